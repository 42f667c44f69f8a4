"""Which episodes feed the observation-normalisation statistics: by default any episode
with probability 0.01 (the original evorobotpy), with normposteval = 1 only the
post-evaluations, every one of them (the original's later openaies.py)."""
import numpy as np
import pytest

from evorobotpy import api, problems, seeding
from evorobotpy.config import from_options
from evorobotpy.errors import UsageError
from evorobotpy.policy import Collect
from evorobotpy.runner import Runner
from evorobotpy.salimans import Salimans

OPTIONS = dict(samplesize=4, ntrials=2, nttrials=3, nhiddens=3, normalize=1, clip=1, maxmsteps=1.0)
POSTEVAL_SEED = 5 + 100000


def cartpole_policy(**options):
    return problems.make_policy(from_options("test.ini", environment="CartPole-v1",
                                             **{**OPTIONS, **options}))


def test_a_rollout_collects_all_none_or_a_sample_of_its_episodes():
    policy = cartpole_policy()
    _, steps = policy.rollout(4, 21, collect=Collect.ALL)
    _, _, count = policy.collected_stats
    assert count == steps > 0          # one count per step of every episode
    policy.rollout(4, 21, collect=Collect.NONE)
    assert policy.collected_stats is None
    # the usual share: an episode collects when its seed's draw is below 0.01
    picked, expected = [], []
    for seed in range(400):
        policy.rollout(1, seed, collect=True)
        picked.append(policy.collected_stats is not None)
        expected.append(seeding.generator(seed, seeding.NORMALIZE).random(1)[0] < 0.01)
    assert picked == expected and 1 <= sum(picked) <= 12


class RecordingPolicy:
    """The CartPole policy, with a log of each rollout: (seed, collect, steps, count)."""

    def __init__(self, policy):
        self.policy, self.log = policy, []

    def __getattr__(self, name):
        return getattr(self.policy, name)

    def rollout(self, ntrials, seed, collect=Collect.SAMPLED, watcher=None, report=None, posteval=False):
        fitness, steps = self.policy.rollout(ntrials, seed, collect, watcher, report)
        stats = self.policy.collected_stats
        self.log.append((seed, Collect(collect), steps, None if stats is None else stats[2]))
        return fitness, steps


def run_generations(outdir, normposteval, generations=6):
    policy = RecordingPolicy(cartpole_policy(normposteval=normposteval))
    config = from_options("test.ini", environment="CartPole-v1", normposteval=normposteval, **OPTIONS)
    runner = Runner(Salimans, policy, config, seed=5, outdir=str(outdir))
    runner.generation_count = 0
    for _ in range(generations):
        runner.run_one_generation()
    runner.finish()
    return policy


def test_normposteval_takes_the_statistics_from_every_post_evaluation_and_nothing_else(tmp_path):
    policy = run_generations(tmp_path, normposteval=1)
    posteval = [entry for entry in policy.log if entry[0] == POSTEVAL_SEED]
    others = [entry for entry in policy.log if entry[0] != POSTEVAL_SEED]
    assert len(posteval) == 6 and len(others) == 6 * (2 * 4 + 1)
    assert all(collect == Collect.NONE and count is None for _, collect, _, count in others)
    assert all(collect == Collect.ALL and count == steps for _, collect, steps, count in posteval)
    # the run's totals are the post-evaluations' steps on top of the 0.01 prior
    assert policy.policy.norm_count == pytest.approx(0.01 + sum(steps for _, _, steps, _ in posteval))


def test_by_default_every_episode_may_collect(tmp_path):
    policy = run_generations(tmp_path, normposteval=0)
    assert {collect for _, collect, _, _ in policy.log} == {Collect.SAMPLED}


def test_normposteval_runs_give_the_same_bytes_with_one_or_two_workers(tmp_path):
    files = []
    for workers in (1, 2):
        outdir = tmp_path / f"w{workers}"
        outdir.mkdir()
        api.evolve("CartPole-v1", seed=3, outdir=str(outdir), workers=workers,
                   **{**OPTIONS, "maxmsteps": 0.01, "normposteval": 1})
        files.append([(outdir / name).read_bytes() for name in ("statS3.npy", "bestgS3.npy", "centroidS3.npy")])
    assert files[0] == files[1]
    vector = np.load(tmp_path / "w1" / "centroidS3.npy")[-8:]   # 4 means, 4 stds
    assert np.any(vector[:4] != 0.0) and np.any(vector[4:] != 1.0)   # statistics were taken


def test_normposteval_without_post_evaluations_is_refused():
    with pytest.raises(UsageError, match="normposteval = 1 needs post-evaluation episodes"):
        from_options("test.ini", environment="CartPole-v1", **{**OPTIONS, "nttrials": 0, "normposteval": 1})


def test_the_policy_computes_the_networks_normalisation_vector_to_the_bit():
    """The statistics live in the policy only; the means and stds it computes are those the
    network's own updateNormalizationVectors computes from the same statistics, bit for bit
    (tiny, huge, near-constant inputs and a variance that rounds below zero included)."""
    policy = cartpole_policy()
    n = policy.ninputs
    rng = np.random.default_rng(11)
    for trial in range(200):
        count = 0.01 + float(rng.integers(0, 10 ** rng.integers(1, 7)))
        mean = rng.normal(0, 10.0 ** rng.integers(-3, 4), n)
        spread = np.abs(rng.normal(0, 10.0 ** rng.integers(-6, 3), n))
        total = mean * count
        squares = (mean ** 2 + spread ** 2) * count
        if trial % 5 == 0:
            squares = mean * mean * count * (1 - 1e-16)    # rounds to a variance just below 0
        policy.norm_sum, policy.norm_sumsq, policy.norm_count = total, squares, count
        policy.update_normalization()
        policy.net.setNormalizationStats(total, squares, count)
        mine = policy.normvector.copy()
        policy.net.updateNormalizationVectors()         # writes the network's into the same buffer
        assert mine.tobytes() == policy.normvector.tobytes(), trial


class CountingNet:
    """A network that counts the calls that move normalisation data between Python and C++."""
    MOVES = ("setNormalizationVectors", "setNormalizationStats", "updateNormalizationVectors",
             "getNormalizationStats", "resetNormalizationVectors")

    def __init__(self, net):
        self.net, self.calls = net, {name: 0 for name in self.MOVES}

    def __getattr__(self, name):
        if name in self.MOVES:
            self.calls[name] += 1
        return getattr(self.net, name)


def test_one_transfer_of_the_normalisation_per_generation_and_the_statistics_never():
    """Per generation the network is handed the vector once; the statistics stay in the
    policy. What a rollout gathers (here every post-evaluation episode, normposteval = 1)
    is collected in the network's zeroed accumulator and read back, episode by episode."""
    config = from_options("test.ini", environment="MountainCarContinuous-v0", samplesize=3, ntrials=1,
                          nttrials=2, nhiddens=3, normalize=1, normposteval=1, maxsteps=50, maxmsteps=1.0)
    policy = problems.make_policy(config)
    policy.reset(5)
    policy.net = counting = CountingNet(policy.net)
    runner = Runner(Salimans, policy, config, seed=5)
    for generation in range(1, 6):
        before = dict(counting.calls)
        runner.run_one_generation()      # its jobs, then its post-evaluation on its own
        moved = {name: counting.calls[name] - before[name] for name in counting.calls}
        assert moved == {"setNormalizationVectors": 1, "updateNormalizationVectors": 0,
                         "resetNormalizationVectors": 0,
                         "setNormalizationStats": 1, "getNormalizationStats": 2}, generation
    assert policy.norm_count == pytest.approx(0.01 + 5 * 100)   # 5 post-evaluations of 2 x 50 steps
