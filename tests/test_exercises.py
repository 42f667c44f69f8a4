"""The exercise scripts run to completion with small budgets and print sane numbers;
their building blocks (network, selection) are checked against hand computations."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from conftest import EXERCISES, ROOT, import_exercise

ex2a = import_exercise("ex2a_numpy_policy")
ex2b = import_exercise("ex2b_steady_state")

NUMBER = r"([-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?)"


def run_exercise(name, *args, timeout=120):
    result = subprocess.run([sys.executable, os.path.join(EXERCISES, name), *map(str, args)],
                            cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout


# --- exercise 1 ------------------------------------------------------------------------

def test_ex1_prints_spaces_and_random_steps():
    out = run_exercise("ex1_spaces.py", "--steps", 2)
    for env_id in ex1_env_ids():
        assert f"== {env_id}" in out
    assert "Discrete(2): integer actions 0..1" in out               # CartPole
    assert "Box shape (1,), every value in [-2, 2]" in out          # Pendulum torque
    assert "Box shape (3,), every value in [-1, 1]" in out          # hopper motors
    rewards = [float(r) for r in re.findall(rf"reward {NUMBER}", out)]
    assert len(rewards) == 2 * len(ex1_env_ids())
    assert all(np.isfinite(rewards))
    # CartPole pays 1 per step; MountainCar and Acrobot charge 1 per step
    cartpole = out.split("== CartPole-v1")[1].split("==")[0]
    assert re.findall(rf"reward {NUMBER}", cartpole) == ["1.000", "1.000"]
    acrobot = out.split("== Acrobot-v1")[1].split("==")[0]
    assert re.findall(rf"reward {NUMBER}", acrobot) == ["-1.000", "-1.000"]


def ex1_env_ids():
    ex1_spaces = import_exercise("ex1_spaces")
    return ex1_spaces.CLASSIC_CONTROL + ex1_spaces.PYBULLET


# --- exercise 2a -----------------------------------------------------------------------

def test_ex2a_network_shapes_and_initialisation():
    policy = ex2a.NumpyPolicy(4, 5, 2)
    assert policy.nparams == 4 * 5 + 5 + 5 * 2 + 2
    params = policy.init_params(np.random.default_rng(0))
    W1, b1, W2, b2 = policy.unpack(params)
    assert W1.shape == (5, 4) and W2.shape == (2, 5)
    assert not b1.any() and not b2.any()
    reference = np.random.default_rng(0)      # same draws, in the same order
    np.testing.assert_array_equal(W1, reference.standard_normal((5, 4)) * 0.1)
    np.testing.assert_array_equal(W2, reference.standard_normal((2, 5)) * 0.1)


def test_ex2a_forward_pass_by_hand():
    policy = ex2a.NumpyPolicy(2, 1, 1)
    # W1 = [[1, -1]], b1 = [0.5], W2 = [[2]], b2 = [-1]
    policy.params[:] = [1.0, -1.0, 0.5, 2.0, -1.0]
    x = np.array([0.3, 0.1])
    h = np.tanh(0.3 - 0.1 + 0.5)
    assert policy.forward(x)[0] == pytest.approx(np.tanh(2 * h - 1))


def test_ex2a_space_sizes():
    import gymnasium as gym
    assert ex2a.space_size(gym.spaces.Discrete(3)) == 3
    assert ex2a.space_size(gym.spaces.Box(-1, 1, (2, 3))) == 6


def test_ex2a_prints_ten_returns_of_at_most_200():
    out = run_exercise("ex2a_numpy_policy.py")
    returns = [float(r) for r in re.findall(rf"episode \d+ return {NUMBER}", out)]
    assert len(returns) == 10
    assert all(1 <= r <= 200 for r in returns)     # CartPole pays 1 per step survived
    average = float(re.search(rf"average return {NUMBER}", out).group(1))
    assert average == pytest.approx(np.mean(returns), abs=0.01)
    assert "network 4->5->2, 37 parameters" in out
    assert run_exercise("ex2a_numpy_policy.py") == out            # seeded: same numbers


# --- exercise 2b -----------------------------------------------------------------------

def test_ex2b_selection_replaces_the_worse_half():
    population = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    fitness = np.array([5.0, 1.0, 9.0, 1.0])      # ranking 2, 0, 1, 3 (ties: lower index first)
    best = ex2b.next_generation(population, fitness, 0.0, np.random.default_rng(0))
    assert best == 2
    np.testing.assert_array_equal(population, [[0, 0], [2, 2], [2, 2], [0, 0]])


def test_ex2b_mutation_is_gaussian_around_the_parent():
    population = np.zeros((2, 20000))
    ex2b.next_generation(population, np.array([1.0, 0.0]), 0.02, np.random.default_rng(3))
    assert not population[0].any()                # the parent is untouched
    assert population[1].std() == pytest.approx(0.02, rel=0.03)
    assert abs(population[1].mean()) < 0.001


def test_ex2b_hill_climber_runs_and_post_evaluates():
    out = run_exercise("ex2b_steady_state.py", "--generations", 3, "--posteval", 5, "--seed", 4)
    lines = re.findall(rf"generation (\d+) best {NUMBER} mean {NUMBER}", out)
    assert [int(g) for g, _, _ in lines] == [0, 1, 2]
    for _, best, mean in lines:
        assert 1 <= float(mean) <= float(best) <= 200
    post = re.search(rf"average return {NUMBER} \(std {NUMBER}\) over 5 episodes", out)
    assert post and 1 <= float(post.group(1)) <= 200
    assert "population 2, sigma 0.02" in out


def test_ex2b_larger_population_and_bad_population():
    out = run_exercise("ex2b_steady_state.py", "--popsize", 4, "--generations", 1, "--posteval", 2,
                       "--ntrials", 1)
    assert "population 4" in out and "over 2 episodes" in out
    bad = subprocess.run([sys.executable, os.path.join(EXERCISES, "ex2b_steady_state.py"), "--popsize", "3"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "--popsize must be even" in bad.stderr


# --- exercise 4 ------------------------------------------------------------------------

def test_ex4_prints_reward_terms_that_add_up():
    out = run_exercise("ex4_compare_rewards.py", "--steps", 4)
    stock = re.findall(rf"stock {NUMBER} = alive {NUMBER} progress {NUMBER} electricity {NUMBER} "
                       rf"joints_at_limit {NUMBER} feet_collision {NUMBER}", out)
    evo = re.findall(rf"evo   {NUMBER} = progress {NUMBER}", out)
    assert 1 <= len(stock) == len(evo) <= 4
    for total, *terms in stock:
        assert float(total) == pytest.approx(sum(map(float, terms)), abs=0.003)   # 3-decimal rounding
    for total, progress in evo:
        assert total == progress                   # the evolution-friendly hopper: progress only
    assert "total reward: stock" in out
