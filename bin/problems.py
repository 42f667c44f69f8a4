"""From the .ini's environment name to a ready Policy: one lookup table, no guessing.

* Er tasks (C++ modules ErDiscrim, ErDpole, ErPredprey) are listed by name.
* Everything else is a Gymnasium id. Ids that are not registered yet are looked up
  again after importing the module named by `[ADAPT] import` and the known providers
  (the PyBullet locomotors and our evolution-friendly variants).
* Old ids in shipped .ini files map to their current versions with a one-line notice.
"""
import importlib
import sys

from errors import UsageError
from policy import BulletPolicy, ErPolicy, GymPolicy, GymPolicyDiscr

ER_TASKS = ("ErDiscrim", "ErDpole", "ErPredprey")
ER_ROBOTS = {"ErDiscrim": 1, "ErDpole": 1, "ErPredprey": 2}

RENAMED_IDS = {
    "CartPole-v0": "CartPole-v1",
    "Acrobot-v0": "Acrobot-v1",
    "Pendulum-v0": "Pendulum-v1",
}

# modules that register Gymnasium ids when imported, tried in order for unknown ids;
# their environments are PyBullet robots
ID_PROVIDERS = ("evobullet", "pybullet_envs_gymnasium")
BULLET_PROVIDERS = ID_PROVIDERS


def make_policy(config, render_mode=None):
    """Build the environment named in `config` and the policy that runs it."""
    name = config.adapt.environment
    if name in ER_TASKS:
        return _make_er(config, name)
    return _make_gym(config, name, render_mode)


def _make_er(config, name):
    module = importlib.import_module(name)
    robots = ER_ROBOTS[name]
    if config.adapt.nrobots != robots:
        raise UsageError(f"{config.path}: {name} simulates {robots} robot(s) but "
                         f"[ADAPT] nrobots = {config.adapt.nrobots}")
    env = module.PyErProblem()
    if hasattr(env, "maxsteps"):
        env.maxsteps = config.policy.maxsteps   # episode length comes from the .ini
    return ErPolicy(config, env, nrobots=robots, heterogeneous=config.adapt.heterogeneous)


def _resolve_gym_id(config, name):
    import gymnasium as gym
    if name in RENAMED_IDS and RENAMED_IDS[name] != name:
        print(f"Notice: {name} is now {RENAMED_IDS[name]}; using {RENAMED_IDS[name]}", file=sys.stderr)
        name = RENAMED_IDS[name]
    extra = config.adapt.values["import"]
    providers = ((extra,) if extra else ()) + ID_PROVIDERS
    for module in (None,) + providers:
        if module is not None:
            try:
                importlib.import_module(module)
            except ImportError as err:
                if module == extra:
                    raise UsageError(f"{config.path}: [ADAPT] import = {module}: {err}") from None
                continue
        if name in gym.registry:
            return name
    raise UsageError(f"{config.path}: unknown environment {name!r} (not an Er task nor a "
                     f"registered Gymnasium id)")


def _make_gym(config, name, render_mode):
    import gymnasium as gym
    from gymnasium import spaces
    name = _resolve_gym_id(config, name)
    env = gym.make(name, render_mode=render_mode)
    if config.adapt.nrobots != 1:
        raise UsageError(f"{config.path}: {name} has one agent but [ADAPT] nrobots = {config.adapt.nrobots}")
    if isinstance(env.action_space, spaces.Discrete):
        return GymPolicyDiscr(config, env)
    if isinstance(env.action_space, spaces.Box):
        bullet = type(env.unwrapped).__module__.split(".")[0] in BULLET_PROVIDERS
        return (BulletPolicy if bullet else GymPolicy)(config, env)
    raise UsageError(f"{name}: action space {env.action_space} is not supported")

