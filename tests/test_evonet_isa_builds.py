"""The network step exists in two builds (portable, and AVX2 where the CPU has it); they
must give the same numbers to the last bit. EVONET_NO_AVX2=1 forces the portable build, so
a child process with it set must reproduce this process's activations exactly."""
import hashlib
import os
import subprocess
import sys

import numpy as np
import pytest

from evonet_support import Rig

# (netType, ninputs, nhiddens, noutputs, nlayers, actFunct, outType, nnetworks, heterogeneous)
CASES = [
    (0, 4, 10, 2, 1, 2, 3, 1, 0), (0, 7, 9, 3, 3, 1, 2, 1, 0), (0, 5, 0, 3, 1, 2, 1, 2, 1),
    (0, 28, 50, 8, 1, 2, 3, 1, 0), (1, 3, 5, 2, 1, 2, 2, 1, 0), (2, 4, 6, 3, 1, 1, 4, 3, 1),
    (3, 3, 10, 1, 1, 2, 2, 1, 0), (3, 8, 10, 2, 1, 2, 2, 2, 1), (3, 1, 1, 1, 1, 2, 3, 1, 0),
    (3, 6, 7, 5, 1, 2, 1, 1, 0), (3, 9, 13, 3, 1, 2, 3, 1, 0),
]


def digest():
    """SHA-256 of every case's activations over 30 steps of random inputs and weights."""
    h = hashlib.sha256()
    for k, (arch, nin, nhid, nout, nl, act, out, nn, het) in enumerate(CASES):
        rig = Rig(netType=arch, ninputs=nin, nhiddens=nhid, noutputs=nout, nlayers=nl,
                  actFunct=act, outType=out, nnetworks=nn, heterogeneous=het)
        rng = np.random.default_rng(k)
        rig.genotype[:] = rng.normal(0.0, 1.5, rig.genotype.size)
        rig.net.resetNet()
        for _ in range(30):
            rig.step(rng.uniform(-3, 3, rig.obs.size).astype(np.float32))
            h.update(rig.neuronact.tobytes())
            h.update(rig.act.tobytes())
    return h.hexdigest()


def test_portable_and_avx2_builds_agree_bit_for_bit():
    env = dict(os.environ, EVONET_NO_AVX2="1")
    here = os.path.dirname(os.path.abspath(__file__))
    code = "import test_evonet_isa_builds as t; print(t.digest())"   # run in tests/
    child = subprocess.run([sys.executable, "-c", code], cwd=here, env=env, capture_output=True,
                           text=True, check=True)
    assert child.stdout.strip() == digest()


@pytest.mark.parametrize("case", range(len(CASES)))
def test_cases_are_finite(case):
    # guards the digest against comparing NaNs that hide a broken build
    arch, nin, nhid, nout, nl, act, out, nn, het = CASES[case]
    rig = Rig(netType=arch, ninputs=nin, nhiddens=nhid, noutputs=nout, nlayers=nl,
              actFunct=act, outType=out, nnetworks=nn, heterogeneous=het)
    rig.genotype[:] = np.random.default_rng(case).normal(0.0, 1.5, rig.genotype.size)
    rig.step(np.ones(rig.obs.size, np.float32))
    assert np.all(np.isfinite(rig.neuronact)) and np.any(rig.neuronact[nin * nn:] != 0.0)
