"""run_episodes: a candidate's episodes in one call. Without action noise the ErDpole
episodes advance in lock-step (four at once, the finished ones masked); they must give
the numbers of the same episodes run one after the other with run_episode, to the bit."""
import numpy as np
import pytest

import ErDiscrim
import net
from conftest import ROOT
from test_erdpole_episode import genotypes, setup_pair


def sequential(genotype, seed, n, maxsteps, rand_act=0):
    task, policy, obs, *_ = setup_pair(genotype, rand_act)
    task.seed(seed)
    policy.seed(seed)
    episodes = [task.run_episode(policy, maxsteps) for _ in range(n)]
    return episodes, task.get_state(), obs.copy()


def batched(genotype, seed, n, maxsteps, rand_act=0):
    task, policy, obs, *_ = setup_pair(genotype, rand_act)
    task.seed(seed)
    policy.seed(seed)
    episodes = task.run_episodes(policy, n, maxsteps)
    return episodes, task.get_state(), obs.copy()


def bits(values):
    return np.asarray(values, dtype=np.float64).view(np.uint64)


@pytest.mark.parametrize("index", range(5))
@pytest.mark.parametrize("n", [1, 3, 4, 5, 10])
def test_lockstep_episodes_equal_one_by_one(index, n):
    genotype = genotypes()[index]
    for maxsteps in (1000, 37):
        want, state, obs = sequential(genotype, 7 + index, n, maxsteps)
        got, got_state, got_obs = batched(genotype, 7 + index, n, maxsteps)
        assert got == want
        np.testing.assert_array_equal(bits(got_state), bits(state))   # the last episode's end
        np.testing.assert_array_equal(got_obs, obs)


def test_episodes_of_different_lengths_are_masked_not_stopped():
    """The shipped xdpole robot, its weights a little disturbed: some episodes balance to
    the end, others fall at different steps."""
    shipped = np.load(f"{ROOT}/xdpole/bestgS1.npy")
    rng = np.random.default_rng(0)
    lengths = set()
    for k in range(6):
        g = shipped + rng.normal(0.0, 0.05 * k, shipped.size)
        got, state, obs = batched(g, 3, 10, 1000)
        assert (got, list(state), list(obs)) == tuple(
            list(v) if i else v for i, v in enumerate(sequential(g, 3, 10, 1000)))
        lengths |= {steps for _, steps in got}
    assert len(lengths) > 5 and 1000 in lengths   # short and full episodes side by side


def test_the_next_call_goes_on_from_the_tasks_generator():
    g = genotypes()[2]
    task, policy, *_ = setup_pair(g)
    task.seed(5)
    first, second = task.run_episodes(policy, 4, 1000), task.run_episodes(policy, 6, 1000)
    assert first + second == sequential(g, 5, 10, 1000)[0]


@pytest.mark.parametrize("index", [0, 4])
def test_networks_with_action_noise_run_one_by_one(index):
    genotype = genotypes()[index]
    assert batched(genotype, 2, 6, 1000, 1)[0] == sequential(genotype, 2, 6, 1000, 1)[0]


def test_a_changed_genotype_is_read_on_the_next_call():
    gens = genotypes()
    task, policy, obs, act, done, params = setup_pair(gens[0])
    for g in gens[1:3]:
        params[:] = g
        task.seed(1)
        assert task.run_episodes(policy, 5, 1000) == sequential(g, 1, 5, 1000)[0]


def test_discrim_episodes_in_one_call_equal_one_by_one():
    def make(seed):
        env = ErDiscrim.PyErProblem()
        obs, act, done = np.zeros(8, np.float32), np.zeros(2, np.float32), np.zeros(1, np.int32)
        env.copyObs(obs), env.copyAct(act), env.copyDone(done)
        n = net.PyEvonet(ninputs=8, nhiddens=10, noutputs=2, bias=1, netType=3, randAct=1)
        g = np.zeros(n.computeParameters())
        n.copyGenotype(g), n.copyInput(obs), n.copyOutput(act)
        n.seed(seed), n.initWeights()
        env.seed(seed)
        return env, n
    env, n = make(4)
    want = [env.run_episode(n, 300) for _ in range(7)] + [env.pose()]
    env, n = make(4)
    assert env.run_episodes(n, 7, 300) + [env.pose()] == want


def test_bad_calls_raise_clear_errors():
    task, policy, *_ = setup_pair(genotypes()[0])
    with pytest.raises(ValueError, match=">= 1"):
        task.run_episodes(policy, 0, 100)
    with pytest.raises(ValueError, match="maxsteps"):
        task.run_episodes(policy, 3, -1)
    with pytest.raises(TypeError, match="PyEvonet"):
        task.run_episodes(object(), 3, 100)
