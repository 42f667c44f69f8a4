#!/usr/bin/env python3
"""Exercise 7: evolution (es.py, OpenAI-ES) and reinforcement learning (rl.py, PPO) on
the same locomotor with the same budget of environment steps, and one plot of both
learning curves against environment steps.

    python3 exercises/ex7_es_vs_ppo.py                        hopper, 1 million steps each
    python3 exercises/ex7_es_vs_ppo.py --ini xwalker/walker.ini --msteps 2 --seed 3
    python3 exercises/ex7_es_vs_ppo.py --rl_args "--num_layers 2 --num_hidden 64"
    python3 exercises/ex7_es_vs_ppo.py --tiny                 a few thousand steps: checks the pipeline

The environment (and the module registering it) and the network size come from the
.ini; its copy in the output folder gets the budget as [ADAPT] maxmsteps. PPO gets the
same number of steps, and the same hidden layers, via rl.py's options. Curves:
    ES   statS<seed>.npy: column 0 (steps) against column 2 (best post-evaluated fitness)
    PPO  progress.csv: time/total_timesteps against rollout/ep_rew_mean
The output folder holds es/ (es.py's files), ppo/ (rl.py's log and model) and
es_vs_ppo.png (saved when there is no display, shown otherwise).
"""
import argparse
import configparser
import os
import shlex
import subprocess
import sys

from evorobotpy import config as configuration, plotrl, plotstat
from evorobotpy.errors import run_script
from evorobotpy.plotting import pyplot, show_or_save

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")

TINY_MSTEPS = 0.004
# tiny runs: a smaller ES population and shorter PPO rollouts, so both log several points
TINY_ES = {"sampleSize": "5", "nttrials": "1"}
TINY_PPO = ["--n_steps", "256", "--batch_size", "64", "--n_epochs", "2"]


def parse_arguments(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ini", default=os.path.join(ROOT, "xhopper", "hopper.ini"),
                   help="the ES experiment (default xhopper/hopper.ini)")
    p.add_argument("--msteps", type=float, default=1.0, help="budget of each method, millions of steps")
    p.add_argument("--seed", type=int, default=1, help="seed of both runs (default 1)")
    p.add_argument("--out", help="output folder (default ex7_<ini name>_s<seed>)")
    p.add_argument("--rl_args", default="", help='more rl.py options, e.g. "--num_layers 2 --lr 1e-4"')
    p.add_argument("--tiny", action="store_true", help=f"{TINY_MSTEPS * 1e6:.0f} steps each, for tests")
    args = p.parse_args(argv)
    if args.tiny:
        args.msteps = TINY_MSTEPS
    if args.msteps <= 0 or args.seed <= 0:
        p.error("--msteps and --seed must be positive")
    if not os.path.isfile(args.ini):
        p.error(f"the .ini file {args.ini} does not exist")
    if args.out is None:
        args.out = f"ex7_{os.path.splitext(os.path.basename(args.ini))[0]}_s{args.seed}"
    if os.path.isdir(args.out) and os.listdir(args.out):
        p.error(f"the output folder {args.out} is not empty: choose another --out or delete it")
    return args


def write_budgeted_ini(source, target, msteps, overrides):
    """A copy of `source` with maxmsteps = msteps (and `overrides`, option -> value)."""
    parser = configparser.ConfigParser(interpolation=None)
    parser.optionxform = str                   # keep the options' spelling
    parser.read(source)
    parser.set("ADAPT", "maxmsteps", repr(msteps))
    for option, value in overrides.items():
        section = "ADAPT" if option in ("sampleSize",) else "POLICY"
        parser.set(section, option, value)
    with open(target, "w") as f:
        parser.write(f)


def run(command, cwd, log_name):
    """Run a driver, its output in a log file; stop with its message if it fails."""
    print("$", " ".join(command), flush=True)
    with open(os.path.join(cwd, log_name), "w") as log:
        result = subprocess.run(command, cwd=cwd, stdout=log, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.exit(f"ex7: {os.path.basename(command[1])} failed: {result.stderr.strip()}")


def run_es(args, es_dir):
    write_budgeted_ini(args.ini, os.path.join(es_dir, "experiment.ini"), args.msteps,
                       TINY_ES if args.tiny else {})
    run([sys.executable, os.path.join(BIN, "es.py"), "-f", "experiment.ini", "-s", str(args.seed)],
        es_dir, "es.log")


def run_ppo(args, cfg, ppo_dir):
    command = [sys.executable, os.path.join(BIN, "rl.py"), "--env", cfg.adapt.environment,
               "--num_timesteps", str(int(round(args.msteps * 1e6))), "--seed", str(args.seed),
               "--num_layers", str(cfg.policy.nlayers), "--num_hidden", str(cfg.policy.nhiddens),
               "--log_dir", ".", "--save_path", "model"]
    if cfg.adapt.values["import"]:
        command += ["--import", cfg.adapt.values["import"]]
    command += (TINY_PPO if args.tiny else []) + shlex.split(args.rl_args)   # later options win
    run(command, ppo_dir, "rl.log")


def plot(args, cfg, es_dir, ppo_dir):
    stats = plotstat.load_stats(os.path.join(es_dir, f"statS{args.seed}.npy"))
    steps, returns = plotrl.load_progress(os.path.join(ppo_dir, "progress.csv"))
    plt = pyplot()
    plt.plot(stats[:, 0], stats[:, 2], label="ES (OpenAI-ES): best post-evaluated fitness")
    plt.plot(steps, returns, label="PPO: mean return of the last 100 training episodes")
    plt.xlabel("environment steps")
    plt.ylabel("return")
    plt.title(f"{cfg.adapt.environment}, seed {args.seed}")
    plt.legend()
    png = os.path.join(args.out, "es_vs_ppo.png")
    show_or_save(plt, png)
    return png, stats, steps, returns


def main(argv):
    args = parse_arguments(argv)
    cfg = configuration.load(args.ini)
    es_dir, ppo_dir = os.path.join(args.out, "es"), os.path.join(args.out, "ppo")
    os.makedirs(es_dir, exist_ok=True)
    os.makedirs(ppo_dir, exist_ok=True)
    print(f"{cfg.adapt.environment}: {args.msteps:g} million steps each, seed {args.seed}")
    run_es(args, es_dir)
    run_ppo(args, cfg, ppo_dir)
    _, stats, steps, returns = plot(args, cfg, es_dir, ppo_dir)
    print(f"ES  final steps {stats[-1, 0]:.0f} best post-evaluated fitness {stats[-1, 2]:.2f}")
    if returns:
        print(f"PPO final steps {steps[-1]:.0f} mean training return {returns[-1]:.2f}")
    return 0


if __name__ == "__main__":
    run_script(main, "ex7")
