#!/usr/bin/env python3
"""Time per step of the shipped locomotors' episodes with evobullet's batched queries
(one PyBullet call for all joints, all parts, all torques) and with the stock robot's
per-joint calls, side by side in one run (the same fitness either way).

Two rounds interleaved of 2 episodes of es.py's rollout on each folder's robot.

    python3 tests/bench/bench_bullet_queries.py

CPU time of this process (time.process_time); ratios are what to compare.
"""
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402

from evorobotpy import config, problems  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ROBOTS = [("xhopper", "hopper.ini", 1), ("xwalker", "walker.ini", 2), ("xhalfcheetah", "halfcheetah.ini", 1),
          ("xant", "ant.ini", 2), ("xhumanoid", "humanoid.ini", 1)]


def policy(folder, ini, seed, stock):
    p = problems.make_policy(config.load(os.path.join(ROOT, folder, ini)))
    p.load_genotype(np.load(os.path.join(ROOT, folder, f"bestgS{seed}.npy")))
    p.rollout(1, 1, collect=False)   # loads the robot
    if stock:
        p.env.unwrapped.queries = p.env.unwrapped.robot
    return p


def main():
    print(f"{'robot':<14} {'batched us/step':>16} {'stock us/step':>14} {'ratio':>6}  same fitness")
    for folder, ini, seed in ROBOTS:
        policies = {"batched": policy(folder, ini, seed, False), "stock": policy(folder, ini, seed, True)}
        times, fitness = {"batched": [], "stock": []}, {}
        for _ in range(2):
            for kind, p in policies.items():
                t0 = time.process_time()
                fitness[kind], steps = p.rollout(2, 100001, collect=False)
                times[kind].append((time.process_time() - t0) / steps * 1e6)
        batched, stock = min(times["batched"]), min(times["stock"])
        print(f"{folder:<14} {batched:>16.0f} {stock:>14.0f} {stock / batched:>5.2f}x  "
              f"{fitness['batched'] == fitness['stock']}")


if __name__ == "__main__":
    main()
