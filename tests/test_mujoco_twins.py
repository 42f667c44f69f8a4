"""The compiled twins of Gymnasium's v5 locomotors (evomujoco) against Gymnasium itself:
from the same start state and the same float32 actions, the same observations, rewards
and terminations step by step, for all five robots, with their default options and with
others; the option table against Gymnasium's own defaults."""
import inspect
import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
gym = pytest.importorskip("gymnasium")

from evorobotpy import mujoco_tasks, mujoco_twin  # noqa: E402
from evorobotpy.mujoco_policy import make_env  # noqa: E402

TOLERANCE = 1e-9     # what the twins promise; on this machine they agree to the bit
STEPS = {"Hopper-v5": 400, "HalfCheetah-v5": 300, "Walker2d-v5": 400, "Ant-v5": 200, "Humanoid-v5": 150}
# options other than the defaults, each exercising a branch of the twin
VARIANTS = {
    "Hopper-v5": dict(exclude_current_positions_from_observation=False, healthy_reward=0.0,
                      terminate_when_unhealthy=False, ctrl_cost_weight=0.05, frame_skip=2),
    "HalfCheetah-v5": dict(exclude_current_positions_from_observation=False, forward_reward_weight=2.0),
    "Walker2d-v5": dict(healthy_z_range=(0.5, 2.5), healthy_angle_range=(-0.5, 0.5)),
    "Ant-v5": dict(include_cfrc_ext_in_observation=False, contact_force_range=(-0.5, 0.5),
                   exclude_current_positions_from_observation=False, healthy_z_range=(0.6, 1.0)),
    "Humanoid-v5": dict(include_cinert_in_observation=False, include_cvel_in_observation=False,
                        contact_cost_range=(-math.inf, 0.001), healthy_reward=0.0),
}


@pytest.fixture(scope="module")
def evomujoco():
    return mujoco_twin.load("the MuJoCo twins")


def defaults(name):
    return {o.name: o.default for o in mujoco_tasks.TASKS[name][1] if o.name not in mujoco_tasks.TOOLKIT_NAMES}


def lockstep(evomujoco, name, options, steps, seed=0):
    """Gymnasium's environment and the twin side by side under the same random actions;
    (largest observation difference, largest reward difference, steps, episodes ended)."""
    env = make_env(name, options)
    core = env.unwrapped
    twin = evomujoco.LocomotorTwin(mujoco_tasks.TASKS[name][0], core.fullpath, options)
    assert twin.nobs == env.observation_space.shape[0]
    rng = np.random.default_rng(seed)
    worst_obs = worst_reward = 0.0
    done, episodes, obs = True, 0, None
    for t in range(steps):
        if done:
            obs, _ = env.reset(seed=seed + episodes)
            twin_obs = twin.reset(core.data.qpos, core.data.qvel)
            worst_obs = max(worst_obs, np.max(np.abs(obs - twin_obs)))
        # half the action range: episodes last long enough to leave the start pose
        action = (0.5 * env.action_space.high * rng.uniform(-1, 1, env.action_space.shape)).astype(np.float32)
        obs, reward, terminated, truncated, _ = env.step(action)
        twin_obs, twin_reward, twin_terminated, unstable = twin.step(action)
        worst_obs = max(worst_obs, np.max(np.abs(obs - twin_obs)))
        worst_reward = max(worst_reward, abs(reward - twin_reward))
        assert twin_terminated == terminated and not unstable, (name, t)
        done = terminated or truncated
        episodes += done
    return worst_obs, worst_reward, episodes


@pytest.mark.parametrize("name", list(mujoco_tasks.TASKS))
def test_the_twin_steps_as_gymnasium_with_the_default_options(evomujoco, name):
    worst_obs, worst_reward, episodes = lockstep(evomujoco, name, defaults(name), STEPS[name])
    assert worst_obs <= TOLERANCE and worst_reward <= TOLERANCE
    if name not in ("HalfCheetah-v5", "Ant-v5"):   # these two kept going; the others fell
        assert episodes >= 1


@pytest.mark.parametrize("name", list(mujoco_tasks.TASKS))
def test_the_twin_steps_as_gymnasium_with_other_options(evomujoco, name):
    options = dict(defaults(name), **VARIANTS[name])
    worst_obs, worst_reward, episodes = lockstep(evomujoco, name, options, STEPS[name] // 2, seed=7)
    assert worst_obs <= TOLERANCE and worst_reward <= TOLERANCE
    if name == "Ant-v5":   # its narrower healthy range ends episodes
        assert episodes >= 1


@pytest.mark.parametrize("name", list(mujoco_tasks.TASKS))
def test_the_option_table_has_gymnasiums_names_and_defaults(name):
    env_class = type(make_env(name, {}).unwrapped)
    parameters = inspect.signature(env_class.__init__).parameters
    for option, default in defaults(name).items():
        assert option in parameters, option
        theirs = parameters[option].default
        assert (tuple(theirs) if isinstance(theirs, tuple) else theirs) == default, option


def test_an_exploding_simulation_is_flagged_and_ends_nothing_else(evomujoco):
    env = make_env("Hopper-v5", {})
    core = env.unwrapped
    twin = evomujoco.LocomotorTwin("Hopper", core.fullpath, defaults("Hopper-v5"))
    env.reset(seed=1)
    qvel = np.full(core.model.nv, 1e12)     # MuJoCo finds this velocity bad and resets
    twin.reset(core.data.qpos, qvel)
    _, _, _, unstable = twin.step(np.zeros(3, dtype=np.float32))
    assert unstable
    twin.reset(core.data.qpos, core.data.qvel)   # a fresh start state is stable again
    assert not twin.step(np.zeros(3, dtype=np.float32))[3]
