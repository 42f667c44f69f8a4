"""The compiled episode (run_episode) equals the per-step Python loop to the last bit."""
import numpy as np
import pytest

import ErDiscrim
import net


def xdiscrim_net(env, obs, act, seed):
    """The xdiscrim policy: LSTM 8-10-2, tanh outputs, bias, Xavier, action noise 0.01."""
    n = net.PyEvonet(1, 0, env.ninputs, 10, env.noutputs, 1, 0, 1, 3, 2, 2, 0, 0, 0, 1, 0.01,
                     0.0, 1, env.low, env.high)
    genotype = np.zeros(n.computeParameters())
    n.copyGenotype(genotype)
    n.copyInput(obs)
    n.copyOutput(act)
    n.seed(seed)
    n.initWeights()
    genotype *= 3.0  # bolder random policies than Xavier's: they move about more
    return n, genotype


def setup(seed):
    env = ErDiscrim.PyErProblem()
    obs = np.zeros(8, np.float32)
    act = np.zeros(2, np.float32)
    done = np.zeros(1, np.int32)
    env.copyObs(obs)
    env.copyAct(act)
    env.copyDone(done)
    n, g = xdiscrim_net(env, obs, act, seed)
    return env, n, obs, act, done


def python_loop(env, n, done, maxsteps):
    env.reset()
    n.resetNet()
    total, steps = 0.0, 0
    while steps < maxsteps:
        n.updateNet()
        total += env.step()
        steps += 1
        if done[0]:
            break
    return total, steps


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5, 6])
def test_run_episode_equals_the_python_loop(seed):
    env_a, net_a, obs_a, act_a, done_a = setup(seed)
    env_b, net_b, obs_b, act_b, done_b = setup(seed)
    results = []
    for episode in range(3):
        env_a.seed(100 * seed + episode)
        env_b.seed(100 * seed + episode)
        fast = env_a.run_episode(net_a, 500)
        slow = python_loop(env_b, net_b, done_b, 500)
        assert fast == slow                      # exact: same floats
        assert env_a.pose() == env_b.pose()
        assert np.array_equal(obs_a, obs_b) and np.array_equal(act_a, act_b)
        results.append(fast)
    assert isinstance(results[0][0], float) and isinstance(results[0][1], int)


def test_some_random_policies_score_and_some_crash():
    outcomes = set()
    for seed in range(1, 13):
        env, n, obs, act, done = setup(seed)
        env.seed(seed)
        total, steps = env.run_episode(n, 500)
        assert 0 <= total <= steps <= 500
        outcomes.add((total > 0, steps < 500))
    assert len(outcomes) >= 2  # the episodes are not all alike


def test_run_episode_checks_the_network():
    env, n, obs, act, done = setup(1)
    with pytest.raises(TypeError, match="PyEvonet"):
        env.run_episode(object(), 10)
    other = ErDiscrim.PyErProblem()
    other.copyObs(np.zeros(8, np.float32))
    other.copyAct(np.zeros(2, np.float32))
    other.copyDone(np.zeros(1, np.int32))
    with pytest.raises(ValueError, match="this task's observation buffer"):
        other.run_episode(n, 10)
    big = net.PyEvonet(1, 0, 8, 5, 3, 1, 0, 1, 3, 2, 2, 0, 0, 0, 0, 0.0, 0.0, 1, -1.0, 1.0)
    big.copyGenotype(np.zeros(big.computeParameters()))
    big.copyInput(obs)
    with pytest.raises(ValueError):
        big.copyOutput(act)  # the network itself refuses a 2-action buffer for 3 outputs
    fresh = ErDiscrim.PyErProblem()
    with pytest.raises(RuntimeError, match="copyObs"):
        fresh.run_episode(n, 10)


def test_threads_give_the_sequential_results():
    """run_episode releases the GIL (as every task's does); tasks and networks share no
    state, so episodes run in threads give exactly the sequential numbers."""
    import threading

    def episodes(seed):
        env, n, *_ = setup(seed)
        env.seed(seed)
        return [(env.run_episode(n, 300), env.pose(), env.cylinder()) for _ in range(8)]

    seeds = [1, 2, 3, 4]
    expected = [episodes(s) for s in seeds]
    got = [None] * len(seeds)

    def worker(k):
        got[k] = episodes(seeds[k])
    threads = [threading.Thread(target=worker, args=(k,)) for k in range(len(seeds))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == expected
