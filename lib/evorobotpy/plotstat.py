#!/usr/bin/env python3
"""Plot the progress of evolution stored in statS<seed>.npy files.

    python3 ../bin/plotstat.py                 every statS file here: post-evaluated fitness
    python3 ../bin/plotstat.py statS11.npy     one run: best fitness and post-evaluated fitness
    python3 ../bin/plotstat.py --passed 500,1000 [statS11.npy ...]
                                               no plot: the steps at which each run's
                                               post-evaluated fitness first reached each level
    python3 ../bin/plotstat.py --at 1,10,50 [statS11.npy ...]
                                               no plot: each run's post-evaluated fitness,
                                               population mean and centroid fitness at
                                               (the first generation that ended at or
                                               after) 1, 10 and 50 million steps

Both tables add the run's time in minutes where the statS<seed>.csv beside the file has
es.py's seconds column. The x axis is the number of environment steps. Without a display
the plot is saved as a PNG next to the data.
"""
import glob
import os
import re

import numpy as np

from evorobotpy.errors import run_script
from evorobotpy.invocation import program_name, usage
from evorobotpy.plotting import pyplot, show_or_save

SCRIPT = "plotstat.py"    # the script in bin/, as the docstring writes it
COLUMNS = 6   # steps, bestfit, bestgfit, average, centroid, best sample


def load_stats(path: str) -> np.ndarray:
    """A statS file as its rows (steps, bestfit, bestgfit and three figures)."""
    stats = np.load(path, allow_pickle=False)
    if stats.size % COLUMNS:
        raise ValueError(f"{path}: {stats.size} values is not a multiple of {COLUMNS}")
    return stats.reshape(-1, COLUMNS)


def run_minutes(path: str, rows: int) -> np.ndarray | None:
    """The run's time in minutes when each of the `rows` generations of the statS file
    `path` ended, from the seconds column of the statS<s>.csv beside it; None where there
    is no such file or column (runs of older versions), or its rows are not the file's."""
    table = os.path.splitext(path)[0] + ".csv"
    if not os.path.isfile(table):
        return None
    with open(table) as f:
        header = f.readline().strip().split(",")
    if "seconds" not in header:
        return None
    seconds = np.loadtxt(table, delimiter=",", skiprows=1, usecols=header.index("seconds"), ndmin=1)
    return seconds / 60.0 if len(seconds) == rows else None


def seed_order(path: str) -> list[int | str]:
    """statS2 before statS10."""
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path)]


def stat_files(argv: list[str]) -> list[str]:
    """The files named, or else every statS file in the folder."""
    paths = argv or sorted(glob.glob("*statS*.npy"), key=seed_order)
    if not paths:
        raise ValueError("no statS*.npy file in this folder")
    return paths


def parse_numbers(text: str, flag: str, example: str) -> list[float]:
    try:
        numbers = [float(number) for number in text.split(",")]
    except ValueError:
        numbers = []
    if not numbers or not all(np.isfinite(numbers)):
        raise ValueError(f"{flag} wants numbers separated by commas, like {example}, not {text!r}")
    return numbers


def first_passed_rows(stats: np.ndarray, levels: list[float]) -> list[int | None]:
    """For each level, the first row (generation) whose bestgfit reached it, or None."""
    rows = [np.flatnonzero(stats[:, 2] >= level) for level in levels]
    return [int(r[0]) if len(r) else None for r in rows]


def first_passed(stats: np.ndarray, levels: list[float]) -> list[float | None]:
    """For each level, the steps at which bestgfit first reached it (None if it never did):
    how the curves of different runs and toolkits are set side by side."""
    return [None if i is None else stats[i, 0] for i in first_passed_rows(stats, levels)]


def rows_at(stats: np.ndarray, steps: list[float]) -> list[int | None]:
    """For each step count, the index of the first row (generation) that ended at or after
    it, or None if the run stopped before: where a curve stood at a given budget."""
    rows = np.searchsorted(stats[:, 0], steps)
    return [int(i) if i < len(stats) else None for i in rows]


def print_at(millions: list[float], paths: list[str]) -> None:
    for path in paths:
        stats = load_stats(path)
        minutes = run_minutes(path, len(stats))
        print(f"{path}: the first generation that ended at or after each step count")
        print(f"{'M steps':>10}{'steps':>14}{'bestgfit':>12}{'mean':>12}{'centroid':>12}"
              + ("" if minutes is None else f"{'minutes':>10}"))
        stopped = f"(stopped at {stats[-1, 0] / 1e6:.2f} M)" if len(stats) else "(no generation)"
        for m, i in zip(millions, rows_at(stats, [m * 1e6 for m in millions]), strict=True):
            if i is None:
                print(f"{m:>10g}{stopped:>26}")
            else:
                steps, _, bestg, mean, centroid = stats[i, :5]
                print(f"{m:>10g}{steps:>14,.0f}{bestg:>12.1f}{mean:>12.1f}{centroid:>12.1f}"
                      + ("" if minutes is None else f"{minutes[i]:>10.1f}"))


def print_passed(levels: list[float], paths: list[str]) -> None:
    label = "bestgfit first reached at"
    width = max(len(p) for p in [label, *paths])
    print(f"{label:<{width}}" + "".join(f"{level:>12g}" for level in levels))
    for path in paths:
        stats = load_stats(path)
        rows = first_passed_rows(stats, levels)
        cells = ("never" if i is None else f"{stats[i, 0] / 1e6:.2f} M" for i in rows)
        print(f"{path:<{width}}" + "".join(f"{cell:>12}" for cell in cells))
        minutes = run_minutes(path, len(stats))
        if minutes is not None:
            print(f"{'  minutes':<{width}}" + "".join(f"{'' if i is None else f'{minutes[i]:.1f}':>12}" for i in rows))


# the flags that take a list of numbers and print a table instead of plotting
TABLES = {"--passed": (print_passed, "500,1000"), "--at": (print_at, "1,10,50 (millions of steps)")}


def main(argv: list[str]) -> int:
    if argv[:1] in (["-h"], ["--help"]):
        print(usage(__doc__, SCRIPT))
        return 0
    if argv[:1] and argv[0] in TABLES:
        if len(argv) < 2:
            print(usage(__doc__, SCRIPT))
            return 2
        print_table, example = TABLES[argv[0]]
        print_table(parse_numbers(argv[1], argv[0], example), stat_files(argv[2:]))
        return 0
    plt = pyplot()
    if len(argv) == 0:
        paths = stat_files(argv)
        colors = np.random.default_rng(1).random((len(paths), 3))
        for path, color in zip(paths, colors, strict=True):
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
        print(usage(__doc__, SCRIPT))
        return 2
    plt.xlabel("environment steps")
    plt.ylabel("fitness")
    plt.legend()
    show_or_save(plt, png)
    return 0


def run() -> None:
    """The command line (bin/plotstat.py, evorobotpy-plotstat, python -m evorobotpy.plotstat):
    exits with main's status."""
    run_script(main, program_name(SCRIPT), catch=(OSError, ValueError))


if __name__ == "__main__":
    run()
