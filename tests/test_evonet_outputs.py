"""Actions: Gaussian noise (fixed or evolvable std), bin decoding, per-network stride."""
import numpy as np
import pytest

from evonet_support import Rig

STEPS = 20000


def noise_samples(rig):
    rig.net.seed(42)
    return np.array([rig.step(np.zeros(rig.obs.size))[0] for _ in range(STEPS)])


def check_gaussian(samples, mean, std):
    n = len(samples)
    assert abs(samples.mean() - mean) < 4 * std / np.sqrt(n)
    assert samples.std() == pytest.approx(std, rel=0.03)


def test_fixed_noise():
    rig = Rig(ninputs=2, nhiddens=3, noutputs=2, randAct=1, randActR=0.3)
    rig.genotype[:] = 0.0
    rig.genotype[3:5] = [0.25, -1.0]                 # output biases: noise-free outputs
    samples = noise_samples(rig)
    check_gaussian(samples[:, 0], 0.25, 0.3)
    check_gaussian(samples[:, 1], -1.0, 0.3)
    assert abs(np.corrcoef(samples.T)[0, 1]) < 0.05  # independent draws
    _, act = rig.step([0.0, 0.0])
    np.testing.assert_array_equal(act[-2:], [0.25, -1.0])   # activations stay noise-free


def test_evolvable_noise():
    rig = Rig(nnetworks=2, heterogeneous=1, ninputs=2, nhiddens=0, noutputs=2, randAct=2)
    rig.genotype[:] = 0.0
    per = rig.genotype.size // 2                     # 2 biases, 4 weights, 2 log-stds
    rig.genotype[per - 2:per] = np.log([0.5, 2.0])
    rig.genotype[2 * per - 2:] = np.log([0.1, 1.0])
    samples = noise_samples(rig)
    for k, std in enumerate([0.5, 2.0, 0.1, 1.0]):
        check_gaussian(samples[:, k], 0.0, std)


def test_bins_decode_with_per_network_stride():
    rig = Rig(nnetworks=2, heterogeneous=1, ninputs=1, nhiddens=0, noutputs=2, nbins=5,
              low=-2.0, high=3.0)
    per = rig.genotype.size // 2                     # 10 output biases + 10 weights
    rig.genotype[:] = 0.0
    winners = [3, 0, 4, 1]
    for n in range(2):
        for k in range(2):
            rig.genotype[n * per + k * 5 + winners[2 * n + k]] = 1.0
    rig.genotype[per + 2] = 0.5                      # net 1 action 0: a lower runner-up
    actions, act = rig.step([0.0, 0.0])
    np.testing.assert_allclose(actions, [-2.0 + j / 4 * 5.0 for j in winners])
    assert rig.neuronact.size == 2 * (1 + 10)


def test_bins_first_maximum_wins_and_noise_uses_randActR():
    rig = Rig(ninputs=1, nhiddens=0, noutputs=1, nbins=3, randAct=1, randActR=0.2,
              low=0.0, high=1.0)
    rig.genotype[:] = 0.0                            # all bins tie -> bin 0 -> low
    samples = noise_samples(rig)
    check_gaussian(samples[:, 0], 0.0, 0.2)


def test_noise_follows_the_seed():
    rig = Rig(ninputs=2, nhiddens=3, noutputs=2, randAct=1, randActR=1.0)
    rig.net.seed(9)
    a = [rig.step([0, 0])[0] for _ in range(5)]
    rig.net.seed(9)
    b = [rig.step([0, 0])[0] for _ in range(5)]
    np.testing.assert_array_equal(a, b)
