"""The registry of environment names that es.py and rl.py accept, with no compiled imports.

* `ER_TASKS`: the C++ Er tasks by name, each with its compiled module (imported when
  first needed), its number of robots and its Gymnasium id, if it has one.
* `GYM_PROVIDERS`: packages that register Gymnasium ids when imported, tried in order for
  an id that is not registered yet: our PyBullet variants, the stock PyBullet robots,
  balance-bot and the Gymnasium wrappers of the Er tasks.
* `RENAMED_IDS`: old ids of shipped .ini files, mapped to their current versions with a
  one-line notice.
Every module here is reached by an import statement; only the modules a user names
(`[ADAPT] import`, rl.py's --import) are imported by their name.
"""
from __future__ import annotations

import dataclasses
import importlib
import sys
from collections.abc import Callable, Iterable
from types import ModuleType

from evorobotpy.errors import UsageError


def _erdiscrim() -> ModuleType:
    import ErDiscrim
    return ErDiscrim


def _erdpole() -> ModuleType:
    import ErDpole
    return ErDpole


def _erpredprey() -> ModuleType:
    import ErPredprey
    return ErPredprey


@dataclasses.dataclass(frozen=True)
class ErTask:
    name: str
    robots: int
    load: Callable[[], ModuleType]     # the compiled module (its PyErProblem, TASK_OPTIONS)
    gym_id: str | None                 # its id among ergym's Gymnasium environments


ER_TASKS = {task.name: task for task in (
    ErTask("ErDiscrim", 1, _erdiscrim, "ErDiscrim-v0"),
    ErTask("ErDpole", 1, _erdpole, "ErDpole-v0"),
    ErTask("ErPredprey", 2, _erpredprey, "ErPredprey-v0"),
)}


def _evobullet() -> None:
    import evobullet  # noqa: F401  (registers evorobotpy/...BulletEnv-v0)


def _pybullet_envs_gymnasium() -> None:
    import pybullet_envs_gymnasium  # noqa: F401  (registers ...BulletEnv-v0)


def _balance_bot() -> None:
    import balance_bot  # noqa: F401  (registers balancebot-v0)


def _ergym() -> None:
    import ergym  # noqa: F401  (registers the Er tasks' ids)


@dataclasses.dataclass(frozen=True)
class GymProvider:
    package: str                       # the package whose import registers its ids
    register: Callable[[], None]       # imports it
    pybullet: bool                     # its robots are PyBullet's (evorobotpy.policy.BulletPolicy)


GYM_PROVIDERS = (
    GymProvider("evobullet", _evobullet, True),
    GymProvider("pybullet_envs_gymnasium", _pybullet_envs_gymnasium, True),
    GymProvider("balance_bot", _balance_bot, True),
    GymProvider("ergym", _ergym, False),
)
PYBULLET_PACKAGES = frozenset(p.package for p in GYM_PROVIDERS if p.pybullet)

RENAMED_IDS = {"CartPole-v0": "CartPole-v1", "Acrobot-v0": "Acrobot-v1", "Pendulum-v0": "Pendulum-v1"}


def current_id(name: str) -> str:
    if name in RENAMED_IDS:
        print(f"Notice: {name} is now {RENAMED_IDS[name]}; using {RENAMED_IDS[name]}", file=sys.stderr)
        return RENAMED_IDS[name]
    return name


def resolve_gym_id(name: str, imports: Iterable[str] = (), import_label: str = "import") -> str:
    """The registered Gymnasium id for `name` (UsageError if none registers it), after
    importing the modules the user names in `imports`, then the providers in turn."""
    import gymnasium as gym
    name = current_id(name)
    for module in imports:
        try:
            importlib.import_module(module)
        except ImportError as err:
            raise UsageError(f"{import_label} {module}: {err}") from None
    for provider in (None, *GYM_PROVIDERS):
        if provider is not None:
            try:
                provider.register()
            except ImportError:
                continue
        if name in gym.registry:
            return name
    raise UsageError(f"unknown environment {name!r}: not an Er task nor a registered Gymnasium id")
