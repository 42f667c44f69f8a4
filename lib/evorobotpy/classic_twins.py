"""When a Gymnasium environment may run its episodes in compiled code.

Gymnasium's CartPole-v1, Acrobot-v1, Pendulum-v1 and MountainCarContinuous-v0 spend
most of an es.py run in NumPy calls on a few numbers. evocore's ClassicTwinTask computes
the same steps in C++, with the same operations in the same order, so a whole episode
(network and physics) is one call and gives Gymnasium's numbers to the last bit
(tests/test_classic_twins.py). A twin is used only for an environment exactly as
gym.make builds it by default: the same class, its default constants (checked again
before every episode, in case a script changed one), no rendering, and no wrapper but
those that never change a number (the time limit is read from its wrapper). Anything
else runs in Gymnasium.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

DEFAULTS = {   # the environment class's name: the constants the twin has compiled in
    "CartPoleEnv": {"gravity": 9.8, "masscart": 1.0, "masspole": 0.1, "total_mass": 0.1 + 1.0,
                    "length": 0.5, "polemass_length": 0.1 * 0.5, "force_mag": 10.0, "tau": 0.02,
                    "kinematics_integrator": "euler", "x_threshold": 2.4,
                    "theta_threshold_radians": 12 * 2 * math.pi / 360,
                    "_sutton_barto_reward": False},
    "AcrobotEnv": {"dt": 0.2, "LINK_LENGTH_1": 1.0, "LINK_LENGTH_2": 1.0, "LINK_MASS_1": 1.0,
                   "LINK_MASS_2": 1.0, "LINK_COM_POS_1": 0.5, "LINK_COM_POS_2": 0.5,
                   "LINK_MOI": 1.0, "MAX_VEL_1": 4 * np.pi, "MAX_VEL_2": 9 * np.pi,
                   "AVAIL_TORQUE": [-1.0, 0.0, 1.0], "torque_noise_max": 0.0,
                   "book_or_nips": "book"},
    "PendulumEnv": {"dt": 0.05, "g": 10.0, "m": 1.0, "l": 1.0, "max_speed": 8,
                    "max_torque": 2.0},
    "Continuous_MountainCarEnv": {"min_action": -1.0, "max_action": 1.0, "min_position": -1.2,
                                  "max_position": 0.6, "max_speed": 0.07, "goal_position": 0.45,
                                  "goal_velocity": 0, "power": 0.0015},
}
TWIN_NAMES = {"CartPoleEnv": "CartPole-v1", "AcrobotEnv": "Acrobot-v1", "PendulumEnv": "Pendulum-v1",
              "Continuous_MountainCarEnv": "MountainCarContinuous-v0"}
# The type of the state that Gymnasium's step leaves, where it is not float64.
STEPPED_STATE_DTYPE = {"Continuous_MountainCarEnv": np.float32}
NEUTRAL_WRAPPERS = ("TimeLimit", "OrderEnforcing", "PassiveEnvChecker")


class ClassicTwin:
    """Runs a policy's episodes of one environment in its compiled twin."""

    def __init__(self, env: Any, task: Any, time_limit: int | None, defaults: dict) -> None:
        self.env, self.task, self.time_limit, self.defaults = env, task, time_limit, defaults

    def applies(self) -> bool:
        """Whether the environment still has the constants compiled into the twin."""
        return has_defaults(self.env.unwrapped, self.defaults)

    def attach(self, net: Any, ob: np.ndarray, ac: np.ndarray) -> None:
        """The network's input and output buffers become the twin's observation and action."""
        self.task.copyObs(ob)
        self.task.copyAct(ac)
        self.task.copyDone(np.zeros(1, dtype=np.int32))
        self.net = net

    def episode(self, first_obs: np.ndarray, maxsteps: int) -> tuple[float, int]:
        """(return, steps) of the episode that Gymnasium's reset just started."""
        if self.time_limit is not None:
            maxsteps = min(maxsteps, self.time_limit)
        core = self.env.unwrapped
        total, steps, state = self.task.run_episode(self.net, core.state, first_obs, maxsteps)
        if steps > 0:   # where Gymnasium's own steps would have left it
            core.state = state.astype(STEPPED_STATE_DTYPE.get(type(core).__name__, np.float64))
        return total, steps


def twin_for(env: Any) -> ClassicTwin | None:
    """The compiled twin of `env` (as gym.make returned it), or None if it has none."""
    core = env.unwrapped
    cls = type(core)
    defaults = DEFAULTS.get(cls.__name__)
    if defaults is None or not cls.__module__.startswith("gymnasium.envs.classic_control."):
        return None
    if core.render_mode is not None or not has_defaults(core, defaults):
        return None
    time_limit = None
    layer = env
    while layer is not core:
        kind = type(layer).__name__
        if kind not in NEUTRAL_WRAPPERS or type(layer).__module__.split(".")[0] != "gymnasium":
            return None
        if kind == "TimeLimit":
            limit = layer._max_episode_steps
            time_limit = limit if time_limit is None else min(time_limit, limit)
        layer = layer.env
    from evocore import ClassicTwinTask
    return ClassicTwin(env, ClassicTwinTask(TWIN_NAMES[cls.__name__]), time_limit, defaults)


def has_defaults(core: Any, defaults: dict) -> bool:
    return all(getattr(core, name, None) == value for name, value in defaults.items())
