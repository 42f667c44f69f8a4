"""What the two runners (runner.Runner and coevo2.Coevo2) share: reading a run's
checkpoint (checkpointS<seed>.npz) and the start of the console lines.

A checkpoint is one .npz written atomically after every generation; a run killed at
any moment resumes from the last one and gives the files an uninterrupted run gives.
"""
import os
import time

import numpy as np

from evorobotpy.errors import UsageError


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


def generations(run, advance, before_end=None) -> None:
    """The generation loop of both runners: advance() until run.finished(), with a
    checkpoint after every generation and the output files every saveeach minutes and
    at the end (after before_end(), if given); then the run's time."""
    run.started = time.time()
    last_save = time.time()
    while not run.finished():
        advance()
        run.save_checkpoint()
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
