"""initWeights: per-block statistics of the three schemes, zeroed biases, reproducibility."""
import numpy as np
import pytest

from evonet_support import Rig
from numpy_evonet import NumpyEvonet


def blocks_of(rig):
    a = rig.args
    model = NumpyEvonet(a["ninputs"], a["nhiddens"], a["noutputs"], a["netType"],
                        a["actFunct"], a["outType"], a["bias"], a["nlayers"], a["nbins"],
                        a["randAct"])
    return model.split(rig.genotype[:model.nparams()])


def initialised(seed=3, **kwargs):
    rig = Rig(**kwargs)
    rig.genotype[:] = np.nan      # every parameter must be written
    rig.net.seed(seed)
    rig.net.initWeights()
    assert np.all(np.isfinite(rig.genotype))
    return rig


# (netType, I, H, O, nlayers) -> expected xavier std of each weight block
XAVIER = [
    ((0, 30, 40, 20, 1), lambda I, H, O: [np.sqrt(2 / (I + H)), np.sqrt(2 / (H + O))]),
    ((0, 30, 0, 40, 1), lambda I, H, O: [np.sqrt(2 / (I + O))]),
    ((0, 30, 40, 20, 2), lambda I, H, O: [np.sqrt(2 / (I + 20)), np.sqrt(2 / 40),
                                          np.sqrt(2 / (20 + O))]),
    ((1, 30, 40, 20, 1), lambda I, H, O: [np.sqrt(2 / (I + 2 * H))] * 2
                                         + [np.sqrt(2 / (H + 2 * O))] * 2),
    ((2, 30, 40, 20, 1), lambda I, H, O: [np.sqrt(2 / ((I + H + O) + H + O))]),
    ((3, 30, 20, 20, 1), lambda I, H, O: [np.sqrt(2 / (I + 2 * H)), np.sqrt(2 / (H + O))]),
]


@pytest.mark.parametrize("arch,stds", XAVIER)
def test_xavier_std_per_block(arch, stds):
    net_type, I, H, O, nlayers = arch
    rig = initialised(netType=net_type, ninputs=I, nhiddens=H, noutputs=O, nlayers=nlayers,
                      randAct=2)
    bh, bo, weights, logstd = blocks_of(rig)
    assert np.all(bh == 0) and np.all(bo == 0) and np.all(logstd == 0)
    expected = stds(I, H, O)
    assert len(weights) == len(expected)
    for w, s in zip(weights, expected, strict=True):
        n = w.size                                   # >= 400 samples in every block
        assert abs(w.mean()) < 4 * s / np.sqrt(n)
        assert w.std() == pytest.approx(s, rel=5 / np.sqrt(n))


@pytest.mark.parametrize("net_type", [0, 1, 2, 3])
@pytest.mark.parametrize("out_type", [2, 3])
def test_normalised_rows(net_type, out_type):
    rig = initialised(wInit=1, netType=net_type, ninputs=5, nhiddens=6, noutputs=3,
                      outType=out_type)
    _, _, weights, _ = blocks_of(rig)
    for k, w in enumerate(weights):
        rows = w.reshape(-1, w.shape[-1])            # LSTM: one row per (unit, gate)
        last = k == len(weights) - 1
        target = 0.01 if (last and out_type == 3) else 1.0
        np.testing.assert_allclose(np.linalg.norm(rows, axis=1), target, rtol=1e-12)
        assert len(np.unique(rows)) == rows.size     # really random, not a constant


def test_uniform_within_range():
    rig = initialised(wInit=2, wrange=0.3, netType=3, ninputs=10, nhiddens=20, noutputs=4)
    _, _, weights, _ = blocks_of(rig)
    w = np.concatenate([b.ravel() for b in weights])
    assert np.all(np.abs(w) <= 0.3)
    assert w.std() == pytest.approx(0.3 / np.sqrt(3), rel=0.03)   # uniform, not Gaussian
    assert w.min() < -0.29 and w.max() > 0.29


def test_same_seed_same_weights_and_heterogeneous_blocks_differ():
    a = initialised(seed=11, nnetworks=2, heterogeneous=1, netType=1)
    b = initialised(seed=11, nnetworks=2, heterogeneous=1, netType=1)
    c = initialised(seed=12, nnetworks=2, heterogeneous=1, netType=1)
    np.testing.assert_array_equal(a.genotype, b.genotype)
    assert not np.array_equal(a.genotype, c.genotype)
    half = a.genotype.size // 2
    assert not np.array_equal(a.genotype[:half], a.genotype[half:])
