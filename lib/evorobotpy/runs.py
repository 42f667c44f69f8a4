"""A run's bookkeeping, written once for every algorithm: its files, run time,
evaluation, checkpoint and resume, stop on request and console lines.

`Run` is the generation loop; an algorithm's run subclasses it and supplies one
generation (`advance`), its start, its files and the state its checkpoint holds: the
runner (evorobotpy.runner) for every ask/tell optimizer, coevo2 (evorobotpy.coevo2) for
co-evolution. A checkpoint is written after every generation, so a run killed at any
moment resumes from the last one and gives the files an uninterrupted run gives.
Ctrl-C, SIGTERM, SIGHUP or a closed stdout during a run asks it to stop at the end of
the generation, with its output files written as well (a second Ctrl-C or SIGTERM stops
it at once, checkpoint kept).
"""
from __future__ import annotations

import abc
import contextlib
import json
import math
import os
import signal
import sys
import threading
import time
from collections.abc import Mapping, Sequence
from typing import Any, Protocol

import numpy as np

from evorobotpy import checkpoints, console, files
from evorobotpy.config import Config
from evorobotpy.errors import StoppedOnRequest
from evorobotpy.evaluation import Context, Evaluator, Job, Result, Rollouts, SerialEvaluator
from evorobotpy.interface import MirroredPairs


class RunPolicy(Rollouts, Protocol):
    """What a run needs of its policy (evorobotpy.policy.Policy) beyond an evaluator's:
    the episodes per evaluation, the parameters, the genotype saved, and the
    normalisation statistics it gathers."""
    ntrials: int
    nttrials: int
    normalize: bool
    params: np.ndarray
    normvector: np.ndarray

    def reset(self, seed: int) -> None: ...

    def genotype(self) -> np.ndarray: ...

    def absorb_stats(self, stats: tuple | None) -> None: ...

    def update_normalization(self) -> None: ...

    def normalization_state(self) -> dict: ...

    def set_normalization_state(self, state: Mapping[str, Any]) -> None: ...


class StopRequests:
    """While a run is in progress, SIGINT (Ctrl-C), SIGTERM and SIGHUP (the terminal
    closed) set `requested` instead of killing it, so that it can stop where its files
    are consistent; a second SIGINT or SIGTERM interrupts at once (a shell that hangs up
    may send SIGHUP twice: that is one request). A signal that was ignored stays ignored
    (a run started in the background by a shell, or under nohup), and outside the main
    thread nothing changes. stdout and stderr are guarded (evorobotpy.console): a closed
    stdout is a request to stop too."""

    SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))

    def __init__(self) -> None:
        self.requested: signal.Signals | None = None
        self.previous: dict = {}
        self.streams = contextlib.ExitStack()

    def __enter__(self) -> StopRequests:
        self.streams.enter_context(console.guarded())
        if threading.current_thread() is threading.main_thread():
            for signum in self.SIGNALS:
                if signal.getsignal(signum) is not signal.SIG_IGN:
                    self.previous[signum] = signal.signal(signum, self.handle)
        return self

    def handle(self, signum: int, frame: object) -> None:
        if self.requested is not None:
            if signum == getattr(signal, "SIGHUP", None):
                return
            raise KeyboardInterrupt
        self.requested = signal.Signals(signum)
        again = "" if signum == getattr(signal, "SIGHUP", None) else " (again to stop now, losing it)"
        print(f"{self.requested.name}: stopping at the end of this generation{again}", file=sys.stderr, flush=True)

    def __exit__(self, *exc: object) -> None:
        for signum, handler in self.previous.items():
            # after a hang-up, the rest of the shell's SIGHUPs must not kill the process
            # while it ends
            hung_up = self.requested is not None and signum == self.requested == getattr(signal, "SIGHUP", None)
            signal.signal(signum, signal.SIG_IGN if hung_up else handler)
        self.previous = {}
        self.streams.close()

    @property
    def reason(self) -> str | None:
        """Why the run is to stop (a signal's name, or its closed stdout), or None."""
        if self.requested is not None:
            return self.requested.name
        return "a closed stdout" if console.lost() else None

    def stopped(self, run: Run) -> StoppedOnRequest:
        status = console.LOST_STATUS if self.requested is None else 128 + int(self.requested)
        return StoppedOnRequest(
            f"stopped on {self.reason} after generation {run.generation_count}, files and checkpoint "
            f"written; run the same command to resume", status)


def times_of(ckpt: Mapping[str, Any], generations: int) -> list[float]:
    """The run time at the end of each generation, as the checkpoint holds it; NaN for
    the generations of a checkpoint written before es.py recorded them."""
    seconds = [float(s) for s in ckpt.get("seconds", ())][:generations]
    return seconds + [math.nan] * (generations - len(seconds))


def progress(seed: int, steps: int, budget: int, generation: int) -> str:
    """The start of a generation's console line."""
    return f"Seed {seed} ({100.0 * steps / budget:.1f}%) gen {generation} msteps {steps // 1000000}"


class Run(abc.ABC):
    """One replication of an experiment: the generation loop and its bookkeeping.

    A subclass sets `name` (written into the checkpoint) and `columns` (of a statS row)
    and writes `header`, `advance` (one generation, its line through `record`),
    `write_files`, `state_entries` and `restore`; it may write `start` (a fresh run's
    first state), `finish` (before the last files), `finished` and `complete`.
    """
    name: str = "run"
    columns: tuple[str, ...] = ()
    budget_options = "maxmsteps"            # what to raise to extend a complete run
    bestsol: np.ndarray | None = None       # the best networks' genotypes, if it keeps any
    bestgsol: np.ndarray | None = None

    def __init__(self, policy: RunPolicy, config: Config, seed: int, outdir: str = ".",
                 evaluator: Evaluator | None = None) -> None:
        self.policy, self.config, self.seed, self.outdir = policy, config, seed, outdir
        self.evaluator = evaluator or SerialEvaluator(policy)
        self.budget = int(round(config.adapt.maxmsteps * 1e6))
        self.generation_count = 0
        self.steps = 0
        self.stats: list = []
        self.seconds: list[float] = []   # the run's time as each generation's row was recorded
        self.elapsed_before = 0.0   # run time spent before the last resume
        self.started = time.time()  # reset when the generation loop starts
        self.last: dict = {}        # figures of the last reported generation
        self.reported = 0           # and its number
        self.last_line = ""

    # --- what each algorithm writes ----------------------------------------------------
    @abc.abstractmethod
    def header(self) -> str:
        """The line printed when the run starts."""

    @abc.abstractmethod
    def advance(self) -> None:
        """One generation (self.generation_count += 1), reported through `record`."""

    @abc.abstractmethod
    def write_files(self) -> None:
        """The output files of the algorithm (statS<s>.csv is written for all)."""

    @abc.abstractmethod
    def state_entries(self, taken: Mapping[str, Any]) -> dict:
        """What the checkpoint holds besides the `taken` entries, to resume exactly."""

    @abc.abstractmethod
    def restore(self, ckpt: Mapping[str, Any]) -> None:
        """Back to the state of a checkpoint (whose common entries are read already)."""

    def start(self) -> None:  # noqa: B027  (an optional hook: nothing to do by default)
        """A fresh run's first state (none is needed by default)."""

    def finish(self) -> None:  # noqa: B027  (an optional hook)
        """What the run does after its last generation, before its last files."""

    def finished(self) -> bool:
        return self.steps >= self.budget

    def complete(self, ckpt: Mapping[str, Any]) -> bool:
        """Whether a checkpoint holds a finished run (which a new run then replaces)."""
        return int(ckpt["steps"]) >= self.budget

    def best_entries(self) -> dict:
        """Checkpoint entries of the best networks, if the algorithm keeps any."""
        return {}

    def pending_entries(self) -> dict:
        """Checkpoint entries of a generation whose line is still to come."""
        return {}

    # --- evaluation --------------------------------------------------------------------
    def begin_generation(self, family: MirroredPairs | None = None) -> None:
        """The normalisation from all the statistics so far, and what this generation's
        jobs share, to the evaluator."""
        self.policy.update_normalization()
        normvector = self.policy.normvector.copy() if self.policy.normalize else None
        self.evaluator.set_context(Context(normvector, family))

    def evaluate(self, jobs: Sequence[Job]) -> np.ndarray:
        """Fitness of each job, in order; counts steps and gathers normalisation statistics."""
        return self.folded(self.evaluator.run(jobs))

    def folded(self, results: Sequence[Result]) -> np.ndarray:
        fitness = np.empty(len(results))
        for i, result in enumerate(results):
            fitness[i] = self.fold(result)
        return fitness

    def fold(self, result: Result) -> float:
        """A result's steps and statistics into the run's, in job order."""
        self.steps += result.steps
        self.policy.absorb_stats(result.norm_stats)
        return result.fitness

    # --- console lines -----------------------------------------------------------------
    def progress(self, generation: int, steps: int | None = None) -> str:
        return progress(self.seed, self.steps if steps is None else steps, self.budget, generation)

    def record(self, generation: int, figures: dict, row: list, line: str, show: bool = True) -> None:
        """Generation's row, its figures and its console line (printed if `show`)."""
        self.last, self.reported, self.last_line = figures, generation, line
        self.stats.append(row)
        self.seconds.append(self.runtime())
        if show:
            print(line, flush=True)

    # --- the run -----------------------------------------------------------------------
    def path(self, name: str) -> str:
        return os.path.join(self.outdir, name.format(s=self.seed))

    def runtime(self) -> float:
        return self.elapsed_before + time.time() - self.started

    def run(self) -> None:
        """The whole run (resumed from its checkpoint if there is one)."""
        with StopRequests() as stop:
            if not self.resume():
                self.start()
            print(self.header())
            self.loop(stop)

    def loop(self, stop: StopRequests) -> None:
        """advance() until finished(), with a checkpoint after every generation and the
        output files every saveeach minutes and at the end; then the run's time. Asked
        to `stop`, it writes the files after the generation in progress and raises
        StoppedOnRequest."""
        self.started = time.time()
        last_save = time.time()
        while not self.finished():
            self.advance()
            self.save_checkpoint()
            if stop.reason and not self.finished():
                self.save_on_stop()
                raise stop.stopped(self)
            if time.time() - last_save > self.config.adapt.saveeach * 60:
                self.save()
                last_save = time.time()
        self.finish()
        self.save_checkpoint()
        self.save()
        minutes, seconds = divmod(int(self.runtime()), 60)
        print(f"Simulation time: {minutes}m{seconds}s")

    # --- files -------------------------------------------------------------------------
    def save(self) -> None:
        """The output files, each written atomically, statS<s>.csv among them."""
        self.write_files()
        files.save_csv(self.path("statS{s}.csv"), ["generation", *self.columns, "seconds"],
                       [[g + 1, *row, round(seconds, 2)]
                        for g, (row, seconds) in enumerate(zip(self.stats, self.seconds, strict=True))])
        print("save data", flush=True)

    def save_on_stop(self) -> None:
        """The output files of a run asked to stop (those of a save, unless the algorithm
        has more to put in them)."""
        self.save()

    # --- checkpoints -------------------------------------------------------------------
    def checkpoint_path(self) -> str:
        return self.path("checkpointS{s}.npz")

    def save_checkpoint(self) -> None:
        entries = dict(
            algorithm=np.array(self.name), options=checkpoints.recorded_options(self.config),
            nparams=np.int64(self.policy.nparams), generation=np.int64(self.generation_count),
            steps=np.int64(self.steps), runtime=np.float64(self.runtime()),
            **self.best_entries(),
            stats=np.asarray(self.stats, dtype=np.float64), seconds=np.asarray(self.seconds, dtype=np.float64),
            last=np.array(json.dumps(self.last)), reported=np.int64(self.reported),
            **self.pending_entries(), **self.policy.normalization_state())
        entries.update(self.state_entries(entries))
        files.save_npz(self.checkpoint_path(), **entries)

    def resume(self) -> bool:
        """Continue from this seed's checkpoint if it holds an unfinished run."""
        path = self.checkpoint_path()
        ckpt = checkpoints.read(path)
        if ckpt is None:
            return False
        try:
            if self.complete(ckpt):
                print(checkpoints.restarting(self.seed, path, self.budget_options))
                return False
            checkpoints.check_origin(ckpt, path, self.name, self.policy.nparams)
            checkpoints.check_options(ckpt, path, self.config)
            self.generation_count = int(ckpt["generation"])
            self.steps = int(ckpt["steps"])
            self.elapsed_before = float(ckpt["runtime"])
            self.stats = list(ckpt["stats"])
            self.seconds = times_of(ckpt, len(self.stats))
            self.last, self.reported = json.loads(str(ckpt["last"])), int(ckpt["reported"])
            self.policy.set_normalization_state(ckpt)
            self.restore(ckpt)
        except KeyError as err:   # e.g. written by an older version of es.py
            raise checkpoints.missing_entry(path, err) from None
        print(checkpoints.resuming(self.seed, self.generation_count, path))
        return True
