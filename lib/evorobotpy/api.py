"""Evolution from Python, without an .ini file or the command line.

    from evorobotpy import api
    run = api.evolve("CartPole-v1", seed=1, maxmsteps=0.05, nhiddens=10, outdir="runs")
    run.stats[:, 2]        # post-evaluated fitness (bestgfit) of each generation

`evolve` runs exactly what `es.py -f FILE.ini -s SEED` runs for the same options (the
same console lines, output files and numbers).
"""
import dataclasses

import numpy as np

from evorobotpy import experiment


@dataclasses.dataclass
class Evolution:
    """What a run leaves: one statS row per generation (`columns` names them: steps,
    bestfit, bestgfit and three figures of the algorithm, doc/files.md; coevo2's rows
    are its own), the genotypes of the best networks (None if there is none) and the
    folder of its files."""
    stats: np.ndarray
    bestg: np.ndarray | None
    best: np.ndarray | None
    outdir: str
    columns: tuple[str, ...] = ()


def evolve(environment: str, seed: int = 1, outdir: str = ".", workers: int = 1,
           **options: object) -> Evolution:
    """Evolve a policy for `environment` (any name es.py accepts: a Gymnasium id, an
    evorobotpy/... id, an Er task) with the .ini options given as keywords
    (algo="CMAES", maxmsteps=0.1, nhiddens=10, ...). The files of the run (statS, bestgS,
    checkpoint, ...) go to `outdir`; `workers` as es.py's -w (0: one per core). Ctrl-C
    stops the run at the end of a generation, files written, raising
    errors.StoppedOnRequest; calling evolve again with the same arguments resumes it."""
    config, algorithm = experiment.configure(dict(environment=environment, **options), outdir=outdir)
    with experiment.Experiment(config, algorithm, workers) as session:
        run = session.evolve(seed, outdir)
    columns = tuple(run.columns)
    return Evolution(np.asarray(run.stats, dtype=np.float64).reshape(-1, len(columns)),
                     run.bestgsol, run.bestsol, outdir, columns)
