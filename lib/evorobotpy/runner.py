"""The run of an ask/tell optimizer (evorobotpy.optimizer): its generations on the one
generation loop of evorobotpy.runs, with post-evaluation, best/bestg bookkeeping,
console lines and output files.

A generation: ask the optimizer for its candidates, evaluate them (and the centre, with
evalCenter = 1) each on its own episodes, keep the best, queue for post-evaluation the
better of the centre and the best candidate, tell the optimizer the fitnesses.

Post-evaluation is overlapped: the candidate that generation t queues runs together
with the jobs of generation t+1, so that its nttrials episodes do not keep one worker
busy while the others wait. Generation t's report is made as soon as that result is in,
before generation t+1's results are folded, so its row holds what it would hold had the
post-evaluation run at once, but for one thing: a normalising network is post-evaluated
under generation t+1's normalisation vector (doc/parallel.md).
"""
from __future__ import annotations

import contextlib
import copy
import inspect
import json
import os
import re
import traceback
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np

from evorobotpy import files, seeding
from evorobotpy.config import Config
from evorobotpy.errors import UsageError
from evorobotpy.evaluation import Evaluator, Job
from evorobotpy.interface import Candidates, vector_problem
from evorobotpy.optimizer import Optimizer
from evorobotpy.policy import Collect
from evorobotpy.runs import Run, RunPolicy

NO_FITNESS = -999999999.0
CANDIDATE_MEMBERS = ("size", "center", "parameters", "episodes", "workers_rebuild", "invalid")


# --- what an optimizer hands the runner, checked so that a mistake in a user's optimizer
# is one line that names it (exit 2), before a worker or a checkpoint stumbles on it
def method_name(optimizer: Optimizer | type, method: str) -> str:
    cls = optimizer if isinstance(optimizer, type) else type(optimizer)
    return f"{cls.__module__}.{cls.__qualname__}.{method}()"


def users(cls: type) -> bool:
    """Whether `cls` is a user's optimizer (not one of the toolkit's, whose failures are
    bugs to report, traceback and all)."""
    return cls.__module__.partition(".")[0] != "evorobotpy"


@contextlib.contextmanager
def blamed(optimizer: Optimizer | type, method: str) -> Iterator[None]:
    """An exception that a user's optimizer raises in `method` becomes one line naming
    the class, the method and the place in the user's file (exit status 2 at the command
    line), not a traceback through the runner."""
    try:
        yield
    except UsageError:
        raise
    except Exception as err:
        cls = optimizer if isinstance(optimizer, type) else type(optimizer)
        if not users(cls):
            raise
        message = (str(err).strip().splitlines() or [""])[0]
        raise UsageError(f"{method_name(cls, method)} raised {type(err).__name__}"
                         f"{': ' + message if message else ''} ({place(err, cls)})") from None


def place(err: BaseException, cls: type) -> str:
    """Where `err` was raised: the innermost line in the file of `cls`, if the traceback
    passes through it, else the innermost line."""
    frames = traceback.extract_tb(err.__traceback__)
    try:
        source = os.path.realpath(inspect.getsourcefile(cls) or "")
    except TypeError:
        source = ""
    mine = [f for f in frames if os.path.realpath(f.filename) == source]
    frame = (mine or frames)[-1]
    return f"{os.path.basename(frame.filename)}, line {frame.lineno}"


def checked_center(optimizer: Optimizer, nparams: int) -> np.ndarray | None:
    """optimizer.center, if it is None or `nparams` finite numbers."""
    with blamed(optimizer, "center"):
        center = optimizer.center
    if center is not None:
        problem = vector_problem("it", center, nparams)
        if problem:
            raise UsageError(f"{method_name(optimizer, 'center')}: {problem}")
    return center


def checked_snapshot(optimizer: Optimizer) -> dict:
    """optimizer.snapshot(), if its keys can end file names and its values are numeric arrays."""
    with blamed(optimizer, "snapshot"):
        snapshot = optimizer.snapshot()
    who = method_name(optimizer, "snapshot")
    if not isinstance(snapshot, dict):
        raise UsageError(f"{who} returned {type(snapshot).__name__}: expected a dict of arrays (empty for none)")
    for key, value in snapshot.items():
        if not isinstance(key, str) or not re.fullmatch(r"[A-Za-z0-9_.-]*", key):
            raise UsageError(f"{who}: the key {key!r} ends a file name (S<seed>G<g><key>.npy): use letters, "
                             f"digits, _ . and -")
        if isinstance(value, (dict, list, tuple, set)) or np.asarray(value).dtype.kind not in "biuf":
            raise UsageError(f"{who}: {key!r} is not a numeric array")
    return snapshot


def checked_candidates(optimizer: Optimizer, ask: Any, nparams: int) -> Candidates:
    """`ask`, what optimizer.ask returned, if it is candidates for `nparams` parameters."""
    if not all(hasattr(ask, member) for member in CANDIDATE_MEMBERS):
        what = f"an array of shape {ask.shape}" if isinstance(ask, np.ndarray) else f"{type(ask).__name__}"
        raise UsageError(f"{method_name(optimizer, 'ask')} returned {what}, not candidates: return "
                         f"Rows(array of one candidate per row) or MirroredPairs (evorobotpy.optimizer)")
    problem = ask.invalid(nparams)
    if problem:
        raise UsageError(f"{method_name(optimizer, 'ask')} returned {type(ask).__name__}: {problem}")
    return ask


def checked_figures(optimizer: Optimizer, figures: Any, known: dict) -> dict:
    """`figures`, what optimizer.tell returned, if its line and statS row can be made from
    them and the `known` figures of the generation."""
    if not isinstance(figures, dict) or not all(
            isinstance(k, str) and isinstance(v, (int, float)) for k, v in figures.items()):
        raise UsageError(f"{method_name(optimizer, 'tell')} returned {figures!r}: expected a dict of "
                         f"figures for the console line, {{name: number}} (float(x) for numpy values)")
    every = {**known, **figures, "gfit": 0.0}
    missing = [c for c in optimizer.stat_columns if c not in every]
    try:
        optimizer.summary.format(**every)
    except (KeyError, IndexError, ValueError) as err:
        missing.append(f"{err} (in summary {optimizer.summary!r})")
    if missing:
        raise UsageError(f"{method_name(optimizer, 'tell')} returned the figures {sorted(figures)}, "
                         f"but the line needs {', '.join(map(str, missing))}; the runner adds "
                         f"{', '.join(sorted(known))} and gfit")
    return figures


def checked_state(optimizer: Optimizer, state: Any, taken: Mapping[str, Any]) -> dict:
    """`state`, what optimizer.state returned, if a checkpoint can hold it beside the
    `taken` entries: names of its own, numeric arrays and strings."""
    who = method_name(optimizer, "state")
    if not isinstance(state, dict):
        raise UsageError(f"{who} returned {type(state).__name__}: expected a dict of arrays")
    for name, value in state.items():
        if not isinstance(name, str) or name in taken:
            raise UsageError(f"{who}: the name {name!r} is " + (
                "a name of the checkpoint's own; choose another" if name in taken else "not a string"))
        nested = isinstance(value, (dict, list, tuple, set))
        if nested or np.asarray(value).dtype.kind not in "biufUS":
            what = f"a {type(value).__name__}" if nested else f"an array of {np.asarray(value).dtype}"
            raise UsageError(f"{who}: {name!r} is {what}; a checkpoint holds numeric arrays and strings "
                             f"(np.array(text)), not objects")
    return state


class Runner(Run):
    """The run of one replication with an optimizer of the class `optimizer_class`, on
    `policy` (problems.make_policy(config)), with the episodes run by `evaluator` (by
    default this process; evaluators.make_evaluator for workers: the numbers are the
    same). The optimizer starts from the initial weights drawn with `seed`, with no
    normalisation statistics (policy.reset(seed)), as es.py's and api.evolve's runs do:
    `Runner(...).run()` is the run of `es.py -s SEED` (and resumes its checkpoint in
    `outdir`, if there is one). Given `initial` parameters, it starts from them instead,
    with the policy's normalisation statistics as they are."""

    def __init__(self, optimizer_class: type, policy: RunPolicy, config: Config, seed: int,
                 outdir: str = ".", evaluator: Evaluator | None = None,
                 initial: np.ndarray | None = None) -> None:
        super().__init__(policy, config, seed, outdir, evaluator)
        if initial is None:
            policy.reset(seed)          # the initial weights, and no normalisation statistics yet
        else:
            policy.set_params(initial)  # with the policy's statistics as they are
        with blamed(optimizer_class, "__init__"):
            self.optimizer = optimizer_class(policy.params.copy(), config, seed)
        self.bestfit, self.bestsol = NO_FITNESS, None
        self.bestgfit, self.bestgsol = NO_FITNESS, None
        # (generation, candidate to post-evaluate or None, figures): a generation awaiting its line
        self.pending: tuple[int, np.ndarray | None, dict] | None = None

    @property
    def name(self) -> str:  # type: ignore[override]
        return self.optimizer.name

    @property
    def columns(self) -> tuple[str, ...]:  # type: ignore[override]
        """The columns of a statS row."""
        return ("steps", "bestfit", "bestgfit", *self.optimizer.stat_columns)

    def header(self) -> str:
        with blamed(self.optimizer, "header"):
            return str(self.optimizer.header())

    # --- evaluation --------------------------------------------------------------------
    def evaluate(self, jobs: Sequence[Job]) -> np.ndarray:
        """Fitness of each job, in order; counts steps and gathers normalisation statistics.
        A post-evaluation still pending runs first, with these jobs."""
        queued = None if self.pending is None else self.pending[1]
        if queued is not None:
            jobs = [self.post_evaluation_job(queued), *jobs]
        results = self.evaluator.run(jobs)
        if queued is not None:
            self.fold(results[0])
            self.finish_pending(results[0].fitness)
            results = results[1:]
        return self.folded(results)

    def episode_seed(self, t: int, index: int) -> int:
        """Episodes of candidate (or antithetic pair) `index` in generation t."""
        if self.config.adapt.sameenvcond == 1:
            return self.seed + t
        return seeding.derive(self.seed, seeding.EPISODES, t, index)

    def jobs(self, ask: Candidates, t: int) -> list:
        """The jobs of the asked candidates, then of the centre if it is to be evaluated.
        A candidate that workers rebuild is named by its number, others carry their
        parameters."""
        ntrials = self.policy.ntrials
        # normposteval leaves the statistics to the post-evaluations
        collect = Collect.NONE if self.config.adapt.normposteval else Collect.SAMPLED
        if ask.workers_rebuild:
            jobs = [Job(ntrials, self.episode_seed(t, ask.episodes(i)), member=i, collect=collect)
                    for i in range(ask.size)]
        else:
            jobs = [Job(ntrials, self.episode_seed(t, ask.episodes(i)), params=ask.parameters(i),
                        collect=collect) for i in range(ask.size)]
        if ask.center is not None and self.config.adapt.evalcenter:
            jobs.append(Job(ntrials, self.episode_seed(t, ask.episodes(ask.size)), params=ask.center,
                            collect=collect))
        return jobs

    def generation(self) -> tuple[dict, np.ndarray | None]:
        """One generation: ask, evaluate, keep the best, tell. Returns its figures and the
        candidate to post-evaluate (None without post-evaluation episodes)."""
        t = self.generation_count
        with blamed(self.optimizer, "ask"):
            asked = self.optimizer.ask(t)
        ask = checked_candidates(self.optimizer, asked, self.policy.nparams)
        self.begin_generation(ask if ask.workers_rebuild else None)  # type: ignore[arg-type]
        results = self.evaluate(self.jobs(ask, t))
        fitness = results[:ask.size]
        candidate = np.empty(self.policy.nparams)
        for i in range(ask.size):
            if fitness[i] > self.bestfit:     # rebuild a candidate only when it is kept
                self.consider_best(fitness[i], ask.parameters(i, out=candidate))
        best = int(np.argmax(fitness))
        centroid = float("nan")
        if ask.center is not None and len(results) > ask.size:
            centroid = results[ask.size]
            self.consider_best(centroid, ask.center)
        queued = self.post_evaluation_candidate(   # the centre if it was evaluated and did better
            ask.center if ask.center is not None and centroid > fitness[best] else ask.parameters(best, out=candidate))
        figures = dict(centroid=centroid, bestsam=float(fitness[best]), avg=float(fitness.mean()))
        with blamed(self.optimizer, "tell"):
            told = self.optimizer.tell(fitness)
        figures.update(checked_figures(self.optimizer, told, figures))
        center = checked_center(self.optimizer, self.policy.nparams)
        if center is not None:
            self.policy.set_params(center)
        self.save_snapshot()
        return figures, queued

    # --- post-evaluation ---------------------------------------------------------------
    def post_evaluation_candidate(self, params: np.ndarray) -> np.ndarray | None:
        """A copy of `params` to post-evaluate on nttrials fixed episodes (seed + 100000,
        the same every generation), which run with the next generation's jobs; None
        without post-evaluation episodes."""
        return np.array(params, dtype=np.float64) if self.policy.nttrials > 0 else None

    def post_evaluation_job(self, params: np.ndarray) -> Job:
        collect = Collect.ALL if self.config.adapt.normposteval else Collect.SAMPLED
        return Job(self.policy.nttrials, self.seed + seeding.POSTEVAL_OFFSET, params=params, collect=collect,
                   posteval=True)

    def finish_pending(self, gfit: float = float("nan"), show: bool = True) -> None:
        """The pending generation's report, now that its post-evaluated fitness is known
        (its line printed if `show`)."""
        assert self.pending is not None
        t, params, figures = self.pending
        self.pending = None
        if params is not None:
            self.consider_bestg(gfit, params)
        row, line = self.report(t, figures, gfit)
        self.record(t, figures, row, line, show)

    def finish(self) -> None:
        """Run a pending post-evaluation on its own (at the end of a run)."""
        if self.pending is not None and self.pending[1] is not None:
            result = self.evaluator.run([self.post_evaluation_job(self.pending[1])])[0]
            self.finish_pending(self.fold(result))
        elif self.pending is not None:
            self.finish_pending()

    def consider_best(self, fitness: float, params: np.ndarray) -> None:
        if fitness > self.bestfit:
            self.bestfit = fitness
            self.policy.set_params(params)
            self.bestsol = self.policy.genotype()

    def consider_bestg(self, fitness: float, params: np.ndarray) -> None:
        if fitness > self.bestgfit:
            self.bestgfit = fitness
            self.policy.set_params(params)
            self.bestgsol = self.policy.genotype()

    # --- console lines and rows ---------------------------------------------------------
    def report(self, t: int, figures: dict, gfit: float) -> tuple[list, str]:
        """(stat row, console line) of generation t; gfit is its post-evaluated fitness."""
        figures["gfit"] = float(gfit)
        row = [self.steps, self.bestfit, self.bestgfit] + [figures[c] for c in self.optimizer.stat_columns]
        return row, f"{self.progress(t)} {self.summary(row, figures)}"

    def summary(self, row: list, figures: dict) -> str:
        """The figures of a console line, from the generation's stat row and figures."""
        return f"bestfit {row[1]:.2f} bestgfit {row[2]:.2f} " + self.optimizer.summary.format(**figures)

    def fit_line(self) -> str:
        """S<s>.fit: the last reported generation as its stat row has it. The steps and
        best fitnesses of the generation evaluated after it, whose report still waits for
        its post-evaluation, are left out."""
        row = self.stats[-1]
        steps = int(row[0])
        if self.optimizer.fit_head == "progress":
            head = self.progress(self.reported, steps)
        else:
            head = f"Seed {self.seed} gen {self.reported} eval {steps}"
        return f"{head} {self.summary(row, self.last)} runtime {self.runtime():.2f}"

    # --- the run ---------------------------------------------------------------------
    def advance(self) -> None:
        """One generation; its report waits for its post-evaluation, if it queued one."""
        self.generation_count += 1
        figures, queued = self.generation()
        self.pending = (self.generation_count, queued, figures)
        if queued is None:
            self.finish_pending()

    def run_one_generation(self) -> tuple:
        """advance() and finish(): the generation's (row, line), for tests and benchmarks."""
        self.advance()
        self.finish()
        return self.stats[-1], self.last_line

    # --- files -------------------------------------------------------------------------
    def write_files(self) -> None:
        """The output files of the original toolkit, each written atomically."""
        if self.bestsol is not None:
            files.save_npy(self.path("bestS{s}.npy"), self.bestsol)
        if self.bestgsol is not None:
            files.save_npy(self.path("bestgS{s}.npy"), self.bestgsol)
        files.save_npy(self.path("statS{s}.npy"), np.asarray(self.stats, dtype=np.float64).ravel())
        if self.optimizer.center is not None:
            self.policy.set_params(self.optimizer.center)
            files.save_npy(self.path("centroidS{s}.npy"), self.policy.genotype())
        if self.reported:
            files.save_text(self.path("S{s}.fit"), self.fit_line() + "\n")

    def save_on_stop(self) -> None:
        """The files of a run asked to stop, holding every generation it evaluated: the
        generation whose post-evaluation waits for the next one's jobs gets it now, under
        the normalisation the next generation would have used, for the files only. The
        run and its checkpoint keep it waiting, so that a resume runs it with the next
        generation's jobs, as an uninterrupted run does, and prints its line then."""
        if self.pending is None or self.pending[1] is None:
            self.save()
            return
        normvector = self.policy.normvector.copy() if self.policy.normalize else None
        self.begin_generation()
        result = self.evaluator.run([self.post_evaluation_job(self.pending[1])])[0]
        stopped = copy.copy(self)           # the run as its files show it
        stopped.stats, stopped.seconds = list(self.stats), list(self.seconds)
        stopped.steps = self.steps + result.steps
        stopped.finish_pending(result.fitness, show=False)
        self.policy.set_normalization_vector(normvector)   # the centroid as a save now would write it
        stopped.save()

    def save_snapshot(self) -> None:
        """Every saveeachg generations, the optimizer's snapshot arrays (OpenAI-ES: its
        centre and Adam moments) and, if it has any, the normalisation vector."""
        g, every = self.generation_count, self.config.adapt.saveeachg
        if every <= 0 or g % every:
            return
        snapshot = checked_snapshot(self.optimizer)
        if not snapshot:
            return
        for suffix, array in snapshot.items():
            files.save_npy(self.path(f"S{{s}}G{g}{suffix}.npy"), array)
        if self.policy.normalize:
            files.save_npy(self.path(f"S{{s}}G{g}n.npy"), self.policy.normvector)

    # --- checkpoints -------------------------------------------------------------------
    def complete(self, ckpt: Mapping[str, Any]) -> bool:
        """Its steps used and no generation awaiting its post-evaluation."""
        return int(ckpt.get("steps", 0)) >= self.budget and int(ckpt.get("pending_generation", 0)) == 0

    def best_entries(self) -> dict:
        empty = np.zeros(0)
        return dict(bestfit=np.float64(self.bestfit), bestgfit=np.float64(self.bestgfit),
                    bestsol=empty if self.bestsol is None else self.bestsol,
                    bestgsol=empty if self.bestgsol is None else self.bestgsol)

    def pending_entries(self) -> dict:
        t, params, figures = self.pending or (0, None, {})
        return dict(pending_generation=np.int64(t), pending_figures=np.array(json.dumps(figures)),
                    pending_params=np.zeros(0) if params is None else params)

    def state_entries(self, taken: Mapping[str, Any]) -> dict:
        with blamed(self.optimizer, "state"):
            state = self.optimizer.state()
        return checked_state(self.optimizer, state, taken)

    def restore(self, ckpt: Mapping[str, Any]) -> None:
        self.bestfit, self.bestgfit = float(ckpt["bestfit"]), float(ckpt["bestgfit"])
        self.bestsol = ckpt["bestsol"] if ckpt["bestsol"].size else None
        self.bestgsol = ckpt["bestgsol"] if ckpt["bestgsol"].size else None
        if int(ckpt["pending_generation"]):
            params = ckpt["pending_params"]
            self.pending = (int(ckpt["pending_generation"]), params if params.size else None,
                            json.loads(str(ckpt["pending_figures"])))
        with blamed(self.optimizer, "set_state"):
            self.optimizer.set_state(ckpt)
        center = checked_center(self.optimizer, self.policy.nparams)
        if center is not None:
            self.policy.set_params(center)
