"""Environment names shared by es.py and rl.py, with no compiled imports.

* Old ids of shipped .ini files map to their current versions with a one-line notice.
* Ids that are not registered yet are looked up again after importing the modules a
  user names and then the known providers, each of which registers ids on import.
"""
import importlib
import sys

from evorobotpy.errors import UsageError

ER_TASKS = ("ErDiscrim", "ErDpole", "ErPredprey")
RENAMED_IDS = {"CartPole-v0": "CartPole-v1", "Acrobot-v0": "Acrobot-v1", "Pendulum-v0": "Pendulum-v1"}
# tried in order for unknown ids: our PyBullet variants, the stock PyBullet robots,
# balance-bot and the Gymnasium wrappers of the Er tasks
ID_PROVIDERS = ("evobullet", "pybullet_envs_gymnasium", "balance_bot", "ergym")


def current_id(name: str) -> str:
    if name in RENAMED_IDS:
        print(f"Notice: {name} is now {RENAMED_IDS[name]}; using {RENAMED_IDS[name]}", file=sys.stderr)
        return RENAMED_IDS[name]
    return name


def resolve_gym_id(name: str, imports=(), import_label: str = "import") -> str:
    """The registered Gymnasium id for `name` (UsageError if none registers it)."""
    import gymnasium as gym
    name = current_id(name)
    for module in imports:
        try:
            importlib.import_module(module)
        except ImportError as err:
            raise UsageError(f"{import_label} {module}: {err}") from None
    for module in (None,) + ID_PROVIDERS:
        if module is not None:
            try:
                importlib.import_module(module)
            except ImportError:
                continue
        if name in gym.registry:
            return name
    raise UsageError(f"unknown environment {name!r}: not an Er task nor a registered Gymnasium id")
