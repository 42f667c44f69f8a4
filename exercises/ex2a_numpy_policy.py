#!/usr/bin/env python3
"""Exercise 2a: a neural-network policy written with NumPy alone, run on CartPole.

The network has one hidden layer of tanh units and tanh outputs:

    h = tanh(W1 x + b1)        y = tanh(W2 h + b2)

Its sizes come from the environment's spaces (a Box gives its shape, a Discrete
space its number of actions). Weights are drawn from N(0, 1) * 0.1 and biases start
at zero. With a discrete action space the action is the index of the largest output.

    python3 exercises/ex2a_numpy_policy.py                  10 episodes of <= 200 steps
    python3 exercises/ex2a_numpy_policy.py --seed 3 --hiddens 10
"""
import argparse

import gymnasium as gym
import numpy as np
from gymnasium import spaces

WEIGHT_SCALE = 0.1


def space_size(space):
    """Number of network inputs or outputs needed for a Gymnasium space."""
    if isinstance(space, spaces.Discrete):
        return int(space.n)
    return int(np.prod(space.shape))


class NumpyPolicy:
    """Two layers of tanh units; all parameters in one flat vector, so an evolutionary
    algorithm can treat the policy as a point in R^n."""

    def __init__(self, ninputs, nhiddens, noutputs):
        self.shapes = [(nhiddens, ninputs), (nhiddens,), (noutputs, nhiddens), (noutputs,)]
        self.nparams = sum(int(np.prod(s)) for s in self.shapes)
        self.params = np.zeros(self.nparams)

    def init_params(self, rng):
        """Weights N(0, 1) * 0.1, biases 0."""
        w1_shape, b1_shape, w2_shape, b2_shape = self.shapes
        return np.concatenate([(rng.standard_normal(w1_shape) * WEIGHT_SCALE).ravel(), np.zeros(b1_shape),
                               (rng.standard_normal(w2_shape) * WEIGHT_SCALE).ravel(), np.zeros(b2_shape)])

    def unpack(self, params):
        """Views W1, b1, W2, b2 into a flat parameter vector."""
        pieces, start = [], 0
        for shape in self.shapes:
            size = int(np.prod(shape))
            pieces.append(params[start:start + size].reshape(shape))
            start += size
        return pieces

    def forward(self, x):
        W1, b1, W2, b2 = self.unpack(self.params)
        h = np.tanh(W1 @ x + b1)
        return np.tanh(W2 @ h + b2)


def make_policy(env, nhiddens):
    return NumpyPolicy(space_size(env.observation_space), nhiddens, space_size(env.action_space))


def run_episode(env, policy, maxsteps, seed):
    """Return of one episode of at most `maxsteps` steps (environment seeded by `seed`)."""
    discrete = isinstance(env.action_space, spaces.Discrete)
    obs, _ = env.reset(seed=seed)
    total = 0.0
    for _ in range(maxsteps):
        output = policy.forward(np.asarray(obs, dtype=np.float64).ravel())
        action = int(np.argmax(output)) if discrete else output
        obs, reward, terminated, truncated, _ = env.step(action)
        total += float(reward)
        if terminated or truncated:
            break
    return total


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="CartPole-v1", help="Gymnasium id (default CartPole-v1)")
    parser.add_argument("--episodes", type=int, default=10, help="episodes to run (default 10)")
    parser.add_argument("--maxsteps", type=int, default=200, help="steps per episode at most (default 200)")
    parser.add_argument("--hiddens", type=int, default=5, help="hidden units (default 5)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the weights and the episodes (default 1)")
    args = parser.parse_args()

    env = gym.make(args.env)
    policy = make_policy(env, args.hiddens)
    rng = np.random.default_rng(args.seed)
    policy.params[:] = policy.init_params(rng)
    print(f"{args.env}: observation {env.observation_space}, action {env.action_space}")
    print(f"network {space_size(env.observation_space)}->{args.hiddens}->{space_size(env.action_space)}, "
          f"{policy.nparams} parameters")
    returns = []
    for episode in range(args.episodes):
        returns.append(run_episode(env, policy, args.maxsteps, seed=args.seed * 1000 + episode))
        print(f"episode {episode} return {returns[-1]:.1f}")
    print(f"average return {np.mean(returns):.2f} over {args.episodes} episodes")
    env.close()


if __name__ == "__main__":
    main()
