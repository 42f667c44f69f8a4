"""Test mode: replaying shipped and random policies, recording without a display."""
import os
import re
from pathlib import Path

from conftest import ROOT, run_es, write_ini


def test_shipped_cartpole_robot_replays_to_its_postevaluated_fitness():
    folder = os.path.join(ROOT, "xcartpole")
    recorded = float(re.search(r"bestgfit (\S+)", Path(os.path.join(folder, "S11.fit")).read_text()).group(1))
    result = run_es(["-f", "cartpole.ini", "-s", "11", "-t", "bestgS11.npy"], folder)
    assert result.returncode == 0, result.stderr
    shown = float(re.search(r"Postevaluation: Average Fitness (\S+)", result.stdout).group(1))
    assert shown == recorded
    assert re.search(r"^Trial 0 Fit \S+ Steps \d+$", result.stdout, re.M)
    assert "Average Fit" in result.stdout


def test_random_policy_and_recordings(workdir):
    write_ini(workdir, "[ADAPT]\nenvironment = CartPole-v1\n[POLICY]\nnttrials = 2\nmaxsteps = 30\n")
    gif = run_es(["-f", "test.ini", "-t", "-o", "episode.gif"], workdir)
    assert gif.returncode == 0, gif.stderr
    assert Path(os.path.join(workdir, "episode.gif")).read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    png = run_es(["-f", "test.ini", "-T", "-o", "bars.png"], workdir)     # the network's bars
    assert png.returncode == 0, png.stderr
    assert Path(os.path.join(workdir, "bars.png")).read_bytes()[:4] == b"\x89PNG"


def test_er_world_frame_to_png(workdir):
    write_ini(workdir, "[ADAPT]\nenvironment = ErDpole\n[POLICY]\nnttrials = 1\nmaxsteps = 20\n"
                       "nhiddens = 4\narchitecture = 3\nbias = 1\n")
    result = run_es(["-f", "test.ini", "-t", "-o", "world.png"], workdir)
    assert result.returncode == 0, result.stderr
    assert Path(os.path.join(workdir, "world.png")).read_bytes()[:4] == b"\x89PNG"
