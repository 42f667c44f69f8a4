"""Steady-state selection (Pagliuca, Milano and Nolfi 2018) and its hill-climber case.

A population of P individuals (P even) starts as P copies of the initial parameters.
Each generation every individual is evaluated anew (survivors too: fitness is noisy),
the best is post-evaluated, and the worse half is replaced by mutated copies of the
better half: rank P/2 + i <- rank i + N(0, noiseStdDev^2). With P = 2 this is a
(1+1) stochastic hill climber that re-evaluates its parent.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from evorobotpy import seeding
from evorobotpy.config import Config
from evorobotpy.errors import UsageError
from evorobotpy.optimizer import Optimizer, Rows


class SSS(Optimizer):
    name = "SSS"
    summary = "cbestfit {bestsam:.2f} cbestgfit {gfit:.2f} avgfit {avg:.2f} weightsize {weightsize:.2f}"
    stat_columns = ("bestsam", "gfit", "avg")
    fit_head = "progress"

    def population_size(self) -> int:
        return self.config.adapt.samplesize

    def __init__(self, center: np.ndarray, config: Config, seed: int) -> None:
        super().__init__(center, config, seed)
        self.size = self.population_size()
        if self.size < 2 or self.size % 2:
            raise UsageError(f"{config.path}: SSS needs an even population of at least 2 "
                             f"([ADAPT] sampleSize = {self.size})")
        self.sigma = config.adapt.noisestddev
        self.population = np.tile(center, (self.size, 1))
        self.generation = 0

    def header(self) -> str:
        return (f"{self.name}: seed {self.seed} maxmsteps {self.config.adapt.maxmsteps:g} popSize "
                f"{self.size} noiseStdDev {self.sigma:g} nparams {self.population.shape[1]}")

    def ask(self, generation: int) -> Rows:
        """Every individual anew (survivors too: fitness is noisy); no single centre."""
        self.generation = generation
        return Rows(self.population)

    def tell(self, fitness: np.ndarray) -> dict:
        """The worse half becomes mutated copies of the better half, rank by rank."""
        half = self.size // 2
        ranking = np.argsort(-fitness, kind="stable")        # best first, ties: lower index
        figures = {"weightsize": float(np.mean(np.abs(self.population[ranking[0]])))}
        for i in range(half):
            mutation = seeding.generator(self.seed, seeding.MUTATION, self.generation, i).standard_normal(
                self.population.shape[1])
            self.population[ranking[half + i]] = self.population[ranking[i]] + self.sigma * mutation
        return figures

    def state(self) -> dict:
        return {"population": self.population}

    def set_state(self, state: Mapping) -> None:
        self.population = np.array(state["population"])


class HillClimber(SSS):
    """SSS with a population of two: one parent, one mutated offspring."""
    name = "ssshc"

    def population_size(self) -> int:
        return 2
