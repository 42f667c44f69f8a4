"""What the two runners (runner.Runner and coevo2.Coevo2) share: reading a run's
checkpoint (checkpointS<seed>.npz) and the start of the console lines.

A checkpoint is one .npz written atomically after every generation; a run killed at
any moment resumes from the last one and gives the files an uninterrupted run gives.
Ctrl-C or SIGTERM during a run asks it to stop at the end of the generation, with its
output files written as well (a second one stops it at once, checkpoint kept).
"""
import json
import os
import signal
import sys
import threading
import time

import numpy as np

from evorobotpy.config import SECTIONS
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


# Options that change no number of a run: where and how it runs, when files are written,
# and its budget (raised to extend a finished run). Every other option is recorded in the
# checkpoint, so that resuming with another .ini cannot silently change the run.
NEUTRAL_OPTIONS = {"workers", "backend", "ray_address", "saveeach", "saveeachg", "fromgeneration",
                   "import", "maxmsteps", "generations"}


def option_defaults(config) -> dict:
    """{section: {option: default}} of the options of `config`'s .ini file: the table's,
    and its algorithm's own in [ADAPT]."""
    defaults = {section: {o.name: o.default for o in options} for section, options in SECTIONS.items()}
    defaults["ADAPT"].update(config.algorithm_options)
    return defaults


def options_of(config) -> dict:
    """{section: {option: value}} of the options that shape a run's numbers."""
    record = {section: {name: getattr(config, section.lower()).values[name.lower()]
                        for name in names if name.lower() not in NEUTRAL_OPTIONS}
              for section, names in option_defaults(config).items()}
    record["TASK"] = dict(config.task)
    return record


def recorded_options(config) -> np.ndarray:
    """options_of(config) as JSON text, for the checkpoint."""
    return np.array(json.dumps(options_of(config), sort_keys=True))


def option_differences(ckpt: dict, config) -> list:
    """'[SECTION] name = A there, B here' for each option that the checkpoint records
    with a value A other than `config`'s B. An option it does not record (one added to
    es.py after it was written) counts as having its default; [TASK] entries as unset."""
    if "options" not in ckpt:   # written before checkpoints recorded their options
        return []
    recorded, now = json.loads(str(ckpt["options"])), options_of(config)
    defaults = option_defaults(config)
    defaults["TASK"] = {}
    differences = []
    for section, values in now.items():
        there = recorded.get(section, {})
        names = sorted(set(values) | set(there)) if section == "TASK" else values
        for name in names:
            old = there.get(name, defaults[section].get(name, "(unset)"))
            new = values.get(name, "(unset)")
            if old != new:
                differences.append(f"[{section}] {name} = {_ini_text(old)} there, {_ini_text(new)} here")
    return differences


def _ini_text(value) -> str:
    return str(int(value)) if isinstance(value, bool) else f"{value}"


def check_options(ckpt: dict, path: str, config) -> None:
    """UsageError if the checkpoint was written with other options than `config`'s."""
    differences = option_differences(ckpt, config)
    if differences:
        raise UsageError(f"the checkpoint {path} was written with other options ({'; '.join(differences)}); "
                         f"resume with the .ini that started it, or delete it to start afresh")


def missing_entry(path: str, err: KeyError) -> UsageError:
    """The error for a checkpoint that lacks an entry (e.g. written by an older es.py)."""
    return UsageError(f"the checkpoint {path} lacks {err}; delete it to start afresh")


def restarting(seed: int, path: str, budget: str = "maxmsteps") -> str:
    """The line printed when a complete run's checkpoint is set aside for a new run."""
    return (f"The run of seed {seed} in {path} is complete: starting a new one over its files "
            f"(raise {budget} to extend it instead)")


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
        last = run.generation_count
        # es.py post-evaluates a generation with the next one's jobs, so the last line
        # printed (and the last row of the files) can be one generation behind
        then = f" (generation {last}'s post-evaluation and line come first)" if run.reported < last else ""
        return StoppedOnRequest(
            f"stopped on {self.requested.name} after generation {last}, files and checkpoint "
            f"written; run the same command to resume{then}", 128 + int(self.requested))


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
