"""Short es.py runs of the shipped PyBullet and Er experiments, as a user starts them."""
import os
import re
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, run_es


def copy_ini(tmp_path, folder, name, **overrides):
    """The shipped .ini with some options replaced (e.g. a tiny budget)."""
    text = Path(os.path.join(ROOT, folder, name)).read_text()
    for key, value in overrides.items():
        text, count = re.subn(rf"(?m)^{key} *=.*$", f"{key} = {value}", text)
        assert count == 1, key
    (tmp_path / name).write_text(text)
    return name


@pytest.mark.parametrize("folder, ini", [("xhopper", "hopper.ini"), ("xhalfcheetah", "halfcheetah.ini")])
def test_two_generations_of_a_locomotor_write_their_files(tmp_path, folder, ini):
    # 2 pairs x 1 episode + centroid + 3 post-evaluation episodes: <= 800 steps a generation
    name = copy_ini(tmp_path, folder, ini, maxmsteps=0.0008, sampleSize=2, maxsteps=100)
    result = run_es(["-f", name, "-s", "1", "-w", "1"], str(tmp_path))
    assert result.returncode == 0, result.stderr[-2000:]
    assert "gen 2 " in result.stdout
    stats = np.load(tmp_path / "statS1.npy").reshape(-1, 6)
    assert len(stats) >= 2 and stats[-1, 0] >= 800
    genotype = np.load(tmp_path / "bestgS1.npy")
    inputs = {"xhopper": 15, "xhalfcheetah": 26}[folder]
    assert genotype[-inputs:].min() > 0        # the appended stds of the normalisation


def test_balancebot_fitness_improves(tmp_path):
    name = copy_ini(tmp_path, "xbalancebot", "balancebot.ini", maxmsteps=0.08, ntrials=1, nttrials=2,
                    maxsteps=200)
    result = run_es(["-f", name, "-s", "1", "-w", "1"], str(tmp_path))
    assert result.returncode == 0, result.stderr[-2000:]
    stats = np.load(tmp_path / "statS1.npy").reshape(-1, 6)
    assert stats[-1, 2] > stats[0, 2] + 10       # post-evaluated fitness rose during the run


def test_erdpole_two_workers_write_the_same_bytes_as_one(tmp_path):
    files = {}
    for workers in (1, 2):
        folder = tmp_path / f"w{workers}"
        folder.mkdir()
        name = copy_ini(folder, "xdpole", "ErDpole.ini", maxmsteps=0.3, sampleSize=10, nttrials=20,
                        sameenvcond=0)
        result = run_es(["-f", name, "-s", "4", "-w", workers], str(folder))
        assert result.returncode == 0, result.stderr
        files[workers] = [(folder / f).read_bytes() for f in ("statS4.npy", "bestgS4.npy", "centroidS4.npy")]
    assert files[1] == files[2]
