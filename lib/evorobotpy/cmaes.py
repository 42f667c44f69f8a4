"""CMA-ES through the `cma` package (Hansen's reference implementation), driven by the
same evaluation, post-evaluation and output files as the other algorithms, so it can
be compared with OpenAI-ES on the same .ini.

Population: 2 * sampleSize (the same number of evaluations as OpenAI-ES), or cma's
default 4 + 3 ln N when sampleSize = 0. Initial step size: noiseStdDev. Beyond 1000
parameters the covariance is kept diagonal (sep-CMA-ES): a full one would cost O(N^2)
memory and O(N^3) time per update.
"""
from __future__ import annotations

import pickle
from collections.abc import Mapping

import numpy as np

from evorobotpy import seeding
from evorobotpy.config import Config
from evorobotpy.optimizer import Optimizer, Rows

FULL_COVARIANCE_LIMIT = 1000


class SeededNormal:
    """cma's sampler, drawing from a generator seeded by the run (picklable with it)."""

    def __init__(self, seed: int) -> None:
        self.rng = seeding.generator(seed, seeding.MUTATION)

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


class CMAES(Optimizer):
    name = "CMAES"
    summary = "centroid {centroid:.2f} bestsam {bestsam:.2f} avg {avg:.2f} sigma {sigma:.4f}"

    def __init__(self, center: np.ndarray, config: Config, seed: int) -> None:
        import cma
        super().__init__(center, config, seed)
        size = config.adapt.samplesize
        options = {"seed": np.nan, "randn": SeededNormal(seed), "verbose": -9, "verb_disp": 0,
                   "verb_log": 0, "CMA_diagonal": len(center) > FULL_COVARIANCE_LIMIT}
        if size > 0:
            options["popsize"] = 2 * size
        self.es = cma.CMAEvolutionStrategy(np.array(center), config.adapt.noisestddev, options)
        self.candidates = None

    def header(self) -> str:
        return (f"CMAES: seed {self.seed} maxmsteps {self.config.adapt.maxmsteps:g} popsize "
                f"{self.es.popsize} sigma0 {self.config.adapt.noisestddev:g} nparams {len(self.es.mean)}")

    def ask(self, generation: int) -> Rows:
        self.candidates = np.array(self.es.ask())
        return Rows(self.candidates, center=np.array(self.es.mean))

    def tell(self, fitness: np.ndarray) -> dict:
        self.es.tell(list(self.candidates), list(-fitness))   # cma minimises
        return {"sigma": float(self.es.sigma)}

    @property
    def center(self) -> np.ndarray:
        return self.es.mean

    def state(self) -> dict:
        return {"cma_state": np.frombuffer(pickle.dumps(self.es), dtype=np.uint8)}

    def set_state(self, state: Mapping) -> None:
        self.es = pickle.loads(state["cma_state"].tobytes())
