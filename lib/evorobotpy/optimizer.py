"""The interface every optimizer of es.py implements, in the ask/tell manner of `cma`.

Each generation the runner (evorobotpy.runner) calls `ask(generation)`, evaluates the
candidates it describes (`Rows`, or `MirroredPairs` that workers rebuild from the seed:
evorobotpy.interface), and calls `tell(fitness)` with their fitnesses in order; every
`saveeachg` generations it saves what `snapshot()` returns, and every generation it
checkpoints `state()`, from which `set_state` resumes. The runner does everything else:
the episodes' seeds, post-evaluation, best/bestg, console lines, output files and
checkpoints. An optimizer only decides where to search.

A user's optimizer lives in their own module and is named in the .ini as
`algo = mypackage.mymodule:MyOptimizer` (or after -a); it subclasses Optimizer, or at
least provides every member of `REQUIRED`. Its own [ADAPT] options are declared in
`options` (Option rows) and read, validated, from `config.adapt`.

This module imports nothing of the toolkit but its plain types, so that writing an
optimizer loads no environment, network or worker machinery.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from evorobotpy.interface import Candidates, MirroredPairs, Option, Rows

if TYPE_CHECKING:
    from evorobotpy.config import Config

__all__ = ["Ask", "Candidates", "MirroredPairs", "Optimizer", "Option", "REQUIRED", "Rows", "missing_members"]

Ask = Rows   # the name that optimizers written before MirroredPairs existed use: Ask(rows=...)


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
    stat_columns: tuple[str, ...] = ("avg", "centroid", "bestsam")
    fit_head = "eval"
    options: tuple[Option, ...] = ()   # its own [ADAPT] options, read from config.adapt

    def __init__(self, center: np.ndarray, config: Config, seed: int) -> None:
        """`center`: the initial parameters; `config`: the run's Config; `seed`: the run's."""
        self.config, self.seed = config, seed

    def header(self) -> str:
        """The line printed when the run starts."""
        return f"{self.name}: seed {self.seed}"

    def ask(self, generation: int) -> Candidates:
        """The candidates of `generation` (1, 2, ...): Rows or MirroredPairs."""
        raise NotImplementedError

    def tell(self, fitness: np.ndarray) -> dict[str, float]:
        """Update from the fitnesses of the asked candidates; return figures for the line."""
        raise NotImplementedError

    @property
    def center(self) -> np.ndarray | None:
        """The current estimate (saved as centroidS<seed>.npy), or None for a population."""
        return None

    def state(self) -> dict[str, Any]:
        """Numeric arrays and strings (np.array(text)) from which set_state restores the
        optimizer exactly, for checkpoints."""
        raise NotImplementedError

    def set_state(self, state: Mapping[str, np.ndarray]) -> None:
        raise NotImplementedError

    def snapshot(self) -> dict[str, np.ndarray]:
        """Arrays saved every [ADAPT] saveeachg generations as S<seed>G<g><key>.npy (none
        by default)."""
        return {}


REQUIRED = ("name", "ask", "tell", "center", "state", "set_state", "header", "summary",
            "stat_columns", "fit_head", "snapshot", "options")
ABSTRACT = ("ask", "tell", "state", "set_state")   # what a subclass must write itself


def missing_members(cls: object) -> list[str]:
    """The members of the interface that `cls` lacks (empty for a valid optimizer)."""
    if not isinstance(cls, type):
        return list(REQUIRED)
    return [name for name in REQUIRED if not hasattr(cls, name)
            or (issubclass(cls, Optimizer) and name in ABSTRACT
                and getattr(cls, name) is getattr(Optimizer, name))]
