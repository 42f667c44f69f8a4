#!/usr/bin/env python3
"""Exercise 2b: a steady-state evolutionary strategy written from scratch, on CartPole.

The policy is the NumPy network of exercise 2a. A population of `popsize`
parameter vectors starts from one random vector. Every generation:

  1. every individual is evaluated anew, parents included: an episode's return is
     noisy (random start states), so a parent that was lucky once must prove
     itself again;
  2. individuals are ranked by fitness (the mean return over `--ntrials` episodes);
  3. the worse half is replaced by copies of the better half, each parameter
     perturbed by Gaussian noise of standard deviation `--sigma`.

With the default population of 2 this is a stochastic hill climber: one parent and
one mutated offspring, the better of which becomes the next parent. At the end the
best individual of the last generation is post-evaluated on 100 fresh episodes.

    python3 exercises/ex2b_steady_state.py                       hill climber, seed 1
    python3 exercises/ex2b_steady_state.py --popsize 10 --seed 2
"""
import argparse

import gymnasium as gym
import numpy as np

from ex2a_numpy_policy import make_policy, run_episode  # beside this script

POSTEVAL_SEED_OFFSET = 100000   # post-evaluation episodes never seen during evolution


def evaluate(env, policy, params, ntrials, maxsteps, rng):
    """Mean return of `params` over `ntrials` episodes with fresh random start states."""
    policy.params[:] = params
    seeds = rng.integers(0, 2**31 - 1, size=ntrials)
    return float(np.mean([run_episode(env, policy, maxsteps, int(s)) for s in seeds]))


def next_generation(population, fitness, sigma, rng):
    """Rank (best first; ties keep the lower index first) and overwrite the worse half
    with mutated copies of the better half: rank half+i <- rank i + N(0, sigma^2)."""
    half = len(population) // 2
    ranking = np.argsort(-fitness, kind="stable")
    for i in range(half):
        parent, child = ranking[i], ranking[half + i]
        population[child] = population[parent] + sigma * rng.standard_normal(population.shape[1])
    return ranking[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="CartPole-v1", help="Gymnasium id (default CartPole-v1)")
    parser.add_argument("--popsize", type=int, default=2, help="population, even (default 2: hill climber)")
    parser.add_argument("--sigma", type=float, default=0.02, help="mutation standard deviation (default 0.02)")
    parser.add_argument("--generations", type=int, default=100, help="generations (default 100)")
    parser.add_argument("--ntrials", type=int, default=3, help="episodes per evaluation (default 3)")
    parser.add_argument("--maxsteps", type=int, default=200, help="steps per episode at most (default 200)")
    parser.add_argument("--hiddens", type=int, default=5, help="hidden units (default 5)")
    parser.add_argument("--posteval", type=int, default=100,
                        help="episodes of the final post-evaluation (default 100)")
    parser.add_argument("--seed", type=int, default=1, help="seed of everything random (default 1)")
    args = parser.parse_args()
    if args.popsize < 2 or args.popsize % 2:
        parser.error(f"--popsize must be even and at least 2 (got {args.popsize})")

    env = gym.make(args.env)
    policy = make_policy(env, args.hiddens)
    rng = np.random.default_rng(args.seed)
    population = np.tile(policy.init_params(rng), (args.popsize, 1))
    print(f"{args.env}: population {args.popsize}, sigma {args.sigma:g}, {policy.nparams} parameters")

    best = 0
    for generation in range(args.generations):
        fitness = np.array([evaluate(env, policy, individual, args.ntrials, args.maxsteps, rng)
                            for individual in population])
        best = next_generation(population, fitness, args.sigma, rng)
        print(f"generation {generation} best {fitness[best]:.1f} mean {fitness.mean():.1f}", flush=True)

    # `best` kept its parameters: only the worse half was overwritten.
    policy.params[:] = population[best]
    returns = [run_episode(env, policy, args.maxsteps, args.seed + POSTEVAL_SEED_OFFSET + k)
               for k in range(args.posteval)]
    print(f"post-evaluation of the best: average return {np.mean(returns):.2f} "
          f"(std {np.std(returns):.2f}) over {args.posteval} episodes")
    env.close()


if __name__ == "__main__":
    main()
