"""The compiled episode loop (run_episode) against the per-step Python loop."""
import numpy as np
import pytest

import ErDpole
import net


def lstm_net(rand_act=0, ninputs=3, noutputs=1):
    # the xdpole policy: LSTM 3-10-1, bias, tanh output, Xavier initialisation
    return net.PyEvonet(1, 0, ninputs, 10, noutputs, 1, 0, 1, 3, 2, 2, 0, 0, 0, rand_act, 0.01,
                        1.0, 1, -1.0, 1.0)


def setup_pair(genotype, rand_act=0):
    task = ErDpole.PyErProblem()
    obs, act, done = np.zeros(3, np.float32), np.zeros(1, np.float32), np.zeros(1, np.int32)
    task.copyObs(obs)
    task.copyAct(act)
    task.copyDone(done)
    policy = lstm_net(rand_act)
    params = np.array(genotype, dtype=np.float64)
    policy.copyGenotype(params)
    policy.copyInput(obs)
    policy.copyOutput(act)
    return task, policy, obs, act, done, params


def python_loop(task, policy, maxsteps, done):
    task.reset()
    policy.resetNet()
    total, steps = 0.0, 0
    while steps < maxsteps:
        policy.updateNet()
        total += task.step()
        steps += 1
        if done[0]:
            break
    return total, steps


def genotypes():
    n = lstm_net().computeParameters()
    rng = np.random.default_rng(5)
    out = []
    for scale in (0.1, 0.5, 1.0, 2.0):
        out.append(rng.normal(0.0, scale, n))
    policy = lstm_net()
    g = np.zeros(n)
    policy.copyGenotype(g)
    policy.seed(11)
    policy.initWeights()
    out.append(g.copy())
    return out


@pytest.mark.parametrize("index", range(5))
@pytest.mark.parametrize("rand_act", [0, 1])
def test_run_episode_equals_python_loop_bit_for_bit(index, rand_act):
    genotype = genotypes()[index]
    results = []
    for fast in (False, True):
        task, policy, obs, act, done, params = setup_pair(genotype, rand_act)
        task.seed(1234)
        policy.seed(99)
        trace = []
        for _ in range(3):
            if fast:
                total, steps = task.run_episode(policy, 1000)
            else:
                total, steps = python_loop(task, policy, 1000, done)
            trace.append((total, steps, task.get_state().tobytes(), obs.tobytes(), act.tobytes(),
                          int(done[0])))
        results.append(trace)
    assert results[0] == results[1]
    assert any(t[1] > 1 for t in results[0])          # the networks act for a while


def test_run_episode_respects_maxsteps():
    task, policy, obs, act, done, params = setup_pair(np.zeros(lstm_net().computeParameters()))
    task.seed(3)
    # a zero network outputs 0: the poles fall after some steps; cap well before
    total, steps = task.run_episode(policy, 5)
    assert (total, steps) == (5.0, 5)
    assert task.run_episode(policy, 0) == (0.0, 0)


def test_run_episode_rejects_mismatched_networks():
    task, policy, obs, act, done, params = setup_pair(np.zeros(lstm_net().computeParameters()))
    with pytest.raises(TypeError, match="PyEvonet"):
        task.run_episode(object(), 10)
    with pytest.raises(ValueError, match="maxsteps"):
        task.run_episode(policy, -1)
    other = np.zeros(3, np.float32)
    policy.copyInput(other)
    with pytest.raises(ValueError, match="observation buffer"):
        task.run_episode(policy, 10)
    wide = lstm_net(ninputs=4)
    with pytest.raises(ValueError, match="3 inputs"):
        task.run_episode(wide, 10)
    unready = lstm_net()
    with pytest.raises(RuntimeError, match="genotype"):
        task.run_episode(unready, 10)


def test_parallel_threads_give_the_sequential_results():
    """run_episode releases the GIL; tasks and networks share no state, so episodes run in
    threads give exactly the sequential numbers."""
    import threading
    gens = genotypes()

    def episodes(genotype, seed):
        task, policy, *_ = setup_pair(genotype)
        task.seed(seed)
        return [task.run_episode(policy, 1000) for _ in range(20)]

    expected = [episodes(g, 10 + k) for k, g in enumerate(gens)]
    got = [None] * len(gens)

    def worker(k):
        got[k] = episodes(gens[k], 10 + k)
    threads = [threading.Thread(target=worker, args=(k,)) for k in range(len(gens))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == expected
