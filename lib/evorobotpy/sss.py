"""Steady-state selection (Pagliuca, Milano and Nolfi 2018) and its hill-climber case.

A population of P individuals (P even) starts as P copies of the initial parameters.
Each generation every individual is evaluated anew (survivors too: fitness is noisy),
the best is post-evaluated, and the worse half is replaced by mutated copies of the
better half: rank P/2 + i <- rank i + N(0, noiseStdDev^2). With P = 2 this is a
(1+1) stochastic hill climber that re-evaluates its parent.
"""
import numpy as np

from evorobotpy import seeding
from evorobotpy.errors import UsageError
from evorobotpy.evoalgo import EvoAlgo


class SSS(EvoAlgo):
    name = "SSS"

    def population_size(self):
        return self.config.adapt.samplesize

    def __init__(self, policy, config, seed, outdir=".", evaluator=None):
        super().__init__(policy, config, seed, outdir, evaluator)
        self.size = self.population_size()
        if self.size < 2 or self.size % 2:
            raise UsageError(f"{config.path}: SSS needs an even population of at least 2 "
                             f"([ADAPT] sampleSize = {self.size})")
        self.sigma = config.adapt.noisestddev

    def start(self):
        self.population = np.tile(self.policy.params, (self.size, 1))

    def header(self):
        return (f"{self.name}: seed {self.seed} maxmsteps {self.config.adapt.maxmsteps:g} popSize "
                f"{self.size} noiseStdDev {self.sigma:g} nparams {self.policy.nparams}")

    def generation(self):
        t, half = self.generation_count, self.size // 2
        self.begin_generation()
        fitness = self.evaluate_population(self.population, t)
        ranking = np.argsort(-fitness, kind="stable")        # best first, ties: lower index
        best = ranking[0]
        self.post_evaluate(self.population[best])
        figures = dict(cbestfit=float(fitness[best]), avgfit=float(fitness.mean()),
                       weightsize=float(np.mean(np.abs(self.population[best]))))
        for i in range(half):
            mutation = seeding.generator(self.seed, seeding.MUTATION, t, i).standard_normal(self.policy.nparams)
            self.population[ranking[half + i]] = self.population[ranking[i]] + self.sigma * mutation
        return figures

    def report(self, t, figures, gfit):
        figures["cbestgfit"] = float(gfit)
        row = [self.steps, self.bestfit, self.bestgfit, figures["cbestfit"], gfit, figures["avgfit"]]
        return row, f"{self.progress(t)} {self.summary(figures)}"

    def summary(self, s):
        return (f"bestfit {self.bestfit:.2f} bestgfit {self.bestgfit:.2f} cbestfit {s['cbestfit']:.2f} "
                f"cbestgfit {s['cbestgfit']:.2f} avgfit {s['avgfit']:.2f} weightsize {s['weightsize']:.2f}")

    def fit_line(self):
        return f"{self.progress(self.reported)} {self.summary(self.last)} runtime {self.runtime():.2f}"

    def state(self):
        return {"population": self.population}

    def set_state(self, ckpt):
        self.population = np.array(ckpt["population"])


class HillClimber(SSS):
    """SSS with a population of two: one parent, one mutated offspring."""
    name = "ssshc"

    def population_size(self):
        return 2
