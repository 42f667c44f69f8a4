"""ErDpole speed: double-pole steps per second and whole-episode throughput with the xdpole
policy (LSTM 3-10-1), per-step Python loop vs the compiled run_episode.

    python tests/bench/bench_erdpole.py [--seconds 2]

The reference evorobotpy trains xdpole at about 350k steps/s (0.7 us per double-pole step,
1.6 us per LSTM update); the target is 3x that (5x aimed). Times are CPU time of this process (time.process_time),
so other jobs sharing the cores disturb the figures less than wall-clock time would.
"""
import argparse
import time

import numpy as np

import ErDpole
import net

REFERENCE_STEPS_PER_S = 350e3


def make_task():
    task = ErDpole.PyErProblem()
    obs, act, done = np.zeros(3, np.float32), np.zeros(1, np.float32), np.zeros(1, np.int32)
    task.copyObs(obs)
    task.copyAct(act)
    task.copyDone(done)
    task.seed(1)
    return task, obs, act, done


def make_net(obs, act, nhiddens, architecture, genotype_seed=0, scale=None):
    policy = net.PyEvonet(1, 0, 3, nhiddens, 1, 1, 0, 1, architecture, 2, 2, 0, 0, 0, 0, 0.01,
                          1.0, 1, -1.0, 1.0)
    params = np.zeros(policy.computeParameters())
    policy.copyGenotype(params)
    policy.copyInput(obs)
    policy.copyOutput(act)
    if scale is None:
        policy.seed(genotype_seed)
        policy.initWeights()
    else:
        params[:] = np.random.default_rng(genotype_seed).normal(0, scale, params.size)
    return policy, params


def timed(run, seconds):
    """Runs `run()` (returning steps done) until `seconds` pass; returns steps per second."""
    run()                                         # warm-up
    steps, start = 0, time.process_time()
    while time.process_time() - start < seconds:
        steps += run()
    return steps / (time.process_time() - start)


def per_step_cost(task, policy, seconds, episodes=200):
    """Marginal cost of one step (us) inside run_episode, with the per-episode overhead
    (Python call, checks, reset) removed: the same seeded episodes are run capped at one
    step and uncapped, and the time difference is divided by the step difference."""
    def batch(maxsteps):
        task.seed(7)
        steps, start = 0, time.process_time()
        for _ in range(episodes):
            steps += task.run_episode(policy, maxsteps)[1]
        return time.process_time() - start, steps
    batch(1000)                                   # warm-up
    full, one = [], []
    deadline = time.process_time() + seconds
    while time.process_time() < deadline:         # minimum over repeats: least disturbed
        full.append(batch(1000))
        one.append(batch(1))
    (t_full, s_full), (t_one, s_one) = min(full), min(one)
    return (t_full - t_one) / (s_full - s_one) * 1e6


def pole_step_cpp(seconds):
    """Task steps in C++ with a feed-forward net of 1 hidden unit (whose cost is small next
    to the physics): throughput over whole episodes, and the marginal cost of a step."""
    task, obs, act, done = make_task()
    policy, params = make_net(obs, act, 1, 0)
    params[:] = 0.0          # action 0: the poles fall on their own, after about 50 steps
    return (timed(lambda: task.run_episode(policy, 1000)[1], seconds),
            per_step_cost(task, policy, seconds))


def pole_step_python(seconds):
    task, obs, act, done = make_task()
    rng = np.random.default_rng(0)

    def run():
        task.reset()
        n = 0
        while n < 1000:
            act[0] = rng.uniform(-1, 1) if n % 8 == 0 else act[0]
            task.step()
            n += 1
            if done[0]:
                break
        return n
    return timed(run, seconds)


def balancing_genotype(seconds_budget=20.0):
    """A genotype of the xdpole LSTM that keeps the poles up for a while, found by a short
    random search, so episodes are long as in late training (the per-step cost is the same
    either way; long episodes only reduce the per-episode overhead)."""
    task, obs, act, done = make_task()
    best, best_len = None, -1
    start = time.process_time()
    k = 0
    while time.process_time() - start < seconds_budget and best_len < 1000:
        policy, params = make_net(obs, act, 10, 3, genotype_seed=k, scale=1.0)
        length = sum(task.run_episode(policy, 1000)[1] for _ in range(3)) / 3
        if length > best_len:
            best, best_len = params.copy(), length
        k += 1
    return best, best_len


def episode_throughput(genotype, seconds):
    task, obs, act, done = make_task()
    policy, params = make_net(obs, act, 10, 3)
    params[:] = genotype

    def python_loop():
        task.reset()
        policy.resetNet()
        n = 0
        while n < 1000:
            policy.updateNet()
            task.step()
            n += 1
            if done[0]:
                break
        return n

    def compiled():
        return task.run_episode(policy, 1000)[1]

    return (timed(python_loop, seconds), timed(compiled, seconds),
            per_step_cost(task, policy, seconds))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="time per measurement")
    args = parser.parse_args()

    cpp, cpp_step = pole_step_cpp(args.seconds)
    py = pole_step_python(args.seconds)
    print("double-pole task (reference: 0.7 us per step)")
    print(f"  C++ via run_episode, FF 3-1-1 net: {cpp / 1e3:7.0f}k steps/s over episodes; "
          f"marginal {cpp_step:.3f} us per step incl. the tiny net")
    print(f"  per-step Python loop (step only):  {py / 1e3:7.0f}k steps/s")

    genotype, mean_len = balancing_genotype()
    loop, fast, lstm_step = episode_throughput(genotype, args.seconds)
    ref = REFERENCE_STEPS_PER_S
    print(f"xdpole LSTM 3-10-1 (reference: 350k steps/s in training, 1.6 us per LSTM update); "
          f"episodes of mean length {mean_len:.0f}")
    print(f"  per-step Python loop (updateNet; step): {loop / 1e3:7.0f}k steps/s = {loop / ref:.2f}x")
    print(f"  compiled run_episode:                   {fast / 1e3:7.0f}k steps/s = {fast / ref:.2f}x")
    print(f"  marginal step in run_episode: {lstm_step:.3f} us = {1e6 / lstm_step / 1e3:.0f}k steps/s "
          f"= {1e6 / lstm_step / ref:.2f}x (1000-step episodes approach this); "
          f"LSTM update about {lstm_step - cpp_step:.3f} us")

if __name__ == "__main__":
    main()
