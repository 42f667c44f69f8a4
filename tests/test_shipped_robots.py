"""Every robot shipped in an experiment folder replays to its recorded post-evaluated fitness.

The table names, per folder, the .ini a user replays with and the seed of the shipped
run; `-t` uses the post-evaluation episodes (seed + 100000), so the replay repeats them
and gives the post-evaluated fitness of S<seed>.fit, as long as the network draws its
action noise the same way. Commit ce5c76d changed that draw (a ziggurat instead of the
polar method): the robots with action noise now meet other noise in those episodes, and
the last column holds what they replay at since (each folder's README gives both figures).
"""
import os
import re
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT, RUNS_UNDER_WAY, run_es

SHIPPED = [                      # folder, .ini for -t, seed, replay (None: as in S<seed>.fit)
    ("xcartpole", "cartpole.ini", 11, None),
    *[("xcartpole", "cartpole.ini", seed, None) for seed in range(1, 11)],
    *[("xacrobot", "acrobot.ini", seed, None) for seed in range(1, 11)],
    *[("xmountaincarcontinuous", "mountaincarcontinuous.ini", seed, None) for seed in range(1, 11)],
    *[("xpendulum", "pendulum.ini", seed, None) for seed in range(1, 11)],
    ("xbalancebot", "balancebot.ini", 1, None),
    ("xdpole", "ErDpole.ini", 1, None),
    *[("xdiscrim", "ErDiscrim.ini", seed, None) for seed in range(1, 11)],
    ("xhopper", "hopper.ini", 1, None),
    ("xhalfcheetah", "halfcheetah.ini", 1, None),
    ("xant", "ant.ini", 2, None),
    ("xant", "ant.ini", 1, None),
    ("xant/unpaired", "../ant-unpaired.ini", 3, None),   # each sample its own episodes (xant/README)
    *[("xant/posteval", "../ant-posteval.ini", seed, None) for seed in (1, 5)],   # stalled (xant/README)
    ("xwalker", "walker.ini", 2, None),
    ("xhumanoid", "humanoid.ini", 1, None),
    *[("xhumanoid/unpaired", "../humanoid-unpaired.ini", seed, None) for seed in (2, 3, 4, 5)],   # (xhumanoid/README)
    ("xhumanoid/linear", "../humanoid-linear.ini", 1, None),   # no hidden layer (xhumanoid/README)
    *[(f"xmujoco/{robot}", f"../{robot}.ini", 1, None)
      for robot in ("hopper", "halfcheetah", "walker", "ant", "humanoid")],
]


def test_table_lists_every_shipped_robot():
    tracked = subprocess.run(["git", "ls-files", "x*/bestgS*.npy"], cwd=ROOT, capture_output=True,
                             text=True).stdout.split()
    if not tracked:
        pytest.skip("not a git checkout: cannot tell shipped files from run outputs")
    shipped = {(os.path.dirname(p), int(re.search(r"bestgS(\d+)", p).group(1))) for p in tracked}
    assert shipped - RUNS_UNDER_WAY == {(folder, seed) for folder, _, seed, _ in SHIPPED}


@pytest.mark.parametrize("folder, ini, seed, replay", SHIPPED)
def test_shipped_robot_replays_within_5_percent(folder, ini, seed, replay):
    path = os.path.join(ROOT, folder)
    if not os.path.exists(os.path.join(path, f"bestgS{seed}.npy")):
        pytest.fail(f"{folder} ships no bestgS{seed}.npy")
    fit = Path(os.path.join(path, f"S{seed}.fit")).read_text()
    recorded = float(re.search(r"bestgfit (\S+)", fit).group(1)) if replay is None else replay
    result = run_es(["-f", ini, "-s", seed, "-t", f"bestgS{seed}.npy"], path, timeout=900)
    assert result.returncode == 0, result.stderr[-2000:]
    replayed = float(re.search(r"Postevaluation: Average Fitness (\S+)", result.stdout).group(1))
    assert abs(replayed - recorded) <= 0.05 * abs(recorded) + 0.01, (replayed, recorded)


def test_shipped_predprey_snapshots_replay_as_stored():
    path = os.path.join(ROOT, "xpredprey")
    result = run_es(["-f", "ErPredprey-small.ini", "-s", 1, "-t", "p-30-3"], path, timeout=900)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "Best 3 predators" in result.stdout and "Average predator reward" in result.stdout
    assert "warning" not in result.stdout      # every replayed match equals its stored fitness


# The level of the original toolkit's seed-1 robot in each experiment, replayed over 20
# episodes: the folder of our best shipped robot that reaches it (named as in SHIPPED),
# the .ini relative to that folder, the level, and the robot's seed (None: none yet; the
# folder's README says where its run stands).
ORIGINAL_LEVEL = {
    "xhopper": ("hopper.ini", 1750, 1),
    "xhalfcheetah": ("halfcheetah.ini", 1300, 1),
    "xant/unpaired": ("../ant-unpaired.ini", 1600, 3),   # each sample its own episodes (xant/README)
    "xwalker": ("walker.ini", 630, 2),
    "xhumanoid/linear": ("../humanoid-linear.ini", 1500, 1),   # no hidden layer (xhumanoid/README)
    "xdpole": ("ErDpole.ini", 680, 1),
    "xdiscrim": ("ErDiscrim.ini", 340, 3),     # the original's robot S4: 340.8 over 5000 episodes
    "xpendulum": ("pendulum.ini", -160, 5),
    "xacrobot": ("acrobot.ini", -90, 5),
}


# The MuJoCo robots' level: the reward thresholds of Mania, Guy and Recht (2018), Table 1,
# on Gymnasium's standard v5 reward (xmujoco/README).
LITERATURE_LEVEL = {
    "xmujoco/hopper": ("../hopper.ini", 3120, 1),
    "xmujoco/halfcheetah": ("../halfcheetah.ini", 3430, 1),
    "xmujoco/walker": ("../walker.ini", 4390, 1),
    "xmujoco/ant": ("../ant.ini", 3580, 1),
    "xmujoco/humanoid": ("../humanoid.ini", 6000, 1),
}


@pytest.mark.parametrize("folder", sorted(ORIGINAL_LEVEL) + sorted(LITERATURE_LEVEL))
def test_best_shipped_robot_reaches_its_level_over_20_episodes(folder, tmp_path):
    ini, level, seed = {**ORIGINAL_LEVEL, **LITERATURE_LEVEL}[folder]
    if seed is None:
        pytest.skip(f"{folder}: no shipped robot at the original's level ({level}) yet")
    text = Path(os.path.join(ROOT, folder, ini)).read_text()
    text, count = re.subn(r"(?m)^nttrials\s*=.*$", "nttrials = 20", text)
    assert count == 1, f"{ini} sets nttrials once"
    (tmp_path / "replay20.ini").write_text(text)
    genotype = os.path.join(ROOT, folder, f"bestgS{seed}.npy")
    result = run_es(["-f", "replay20.ini", "-s", seed, "-t", genotype], str(tmp_path), timeout=900)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "Test Episodes 20" in result.stdout
    replayed = float(re.search(r"Postevaluation: Average Fitness (\S+)", result.stdout).group(1))
    assert replayed >= level, (replayed, level)
