"""ergym: the Er tasks as Gymnasium environments (ErDpole-v0, ErDiscrim-v0).

Checked against Gymnasium's own checker (warnings are errors) and against the tasks'
definitions: observation scaling, termination, time limits, seeding, the copies
returned, and where things appear in the rendered frames."""
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import ergym
from ergym._renderworld import load_renderworld
from ergym.envs import ErDiscrimEnv, ErDpoleEnv

IDS = ("ErDpole-v0", "ErDiscrim-v0")


class FakeWindow:
    """Stands in for renderWorld.Window on machines without a display."""
    instances = []

    def __init__(self, *args, **kwargs):
        self.frames, self.closed = [], False
        FakeWindow.instances.append(self)

    def show(self, frame):
        self.frames.append(frame.copy())

    def close(self):
        self.closed = True


@pytest.fixture
def fake_display(monkeypatch):
    renderworld = load_renderworld()
    monkeypatch.setattr(renderworld, "display_available", lambda: True)
    monkeypatch.setattr(renderworld, "Window", FakeWindow)
    FakeWindow.instances = []
    # human mode paces frames at render_fps; no need to wait in the tests
    monkeypatch.setattr("ergym.envs.time.sleep", lambda seconds: None)
    return FakeWindow


def pixel(frame, x, y):
    """The colour at canvas point (x, y) (pixels, y up)."""
    return tuple(frame[frame.shape[0] - 1 - int(y), int(x)])


def drawn_near(frame, x, y, colour):
    """Whether `colour` is within a pixel of canvas point (x, y) (thin lines)."""
    return any(pixel(frame, x + dx, y + dy) == colour for dx in (-1, 0, 1) for dy in (-1, 0, 1))


# --- registration and the checker ----------------------------------------------------------

def test_ids_are_registered_with_their_time_limits():
    assert gym.spec("ErDpole-v0").max_episode_steps == 1000
    assert gym.spec("ErDiscrim-v0").max_episode_steps == 500
    assert gym.spec("ErDpole-v0").entry_point == "ergym.envs:ErDpoleEnv"
    env = gym.make("ErDiscrim-v0")
    assert isinstance(env, gym.wrappers.TimeLimit) and isinstance(env.unwrapped, ErDiscrimEnv)
    import importlib
    importlib.reload(ergym)           # registering again is harmless
    assert gym.spec("ErDiscrim-v0").max_episode_steps == 500


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("render_mode", [None, "rgb_array", "human"])
def test_gymnasium_checker_passes_without_warnings(env_id, render_mode, fake_display):
    env = gym.make(env_id, render_mode=render_mode).unwrapped
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env)          # also makes the environment in every declared render mode
    env.close()


def test_spaces_are_the_tasks_bounds():
    dpole, discrim = ErDpoleEnv(), ErDiscrimEnv()
    assert dpole.action_space == gym.spaces.Box(-1, 1, (1,), np.float32)
    assert discrim.action_space == gym.spaces.Box(-1, 1, (2,), np.float32)
    # unclipped noise of std 0.03 from a generator that never exceeds 12.02 std
    assert discrim.observation_space == gym.spaces.Box(np.float32(-0.3606), np.float32(1.3606), (8,), np.float32)
    clipped = ErDiscrimEnv(clip_observations=True, ir_rows="header")
    assert clipped.observation_space == gym.spaces.Box(0, 1, (8,), np.float32)
    assert clipped.task.ir_rows == "header"
    with pytest.raises(TypeError, match="unknown option 'noise'"):
        ErDiscrimEnv(noise=0.1)
    # twice the failure limits: x 2.4 m of 4.8, angles 0.628329 rad of 0.52
    np.testing.assert_allclose(dpole.observation_space.high, [1.0, 2 * 0.628329 / 0.52, 2 * 0.628329 / 0.52],
                               rtol=1e-6)
    np.testing.assert_array_equal(dpole.observation_space.low, -dpole.observation_space.high)
    assert dpole.observation_space.dtype == np.float32


# --- ErDpole ----------------------------------------------------------------------------

def test_dpole_observation_is_the_scaled_state_and_a_copy():
    env = ErDpoleEnv()
    obs, info = env.reset(seed=5)
    assert info == {} and obs.dtype == np.float32
    state = env.get_state()
    np.testing.assert_array_equal(obs, np.float32(state[[0, 2, 4]] / [4.8, 0.52, 0.52]))
    ranges = np.array([1.944, 1.215, 0.10472, 0.135088, 0.10472, 0.135088])
    assert np.all(np.abs(state) < ranges)
    kept = obs.copy()
    obs2, reward, terminated, truncated, info = env.step(np.array([0.5], np.float32))
    np.testing.assert_array_equal(obs, kept)          # the first observation was not overwritten
    assert (reward, terminated, truncated, info) == (1.0, False, False, {})
    np.testing.assert_array_equal(obs2, np.float32(env.get_state()[[0, 2, 4]] / [4.8, 0.52, 0.52]))


def test_dpole_fails_when_the_cart_leaves_the_track():
    env = ErDpoleEnv()
    env.reset(seed=0)
    env.task.set_state([2.39, 3.0, 0.0, 0.0, 0.0, 0.0])   # 3 m/s: leaves |x| <= 2.4 in one step
    obs, reward, terminated, truncated, _ = env.step([1.0])
    assert (reward, terminated, truncated) == (0.0, True, False)
    assert obs[0] > 2.4 / 4.8 and obs in env.observation_space


def test_dpole_failing_observations_stay_in_the_space():
    """Bang-bang and random forces from many starts: every observation, failing ones
    included, lies inside the declared bounds."""
    env = ErDpoleEnv()
    rng = np.random.default_rng(0)
    for seed in range(30):
        obs, _ = env.reset(seed=seed)
        policy = seed % 3
        for _ in range(1000):
            action = [1.0] if policy == 0 else [-1.0] if policy == 1 else rng.uniform(-1, 1, 1)
            obs, _, terminated, _, _ = env.step(np.asarray(action, np.float32))
            assert obs in env.observation_space
            if terminated:
                break
        assert terminated


def test_dpole_is_truncated_at_1000_steps():
    env = gym.make("ErDpole-v0")
    env.reset(seed=0)
    env.unwrapped.task.set_state(np.zeros(6))    # upright and still: stays up with no force
    for step in range(1, 1001):
        _, reward, terminated, truncated, _ = env.step(np.zeros(1, np.float32))
        assert reward == 1.0 and not terminated
        assert truncated == (step == 1000)


def test_seeding_is_reproducible():
    for env_id in IDS:
        env = gym.make(env_id)
        runs = []
        for _ in range(2):
            obs = [env.reset(seed=42)[0]]
            env.action_space.seed(1)
            for _ in range(20):
                obs.append(env.step(env.action_space.sample())[0])
            obs.append(env.reset()[0])       # unseeded reset continues the task's generator
            runs.append(np.array(obs))
        np.testing.assert_array_equal(runs[0], runs[1])
        assert not np.array_equal(env.reset(seed=43)[0], runs[0][0])


def test_bad_use_raises_clear_errors():
    env = ErDpoleEnv()
    with pytest.raises(gym.error.ResetNeeded, match="reset"):
        env.step([0.0])
    env.reset(seed=0)
    with pytest.raises(ValueError, match="1 value"):
        env.step([0.0, 1.0])
    with pytest.raises(ValueError, match="render_mode"):
        ErDiscrimEnv(render_mode="ansi")


# --- ErDiscrim -----------------------------------------------------------------------------

def test_discrim_start_state_and_reward_follow_the_distance():
    env = ErDiscrimEnv()
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        assert obs in env.observation_space
        x, y, theta = env.robot_pose()
        cx, cy, radius = env.cylinder()
        assert 150 <= x <= 250 and 270 <= y <= 370 and 0 <= theta < 2 * np.pi
        assert 100 <= cx <= 300 and 100 <= cy <= 200 and radius == 12.5
        for _ in range(30):
            obs, reward, terminated, _, _ = env.step(env.action_space.sample())
            assert obs in env.observation_space
            if terminated:
                assert reward == 0.0
                break
            assert reward == float(env.distance_to_cylinder() < 100.0)


def test_discrim_robot_placed_near_the_cylinder_is_rewarded():
    env = ErDiscrimEnv()
    env.reset(seed=0)
    env.task.set_cylinder(200.0, 150.0)
    env.task.set_pose(200.0, 240.0, 0.0)            # 90 mm from the centre
    assert env.step(np.zeros(2, np.float32))[1] == 1.0
    env.task.set_pose(200.0, 260.0, 0.0)            # 110 mm
    assert env.step(np.zeros(2, np.float32))[1] == 0.0


def test_discrim_collision_terminates_and_standing_still_is_truncated():
    env = gym.make("ErDiscrim-v0")
    env.reset(seed=3)
    for step in range(1, 501):                      # both wheels stopped: never collides
        _, _, terminated, truncated, _ = env.step(np.zeros(2, np.float32))
        assert not terminated and truncated == (step == 500)
    env.reset(seed=3)
    env.unwrapped.task.set_pose(200.0, 360.0, np.pi / 2)   # facing the top wall, 12.5 mm away
    _, reward, terminated, _, _ = env.step(np.ones(2, np.float32))
    assert terminated and reward == 0.0
    assert env.unwrapped.robot_pose()[:2] == (200.0, 360.0)    # the move was undone


def test_discrim_sensors_see_a_wall_ahead():
    env = ErDiscrimEnv()
    env.reset(seed=0)
    env.task.set_cylinder(100.0, 100.0)
    env.task.set_pose(200.0, 400.0 - 27.5 - 10.0, np.pi / 2)    # 10 mm gap to the top wall
    obs, *_ = env.step(np.zeros(2, np.float32))
    assert obs[2] > 0.9 and obs[3] > 0.9                   # the front pair (-8.4 and 15.8 degrees)
    assert obs[6] < 0.2 and obs[7] < 0.2                   # the back pair sees nothing


# --- rendering -------------------------------------------------------------------------------

def test_rgb_array_frames_show_the_tasks():
    env = ErDiscrimEnv(render_mode="rgb_array")
    env.reset(seed=1)
    frame = env.render()
    assert frame.shape == (510, 610, 3) and frame.dtype == np.uint8
    view = env._canvas.view                                        # records (mm) -> frame
    cx, cy, _ = env.cylinder()
    x, y, theta = env.robot_pose()
    assert pixel(frame, *view.point(cx, cy)) != (255, 255, 255)    # the cylinder's disk
    c, s = np.cos(theta), np.sin(theta)
    assert pixel(frame, *view.point(x - 13 * c, y - 13 * s)) == (255, 255, 255)  # inside, behind
    assert drawn_near(frame, *view.point(x + 13 * c, y + 13 * s), (255, 0, 0))   # heading line
    assert drawn_near(frame, *view.point(x - 27.5 * c, y - 27.5 * s), (255, 0, 0))  # the ring

    dpole = ErDpoleEnv(render_mode="rgb_array")
    dpole.reset(seed=0)
    dpole.task.set_state([1.0, 0, 0, 0, 0, 0])
    frame = dpole.render()
    view = dpole._canvas.view
    cart = pixel(frame, *view.point(200 + 50 * 1.0, 108))          # 50 px/m, track at 100 px
    assert cart == (51, 76, 204)                                   # the cart's blue
    assert pixel(frame, *view.point(200, 108)) == (255, 255, 255)
    assert dpole._canvas.scale_bar is not None                     # in metres


def test_render_without_mode_warns_and_returns_none():
    env = ErDpoleEnv()
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.render() is None


def test_human_mode_shows_every_step_in_a_window(fake_display):
    env = gym.make("ErDiscrim-v0", render_mode="human")
    env.reset(seed=0)
    for _ in range(3):
        env.step(env.action_space.sample())
    window, = fake_display.instances
    assert len(window.frames) == 4 and window.frames[0].shape == (510, 610, 3)
    env.close()
    assert window.closed
    env.close()                                   # closing twice is allowed


def test_human_mode_without_a_display_says_so(monkeypatch):
    monkeypatch.setattr(load_renderworld(), "display_available", lambda: False)
    with pytest.raises(RuntimeError, match="needs a display"):
        ErDpoleEnv(render_mode="human")


def test_renderworld_is_loaded_once():
    import sys
    assert load_renderworld() is load_renderworld() is sys.modules["evorobotpy.renderworld"]
