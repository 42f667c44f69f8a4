"""CMA-ES through the `cma` package (Hansen's reference implementation), driven by the
same evaluation, post-evaluation and output files as the other algorithms, so it can
be compared with OpenAI-ES on the same .ini.

Population: 2 * sampleSize (the same number of evaluations as OpenAI-ES), or cma's
default 4 + 3 ln N when sampleSize = 0. Initial step size: noiseStdDev. Beyond 1000
parameters the covariance is kept diagonal (sep-CMA-ES): a full one would cost O(N^2)
memory and O(N^3) time per update.
"""
import pickle

import numpy as np

from evorobotpy import seeding
from evorobotpy.evoalgo import EvoAlgo

FULL_COVARIANCE_LIMIT = 1000


class SeededNormal:
    """cma's sampler, drawing from a generator seeded by the run (picklable with it)."""

    def __init__(self, seed):
        self.rng = seeding.generator(seed, seeding.MUTATION)

    def __call__(self, *shape):
        return self.rng.standard_normal(shape)


class CMAES(EvoAlgo):
    name = "CMAES"

    def start(self):
        import cma
        size = self.config.adapt.samplesize
        options = {"seed": np.nan, "randn": SeededNormal(self.seed), "verbose": -9,
                   "verb_disp": 0, "verb_log": 0, "CMA_diagonal": self.policy.nparams > FULL_COVARIANCE_LIMIT}
        if size > 0:
            options["popsize"] = 2 * size
        self.es = cma.CMAEvolutionStrategy(self.policy.params.copy(), self.config.adapt.noisestddev, options)

    def header(self):
        return (f"CMAES: seed {self.seed} maxmsteps {self.config.adapt.maxmsteps:g} popsize "
                f"{self.es.popsize} sigma0 {self.config.adapt.noisestddev:g} nparams {self.policy.nparams}")

    def generation(self):
        t = self.generation_count
        self.begin_generation()
        candidates = np.array(self.es.ask())
        fitness = self.evaluate_population(candidates, t)
        best = int(np.argmax(fitness))
        mean = np.array(self.es.mean)
        centroidfit = float("nan")
        if self.config.adapt.evalcenter:
            centroidfit = self.evaluate(mean, self.policy.ntrials, self.episode_seed(t, len(candidates)))
            self.consider_best(centroidfit, mean)
        self.post_evaluate(mean if centroidfit > fitness[best] else candidates[best])
        self.es.tell(list(candidates), list(-fitness))   # cma minimises
        self.policy.set_params(self.es.mean)
        return dict(centroid=centroidfit, bestsam=float(fitness[best]), avg=float(fitness.mean()),
                    sigma=float(self.es.sigma))

    def report(self, t, figures, gfit):
        row = [self.steps, self.bestfit, self.bestgfit, figures["avg"], figures["centroid"],
               figures["bestsam"]]
        return row, f"{self.progress(t)} {self.summary(figures)}"

    def summary(self, s):
        return (f"bestfit {self.bestfit:.2f} bestgfit {self.bestgfit:.2f} centroid {s['centroid']:.2f} "
                f"bestsam {s['bestsam']:.2f} avg {s['avg']:.2f} sigma {s['sigma']:.4f}")

    def fit_line(self):
        return (f"Seed {self.seed} gen {self.reported} eval {self.steps} {self.summary(self.last)} "
                f"runtime {self.runtime():.2f}")

    def extra_files(self):
        self.policy.set_params(self.es.mean)
        return {"centroidS{s}.npy": self.policy.genotype()}

    def state(self):
        return {"cma_state": np.frombuffer(pickle.dumps(self.es), dtype=np.uint8)}

    def set_state(self, ckpt):
        self.es = pickle.loads(ckpt["cma_state"].tobytes())
