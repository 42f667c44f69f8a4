#!/usr/bin/env python3
"""Exercise 1: what a robot senses and what it can do, in the environments we use.

For each environment: print its observation and action spaces, then take a few
random actions and print what comes back (observation, reward, whether the episode
ended). The classic-control tasks come with Gymnasium; the hopper is a PyBullet robot
with the evolution-friendly reward of `evobullet`.

    python3 exercises/ex1_spaces.py                 every environment, 5 random steps
    python3 exercises/ex1_spaces.py --steps 20 --env Pendulum-v1
"""
import argparse

import gymnasium as gym
import numpy as np

CLASSIC_CONTROL = ["CartPole-v1", "Acrobot-v1", "MountainCar-v0", "MountainCarContinuous-v0", "Pendulum-v1"]
PYBULLET = ["evorobotpy/HopperBulletEnv-v0"]


def describe_space(space):
    """A Box has a shape and bounds; a Discrete space has n actions 0..n-1."""
    if isinstance(space, gym.spaces.Discrete):
        return f"Discrete({space.n}): integer actions 0..{space.n - 1}"
    low, high = np.ravel(space.low), np.ravel(space.high)
    if np.all(low == low[0]) and np.all(high == high[0]):
        return f"Box shape {space.shape}, every value in [{low[0]:g}, {high[0]:g}]"
    return f"Box shape {space.shape}, low {low}, high {high}"


def explore(env_id, steps, seed):
    if env_id.startswith("evorobotpy/"):
        import evobullet  # noqa: F401  (registers the evorobotpy/... ids)
    env = gym.make(env_id)
    print(f"== {env_id}")
    print(f"observation space: {describe_space(env.observation_space)}")
    print(f"action space:      {describe_space(env.action_space)}")
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    print(f"reset: obs {np.asarray(obs)}")
    for step in range(steps):
        action = env.action_space.sample()
        obs, reward, terminated, truncated, _ = env.step(action)
        print(f"step {step} action {np.asarray(action)} "
              f"obs {np.asarray(obs)} reward {float(reward):.3f} "
              f"terminated {terminated} truncated {truncated}")
        if terminated or truncated:
            obs, _ = env.reset()
            print("episode over: reset")
    env.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5, help="random steps per environment (default 5)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the episodes and actions (default 1)")
    parser.add_argument("--env", action="append",
                        help="only this Gymnasium id (repeatable); default: all of them")
    parser.add_argument("--no-bullet", action="store_true", help="skip the PyBullet hopper")
    args = parser.parse_args()
    env_ids = args.env or CLASSIC_CONTROL + ([] if args.no_bullet else PYBULLET)
    np.set_printoptions(linewidth=200, precision=3, suppress=True)
    for env_id in env_ids:
        explore(env_id, args.steps, args.seed)


if __name__ == "__main__":
    main()
