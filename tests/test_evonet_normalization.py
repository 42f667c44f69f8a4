"""Observation normalisation: statistics from every network's raw inputs, in-place apply."""
import numpy as np
import pytest

from evonet_support import Rig


def expected_vectors(samples):
    x = np.asarray(samples, dtype=np.float64)
    count = 0.01 + len(x)
    mean = x.sum(axis=0) / count
    std = np.sqrt(np.maximum((0.01 + (x ** 2).sum(axis=0)) / count - mean ** 2, 0.01))
    return mean, std


def feed(rig, rng, steps, scale, offset):
    nin, nn = rig.args["ninputs"], rig.args["nnetworks"]
    seen = []
    for _ in range(steps):
        obs = (offset + scale * rng.normal(size=nin * nn)).astype(np.float32)
        seen.extend(obs.reshape(nn, nin))
        rig.step(obs)
    return seen


def test_statistics_pool_every_network():
    rig = Rig(nnetworks=3, heterogeneous=1, ninputs=4, normalize=1)
    rng = np.random.default_rng(5)
    offset, scale = np.array([1.0, -2.0, 0.0, 5.0]), np.array([0.5, 2.0, 0.05, 3.0])
    rig.net.normphase(1)
    seen = feed(rig, rng, 200, np.tile(scale, 3), np.tile(offset, 3))
    rig.net.normphase(0)
    feed(rig, rng, 50, 100.0, 0.0)                   # not collected
    rig.net.updateNormalizationVectors()
    mean, std = expected_vectors(seen)
    np.testing.assert_allclose(rig.normvec[:4], mean, rtol=1e-12)
    np.testing.assert_allclose(rig.normvec[4:], std, rtol=1e-12)
    assert std[2] == pytest.approx(0.1)              # variance floor 0.01
    total, squares, count = rig.net.getNormalizationStats()
    assert count == pytest.approx(0.01 + 600)


def test_phase_starts_off_and_raw_values_are_collected_after_an_update():
    rig = Rig(ninputs=3, normalize=1)
    rng = np.random.default_rng(2)
    feed(rig, rng, 20, 1.0, 0.0)                     # phase 0 at construction
    total, squares, count = rig.net.getNormalizationStats()
    assert count == 0.01 and np.all(total == 0) and np.all(squares == 0.01)
    rig.net.normphase(1)
    seen = feed(rig, rng, 100, 2.0, 3.0)
    rig.net.updateNormalizationVectors()             # now inputs are being normalised...
    seen += feed(rig, rng, 100, 2.0, 3.0)            # ...but raw values still collected
    rig.net.updateNormalizationVectors()
    mean, std = expected_vectors(seen)
    np.testing.assert_allclose(rig.normvec, np.concatenate([mean, std]), rtol=1e-12)


@pytest.mark.parametrize("clip", [0, 1])
def test_apply_in_place_and_clip(clip):
    rig = Rig(nnetworks=2, ninputs=3, nhiddens=0, noutputs=1, normalize=1, clip=clip)
    rig.normvec[:] = [1.0, -1.0, 0.0, 2.0, 0.5, 0.01]
    rig.net.setNormalizationVectors()
    raw = np.array([3.0, 0.0, 1.0, -1.0, -1.0, -0.2], dtype=np.float32)
    _, act = rig.step(raw)
    expected = ((raw.astype(np.float64) - np.tile(rig.normvec[:3], 2))
                / np.tile(rig.normvec[3:], 2)).astype(np.float32)
    if clip:
        expected = np.clip(expected, -5, 5)
    np.testing.assert_array_equal(rig.obs, expected)            # the caller's buffer
    k = rig.nneurons
    np.testing.assert_array_equal(act[0:3], expected[:3])       # processed inputs
    np.testing.assert_array_equal(act[k:k + 3], expected[3:])
    assert (abs(rig.obs[2]) == 5.0) == bool(clip)               # 1/0.01 = 100 clipped


def test_clip_without_normalisation():
    rig = Rig(ninputs=2, nhiddens=0, noutputs=1, clip=1)
    rig.step([7.0, -0.5])
    np.testing.assert_array_equal(rig.obs, [5.0, -0.5])


def test_reset_and_checkpoint_round_trip():
    rig = Rig(ninputs=2, normalize=1)
    rig.net.normphase(1)
    feed(rig, np.random.default_rng(0), 30, 1.0, 2.0)
    saved = rig.net.getNormalizationStats()
    other = Rig(ninputs=2, normalize=1)
    other.net.setNormalizationStats(*saved)
    rig.net.updateNormalizationVectors()
    other.net.updateNormalizationVectors()
    np.testing.assert_array_equal(rig.normvec, other.normvec)
    rig.net.resetNormalizationVectors()
    total, squares, count = rig.net.getNormalizationStats()
    assert count == 0.01 and list(squares) == [0.01, 0.01]
    rig.step([3.0, 4.0])                     # mean 0, std 1 after a reset
    np.testing.assert_array_equal(rig.obs, [3.0, 4.0])
    with pytest.raises(ValueError, match="expected 2"):
        rig.net.setNormalizationStats(np.zeros(3), np.zeros(2), 1.0)
