"""Parallel efficiency of the worker processes: serial time / parallel time, 2 workers.

For the xhopper and xdpole settings, a few OpenAI-ES generations are run with one
process and with two workers (same seed, so the same episodes); the script prints the
seconds per generation, the efficiency (target >= 1.8) and the overhead of the parallel
machinery, estimated as parallel time - serial time / 2, as a share of a generation.

    python3 tests/bench/bench_parallel.py [generations]
"""
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "bin"))

import config as configuration  # noqa: E402
import evaluation  # noqa: E402
import problems  # noqa: E402
from salimans import Salimans  # noqa: E402

SETTINGS = [("xhopper", "hopper.ini"), ("xdpole", "ErDpole.ini")]


def seconds_per_generation(cfg, workers, generations, seed=1):
    policy = problems.make_policy(cfg)
    policy.reset(seed)
    evaluator = evaluation.make_evaluator(cfg, policy, workers)
    try:
        algo = Salimans(policy, cfg, seed, outdir="/tmp", evaluator=evaluator)
        algo.start()
        algo.started = time.time()
        algo.run_one_generation()              # warm-up (worker start, first episodes)
        t0 = time.perf_counter()
        for _ in range(generations):
            algo.advance()
        algo.flush()
        return (time.perf_counter() - t0) / generations, algo.steps
    finally:
        evaluator.close()


def main():
    generations = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    for folder, ini in SETTINGS:
        os.chdir(os.path.join(ROOT, folder))
        cfg = configuration.load(ini)
        serial, steps = seconds_per_generation(cfg, 1, generations)
        parallel, _ = seconds_per_generation(cfg, 2, generations)
        overhead = max(parallel - serial / 2, 0.0)
        print(f"{folder:8s} {serial:7.3f} s/gen serial, {parallel:7.3f} s/gen with 2 workers: "
              f"efficiency {serial / parallel:4.2f} (target >= 1.8), parallel overhead "
              f"{100 * overhead / parallel:4.1f}% of a generation (target < 5%)")


if __name__ == "__main__":
    main()
