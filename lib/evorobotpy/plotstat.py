#!/usr/bin/env python3
"""Plot the progress of evolution stored in statS<seed>.npy files.

    python3 ../bin/plotstat.py                 every statS file here: post-evaluated fitness
    python3 ../bin/plotstat.py statS11.npy     one run: best fitness and post-evaluated fitness

The x axis is the number of environment steps. Without a display the plot is saved as
a PNG next to the data.
"""
import glob
import sys

import numpy as np

from evorobotpy.errors import run_script
from evorobotpy.plotting import pyplot, show_or_save

COLUMNS = 6   # steps, bestfit, bestgfit, average, centroid, best sample


def load_stats(path):
    stats = np.load(path, allow_pickle=False)
    if stats.size % COLUMNS:
        raise ValueError(f"{path}: {stats.size} values is not a multiple of {COLUMNS}")
    return stats.reshape(-1, COLUMNS)


def main(argv):
    plt = pyplot()
    if len(argv) == 0:
        paths = sorted(glob.glob("*statS*.npy"))
        if not paths:
            print("plotstat.py: no statS*.npy file in this folder", file=sys.stderr)
            return 2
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
