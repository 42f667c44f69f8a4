"""A policy without an environment: fitness is a known function of the parameters.

Lets the algorithm tests check each update against a hand computation, and the
benchmarks time the algorithms' own work without any episode cost.
"""
import numpy as np


class QuadraticPolicy:
    """fitness = -|params - target|^2; every rollout uses `steps_per_episode` steps."""

    def __init__(self, nparams, ntrials=1, nttrials=2, steps_per_episode=10, seed=0, record=True):
        self.nparams, self.ntrials, self.nttrials = nparams, ntrials, nttrials
        self.normalize = False
        self.steps_per_episode = steps_per_episode
        self.target = np.random.default_rng(seed).standard_normal(nparams)
        self.params = np.zeros(nparams)
        self.record = record
        self.seeds = []   # (params copy, ntrials, seed) of every rollout, in order, if record

    def set_params(self, x):
        np.copyto(self.params, x)

    def genotype(self):
        return self.params.copy()

    def fitness(self, x):
        return -float(np.sum((x - self.target) ** 2))

    def rollout(self, ntrials, seed, collect=True, watcher=None, report=None, posteval=False):
        if not self.record:   # benchmarks: a rollout that costs nothing
            return 0.0, ntrials * self.steps_per_episode
        self.seeds.append((self.params.copy(), ntrials, seed))
        return self.fitness(self.params), ntrials * self.steps_per_episode

    def reset(self, seed):
        self.params[:] = 0.0

    collected_stats = None

    def update_normalization(self):
        pass

    def set_normalization_vector(self, vector):
        pass

    def absorb_stats(self, stats):
        assert stats is None

    def normalization_state(self):
        return {}

    def set_normalization_state(self, state):
        pass
