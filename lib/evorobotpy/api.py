"""Evolution from Python, without an .ini file or the command line.

    from evorobotpy import api
    run = api.evolve("CartPole-v1", seed=1, maxmsteps=0.05, nhiddens=10, outdir="runs")
    run.stats[:, 2]        # post-evaluated fitness (bestgfit) of each generation

`evolve` runs exactly what `es.py -f FILE.ini -s SEED` runs for the same options (the
same console lines, output files and numbers).
"""
import dataclasses
import os

import numpy as np

from evorobotpy import algorithms, config as configuration, evaluators, problems


@dataclasses.dataclass
class Evolution:
    """What a run leaves: one statS row per generation (steps, bestfit, bestgfit and three
    figures of the algorithm, doc/files.md), the genotypes of the best networks (None if
    there is none) and the folder of its files."""
    stats: np.ndarray
    bestg: np.ndarray
    best: np.ndarray
    outdir: str


def evolve(environment: str, seed: int = 1, outdir: str = ".", workers: int = 1,
           **options) -> Evolution:
    """Evolve a policy for `environment` (any name es.py accepts: a Gymnasium id, an
    evorobotpy/... id, an Er task) with the .ini options given as keywords
    (algo="CMAES", maxmsteps=0.1, nhiddens=10, ...). The files of the run (statS, bestgS,
    checkpoint, ...) go to `outdir`; `workers` as es.py's -w (0: one per core). Ctrl-C
    stops the run at the end of a generation, files written, raising
    errors.StoppedOnRequest; calling evolve again with the same arguments resumes it."""
    config = configuration.from_options("evolve()", environment=environment, **options)
    name = config.adapt.algo
    cls = algorithms.resolve(name, "algo", os.path.join(os.path.abspath(outdir), "evolve.ini"))
    policy = problems.make_policy(config)
    evaluator = evaluators.make_evaluator(config, policy, workers)
    try:
        policy.reset(seed)
        run = algorithms.make_run(name, cls, policy, config, seed, outdir, evaluator)
        run.run()
    finally:
        evaluator.close()
    columns = 7 if name in algorithms.RUNNERS else 6
    return Evolution(np.asarray(run.stats, dtype=np.float64).reshape(-1, columns),
                     getattr(run, "bestgsol", None), getattr(run, "bestsol", None), outdir)
