"""The learning-curve figures in the experiment folders' READMEs are the runs' own.

Two kinds of table are checked against the statS<seed>.npy files they describe:
* milestone tables, introduced by "`python3 ../bin/plotstat.py --passed LEVELS FILE`
  prints this toolkit's column": that column must give, for each level, the steps at
  which the file's post-evaluated best first reached it (to the digits printed), or
  "not yet" where it never did;
* the humanoid's tables of "best / mean / centroid" at given step counts, whose cells
  come from the first stat row at or after each count (rounded to one decimal).
Where such a table has a minutes column, its cells are the run's time at those rows, from
the seconds column of the statS<seed>.csv beside the file.
The humanoid's table of parameter sizes is checked against the centroid files it names,
and its table of the runs' stretches against their stat rows.
"""
import functools
import glob
import math
import os
import re
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, RUNS_UNDER_WAY
from evorobotpy import config
from evorobotpy.openai_es import WEIGHT_DECAY
from evorobotpy.plotstat import first_passed, first_passed_rows, load_stats, rows_at, run_minutes
from evorobotpy.problems import make_policy

COMMAND = re.compile(r"`python3 \.\./bin/plotstat\.py --passed ([-\d.,]+) ([\w/.]+\.npy)` "
                     r"prints this toolkit's column")
UNITS = {"M": 1e6, "B": 1e9}


def cells(line):
    return [cell.strip() for cell in line.strip().strip("|").split("|")]


def table_after(lines, start, header_prefix, with_header=False):
    """The cells of the rows of the first table at or after `start` whose header starts
    with `header_prefix` (and the header's cells first, `with_header`)."""
    i = next((k for k in range(start, len(lines)) if lines[k].startswith(header_prefix)), None)
    assert i is not None, f"no table headed {header_prefix!r}"
    rows = [cells(lines[i])] if with_header else []
    for line in lines[i + 2:]:   # past the header and the |---| line
        if not line.startswith("|"):
            break
        rows.append(cells(line))
    return rows


def milestone_tables() -> list:
    tables = []
    for readme in sorted(glob.glob(os.path.join(ROOT, "x*", "README.md"))):
        lines = Path(readme).read_text().splitlines()
        for i, line in enumerate(lines):
            match = COMMAND.search(line)
            if match:
                folder = os.path.relpath(os.path.dirname(readme), ROOT)
                tables.append(pytest.param(readme, match.group(1), match.group(2),
                                           table_after(lines, i, "| level", with_header=True),
                                           id=f"{folder}/{match.group(2)}"))
    return tables


def steps_in(cell: str):
    """(steps, half of the last printed digit's value) of a cell such as "2.42 M"."""
    number, unit = cell.split()
    decimals = len(number.partition(".")[2])
    return float(number) * UNITS[unit], 0.5 * 10.0 ** -decimals * UNITS[unit]


def test_every_experiment_with_a_curve_table_is_checked():
    checked = {os.path.basename(os.path.dirname(p.values[0])) for p in milestone_tables()}
    assert all("minutes" in p.values[3][0] for p in milestone_tables() if "xmujoco" in p.values[0])
    assert {"xhopper", "xhalfcheetah", "xant", "xwalker", "xhumanoid", "xdpole"} <= checked


@pytest.mark.parametrize("readme, levels, stat_file, rows", milestone_tables())
def test_milestone_column_is_what_plotstat_prints(readme, levels, stat_file, rows):
    header, *rows = rows
    levels = [float(level) for level in levels.split(",")]
    path = os.path.join(os.path.dirname(readme), stat_file)
    stats = load_stats(path)
    passed = dict(zip(levels, first_passed(stats, levels), strict=True))
    passed_rows = dict(zip(levels, first_passed_rows(stats, levels), strict=True))
    assert rows and all(float(row[0]) in passed for row in rows), "every level of the table is in the command"
    for row in rows:
        level, cell = float(row[0]), row[1]
        steps = passed[level]
        if steps is None:
            assert cell.startswith("not yet"), (level, cell)
        else:
            shown, tolerance = steps_in(cell)
            assert abs(shown - steps) <= tolerance * 1.0001, (level, cell, steps)
            if "minutes" in header:
                cell = row[header.index("minutes")]
                assert cell == minutes_cell(path, len(stats), passed_rows[level]), row


def minutes_cell(path, rows, i):
    """The minutes plotstat prints for row i of the statS file `path`."""
    minutes = run_minutes(path, rows)
    assert minutes is not None, f"{path}: a minutes column needs the seconds of the statS csv beside it"
    return f"{minutes[i]:.1f}"


AT_COMMAND = re.compile(r"`python3 \.\./bin/plotstat\.py --at ([\d.,]+) ([\w/.]+\.npy)` prints these")
AT_HEADER = "| M steps | post-evaluated best | mean | centre |"


def at_tables() -> list:
    """The tables introduced by "`python3 ../bin/plotstat.py --at BUDGETS FILE` prints these"."""
    tables = []
    for readme in sorted(glob.glob(os.path.join(ROOT, "x*", "README.md"))):
        lines = Path(readme).read_text().splitlines()
        for i, line in enumerate(lines):
            match = AT_COMMAND.search(line)
            if match:
                folder = os.path.relpath(os.path.dirname(readme), ROOT)
                tables.append(pytest.param(readme, match.group(1), match.group(2), table_after(lines, i, AT_HEADER),
                                           id=f"{folder}/{match.group(2)}"))
    return tables


def test_every_mujoco_robot_has_its_curve_checked():
    """... against steps and minutes."""
    checked = {p.values[2].split("/")[0] for p in at_tables() if "xmujoco" in p.values[0]}
    assert all(len(row) == 5 for p in at_tables() if "xmujoco" in p.values[0] for row in p.values[3])
    stat_files = glob.glob(os.path.join(ROOT, "xmujoco", "*", "statS1.npy"))
    shipped = {os.path.basename(os.path.dirname(p)) for p in stat_files} - {
        os.path.basename(folder) for folder, _ in RUNS_UNDER_WAY}
    assert shipped and checked == shipped


@pytest.mark.parametrize("readme, budgets, stat_file, rows", at_tables())
def test_at_rows_are_what_plotstat_prints(readme, budgets, stat_file, rows):
    path = os.path.join(os.path.dirname(readme), stat_file)
    stats = load_stats(path)
    budgets = [float(b) for b in budgets.split(",")]
    assert [float(row[0]) for row in rows] == budgets, "one row per budget of the command, in order"
    for row, i in zip(rows, rows_at(stats, [b * 1e6 for b in budgets]), strict=True):
        assert i is not None, (stat_file, row[0], "the run has no row there")
        assert row[1:4] == [f"{v:.1f}" for v in (stats[i, 2], stats[i, 3], stats[i, 4])], (stat_file, row)
        if len(row) > 4:
            assert row[4] == minutes_cell(path, len(stats), i), (stat_file, row)


HUMANOID = os.path.join(ROOT, "xhumanoid")
HUMANOID_STATS = {1: "statS1.npy", 2: "unpaired/statS2.npy", 3: "unpaired/statS3.npy", 4: "unpaired/statS4.npy",
                  5: "unpaired/statS5.npy", "linear 1": "linear/statS1.npy"}
# header prefix -> per column after the first: (seed, how many of best / mean / centroid)
HUMANOID_TABLES = {
    "| steps | seed 1, shared episodes | seed 2, unpaired |": [(1, 3), (2, 3)],
    "| steps | seed 3: post-evaluated best": [(3, 3), (2, 3)],
    "| steps | seed 4: post-evaluated best": [(4, 3), (2, 2), (3, 2)],
    "| steps | seed 5: post-evaluated best": [(5, 3), ("linear 1", 3), (2, 2), (3, 2), (4, 2)],
}


@pytest.mark.parametrize("header", sorted(HUMANOID_TABLES))
def test_humanoid_step_tables_are_the_stat_rows(header):
    lines = Path(os.path.join(HUMANOID, "README.md")).read_text().splitlines()
    rows = table_after(lines, 0, header)
    assert len(rows) >= 5
    stats = {seed: load_stats(os.path.join(HUMANOID, path)) for seed, path in HUMANOID_STATS.items()}
    for row in rows:
        steps = float(row[0].removesuffix(" M")) * 1e6
        for (seed, count), cell in zip(HUMANOID_TABLES[header], row[1:], strict=True):
            s = stats[seed]
            [i] = rows_at(s, [steps])
            if cell.startswith("(stopped at"):
                assert i is None, (seed, row[0], "the run has a row there")
                continue
            best, mean, centroid = s[i, 2], s[i, 3], s[i, 4]
            assert cell == " / ".join(f"{v:.1f}" for v in (best, mean, centroid)[:count]), (seed, row[0], cell)


STRETCH_TABLE = "| run | stretch | workers (`-w`) | beside it | minutes | to steps | generations |"
STRETCH_RUNS = {"seed 5": 5, "linear": "linear 1"}


def test_humanoid_stretch_table_is_the_stat_rows():
    """Each stretch ends at its run's stat row, its speed is its own steps over its
    minutes, and each run's last stretch ends where its committed files do."""
    lines = Path(os.path.join(HUMANOID, "README.md")).read_text().splitlines()
    rows = table_after(lines, 0, STRETCH_TABLE)
    stats = {run: load_stats(os.path.join(HUMANOID, HUMANOID_STATS[seed])) for run, seed in STRETCH_RUNS.items()}
    reached = {}   # run -> (stretches so far, steps at the end of the last)
    for run, stretch, workers, _, minutes, steps, generations, per_worker, _ in rows:
        count, start = reached.get(run, (0, 0))
        end = int(steps.replace(",", ""))
        assert int(stretch) == count + 1, (run, stretch)
        assert stats[run][int(generations) - 1, 0] == end, (run, stretch)
        speed = (end - start) / (float(minutes) * 60 * int(workers))
        assert per_worker == f"{round(speed, -1):,.0f}", (run, stretch, speed)
        reached[run] = (count + 1, end)
    assert reached.keys() == stats.keys()
    for run, (_, end) in reached.items():
        assert stats[run][-1, 0] == end, run


WEIGHT_SIZE_TABLE = "| centroid file | run | pairs | generations | worked out | measured |"


def noise_level(pairs: int, stepsize: float, generations=None) -> float:
    """Mean |parameter| that weight decay and the noise of the gradient estimate alone
    give under Adam (xhumanoid/README, "Why the parameters stay at 0.09"): settled, or
    after `generations` from 0."""
    noise = 1 / (2 * math.sqrt(6 * pairs))
    variance = stepsize * noise / (2 * WEIGHT_DECAY)
    if generations is not None:
        variance *= 1 - math.exp(-generations * 2 * stepsize * WEIGHT_DECAY / noise)
    return math.sqrt(2 / math.pi * variance)


def es_settings(folder: str) -> set:
    """The (sampleSize, stepsize) pairs of the folder's .ini files."""
    adapts = [config.load(ini).adapt for ini in glob.glob(os.path.join(ROOT, folder, "*.ini"))]
    return {(adapt.sampleSize, adapt.stepsize) for adapt in adapts}


@functools.cache   # several table rows name the same folder
def observation_count(folder: str) -> int:
    """How many observations the folder's robot has (a centroid file ends with a mean
    and a scale for each), from the environment its .ini files name."""
    counts = set()
    for ini in glob.glob(os.path.join(ROOT, folder, "*.ini")):
        policy = make_policy(config.load(ini))
        counts.add(policy.ninputs)
        policy.env.close()
    [count] = counts
    return count


def test_humanoid_weight_size_table_is_the_centroids():
    lines = Path(os.path.join(HUMANOID, "README.md")).read_text().splitlines()
    rows = table_after(lines, 0, WEIGHT_SIZE_TABLE)
    assert len(rows) >= 6
    for file, run, pairs, generations, worked_out, measured in rows:
        path = os.path.normpath(os.path.join(HUMANOID, file.strip("`")))
        folder = os.path.relpath(path, ROOT).split(os.sep)[0]
        [(sample_size, stepsize)] = es_settings(folder)
        assert sample_size == int(pairs), file
        assert len(load_stats(path.replace("centroidS", "statS"))) == int(generations), file
        parameters = np.load(path)[:-2 * observation_count(folder)]   # without the normalisation
        assert f"{np.mean(np.abs(parameters)):.3f}" == measured, file
        from_zero = int(generations) if "starts near 0" in run else None
        assert f"{noise_level(int(pairs), stepsize, from_zero):.3f}" == worked_out, file
