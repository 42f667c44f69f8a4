"""ErDpole speed: double-pole steps per second and whole-episode throughput with the xdpole
policy (LSTM 3-10-1), per-step Python loop vs the compiled run_episode.

    python tests/bench/bench_erdpole.py [--seconds 2]

The reference evorobotpy trains xdpole at about 350k steps/s (0.7 us per double-pole step,
1.6 us per LSTM update); the target is 3x that (5x aimed).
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
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        steps += run()
    return steps / (time.perf_counter() - start)


def pole_step_cpp(seconds):
    """Task steps in C++ with a feed-forward net of 1 hidden unit (the network cost is small
    next to the physics); episodes of up to 1000 steps."""
    task, obs, act, done = make_task()
    policy, _ = make_net(obs, act, 1, 0)
    return timed(lambda: task.run_episode(policy, 1000)[1], seconds)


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
    start = time.perf_counter()
    k = 0
    while time.perf_counter() - start < seconds_budget and best_len < 1000:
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

    return timed(python_loop, seconds), timed(compiled, seconds)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="time per measurement")
    args = parser.parse_args()

    cpp = pole_step_cpp(args.seconds)
    py = pole_step_python(args.seconds)
    print(f"double-pole step, C++ via run_episode (FF 3-1-1 net): {cpp / 1e3:9.0f}k steps/s "
          f"({1e6 / cpp:.3f} us/step incl. net)")
    print(f"double-pole step, per-step Python loop:               {py / 1e3:9.0f}k steps/s")

    genotype, mean_len = balancing_genotype()
    loop, fast = episode_throughput(genotype, args.seconds)
    print(f"xdpole LSTM 3-10-1 episodes (mean length {mean_len:.0f} steps):")
    print(f"  per-step Python loop (updateNet; step): {loop / 1e3:9.0f}k steps/s "
          f"= {loop / REFERENCE_STEPS_PER_S:.2f}x the original's 350k")
    print(f"  compiled run_episode:                   {fast / 1e3:9.0f}k steps/s "
          f"= {fast / REFERENCE_STEPS_PER_S:.2f}x the original's 350k "
          f"({1e6 / fast:.3f} us per step incl. LSTM)")


if __name__ == "__main__":
    main()
