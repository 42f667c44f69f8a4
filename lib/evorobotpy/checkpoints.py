"""Reading and writing a run's checkpoint (checkpointS<seed>.npz): the checks a resume
makes (the algorithm, the network's size, the options that shape the run's numbers)
and the lines it prints.

A checkpoint is one .npz written atomically after every generation; a run killed at
any moment resumes from the last one and gives the files an uninterrupted run gives.
"""
from __future__ import annotations

import json
import os

import numpy as np

from evorobotpy.config import SECTIONS, Config
from evorobotpy.errors import UsageError


def read(path: str) -> dict | None:
    """The checkpoint's arrays, or None if there is none; UsageError if unreadable."""
    if not os.path.exists(path):
        return None
    try:
        return dict(np.load(path, allow_pickle=False))
    except (OSError, ValueError) as err:
        raise UsageError(f"cannot read the checkpoint {path} ({err}); delete it to start afresh") from None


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


def option_defaults(config: Config) -> dict:
    """{section: {option: default}} of the options of `config`'s .ini file: the table's,
    and its algorithm's own in [ADAPT]."""
    defaults = {section: {o.name: o.default for o in options} for section, options in SECTIONS.items()}
    defaults["ADAPT"].update(config.algorithm_options)
    return defaults


def options_of(config: Config) -> dict:
    """{section: {option: value}} of the options that shape a run's numbers."""
    record = {section: {name: getattr(config, section.lower()).values[name.lower()]
                        for name in names if name.lower() not in NEUTRAL_OPTIONS}
              for section, names in option_defaults(config).items()}
    record["TASK"] = dict(config.task)
    return record


def recorded_options(config: Config) -> np.ndarray:
    """options_of(config) as JSON text, for the checkpoint."""
    return np.array(json.dumps(options_of(config), sort_keys=True))


def option_differences(ckpt: dict, config: Config) -> list[str]:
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


def _ini_text(value: object) -> str:
    return str(int(value)) if isinstance(value, bool) else f"{value}"


def check_options(ckpt: dict, path: str, config: Config) -> None:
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
