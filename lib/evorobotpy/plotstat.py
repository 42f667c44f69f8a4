#!/usr/bin/env python3
"""Plot the progress of evolution stored in statS<seed>.npy files.

    python3 ../bin/plotstat.py                 every statS file here: post-evaluated fitness
    python3 ../bin/plotstat.py statS11.npy     one run: best fitness and post-evaluated fitness
    python3 ../bin/plotstat.py --passed 500,1000 [statS11.npy ...]
                                               no plot: the steps at which each run's
                                               post-evaluated fitness first reached each level

The x axis is the number of environment steps. Without a display the plot is saved as
a PNG next to the data.
"""
import glob
import re

import numpy as np

from evorobotpy.errors import run_script
from evorobotpy.plotting import pyplot, show_or_save

COLUMNS = 6   # steps, bestfit, bestgfit, average, centroid, best sample


def load_stats(path):
    stats = np.load(path, allow_pickle=False)
    if stats.size % COLUMNS:
        raise ValueError(f"{path}: {stats.size} values is not a multiple of {COLUMNS}")
    return stats.reshape(-1, COLUMNS)


def seed_order(path):
    """statS2 before statS10."""
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path)]


def stat_files(argv):
    """The files named, or else every statS file in the folder."""
    paths = argv or sorted(glob.glob("*statS*.npy"), key=seed_order)
    if not paths:
        raise ValueError("no statS*.npy file in this folder")
    return paths


def parse_levels(text):
    try:
        return [float(level) for level in text.split(",")]
    except ValueError:
        raise ValueError(f"--passed wants fitness levels separated by commas, like 500,1000, not {text!r}")


def first_passed(stats, levels):
    """For each level, the steps at which bestgfit first reached it (None if it never did):
    how the curves of different runs and toolkits are set side by side."""
    steps = []
    for level in levels:
        rows = np.flatnonzero(stats[:, 2] >= level)
        steps.append(stats[rows[0], 0] if len(rows) else None)
    return steps


def print_passed(levels, paths):
    label = "bestgfit first reached at"
    width = max(len(p) for p in [label, *paths])
    print(f"{label:<{width}}" + "".join(f"{level:>12g}" for level in levels))
    for path in paths:
        cells = ("never" if s is None else f"{s / 1e6:.2f} M" for s in first_passed(load_stats(path), levels))
        print(f"{path:<{width}}" + "".join(f"{cell:>12}" for cell in cells))


def main(argv):
    if argv[:1] == ["--passed"]:
        if len(argv) < 2:
            print(__doc__)
            return 2
        print_passed(parse_levels(argv[1]), stat_files(argv[2:]))
        return 0
    plt = pyplot()
    if len(argv) == 0:
        paths = stat_files(argv)
        colors = np.random.default_rng(1).random((len(paths), 3))
        for path, color in zip(paths, colors):
            stats = load_stats(path)
            plt.plot(stats[:, 0], stats[:, 2], color=color, label=path)
        plt.title("post-evaluated fitness (bestgfit)")
        png = "statS.png"
    elif len(argv) == 1:
        stats = load_stats(argv[0])
        plt.plot(stats[:, 0], stats[:, 1], color="red", label="fit")
        plt.plot(stats[:, 0], stats[:, 2], color="blue", label="gfit")
        plt.title(argv[0])
        png = argv[0].rsplit(".", 1)[0] + ".png"
    else:
        print(__doc__)
        return 2
    plt.xlabel("environment steps")
    plt.ylabel("fitness")
    plt.legend()
    show_or_save(plt, png)
    return 0


def run():
    """The command line (plotstat.py): exits with main's status."""
    run_script(main, "plotstat.py", catch=(OSError, ValueError))
