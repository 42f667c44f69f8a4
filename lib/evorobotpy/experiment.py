"""The set-up that es.py and api.evolve share: from an experiment's description (an .ini
file, or keyword options) to its validated Config and Algorithm, then to its runs.

    config, algorithm = configure("hopper.ini", algo=None, outdir=".")
    with Experiment(config, algorithm, workers=2) as experiment:
        run = experiment.evolve(seed=1, outdir=".")
"""
from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

from evorobotpy import algorithms, config as configuration, evaluators, problems
from evorobotpy.algorithms import Algorithm
from evorobotpy.config import Config
from evorobotpy.errors import UsageError


def configure(source: str | Mapping[str, Any], algo: str | None = None, outdir: str = ".",
              label: str = "evolve()") -> tuple[Config, Algorithm]:
    """The Config and Algorithm of an experiment. `source` is the path of its .ini file,
    or its options as keywords (`label` then names it in error messages); `algo`, if
    given, overrides [ADAPT] algo (as -a does). A user's module:Class is looked for
    beside the .ini file (beside `outdir` for keyword options). UsageError, one line, if
    anything cannot be had, `outdir` included."""
    # the algorithm first: its own options are among those the experiment may set
    if isinstance(source, str):
        parser = configuration.read(source)
        name, where = configuration.algo_of(parser), "[ADAPT] algo"
        ini_path = source
    else:
        name, where = configuration.algo_of(source), "algo"
        ini_path = os.path.join(os.path.abspath(outdir), "evolve.ini")
    if algo:
        name, where = algo, "-a"
    algorithm = algorithms.resolve(name, where, ini_path)
    if isinstance(source, str):
        config = configuration.from_parser(parser, source, algorithm.options)
    else:
        config = configuration.from_options(label, algorithm.options, **source)
    if not os.path.isdir(outdir):
        raise UsageError(f"the output folder {outdir} does not exist")
    return config, algorithm


class Experiment:
    """The policy (environment and network) of an experiment and, from its first run
    on, its evaluator (`workers` as es.py's -w: 0 one per core)."""

    def __init__(self, config: Config, algorithm: Algorithm, workers: int) -> None:
        self.config, self.algorithm, self.workers = config, algorithm, workers
        self.policy = problems.make_policy(config)
        self.evaluator: evaluators.Evaluator | None = None

    def evolve(self, seed: int, outdir: str) -> Any:
        """One replication, from fresh initial weights drawn with `seed` (resumed from its
        checkpoint in `outdir` if there is one); the run when it is done."""
        if self.evaluator is None:
            self.evaluator = evaluators.make_evaluator(self.config, self.policy, self.workers)
        self.policy.reset(seed)
        run = self.algorithm.make_run(self.policy, self.config, seed, outdir, self.evaluator)
        run.run()
        return run

    def close(self) -> None:
        if self.evaluator is not None:
            self.evaluator.close()
            self.evaluator = None

    def __enter__(self) -> Experiment:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
