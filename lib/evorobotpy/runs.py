"""What the two runners (runner.Runner and coevo2.Coevo2) share: reading a run's
checkpoint (checkpointS<seed>.npz) and the start of the console lines.

A checkpoint is one .npz written atomically after every generation; a run killed at
any moment resumes from the last one and gives the files an uninterrupted run gives.
Ctrl-C or SIGTERM during a run asks it to stop at the end of the generation, with its
output files written as well (a second one stops it at once, checkpoint kept).
"""
import os
import signal
import sys
import threading
import time

import numpy as np

from evorobotpy.errors import StoppedOnRequest, UsageError


def read(path: str) -> dict:
    """The checkpoint's arrays, or None if there is none; UsageError if unreadable."""
    if not os.path.exists(path):
        return None
    try:
        return dict(np.load(path, allow_pickle=False))
    except (OSError, ValueError) as err:
        raise UsageError(f"cannot read the checkpoint {path} ({err}); delete it to start afresh")


def check_origin(ckpt: dict, path: str, algorithm: str, nparams: int) -> None:
    """UsageError unless the checkpoint was written by `algorithm` for `nparams` parameters."""
    if str(ckpt["algorithm"]) != algorithm or int(ckpt["nparams"]) != nparams:
        raise UsageError(f"the checkpoint {path} is from another algorithm or network "
                         f"({ckpt['algorithm']}, {int(ckpt['nparams'])} parameters); "
                         f"delete it to start afresh")


def missing_entry(path: str, err: KeyError) -> UsageError:
    """The error for a checkpoint that lacks an entry (e.g. written by an older es.py)."""
    return UsageError(f"the checkpoint {path} lacks {err}; delete it to start afresh")


def resuming(seed: int, generation: int, path: str) -> str:
    return (f"Resuming seed {seed} after generation {generation} from {path} "
            f"(delete it to start afresh)")


class StopRequests:
    """While a run is in progress, SIGINT (Ctrl-C) and SIGTERM set `requested` instead of
    killing it, so that it can stop where its files are consistent; a second signal
    interrupts at once. A signal that was ignored stays ignored (a run started in the
    background by a shell), and outside the main thread nothing changes."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.requested, self.previous = None, {}

    def __enter__(self) -> "StopRequests":
        if threading.current_thread() is threading.main_thread():
            for signum in self.SIGNALS:
                if signal.getsignal(signum) is not signal.SIG_IGN:
                    self.previous[signum] = signal.signal(signum, self.handle)
        return self

    def handle(self, signum: int, frame) -> None:
        if self.requested is not None:
            raise KeyboardInterrupt
        self.requested = signal.Signals(signum)
        print(f"{self.requested.name}: stopping at the end of this generation "
              f"(again to stop now, losing it)", file=sys.stderr, flush=True)

    def __exit__(self, *exc) -> None:
        for signum, handler in self.previous.items():
            signal.signal(signum, handler)
        self.previous = {}

    def stopped(self, run) -> StoppedOnRequest:
        return StoppedOnRequest(
            f"stopped on {self.requested.name} after generation {run.generation_count}, files and "
            f"checkpoint written; run the same command to resume", 128 + int(self.requested))


def generations(run, advance, before_end=None) -> None:
    """The generation loop of both runners: advance() until run.finished(), with a
    checkpoint after every generation and the output files every saveeach minutes and
    at the end (after before_end(), if given); then the run's time. Asked to stop, it
    writes the files after the generation in progress and raises StoppedOnRequest."""
    run.started = time.time()
    last_save = time.time()
    with StopRequests() as stop:
        while not run.finished():
            advance()
            run.save_checkpoint()
            if stop.requested:
                run.save()
                raise stop.stopped(run)
            if time.time() - last_save > run.config.adapt.saveeach * 60:
                run.save()
                last_save = time.time()
    if before_end is not None:
        before_end()
    run.save_checkpoint()
    run.save()
    minutes, seconds = divmod(int(run.runtime()), 60)
    print(f"Simulation time: {minutes}m{seconds}s")


def progress(seed: int, steps: int, budget: int, generation: int) -> str:
    """The start of a generation's console line."""
    return f"Seed {seed} ({100.0 * steps / budget:.1f}%) gen {generation} msteps {steps // 1000000}"
