"""The OpenAI-ES update (Salimans et al. 2017), written once for Salimans and coevo2:
centred-rank fitness shaping, the gradient estimated from antithetic pairs, optional
weight decay and an Adam step with bias correction."""
import math

import numpy as np

ADAM_BETA1, ADAM_BETA2, ADAM_EPSILON = 0.9, 0.999, 1e-8
WEIGHT_DECAY = 0.005


def centered_ranks(fitness: np.ndarray) -> np.ndarray:
    """Utilities in [-0.5, 0.5] by ascending rank; ties: the lower index ranks lower."""
    ranks = np.empty(len(fitness), dtype=np.float64)
    ranks[np.argsort(fitness, kind="stable")] = np.arange(len(fitness))
    return ranks / (len(fitness) - 1) - 0.5


class Adam:
    def __init__(self, size: int, stepsize: float) -> None:
        self.m = np.zeros(size)
        self.v = np.zeros(size)
        self.t = 0
        self.stepsize = stepsize

    def step(self, direction: np.ndarray) -> np.ndarray:
        """The change to add to the parameters to descend along `direction`."""
        self.t += 1
        a = self.stepsize * math.sqrt(1 - ADAM_BETA2 ** self.t) / (1 - ADAM_BETA1 ** self.t)
        self.m *= ADAM_BETA1
        self.m += (1 - ADAM_BETA1) * direction
        self.v *= ADAM_BETA2
        self.v += (1 - ADAM_BETA2) * direction * direction
        return -a * self.m / (np.sqrt(self.v) + ADAM_EPSILON)


def update(theta: np.ndarray, adam: Adam, noise: np.ndarray, fitness: np.ndarray, sigma: float,
           weight_decay: bool) -> None:
    """Move `theta` in place one step up the fitness of the pairs theta +- sigma noise[b]
    (fitness in the order +, - of pair 0, then of pair 1, ...)."""
    utilities = centered_ranks(fitness)
    weights = utilities[0::2] - utilities[1::2]
    gradient = weights @ noise / (2 * len(noise) * sigma)
    direction = -gradient
    if weight_decay:
        # The reference adds the decay to a gradient it does not divide by sigma; scaling
        # the decay by 1/sigma keeps that ratio, so the decay is as strong as there.
        direction += (WEIGHT_DECAY / sigma) * theta
    theta += adam.step(direction)
