#!/usr/bin/env python3
"""Time per step of the shipped locomotors' episodes with evobullet's batched queries
(one PyBullet call for all joints, all parts, all torques) and with the stock robot's
per-joint calls, side by side in one run (the same fitness either way).

Two rounds interleaved of 2 episodes of es.py's rollout on each folder's robot.

    python3 tests/bench/bench_bullet_queries.py
    python3 tests/bench/bench_bullet_queries.py --against PYTHON

With --against, PYTHON is the interpreter of another checkout's venv, for example
`git worktree add /tmp/old HEAD~1 && make -C /tmp/old install` and then
/tmp/old/venv/bin/python: this tree's batched step and that checkout's are timed side
by side instead, in child processes taking turns, on this tree's robots.

CPU time of this process (time.process_time); ratios are what to compare.
"""
import json
import os
import subprocess
import sys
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


def timed_rollout(p):
    """CPU microseconds per step of 2 episodes of es.py's rollout, and their fitness."""
    t0 = time.process_time()
    fitness, steps = p.rollout(2, 100001, collect=False)
    return (time.process_time() - t0) / steps * 1e6, fitness


def time_per_step(folder, ini, seed):
    """The best of two timed rollouts of a folder's robot with the batched queries."""
    p = policy(folder, ini, seed, False)
    runs = [timed_rollout(p) for _ in range(2)]
    return min(t for t, _ in runs), runs[-1][1]


def child(python):
    """The times and fitnesses of ROBOTS under `python`, whose venv has its own evorobotpy."""
    out = subprocess.run([python, os.path.abspath(__file__), "--child"], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def against(other):
    print(f"{'robot':<14} {'this us/step':>13} {'other us/step':>14} {'ratio':>6}  same fitness")
    rounds = {"this": [], "other": []}
    for _ in range(2):   # take turns, so that drift in the machine's speed hits both
        rounds["this"].append(child(sys.executable))
        rounds["other"].append(child(other))
    for i, (folder, _, _) in enumerate(ROBOTS):
        this = min(r[i][0] for r in rounds["this"])
        that = min(r[i][0] for r in rounds["other"])
        same = rounds["this"][0][i][1] == rounds["other"][0][i][1]
        print(f"{folder:<14} {this:>13.0f} {that:>14.0f} {that / this:>5.2f}x  {same}")


def main():
    if sys.argv[1:2] == ["--child"]:
        print(json.dumps([time_per_step(*robot) for robot in ROBOTS]))
        return
    if sys.argv[1:2] == ["--against"]:
        if len(sys.argv) != 3 or not os.access(sys.argv[2], os.X_OK):
            sys.exit("usage: bench_bullet_queries.py --against PYTHON (another checkout's venv/bin/python)")
        against(sys.argv[2])
        return
    print(f"{'robot':<14} {'batched us/step':>16} {'stock us/step':>14} {'ratio':>6}  same fitness")
    for folder, ini, seed in ROBOTS:
        policies = {"batched": policy(folder, ini, seed, False), "stock": policy(folder, ini, seed, True)}
        times, fitness = {"batched": [], "stock": []}, {}
        for _ in range(2):
            for kind, p in policies.items():
                us, fitness[kind] = timed_rollout(p)
                times[kind].append(us)
        batched, stock = min(times["batched"]), min(times["stock"])
        print(f"{folder:<14} {batched:>16.0f} {stock:>14.0f} {stock / batched:>5.2f}x  "
              f"{fitness['batched'] == fitness['stock']}")


if __name__ == "__main__":
    main()
