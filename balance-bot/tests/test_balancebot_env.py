"""Tests of the balance-bot environments: `pytest balance-bot/tests` (add `-m slow` for the
GUI test, which needs xvfb-run)."""
import math
import os
import shutil
import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import balance_bot

CONTINUOUS, DISCRETE = "BalancebotBulletEnv-v0", "balancebot-v0"


@pytest.fixture
def no_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)


@pytest.mark.parametrize("env_id", [CONTINUOUS, DISCRETE])
def test_check_env_passes(env_id, no_display):
    env = gymnasium.make(env_id, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any checker warning fails the test, except that
        # the render-mode check also makes a 'human' env, which has no window here
        warnings.filterwarnings("ignore", message=".*needs a display")
        check_env(env.unwrapped)
    env.close()


def test_spaces_and_registration():
    env = gymnasium.make(CONTINUOUS)
    assert env.spec.max_episode_steps == 500
    assert env.action_space == gymnasium.spaces.Box(-1.0, 1.0, (1,), np.float32)
    np.testing.assert_array_equal(env.observation_space.high, np.float32([math.pi, 50.0, 24.6]))
    env.close()
    env = gymnasium.make(DISCRETE)
    assert env.action_space == gymnasium.spaces.Discrete(9)
    env.close()


def test_reset_is_deterministic_and_draws_the_roll_from_the_seed():
    first, second = gymnasium.make(CONTINUOUS), gymnasium.make(CONTINUOUS)
    obs1, _ = first.reset(seed=42)
    obs2, _ = second.reset(seed=42)
    np.testing.assert_array_equal(obs1, obs2)
    # Gymnasium seeds np_random as NumPy's default_rng does
    expected_roll = np.random.default_rng(42).uniform(-0.3, 0.3)
    assert obs1[0] == pytest.approx(expected_roll, abs=1e-6)
    assert obs1[1] == pytest.approx(0.0, abs=1e-9) and obs1[2] == 0.0
    # the whole trajectory repeats too
    for _ in range(30):
        step1, step2 = first.step(np.float32([0.3])), second.step(np.float32([0.3]))
        np.testing.assert_array_equal(step1[0], step2[0])
    assert first.reset(seed=7)[0][0] != obs1[0]
    first.close()
    second.close()


def test_start_roll_stays_within_the_stated_range_and_wheels_touch_the_ground():
    env = gymnasium.make(CONTINUOUS)
    rolls = [env.reset(seed=s)[0][0] for s in range(40)]
    assert max(np.abs(rolls)) <= 0.3 and max(rolls) > 0.2 and min(rolls) < -0.2
    base = env.unwrapped
    for seed in (0, 3):
        env.reset(seed=seed)
        p, robot = base._p, base.robot
        wheel_bottoms = [p.getAABB(robot, wheel)[0][2] for wheel in base.wheels]
        assert max(abs(z) for z in wheel_bottoms) < 0.03  # within PyBullet's contact margin
    env.close()


def test_reward_is_one_minus_five_hundredths_of_the_wheel_speed():
    env = gymnasium.make(CONTINUOUS)
    env.reset(seed=0)
    # v: 0 -> 0.75 -> 1.25 -> 2.25 (5.0 is clipped to 1) -> 2.0; reward 1 - 0.05 |v|
    for action, speed, reward_by_hand in [(0.75, 0.75, 0.9625), (0.5, 1.25, 0.9375),
                                          (5.0, 2.25, 0.8875), (-0.25, 2.0, 0.9)]:
        obs, reward, terminated, truncated, _ = env.step(np.float32([action]))
        assert obs[2] == speed
        assert reward == pytest.approx(reward_by_hand, abs=1e-12)
    env.close()


def test_wheel_speed_saturates_at_24_6():
    env = gymnasium.make(CONTINUOUS).unwrapped  # no time limit, falling ignored
    env.reset(seed=0)
    for _ in range(30):
        obs, reward, *_ = env.step(np.float32([1.0]))
    assert obs[2] == pytest.approx(24.6, abs=1e-5)
    assert reward == pytest.approx(1.0 - 0.05 * 24.6)
    env.close()


def test_discrete_actions_are_the_nine_velocity_changes():
    env = gymnasium.make(DISCRETE)
    env.reset(seed=0)
    speed = 0.0
    for action, change in [(8, 1.0), (6, 0.2), (3, -0.01), (4, 0.0), (0, -1.0)]:
        obs, reward, *_ = env.step(action)
        speed += change
        assert obs[2] == pytest.approx(speed, abs=1e-6)
        assert reward == pytest.approx(1.0 - 0.05 * abs(speed), abs=1e-12)
    env.close()


def test_bad_actions_raise_value_error():
    env = gymnasium.make(DISCRETE).unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="integer"):
        env.step(9)
    env.close()
    env = gymnasium.make(CONTINUOUS).unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="one number"):
        env.step(np.zeros(2, dtype=np.float32))
    env.close()
    with pytest.raises(ValueError, match="render_mode"):
        balance_bot.envs.BalancebotEnv(render_mode="ansi")


def test_falling_terminates_when_the_body_drops_below_0_15_m():
    env = gymnasium.make(CONTINUOUS)
    env.reset(seed=1)
    base = env.unwrapped
    heights = [base.body_height()]
    for _ in range(500):  # no control: it falls over
        _, _, terminated, truncated, _ = env.step(np.float32([0.0]))
        heights.append(base.body_height())
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert heights[-1] < 0.15 <= min(heights[:-1])
    env.close()


def test_balanced_episode_is_truncated_after_500_steps():
    env = gymnasium.make(CONTINUOUS)
    obs, _ = env.reset(seed=2)
    steps = 0
    for _ in range(501):
        action = np.float32([np.clip(10.0 * obs[0] + 1.0 * obs[1], -1, 1)])  # a PD balancer
        obs, _, terminated, truncated, _ = env.step(action)
        steps += 1
        assert not terminated
        if truncated:
            break
    assert truncated and steps == 500
    env.close()


def test_rgb_array_render_shows_the_robot():
    env = gymnasium.make(CONTINUOUS, render_mode="rgb_array")
    env.reset(seed=0)
    image = env.render()
    assert image.shape == (240, 320, 3) and image.dtype == np.uint8
    assert (image.max(axis=2) < 60).sum() > 500  # dark wheels in front of the light floor
    env.close()
    env.close()  # closing twice is allowed


@pytest.mark.slow  # about 8 s to start a virtual X server and the GUI
@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs xvfb-run for a virtual display")
def test_human_render_opens_the_pybullet_gui_on_a_display():
    script = ("import gymnasium, balance_bot, pybullet\n"
              "env = gymnasium.make('BalancebotBulletEnv-v0', render_mode='human')\n"
              "env.reset(seed=0)\n"
              "assert env.unwrapped._p.getConnectionInfo()['connectionMethod'] == pybullet.GUI\n"
              "for _ in range(5):\n"
              "    env.step([0.0])\n"
              "env.close()\n"
              "print('GUI OK')\n")
    result = subprocess.run(["xvfb-run", "-a", sys.executable, "-c", script], capture_output=True,
                            text=True, timeout=120, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    assert "GUI OK" in result.stdout, result.stdout[-2000:] + result.stderr[-2000:]
