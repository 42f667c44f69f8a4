"""Every random stream of a run is derived from the run's seed and a stable key.

A key names what the numbers are for (the perturbation of pair b in generation t, the
episodes of that pair, ...), so the numbers do not depend on the order in which
candidates are evaluated, on the number of workers, or on where a run was resumed.
"""
import numpy as np

# stream tags: the first element of every key after the seed
NOISE = 1        # parameter perturbations (per generation)
EPISODES = 2     # episode seeds of a candidate's evaluation
NORMALIZE = 3    # which episodes collect normalisation statistics
MUTATION = 4     # SSS mutations and other algorithm decisions
MATCHES = 10     # coevo2: the episode seed of every match
CHOICES = 11     # coevo2: competitors and learners of a generation
INIT = 12        # coevo2: the initial networks

POSTEVAL_OFFSET = 100000   # post-evaluation and test episodes use seed + 100000, as the original


def generator(seed: int, *key: int) -> np.random.Generator:
    """A NumPy generator for the stream (seed, key...)."""
    return np.random.default_rng(np.random.SeedSequence([seed, *key]))


def derive(seed: int, *key: int) -> int:
    """A 31-bit integer seed for the stream (seed, key...), for environments and networks."""
    state = np.random.SeedSequence([seed, *key]).generate_state(1, dtype=np.uint32)[0]
    return int(state) & 0x7FFFFFFF


def perturbations(seed: int, t: int, pairs: int, size: int) -> np.ndarray:
    """The OpenAI-ES perturbations of generation t, one row per pair. One generator draws
    them all: any process can redraw the matrix in about a millisecond per 100k numbers,
    where a generator per row would cost more to set up than to draw from."""
    return generator(seed, NOISE, t).standard_normal((pairs, size))
