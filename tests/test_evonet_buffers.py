"""Bad buffers raise clear errors (checked in a subprocess, so a crash fails the test);
objects do not share state."""
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from evonet_support import Rig

SETUP = """
import numpy as np, net
n = net.PyEvonet(2, 1, 4, 10, 2, 1, 0, 1, 0, 2, 3, 0, 0, 1, 0, 0.0, 0.0, 1, -1.0, 1.0)
P = n.computeParameters()    # 2 * (12 + 40 + 20) = 144
"""

BAD = {
    "genotype-dtype": ("n.copyGenotype(np.zeros(P, dtype=np.float32))", TypeError, "float64"),
    "genotype-length": ("n.copyGenotype(np.zeros(P - 1))", ValueError, "expected 144"),
    "genotype-list": ("n.copyGenotype([0.0] * P)", TypeError, "ndarray"),
    "input-dtype": ("n.copyInput(np.zeros(8))", TypeError, "float32"),
    "input-length": ("n.copyInput(np.zeros(4, dtype=np.float32))", ValueError, "expected 8"),
    "input-strided": ("n.copyInput(np.zeros(16, dtype=np.float32)[::2])", ValueError,
                      "contiguous"),
    "output-length": ("n.copyOutput(np.zeros(2, dtype=np.float32))", ValueError,
                      "expected 4"),
    "neuronact-length": ("n.copyNeuronact(np.zeros(16))", ValueError, "expected 32"),
    "normalization-length": ("n.copyNormalization(np.zeros(4))", ValueError, "expected 8"),
    "readonly": ("a = np.zeros(P); a.flags.writeable = False; n.copyGenotype(a)",
                 ValueError, "writeable"),
    "update-unregistered": ("n.updateNet()", RuntimeError, "copyGenotype"),
    "update-without-output": ("n.copyGenotype(np.zeros(P)); "
                              "n.copyInput(np.zeros(8, dtype=np.float32)); n.updateNet()",
                              RuntimeError, "copyOutput"),
    "init-unregistered": ("n.initWeights()", RuntimeError, "copyGenotype"),
    "setnorm-unregistered": ("n.setNormalizationVectors()", RuntimeError, "copyNormalization"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_use_raises_in_subprocess(case):
    statement, error, text = BAD[case]
    code = SETUP + textwrap.dedent(f"""
        try:
            {statement}
        except {error.__name__} as e:
            print("RAISED", e)
        else:
            print("NO ERROR")
        """)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("RAISED"), proc.stdout
    assert text in proc.stdout


def test_registered_arrays_stay_alive():
    rig = Rig(ninputs=2, nhiddens=2, noutputs=1)
    rig.net.copyGenotype(np.full(rig.genotype.size, 0.1))   # only the wrapper holds it
    import gc
    gc.collect()
    np.zeros(10000)                                          # reuse freed memory if any
    rig.net.updateNet()
    h = np.tanh(0.1 + 0.0)
    assert rig.act[0] == pytest.approx(0.1 + 2 * 0.1 * h, abs=1e-6)


def test_networks_do_not_share_state():
    def trace(rig, other=None):
        rig.net.seed(5)
        rig.net.resetNet()
        out = []
        for t in range(10):
            if other is not None:                # interleave a second object's work
                other.net.seed(100 + t)
                other.net.initWeights()
                other.step(np.ones(other.obs.size))
            out.append(rig.step(np.full(rig.obs.size, 0.3))[0])
        return np.array(out)

    a = Rig(ninputs=3, nhiddens=4, noutputs=2, netType=3, randAct=1, randActR=0.5)
    a.net.seed(1)
    a.net.initWeights()
    alone = trace(a)
    b = Rig(ninputs=5, nhiddens=6, noutputs=3, netType=2, randAct=1, randActR=2.0,
            normalize=1)
    b.net.normphase(1)
    np.testing.assert_array_equal(trace(a, other=b), alone)
    _, _, count = a.net.getNormalizationStats()
    assert count == 0.01                          # b's statistics stayed in b


def test_neuronact_buffer_is_optional():
    from evonet_support import make_net
    n, _ = make_net(ninputs=2, nhiddens=3, noutputs=1, netType=1)
    g = np.full(n.computeParameters(), 0.2)
    x = np.array([1.0, -1.0], dtype=np.float32)
    y = np.zeros(1, dtype=np.float32)
    n.copyGenotype(g)
    n.copyInput(x)
    n.copyOutput(y)
    n.updateNet()                                  # internal activations
    first = y.copy()
    act = np.zeros(n.nneurons())
    n.copyNeuronact(act)                           # from now on the caller's vector
    n.resetNet()
    n.updateNet()
    np.testing.assert_array_equal(y, first)
    assert act[0] == 1.0 and y[0] == pytest.approx(act[-1], abs=1e-6)
