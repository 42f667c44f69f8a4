"""Parallel efficiency of the worker processes: serial time / parallel time, 2 workers.

For the xhopper, xdpole and xdiscrim settings, a few OpenAI-ES generations are run with one
process and with two workers (same seed, so the same episodes); the script prints the
seconds per generation, the efficiency (target >= 1.8) and the overhead of the parallel
machinery: the time the two workers are not running episodes (a generation's time minus
half the episodes' time, as the workers measure it), as a share of a generation; and the
CPU time the master process spends per generation with two workers. When
the efficiency falls short with a small overhead, the episodes themselves ran slower in
two processes at once (shared caches and memory), which the machinery cannot change.

First, per setting, how long two workers take to start and return one short job,
forked and spawned (evaluation.start_method). Then two starting points: the .ini's
random initial network (short episodes, where a generation is cheap and the machinery
weighs most) and the folder's shipped centroid
(a trained network: long episodes, where the time of a real run goes).

    python3 tests/bench/bench_parallel.py [generations [folder ...]]

Needs idle cores: run nothing else meanwhile.
"""
import contextlib
import io
import os
import sys
import time

import numpy as np

from evorobotpy import config as configuration, evaluation, evaluators, problems
from evorobotpy.runner import Runner
from evorobotpy.salimans import Salimans

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")

SETTINGS = [("xhopper", "hopper.ini"), ("xdpole", "ErDpole.ini"), ("xdiscrim", "ErDiscrim.ini")]
TRAINED = "centroidS1.npy"
NORMALISATION_WEIGHT = 1e6   # episodes' worth of statistics behind a loaded normalisation vector


def load_trained(policy, path):
    """Start from a saved genotype; its normalisation vector becomes statistics that the
    few generations of the benchmark barely move."""
    policy.load_genotype(np.load(path), source=path)
    if policy.normalize:
        n = policy.ninputs
        mean, std = policy.normvector[:n], policy.normvector[n:]
        policy.norm_count = NORMALISATION_WEIGHT
        policy.norm_sum = mean * NORMALISATION_WEIGHT
        policy.norm_sumsq = (std ** 2 + mean ** 2) * NORMALISATION_WEIGHT


def seconds_per_generation(cfg, workers, generations, trained=None, seed=1):
    policy = problems.make_policy(cfg)
    policy.reset(seed)
    if trained:
        load_trained(policy, trained)
    evaluator = evaluators.make_evaluator(cfg, policy, workers)
    episode_seconds = []
    run = evaluator.run

    def timed_run(jobs):
        results = run(jobs)
        episode_seconds.append(sum(result.seconds for result in results))
        return results
    evaluator.run = timed_run
    try:
        algo = Runner(Salimans, policy, cfg, seed, outdir="/tmp", evaluator=evaluator)
        algo.started = time.time()
        with contextlib.redirect_stdout(io.StringIO()):
            algo.run_one_generation()              # warm-up (worker start, first episodes)
            t0, cpu0 = time.perf_counter(), time.process_time()
            steps0 = algo.steps
            episode_seconds.clear()
            for _ in range(generations):
                algo.advance()
            seconds = time.perf_counter() - t0
            master = time.process_time() - cpu0     # this process: all of it with workers = 1
            steps = algo.steps - steps0
            episodes = sum(episode_seconds)
            algo.finish()  # once a run: not part of a generation's cost
        return seconds / generations, steps / generations, episodes / generations, \
            master / generations
    finally:
        evaluator.close()


def start_up_seconds(cfg, method):
    """Wall time from starting 2 workers (forked or spawned) to the result of one short
    job: what a run waits before its first generation can go."""
    policy = problems.make_policy(cfg)
    policy.reset(1)
    chosen = evaluation.start_method
    evaluation.start_method = lambda: method
    try:
        start = time.perf_counter()
        evaluator = evaluators.make_evaluator(cfg, policy, 2)
    finally:
        evaluation.start_method = chosen
    try:
        evaluator.set_context(evaluation.Context(normvector=policy.normvector.copy() if policy.normalize else None))
        evaluator.run([evaluation.Job(1, 1, params=policy.params.copy())])
        return time.perf_counter() - start
    finally:
        evaluator.close()


def main():
    generations = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    chosen = sys.argv[2:] or [folder for folder, _ in SETTINGS]
    for folder, ini in SETTINGS:
        if folder not in chosen:
            continue
        os.chdir(os.path.join(ROOT, folder))
        cfg = configuration.load(ini)
        print(f"{folder:8s} 2 workers through their first job: {start_up_seconds(cfg, 'fork'):.3f} s forked, "
              f"{start_up_seconds(cfg, 'spawn'):.3f} s spawned", flush=True)
        starts = [("initial", None)] + ([("trained", TRAINED)] if os.path.exists(TRAINED) else [])
        for label, trained in starts:
            serial, steps, serial_episodes, _ = seconds_per_generation(cfg, 1, generations, trained)
            parallel, _, episodes, master = seconds_per_generation(cfg, 2, generations, trained)
            overhead = max(parallel - episodes / 2, 0.0)
            print(f"{folder:8s} {label:8s} {steps:9.0f} steps/gen {serial:7.3f} s/gen serial, "
                  f"{parallel:7.3f} s/gen with 2 workers: efficiency {serial / parallel:4.2f} "
                  f"(target >= 1.8); episodes {episodes / serial_episodes:4.2f}x as long as serially; "
                  f"parallel overhead {100 * overhead / parallel:4.1f}% of a generation "
                  f"(target < 5%); master CPU {1000 * master:.1f} ms/gen", flush=True)


if __name__ == "__main__":
    main()
