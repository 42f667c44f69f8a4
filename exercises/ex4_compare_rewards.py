#!/usr/bin/env python3
"""Exercise 4: the stock reward of a PyBullet locomotor against the evolution-friendly one.

Both hoppers are made in the same process: `HopperBulletEnv-v0` is the stock task of
pybullet-envs-gymnasium (designed for reinforcement learning), and
`evorobotpy/HopperBulletEnv-v0` (registered by `import evobullet`) keeps the same
robot, observation and physics but rewards progress only. The same random actions
drive both, and every step prints the terms that add up to each reward.

    python3 exercises/ex4_compare_rewards.py                   20 random steps
    python3 exercises/ex4_compare_rewards.py --steps 100 --robot Walker2D
"""
import argparse

import gymnasium as gym
import numpy as np

import evobullet  # noqa: F401  (registers the evorobotpy/... ids next to the stock ones)

STOCK_TERMS = ["alive", "progress", "electricity", "joints_at_limit", "feet_collision"]
ROBOTS = ["Hopper", "Walker2D", "HalfCheetah", "Ant", "Humanoid"]


def stock_terms(env):
    """The stock env keeps the last step's terms in `rewards`, in the order of STOCK_TERMS."""
    return dict(zip(STOCK_TERMS, env.unwrapped.rewards, strict=True))


def format_terms(terms):
    return " ".join(f"{name} {value:+.3f}" for name, value in terms.items())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="Hopper", choices=ROBOTS, help="locomotor (default Hopper)")
    parser.add_argument("--steps", type=int, default=20, help="random steps (default 20)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the start state and actions (default 1)")
    args = parser.parse_args()

    stock_id = f"{args.robot}BulletEnv-v0"
    evo_id = f"evorobotpy/{stock_id}"
    stock, evo = gym.make(stock_id), gym.make(evo_id)
    print(f"stock: {stock_id}   evolution-friendly: {evo_id}")
    print(f"evolution-friendly rule: {evo.unwrapped.reward_summary}")
    stock.reset(seed=args.seed)
    evo.reset(seed=args.seed)
    rng = np.random.default_rng(args.seed)
    totals = {"stock": 0.0, "evo": 0.0}
    for step in range(args.steps):
        action = rng.uniform(-1.0, 1.0, size=stock.action_space.shape).astype(np.float32)
        _, r_stock, end_stock, _, _ = stock.step(action)
        _, r_evo, end_evo, _, info = evo.step(action)
        totals["stock"] += r_stock
        totals["evo"] += r_evo
        print(f"step {step:3d} stock {r_stock:+.3f} = {format_terms(stock_terms(stock))}")
        print(f"         evo   {r_evo:+.3f} = {format_terms(info['reward_terms'])}")
        if end_stock or end_evo:
            print(f"episode over: stock terminated {end_stock}, evolution-friendly terminated {end_evo}")
            break
    print(f"total reward: stock {totals['stock']:.3f}, evolution-friendly {totals['evo']:.3f}")
    stock.close()
    evo.close()


if __name__ == "__main__":
    main()
