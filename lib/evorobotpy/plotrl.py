#!/usr/bin/env python3
"""Plot the learning curves in progress.csv files written by rl.py.

    python3 ../bin/plotrl.py                          every progress.csv here and one folder down
    python3 ../bin/plotrl.py run1/progress.csv run2/progress.csv
    python3 ../bin/plotrl.py -o curves.png run1/progress.csv

The curve is rollout/ep_rew_mean (mean return of the last 100 training episodes)
against time/total_timesteps (environment steps). Without a display the plot is saved
as a PNG: next to the data for one file, progress.png in the current folder otherwise,
or the -o file.
"""
import csv
import glob
import os
import sys

from evorobotpy.errors import run_script
from evorobotpy.invocation import program_name, usage
from evorobotpy.plotting import pyplot, show_or_save

SCRIPT = "plotrl.py"     # the script in bin/, as the docstring writes it
STEPS = "time/total_timesteps"
RETURN = "rollout/ep_rew_mean"


def load_progress(path: str) -> tuple[list[float], list[float]]:
    """(steps, mean returns) of the rows of `path` that have both values."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in (STEPS, RETURN) if c not in (reader.fieldnames or ())]
        if missing:
            raise ValueError(f"{path}: no column {', '.join(missing)} (is it a progress.csv of rl.py?)")
        steps, returns = [], []
        for row in reader:
            if row[STEPS] and row[RETURN]:
                steps.append(float(row[STEPS]))
                returns.append(float(row[RETURN]))
    return steps, returns


def curve_label(path: str) -> str:
    folder = os.path.basename(os.path.dirname(os.path.abspath(path)))
    return folder or path


def main(argv: list[str]) -> int:
    if argv and argv[0] in ("-h", "--help"):
        print(usage(__doc__, SCRIPT))
        return 0
    png = None
    if len(argv) >= 2 and argv[0] == "-o":
        png, argv = argv[1], argv[2:]
    paths = argv or sorted(glob.glob("progress.csv") + glob.glob("*/progress.csv"))
    if not paths:
        print(f"{program_name(SCRIPT)}: no progress.csv here nor in a folder below", file=sys.stderr)
        return 2
    curves = [(path, *load_progress(path)) for path in paths]
    plt = pyplot()
    for path, steps, returns in curves:
        plt.plot(steps, returns, label=curve_label(path))
    if png is None:
        png = (os.path.join(os.path.dirname(paths[0]), "progress.png") if len(paths) == 1
               else "progress.png")
    if all(not steps for _, steps, _ in curves):
        print(f"{program_name(SCRIPT)}: warning: no episode has ended yet, the plot is empty", file=sys.stderr)
    plt.xlabel("environment steps")
    plt.ylabel("mean training return (last 100 episodes)")
    plt.title("PPO learning curves" if len(paths) > 1 else curve_label(paths[0]))
    plt.legend()
    show_or_save(plt, png)
    return 0


def run() -> None:
    """The command line (bin/plotrl.py, evorobotpy-plotrl, python -m evorobotpy.plotrl):
    exits with main's status."""
    run_script(main, program_name(SCRIPT), catch=(OSError, ValueError))


if __name__ == "__main__":
    run()
