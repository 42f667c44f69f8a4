"""From the .ini's environment name to a ready Policy, through the registry of
evorobotpy.envnames: no guessing.

Er tasks (the C++ modules ErDiscrim, ErDpole, ErPredprey) are listed there by name;
anything else is a Gymnasium id, found as envnames.resolve_gym_id says (after importing
the module named by `[ADAPT] import`, if any).
"""
from __future__ import annotations

import difflib
from types import ModuleType
from typing import Any

from evorobotpy import config as config_module, mujoco_tasks
from evorobotpy.config import Config
from evorobotpy.envnames import ER_TASKS, PYBULLET_PACKAGES, ErTask, resolve_gym_id
from evorobotpy.errors import UsageError
from evorobotpy.policy import BulletPolicy, ErPolicy, GymPolicy, GymPolicyDiscr, Policy


def make_policy(config: Config, render_mode: str | None = None) -> Policy:
    """Build the environment named in `config` and the policy that runs it."""
    name = config.adapt.environment
    if name in ER_TASKS:
        return _make_er(config, ER_TASKS[name])
    if mujoco_tasks.handles(name):   # the MuJoCo locomotors: their [TASK] options, their twins
        from evorobotpy import mujoco_policy
        return mujoco_policy.make_policy(config, name, render_mode)
    if config.task:
        raise UsageError(f"{config.path}: [TASK] {next(iter(config.task))}: {name} takes no [TASK] options"
                         f"{mujoco_tasks.hint_for_other(name)}")
    return _make_gym(config, name, render_mode)


def apply_task_options(config: Config, name: str, env: Any, module: ModuleType) -> None:
    """Set the [TASK] options of `config` on the Er task `env` (module.TASK_OPTIONS
    names them, with their types); an unknown name or a bad value is a UsageError."""
    options = {o.name: o for o in config_module.task_option_rows(module)}
    for key, text in config.task.items():
        if key not in options:
            close = difflib.get_close_matches(key, options, n=1, cutoff=0.6)
            known = f"; did you mean {close[0]}?" if close else (
                f" (its options: {', '.join(options)})" if options else " (it has none)")
            raise UsageError(f"{config.path}: unknown option [TASK] {key} for {name}{known}")
        value = config_module.convert_value(options[key], text, config.path, "TASK")
        try:
            setattr(env, key, value)      # the task checks ranges and names
        except ValueError as err:
            raise UsageError(f"{config.path}: [TASK] {key} = {text!r}: {err}") from None


def _make_er(config: Config, task: ErTask) -> ErPolicy:
    module, robots = task.load(), task.robots
    if config.adapt.nrobots != robots:
        raise UsageError(f"{config.path}: {task.name} simulates {robots} robot(s) but "
                         f"[ADAPT] nrobots = {config.adapt.nrobots}")
    env = module.PyErProblem()
    apply_task_options(config, task.name, env, module)
    if hasattr(env, "maxsteps"):
        env.maxsteps = config.policy.maxsteps   # episode length comes from the .ini
    return ErPolicy(config, env, nrobots=robots, heterogeneous=config.adapt.heterogeneous)


def _make_gym(config: Config, name: str, render_mode: str | None) -> GymPolicy:
    import gymnasium as gym
    from gymnasium import spaces
    extra = config.adapt.values["import"]
    try:
        name = resolve_gym_id(name, (extra,) if extra else (), import_label="[ADAPT] import =")
    except UsageError as err:
        raise UsageError(f"{config.path}: {err}") from None
    env = gym.make(name, render_mode=render_mode)
    if config.adapt.nrobots != 1:
        raise UsageError(f"{config.path}: {name} has one agent but [ADAPT] nrobots = {config.adapt.nrobots}")
    if isinstance(env.action_space, spaces.Discrete):
        return GymPolicyDiscr(config, env)
    if isinstance(env.action_space, spaces.Box):
        bullet = type(env.unwrapped).__module__.split(".")[0] in PYBULLET_PACKAGES
        return (BulletPolicy if bullet else GymPolicy)(config, env)
    raise UsageError(f"{name}: action space {env.action_space} is not supported")

