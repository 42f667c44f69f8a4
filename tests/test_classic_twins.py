"""The compiled twins of CartPole-v1, Acrobot-v1, Pendulum-v1 and MountainCarContinuous-v0
give Gymnasium's numbers to the bit.

Single steps from random states (with the float32 torques whose square NumPy rounds
differently from a multiplication, and the car's bounds hit exactly), whole es.py episodes
of shipped and random networks with action noise and normalisation (the car's first step
computes in float64, the next ones in float32), and the cases where no twin may be used.
"""
import os
import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from conftest import ROOT
from evocore import ClassicTwinTask
from evorobotpy import classic_twins, config, problems


def registered(name):
    task = ClassicTwinTask(name)
    ob = np.zeros(task.ninputs, np.float32)
    ac = np.zeros(task.noutputs, np.float32)
    task.copyObs(ob)
    task.copyAct(ac)
    task.copyDone(np.zeros(1, np.int32))
    return task, ob, ac


def random_start(name, rng):
    if name == "CartPole-v1":   # near and beyond the bounds, so that both outcomes occur
        return rng.uniform([-2.6, -3, -0.25, -4], [2.6, 3, 0.25, 4])
    if name == "Acrobot-v1":   # beyond the velocity bounds too, so that they clip
        return np.array([rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi),
                         rng.uniform(-14, 14), rng.uniform(-30, 30)])
    if name == "Pendulum-v1":
        return np.array([rng.uniform(-9, 9), rng.uniform(-10, 10)])
    # MountainCarContinuous: a state as its steps leave it (float32), on the left wall at
    # times, and beyond the bounds so that they clip
    position = -1.2 if rng.random() < 0.2 else rng.uniform(-1.25, 0.65)
    return np.array([position, rng.uniform(-0.08, 0.08)], np.float32)


def random_action(name, rng, i):
    if name == "CartPole-v1":
        return rng.standard_normal(2).astype(np.float32)
    if name == "Acrobot-v1":
        return rng.standard_normal(3).astype(np.float32)
    if name == "MountainCarContinuous-v0":   # exactly at the bounds at times, as a float32
        return np.array([rng.choice([-1.0, 1.0]) if i % 4 == 0 else rng.uniform(-1.5, 1.5)], np.float32)
    if i % 2:   # 13 significant bits: u**2 is a tie that powf and u*u may round apart
        return np.array([rng.integers(4096, 8192) / 4096 * rng.choice([-0.5, 1, -1])], np.float32)
    return rng.uniform(-3, 3, 1).astype(np.float32)   # clipped beyond +-2


@pytest.mark.parametrize("name", ["CartPole-v1", "Acrobot-v1", "Pendulum-v1", "MountainCarContinuous-v0"])
def test_a_step_equals_gymnasiums(name):
    env = gym.make(name).unwrapped
    task, ob, ac = registered(name)
    rng = np.random.default_rng(7)
    terminations = 0
    for i in range(20000):
        state = random_start(name, rng)
        ac[:] = random_action(name, rng, i)
        env.state = state.copy()
        discrete = name in ("CartPole-v1", "Acrobot-v1")
        env.steps_beyond_terminated = None   # CartPole: each step as the first after a reset
        obs, reward, terminated, _, _ = env.step(int(np.argmax(ac)) if discrete else ac)
        task.set_state(state)
        twin_reward = task.step()
        assert ob.tobytes() == obs.tobytes(), (i, state, ac)
        assert np.float64(twin_reward).tobytes() == np.float64(reward).tobytes(), (i, state, ac)
        assert task.get_state().tobytes() == np.asarray(env.state, np.float64).tobytes(), (i, state)
        assert task.isDone() == terminated
        terminations += terminated
    assert name == "Pendulum-v1" or terminations > 100   # both outcomes were compared


def policy_for(folder, ini, tmp_path, **changes):
    text = Path(os.path.join(ROOT, folder, ini)).read_text()
    for key, value in changes.items():
        text, count = re.subn(rf"(?m)^{key}\s*=.*$", f"{key} = {value}", text)
        assert count == 1, key
    path = tmp_path / ini
    path.write_text(text)
    return problems.make_policy(config.load(str(path)))


def rollouts(policy, genotype, seeds, collect):
    policy.reset(1)
    policy.reset_normalization()
    if genotype is not None:
        policy.load_genotype(genotype)
    out = []
    for seed in seeds:
        fitness, steps = policy.rollout(policy.ntrials, seed, collect=collect)
        out.append((np.float64(fitness).tobytes(), steps,
                    None if policy.collected_stats is None else
                    [np.asarray(x).tobytes() for x in policy.collected_stats]))
    return out


@pytest.mark.parametrize("folder, ini", [("xcartpole", "cartpole.ini"), ("xacrobot", "acrobot.ini"),
                                         ("xpendulum", "pendulum.ini"),
                                         ("xmountaincarcontinuous", "mountaincarcontinuous.ini")])
@pytest.mark.parametrize("robot", ["shipped", "initial"])
def test_es_episodes_equal_gymnasiums(folder, ini, robot, tmp_path):
    """Policy.rollout with the twin and with Gymnasium's steps in the Python loop: the same
    fitness, steps and normalisation statistics to the bit (action noise and
    normalisation on for the acrobot, as in its .ini; 20 episodes per rollout)."""
    fast = policy_for(folder, ini, tmp_path, ntrials=20)
    slow = policy_for(folder, ini, tmp_path, ntrials=20)
    assert fast.twin is not None
    slow.twin = None
    genotype = np.load(os.path.join(ROOT, folder, "bestgS1.npy")) if robot == "shipped" else None
    seeds = [3, 100001, 42]
    for collect in (False, True):
        assert rollouts(fast, genotype, seeds, collect) == rollouts(slow, genotype, seeds, collect)


@pytest.mark.parametrize("folder, ini", [("xpendulum", "pendulum.ini"),
                                         ("xmountaincarcontinuous", "mountaincarcontinuous.ini")])
def test_the_episode_leaves_gymnasiums_state_where_its_steps_would(folder, ini, tmp_path):
    fast = policy_for(folder, ini, tmp_path, ntrials=1)
    slow = policy_for(folder, ini, tmp_path, ntrials=1)
    slow.twin = None
    for p in (fast, slow):
        p.reset(5)
        p.rollout(1, 9, collect=False)
    fast_state, slow_state = fast.env.unwrapped.state, slow.env.unwrapped.state
    assert fast_state.dtype == slow_state.dtype and fast_state.tobytes() == slow_state.tobytes()


def test_the_time_limit_and_the_ini_cap_an_episode(tmp_path):
    short = policy_for("xpendulum", "pendulum.ini", tmp_path, maxsteps=77)
    short.reset(1)
    assert short.rollout(1, 1, collect=False)[1] == 77
    long = policy_for("xpendulum", "pendulum.ini", tmp_path, maxsteps=1000)
    long.reset(1)
    assert long.rollout(1, 1, collect=False)[1] == 200   # Pendulum-v1's TimeLimit


@pytest.mark.parametrize("make", [
    lambda: gym.make("Acrobot-v1", render_mode="rgb_array"),
    lambda: gym.make("Pendulum-v1", g=9.81),
    lambda: gym.wrappers.ClipAction(gym.make("Pendulum-v1")),
    lambda: gym.make("CartPole-v1", sutton_barto_reward=True),
    lambda: gym.make("MountainCarContinuous-v0", goal_velocity=0.01),
])
def test_no_twin_where_gymnasium_would_compute_other_numbers(make):
    assert classic_twins.twin_for(make()) is None


def test_a_constant_changed_after_the_policy_was_made_runs_in_gymnasium(tmp_path):
    changed = policy_for("xacrobot", "acrobot.ini", tmp_path)
    slow = policy_for("xacrobot", "acrobot.ini", tmp_path)
    slow.twin = None
    for p in (changed, slow):
        p.env.unwrapped.dt = 0.1   # as a script exploring the task might
        p.reset(2)
    assert not changed.twin.applies()
    assert changed.rollout(3, 4, collect=False) == slow.rollout(3, 4, collect=False)


def test_a_changed_constant_disables_the_twin():
    env = gym.make("Acrobot-v1")
    env.unwrapped.book_or_nips = "nips"
    assert classic_twins.twin_for(env) is None
    assert classic_twins.twin_for(gym.make("Acrobot-v1")) is not None


def test_bad_input_gets_a_clear_error():
    task, ob, ac = registered("Acrobot-v1")
    with pytest.raises(ValueError, match="state of 4 values"):
        task.set_state(np.zeros(3))
    with pytest.raises(ValueError, match="no compiled twin"):
        ClassicTwinTask("MountainCar-v0")
    with pytest.raises(TypeError, match="dtype float32"):
        task.copyObs(np.zeros(6))
