"""ErPredprey for RL and multi-agent libraries: ErPredprey-v0 (Gymnasium, one side against a
fixed opponent network) and ergym.multiagent.ErPredpreyParallelEnv (PettingZoo, both sides).

Checked with the libraries' own checkers (warnings are errors), against the task's
rules worked out by hand (where a straight run meets the other robot), and against
co-evolution itself: a pair of the shipped co-evolved robots played through the
environment scores what es.py's coevo2 matches give."""
import os
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import ergym  # noqa: F401  (registers the ids)
from conftest import ROOT
from ergym.predprey import OPPONENT_NETWORK, ErPredpreyEnv, Opponent, robot_observation_space
from test_ergym import fake_display  # noqa: F401  (fixture)

POPULATION = os.path.join(ROOT, "xpredprey", "S1G30.npy")      # 10 predators, then 10 prey
SMALL_INI = os.path.join(ROOT, "xpredprey", "ErPredprey-small.ini")


def strict(function, *args, **kwargs):
    """Run a checker with every warning an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return function(*args, **kwargs)


# --- Gymnasium: ErPredprey-v0 -------------------------------------------------------------

@pytest.mark.parametrize("side", ["predator", "prey"])
@pytest.mark.parametrize("opponent", [None, POPULATION])
@pytest.mark.parametrize("render_mode", [None, "rgb_array", "human"])
def test_gymnasium_checker_passes_without_warnings(side, opponent, render_mode, fake_display):  # noqa: F811
    env = gym.make("ErPredprey-v0", side=side, opponent=opponent, render_mode=render_mode).unwrapped
    strict(check_env, env)
    env.close()


def test_a_straight_run_catches_at_the_step_worked_out_by_hand():
    # 1000 mm apart centre to centre, radii 85: a gap of 830 mm; the predator covers 400 mm/s
    # x 0.1 s = 40 mm a step, so the move of step 21 (to 1840 mm) would overlap: caught at 21
    env = gym.make("ErPredprey-v0").unwrapped                   # the prey stands still
    env.reset(seed=1)
    rewards = []
    for _ in range(40):
        obs, reward, terminated, truncated, _ = env.step(np.ones(2, np.float32))
        rewards.append(reward)
        if terminated:
            break
    assert len(rewards) == 21 and terminated and not truncated
    assert rewards[-1] == pytest.approx(1 - 21 / 1000) and sum(rewards[:-1]) == 0
    assert env.poses()[0] == pytest.approx((1800.0, 1500.0, 0.0))
    assert obs[22] == pytest.approx(21 / 1000)                  # the time input
    with pytest.raises(gym.error.ResetNeeded, match="episode is over"):
        env.step(np.zeros(2, np.float32))
    # the prey at 50 mm a step runs into a still predator at step 17 (16 x 50 = 800 < 830)
    env = gym.make("ErPredprey-v0", side="prey", maxsteps=200).unwrapped
    env.reset(seed=1)
    total, steps, terminated = 0.0, 0, False
    while not terminated:
        _, reward, terminated, truncated, _ = env.step(np.ones(2, np.float32))
        total, steps = total + reward, steps + 1
        assert reward == 1 / 200
    assert steps == 17 and total == pytest.approx(17 / 200)     # 1 minus the predator's 1 - 17/200


def test_a_prey_never_caught_scores_one_and_is_truncated_at_maxsteps():
    env = gym.make("ErPredprey-v0", side="prey", maxsteps=50).unwrapped
    obs, _ = env.reset(seed=3)
    total = 0.0
    for step in range(1, 51):
        obs, reward, terminated, truncated, _ = env.step(np.array([-1.0, -1.0], np.float32))   # backwards
        total += reward
        assert not terminated and truncated == (step == 50)
    assert total == pytest.approx(1.0) and obs[22] == pytest.approx(1.0)


def play_through_the_environment(side, predator, prey):
    """The return of `side` over one episode of the co-evolved `predator` against `prey`, the
    learner's actions coming from its own network fed with the environment's observations."""
    robot = 0 if side == "predator" else 1
    population = np.load(POPULATION)
    opponent_row = prey if side == "predator" else predator
    env = gym.make("ErPredprey-v0", side=side, opponent=population, opponent_index=opponent_row,
                   network=SMALL_INI).unwrapped
    learner = Opponent(population, robot, predator if side == "predator" else prey, network=SMALL_INI)
    obs, _ = env.reset(seed=5)
    learner.reset(5)
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(learner.act(obs).copy())
        total += reward
        done = terminated or truncated
    return total


def test_coevolved_robots_score_in_the_environment_what_coevolution_gives_them():
    from evorobotpy import config
    from evorobotpy.coevo2_replay import Arena
    arena = Arena(config.load(SMALL_INI), 1, workers=1)        # the matches of es.py -t p-30-...
    population = np.load(POPULATION)
    size = len(population) // 2
    for predator, prey in ((0, 0), (9, 0), (3, 7)):
        coevolved = arena.play_one(population[predator], population[size + prey])
        assert play_through_the_environment("predator", predator, prey) == pytest.approx(coevolved, abs=1e-12)
        assert play_through_the_environment("prey", predator, prey) == pytest.approx(1 - coevolved, abs=1e-9)
    arena.close()


def test_the_default_opponent_network_is_that_of_the_experiment():
    import configparser
    parser = configparser.ConfigParser()
    parser.read(os.path.join(ROOT, "xpredprey", "ErPredprey.ini"))
    policy = {k: int(v) for k, v in parser["POLICY"].items() if k != "maxsteps"}
    assert policy == OPPONENT_NETWORK
    genotype = np.load(POPULATION)
    assert Opponent(genotype, 1, 0).policy.nparams == genotype.shape[1]


def test_observations_stay_in_the_space_wherever_the_robots_are():
    space = robot_observation_space()
    env = ErPredpreyEnv(maxsteps=100)
    env.reset(seed=0)
    rng = np.random.default_rng(7)
    seen = []
    for _ in range(400):
        poses = rng.uniform([90, 90, -7], [2910, 2910, 7], size=(2, 3))
        if np.hypot(*(poses[0, :2] - poses[1, :2])) < 171:
            continue
        for robot in (0, 1):
            env.task.set_pose(robot, *poses[robot])
        seen += [env.observation(0), env.observation(1)]
    for corner in ((86, 86, np.pi / 4), (2914, 2914, -3 * np.pi / 4), (86, 2914, 0.0)):   # against the walls
        env.task.set_pose(0, *corner)
        env.task.set_pose(1, 1500, 1500, 0.0)
        seen.append(env.observation(0))
    seen = np.array(seen)
    assert all(space.contains(obs) for obs in seen)
    ground = seen[:, 17:21]
    assert ground.min() < 0.2 and ground.max() > 0.8        # the bounds are not loose by much
    assert np.all(seen[:, 23] == 1.0)


def test_bad_arguments_are_clear_errors(tmp_path):
    with pytest.raises(ValueError, match="side must be one of predator, prey"):
        gym.make("ErPredprey-v0", side="wolf")
    with pytest.raises(FileNotFoundError, match="missing.npy does not exist"):
        gym.make("ErPredprey-v0", opponent=str(tmp_path / "missing.npy"))
    width = np.load(POPULATION).shape[1]                         # 4977: a 24-25-2 LSTM
    with pytest.raises(ValueError, match=f"expected {width} parameters"):
        gym.make("ErPredprey-v0", opponent=np.zeros(12))
    with pytest.raises(ValueError, match=r"opponent_index must be in \[0, 10\)"):
        gym.make("ErPredprey-v0", opponent=POPULATION, opponent_index=10)
    with pytest.raises(ValueError, match="not all finite"):
        gym.make("ErPredprey-v0", opponent=np.full(width, np.nan))
    with pytest.raises(ValueError, match="maxsteps must be a positive integer"):
        gym.make("ErPredprey-v0", maxsteps=0)
    with pytest.raises(TypeError, match="unknown option 'ir_noise'"):
        gym.make("ErPredprey-v0", ir_noise=0.1)
    env = gym.make("ErPredprey-v0").unwrapped
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros(2))
    env.reset()
    with pytest.raises(ValueError, match="expected an action of 2 values"):
        env.step(np.zeros(4))


def test_the_frame_names_both_robots(fake_display):  # noqa: F811
    env = gym.make("ErPredprey-v0", side="prey", opponent=POPULATION, render_mode="rgb_array")
    env.reset(seed=1)
    env.step(env.action_space.sample())
    frame = env.render()
    canvas = env.unwrapped._canvas
    assert frame.shape == (510, 610, 3)
    assert [name for name, _ in canvas.labels] == ["predator", "prey"]
    assert [[name for name, *_ in row.groups] for row in canvas.rows] == [["predator", "prey"]] * 2
    assert env.unwrapped._caption() == "ErPredprey-v0: prey against a fixed predator"


# --- PettingZoo: ErPredpreyParallelEnv ------------------------------------------------------

@pytest.fixture
def parallel_env():
    pytest.importorskip("pettingzoo", reason="the pettingzoo extra is not installed")
    from ergym.multiagent import ErPredpreyParallelEnv
    return ErPredpreyParallelEnv


def test_pettingzoo_checkers_pass_without_warnings(parallel_env):
    from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test
    from pettingzoo.test.state_test import test_parallel_env as check_state
    from pettingzoo.utils.conversions import parallel_to_aec
    strict(parallel_api_test, parallel_env(), num_cycles=1000)
    strict(parallel_seed_test, lambda: parallel_env(maxsteps=300), num_cycles=300)
    strict(check_state, parallel_env())
    strict(api_test, parallel_to_aec(parallel_env(maxsteps=200)), num_cycles=200)


def test_parallel_agents_meet_as_worked_out_by_hand_and_their_returns_add_up_to_one(parallel_env):
    env = parallel_env(maxsteps=500)
    observations, infos = env.reset(seed=2)
    assert env.agents == ["predator_0", "prey_0"] and set(observations) == set(infos) == set(env.agents)
    returns = {agent: 0.0 for agent in env.agents}
    steps = 0
    while env.agents:
        # both drive at full speed towards each other: a gap of 830 mm closed by 90 mm a
        # step, so the moves of step 10 (predator to 1400, then the prey to 1500) meet
        actions = {agent: np.ones(2, np.float32) for agent in env.agents}
        observations, rewards, terminations, truncations, _ = env.step(actions)
        steps += 1
        for agent, reward in rewards.items():
            returns[agent] += reward
    assert steps == 10 and all(terminations.values()) and not any(truncations.values())
    assert returns["predator_0"] == pytest.approx(1 - 10 / 500)
    assert returns["prey_0"] == pytest.approx(10 / 500)
    assert sum(returns.values()) == pytest.approx(1.0)
    assert np.array_equal(env.state(), np.concatenate([observations["predator_0"], observations["prey_0"]]))


def test_parallel_env_is_the_gymnasium_env_with_both_sides_given(parallel_env):
    population = np.load(POPULATION)
    predator = Opponent(population, 0, 2, network=SMALL_INI)
    prey = Opponent(population, 1, 4, network=SMALL_INI)
    env = parallel_env(maxsteps=1000)
    observations, _ = env.reset(seed=0)
    predator.reset(0)
    prey.reset(0)
    total = 0.0
    while env.agents:
        actions = {"predator_0": predator.act(observations["predator_0"]).copy(),
                   "prey_0": prey.act(observations["prey_0"]).copy()}
        observations, rewards, *_ = env.step(actions)
        total += rewards["predator_0"]
    assert total == pytest.approx(play_through_the_environment("predator", 2, 4), abs=1e-12)
    with pytest.raises(RuntimeError, match="no live agents"):
        env.step({"predator_0": np.zeros(2), "prey_0": np.zeros(2)})
    env.reset()
    with pytest.raises(KeyError, match="no action for prey_0"):
        env.step({"predator_0": np.zeros(2)})


def test_parallel_frames_show_both_robots(parallel_env):
    env = parallel_env(render_mode="rgb_array")
    env.reset(seed=1)
    env.step({agent: env.action_space(agent).sample() for agent in env.agents})
    frame = env.render()
    assert frame.shape == (510, 610, 3) and frame.dtype == np.uint8
    assert [name for name, _ in env._task._canvas.labels] == ["predator", "prey"]
    env.close()
