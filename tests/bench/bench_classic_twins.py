#!/usr/bin/env python3
"""Steps per second of es.py's CartPole-v1, Acrobot-v1, Pendulum-v1 and
MountainCarContinuous-v0 episodes, in the compiled twin and in Gymnasium's own steps,
side by side in one run (the same numbers either way).

The shipped seed-1 robots of xcartpole, xacrobot, xpendulum and xmountaincarcontinuous,
20 episodes of es.py's
rollout (action noise and normalisation as in the folder's .ini), three rounds
interleaved.

    python3 tests/bench/bench_classic_twins.py

CPU time of this process (time.process_time); ratios are what to compare.
"""
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402

from evorobotpy import config, problems  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXPERIMENTS = [("xcartpole", "cartpole.ini"), ("xacrobot", "acrobot.ini"), ("xpendulum", "pendulum.ini"),
               ("xmountaincarcontinuous", "mountaincarcontinuous.ini")]


def steps_per_second(policy, rounds_of=20):
    t0 = time.process_time()
    fitness, steps = policy.rollout(rounds_of, 100001, collect=False)
    return steps / (time.process_time() - t0), fitness


def main():
    print(f"{'experiment':<22} {'twin steps/s':>14} {'Gymnasium steps/s':>18} {'ratio':>7}  same fitness")
    for folder, ini in EXPERIMENTS:
        policies = {}
        for kind in ("twin", "gym"):
            policy = problems.make_policy(config.load(os.path.join(ROOT, folder, ini)))
            policy.load_genotype(np.load(os.path.join(ROOT, folder, "bestgS1.npy")))
            if kind == "gym":
                policy.twin = None
            policies[kind] = policy
        rates = {"twin": [], "gym": []}
        fitness = {}
        for _ in range(3):
            for kind, policy in policies.items():
                rate, fitness[kind] = steps_per_second(policy)
                rates[kind].append(rate)
        twin, gym = max(rates["twin"]), max(rates["gym"])
        print(f"{folder:<22} {twin:>14,.0f} {gym:>18,.0f} {twin / gym:>6.1f}x  "
              f"{fitness['twin'] == fitness['gym']}")


if __name__ == "__main__":
    main()
