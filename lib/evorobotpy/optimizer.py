"""The interface every optimizer of es.py implements, in the ask/tell manner of `cma`.

Each generation the runner (evorobotpy.runner) calls `ask(generation)`, evaluates the
candidates it describes, and calls `tell(fitness)` with their fitnesses in order. The
runner does everything else: the episodes' seeds, post-evaluation, best/bestg, console
lines, output files and checkpoints. An optimizer only decides where to search.

A user's optimizer lives in their own module and is named in the .ini as
`algo = mypackage.mymodule:MyOptimizer` (or after -a); it subclasses Optimizer, or at
least provides everything that `missing_members` checks.
"""
import dataclasses
from collections.abc import Mapping

import numpy as np

from evorobotpy.evaluation import perturbed


@dataclasses.dataclass
class Ask:
    """A generation's candidates, described so that a worker can rebuild each of them.

    Either `rows` (one candidate per row) or `pairs` > 0: OpenAI-ES pairs, candidates
    center + sigma * noise[b] and center - sigma * noise[b] for b = 0 .. pairs-1 (in that
    order), where noise = seeding.perturbations(seed, generation, pairs, len(center)):
    workers redraw it from the seed, so only the centre travels.
    `center`, if given, is evaluated too when [ADAPT] evalCenter = 1.
    `pairs_share_episodes` False gives each sample of a pair its own episodes."""
    rows: np.ndarray = None
    pairs: int = 0
    center: np.ndarray = None
    sigma: float = 0.0
    noise: np.ndarray = None
    pairs_share_episodes: bool = True

    @property
    def size(self) -> int:
        return 2 * self.pairs if self.pairs else len(self.rows)

    def episodes(self, i: int) -> int:
        """Whose episodes candidate i plays: the two of a pair share theirs (unless
        `pairs_share_episodes` is False); i == size stands for the centre, which plays
        those of an index after the last candidate's."""
        shared = self.pairs and self.pairs_share_episodes
        if i == self.size:
            return self.pairs if shared else self.size
        return i // 2 if shared else i

    def candidate(self, i: int, out: np.ndarray = None) -> np.ndarray:
        """The parameters of candidate i (written into `out` for pairs)."""
        if not self.pairs:
            return self.rows[i]
        return perturbed(self.center, self.sigma, self.noise[i // 2], 1.0 if i % 2 == 0 else -1.0, out=out)


class Optimizer:
    """Base class of the optimizers. Subclasses set `name` and implement the methods.

    Console line and statS row: the runner prints "bestfit .. bestgfit .." and then
    `summary` formatted with the generation's figures: `centroid` (the centre's fitness,
    nan if it was not evaluated), `bestsam` (best candidate), `avg` (mean candidate),
    `gfit` (the post-evaluated fitness) and whatever `tell` returned. The statS row is
    steps, bestfit, bestgfit and the figures named in `stat_columns` (statS files have
    six columns). The S<seed>.fit line starts with "Seed s gen g eval steps", or with the
    console line's progress when `fit_head` is "progress".
    """
    name = "optimizer"
    summary = "centroid {centroid:.2f} bestsam {bestsam:.2f} avg {avg:.2f}"
    stat_columns = ("avg", "centroid", "bestsam")
    fit_head = "eval"

    def __init__(self, center: np.ndarray, config, seed: int) -> None:
        """`center`: the initial parameters; `config`: the run's Config; `seed`: the run's."""
        self.config, self.seed = config, seed

    def header(self) -> str:
        """The line printed when the run starts."""
        return f"{self.name}: seed {self.seed}"

    def ask(self, generation: int) -> Ask:
        raise NotImplementedError

    def tell(self, fitness: np.ndarray) -> dict:
        """Update from the fitnesses of the asked candidates; return figures for the line."""
        raise NotImplementedError

    @property
    def center(self) -> np.ndarray:
        """The current estimate (saved as centroidS<seed>.npy), or None for a population."""
        return None

    def state(self) -> dict:
        """Arrays from which set_state restores the optimizer exactly (for checkpoints)."""
        raise NotImplementedError

    def set_state(self, state: Mapping) -> None:
        raise NotImplementedError


REQUIRED = ("name", "ask", "tell", "center", "state", "set_state", "header", "summary",
            "stat_columns", "fit_head")


def missing_members(cls) -> list:
    """The members of the interface that `cls` lacks (empty for a valid optimizer)."""
    if not isinstance(cls, type):
        return list(REQUIRED)
    return [name for name in REQUIRED if not hasattr(cls, name)
            or (issubclass(cls, Optimizer) and name in ("ask", "tell", "state", "set_state")
                and getattr(cls, name) is getattr(Optimizer, name))]

