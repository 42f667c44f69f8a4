#!/usr/bin/env python3
"""Steps per second of ErDiscrim with the xdiscrim policy (LSTM 8-10-2, tanh outputs,
action noise 0.01): the per-step Python loop against the compiled run_episode, for a
Xavier-initialised network and for the shipped robot (xdiscrim/bestgS1.npy), which
spends its episodes near the cylinder and so senses more objects per step.

    python3 tests/bench/bench_erdiscrim.py [episodes]

The reference toolkit trains xdiscrim at 350-430k steps/s on one core; the ratio below
is against 400k steps/s (target: >= 3x for run_episode).
"""
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # idle BLAS threads would count as CPU time
import numpy as np  # noqa: E402

import ErDiscrim  # noqa: E402
import net  # noqa: E402

REFERENCE_STEPS_PER_S = 400e3


def setup(seed, genotype_file=None):
    env = ErDiscrim.PyErProblem()
    obs = np.zeros(env.ninputs, np.float32)
    act = np.zeros(env.noutputs, np.float32)
    done = np.zeros(1, np.int32)
    env.copyObs(obs)
    env.copyAct(act)
    env.copyDone(done)
    n = net.PyEvonet(1, 0, env.ninputs, 10, env.noutputs, 1, 0, 1, 3, 2, 2, 0, 0, 0, 1, 0.01,
                     0.0, 1, env.low, env.high)
    genotype = np.zeros(n.computeParameters())
    n.copyGenotype(genotype)
    n.copyInput(obs)
    n.copyOutput(act)
    n.seed(seed)
    n.initWeights()
    if genotype_file:
        genotype[:] = np.load(genotype_file)
    env.seed(seed)
    return env, n, done


def python_loop(env, n, done, maxsteps=500):
    env.reset()
    n.resetNet()
    steps = 0
    while steps < maxsteps:
        n.updateNet()
        env.step()
        steps += 1
        if done[0]:
            break
    return steps


def measure(episodes, fn):
    """Steps per second of wall-clock time and of this process's CPU time (the fair figure
    on a shared machine: the reference's 400k steps/s is for one dedicated core)."""
    total = 0
    w0, c0 = time.perf_counter(), time.process_time()
    for _ in range(episodes):
        total += fn()
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    return total / cpu, total / wall, total


def main():
    episodes = int(sys.argv[1]) if len(sys.argv) > 1 else 400
    env, n, done = setup(1)
    slow, slow_wall, s1 = measure(episodes // 4, lambda: python_loop(env, n, done))
    env, n, done = setup(1)
    fast, fast_wall, s2 = measure(episodes, lambda: env.run_episode(n, 500)[1])
    print("ErDiscrim, LSTM 8-10-2, maxsteps 500, Xavier-initialised policy")
    print(f"  per-step Python loop: {slow:12,.0f} steps/CPU-s ({slow_wall:,.0f} wall)  "
          f"{s1} steps  {slow / REFERENCE_STEPS_PER_S:.2f}x reference")
    print(f"  run_episode (C++):    {fast:12,.0f} steps/CPU-s ({fast_wall:,.0f} wall)  "
          f"{s2} steps  {fast / REFERENCE_STEPS_PER_S:.2f}x reference (400k steps/s)")
    print(f"  run_episode / Python loop: {fast / slow:.1f}x")
    shipped = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "xdiscrim",
                           "bestgS1.npy")
    env, n, done = setup(1, shipped)
    trained, trained_wall, s3 = measure(episodes, lambda: env.run_episode(n, 500)[1])
    print(f"  run_episode, shipped robot: {trained:10,.0f} steps/CPU-s ({trained_wall:,.0f} wall)  "
          f"{s3} steps  {trained / REFERENCE_STEPS_PER_S:.2f}x reference")


if __name__ == "__main__":
    main()
