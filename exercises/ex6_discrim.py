#!/usr/bin/env python3
"""Exercise 6: evolve a Khepera that finds a cylinder (ErDiscrim), then check where it ends.

The robot sees only 8 noisy infrared sensors; walls and the small cylinder both light
them up. It earns 1 for every step within 100 mm of the cylinder (centre to centre),
so a good robot must tell the cylinder from the walls, go there and stay.

The script writes an experiment file (xdiscrim/ErDiscrim.ini with the budget and network
given here, and a step size and perturbation of 0.05 for a short run) into --outdir,
runs bin/es.py on it, and replays the best post-evaluated robot (bestgS<seed>.npy) on
the test episodes, printing where each one ends: the distance from the robot to the
cylinder at the last step, and whether the robot is near it (< 100 mm, i.e. rewarded at
the last step).

    python3 exercises/ex6_discrim.py                          evolve 10 million steps, seed 1
    python3 exercises/ex6_discrim.py --hiddens 3              a smaller network
    python3 exercises/ex6_discrim.py --test-noise 0.1         test with noisier sensors
    python3 exercises/ex6_discrim.py --genotype OUT/bestgS1.npy --test-noise 0.1
                                                              only test a robot evolved before
"""
import argparse
import configparser
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
BASE_INI = os.path.join(ROOT, "xdiscrim", "ErDiscrim.ini")
NEAR_MM = 100.0        # the task's reward distance: 27.5 + 12.5 + 60 mm between centres
# A short run needs larger steps than the shipped file's 0.01 and 0.02 (tuned for 350
# million steps) to get anywhere within a few million.
SHORT_RUN_SETTINGS = {("ADAPT", "stepsize"): 0.05, ("ADAPT", "noiseStdDev"): 0.05}


def write_experiment(path, budget, hiddens=None, architecture=None, overrides=SHORT_RUN_SETTINGS):
    """xdiscrim/ErDiscrim.ini with maxmsteps = budget (millions of steps) and the given
    network, written to `path`. `overrides`: {(section, option): value} for anything else
    (by default the larger step size and perturbations of a short run)."""
    parser = configparser.ConfigParser(interpolation=None)
    parser.optionxform = str
    parser.read(BASE_INI)
    parser["ADAPT"]["maxmsteps"] = str(budget)
    if hiddens is not None:
        parser["POLICY"]["nhiddens"] = str(hiddens)
    if architecture is not None:
        parser["POLICY"]["architecture"] = str(architecture)
    for (section, option), value in (overrides or {}).items():
        parser[section][option] = str(value)
    with open(path, "w") as f:
        parser.write(f)
    return path


def evolve(ini, seed, outdir, workers=1):
    """Runs es.py on `ini` with `seed` in `outdir`; returns the path of bestgS<seed>.npy."""
    result = subprocess.run([sys.executable, os.path.join(BIN, "es.py"), "-f", os.path.abspath(ini),
                             "-s", str(seed), "-w", str(workers), "-d", outdir],
                            cwd=outdir, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"es.py failed:\n{result.stdout[-2000:]}{result.stderr[-2000:]}")
    return os.path.join(outdir, f"bestgS{seed}.npy")


def make_discrim_policy(ini, genotype=None, seed=1):
    """The ErPolicy of `ini` with the genotype file loaded (or random weights from `seed`)."""
    from evorobotpy import config, problems, replay
    policy = problems.make_policy(config.load(ini))
    if genotype is not None:
        policy.load_genotype(replay.load_genotype_file(genotype), source=genotype)
    else:
        policy.reset(seed)
    return policy


def test_episodes(policy, seed, ntrials=None, test_noise=0.0):
    """Runs the test episodes of es.py -t (seed + 100000, nttrials of them) step by step and
    returns one (return, steps, final distance in mm) per episode.

    test_noise adds N(0, test_noise^2) to every infrared reading on top of the task's own
    0.03 (unclipped, as the task's own noise), to see how the robot copes with worse
    sensors. With 0 the episodes are exactly those of `es.py -t bestgS<seed>.npy`."""
    from evorobotpy import seeding
    ntrials = ntrials or (policy.nttrials if policy.nttrials > 0 else policy.ntrials)
    episode_seed = seed + seeding.POSTEVAL_OFFSET
    policy.seed_episodes(episode_seed)
    noise = np.random.default_rng(episode_seed)
    env, results = policy.env, []
    for _ in range(ntrials):
        env.reset()
        policy.net.resetNet()
        total, steps = 0.0, 0
        while steps < policy.maxsteps:
            if test_noise > 0:
                policy.ob[:] = policy.ob + noise.normal(0.0, test_noise, policy.ob.size)
            policy.net.updateNet()
            total += env.step()
            steps += 1
            if policy.done[0]:
                break
        (x, y, _), (cx, cy, _) = env.pose(), env.cylinder()
        results.append((total, steps, float(np.hypot(x - cx, y - cy))))
    return results


def near_fraction(results):
    """Fraction of episodes that end with the robot within NEAR_MM of the cylinder."""
    return sum(distance < NEAR_MM for _, _, distance in results) / len(results)


def report(results):
    for trial, (total, steps, distance) in enumerate(results):
        where = "near the cylinder" if distance < NEAR_MM else "away"
        print(f"test episode {trial:2d}: return {total:5.0f} in {steps:3d} steps, "
              f"ends {distance:6.1f} mm from the cylinder ({where})")
    near = sum(distance < NEAR_MM for _, _, distance in results)
    mean_return = np.mean([total for total, _, _ in results])
    print(f"near the cylinder at the end of {near} of {len(results)} test episodes "
          f"({100 * near / len(results):.0f}%); mean return {mean_return:.1f}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1, help="evolution seed (default 1)")
    parser.add_argument("--budget", type=float, default=10.0,
                        help="millions of environment steps (default 10; the full experiment uses 350)")
    parser.add_argument("--hiddens", type=int, default=None, help="hidden units (default: the .ini's 10)")
    parser.add_argument("--architecture", type=int, default=None,
                        help="0 feed-forward, 1 recurrent, 2 fully recurrent, 3 LSTM (default: the .ini's 3)")
    parser.add_argument("--test-noise", type=float, default=0.0,
                        help="extra infrared noise (std) during the test episodes (default 0)")
    parser.add_argument("--episodes", type=int, default=None, help="test episodes (default: nttrials = 20)")
    parser.add_argument("--outdir", default="ex6-output", help="folder for the run's files (default ex6-output)")
    parser.add_argument("--genotype", default=None,
                        help="test this bestgS file instead of evolving (its ex6.ini must be next to it)")
    parser.add_argument("--random", action="store_true", help="test a random network instead (no evolution)")
    args = parser.parse_args(argv)

    if args.genotype:
        folder = os.path.dirname(os.path.abspath(args.genotype))
        ini = os.path.join(folder, "ex6.ini")
        if not os.path.isfile(ini):
            parser.error(f"{ini} not found: --genotype needs the ex6.ini that evolved it")
        genotype = args.genotype
    else:
        os.makedirs(args.outdir, exist_ok=True)
        ini = write_experiment(os.path.join(args.outdir, "ex6.ini"), args.budget, args.hiddens,
                               args.architecture)
        genotype = None
        if not args.random:
            print(f"evolving {args.budget:g} million steps with seed {args.seed} in {args.outdir}/ ...",
                  flush=True)
            genotype = evolve(ini, args.seed, os.path.abspath(args.outdir))
            print(Path(os.path.join(args.outdir, f"S{args.seed}.fit")).read_text().strip())
    policy = make_discrim_policy(ini, genotype, args.seed)
    print(f"testing {genotype or 'a random network'}"
          + (f" with extra sensor noise {args.test_noise:g}" if args.test_noise else ""))
    report(test_episodes(policy, args.seed, args.episodes, args.test_noise))
    return 0


if __name__ == "__main__":
    sys.exit(main())
