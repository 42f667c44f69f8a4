"""Short training runs from fixed seeds: fitness thresholds, reproducibility, resuming."""
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np

from conftest import BIN, fit_value, run_es, write_ini

CARTPOLE = """[ADAPT]
environment = CartPole-v1
maxmsteps = {budget}
sampleSize = 20
stepsize = 0.01
noiseStdDev = 0.02
saveeach = 1
[POLICY]
ntrials = 3
nttrials = 10
maxsteps = 500
nhiddens = 10
bias = 1
out_type = 3
winit = 1
"""

ACROBOT = """[ADAPT]
environment = Acrobot-v1
maxmsteps = 0.05
sampleSize = 10
stepsize = 0.05
noiseStdDev = 0.02
[POLICY]
ntrials = 1
nttrials = 3
maxsteps = 500
nhiddens = 10
bias = 1
out_type = 3
winit = 1
normalize = 1
clip = 1
"""


def test_cartpole_reaches_maximum_fitness(workdir):
    write_ini(workdir, CARTPOLE.format(budget=0.3))   # seed 1: 500 after 0.21 M steps
    result = run_es(["-f", "test.ini", "-s", "1"], workdir)
    assert result.returncode == 0, result.stderr
    assert fit_value(workdir, 1, "bestgfit") == 500.0
    stats = np.load(os.path.join(workdir, "statS1.npy")).reshape(-1, 6)
    assert stats[-1, 0] >= 300000 and np.all(np.diff(stats[:, 0]) > 0)   # steps column grows
    assert np.all(np.diff(stats[:, 2]) >= 0)                              # bestgfit never drops


def test_acrobot_postevaluated_fitness_and_replay(workdir):
    write_ini(workdir, ACROBOT)
    result = run_es(["-f", "test.ini", "-s", "1"], workdir)
    assert result.returncode == 0, result.stderr
    bestgfit = fit_value(workdir, 1, "bestgfit")
    assert bestgfit > -100
    genotype = np.load(os.path.join(workdir, "bestgS1.npy"))
    # 6 inputs, 10 hidden, 3 outputs: 60 + 30 weights + 13 biases, then 2*6 normalisation values
    assert genotype.shape == (103 + 12,)
    replay = run_es(["-f", "test.ini", "-s", "1", "-t", "bestgS1.npy"], workdir)
    assert replay.returncode == 0, replay.stderr
    assert len(re.findall(r"^Trial \d+ Fit", replay.stdout, re.M)) == 3
    shown = float(re.search(r"Postevaluation: Average Fitness (-?[\d.]+)", replay.stdout).group(1))
    assert shown == round(bestgfit, 2)      # same seed as the post-evaluation: same episodes


def test_same_seed_gives_identical_files(tmp_path):
    outputs = []
    for name in ("a", "b"):
        folder = tmp_path / name
        folder.mkdir()
        write_ini(str(folder), CARTPOLE.format(budget=0.03))
        assert run_es(["-f", "test.ini", "-s", "5"], str(folder)).returncode == 0
        outputs.append([(folder / f).read_bytes() for f in ("statS5.npy", "bestgS5.npy", "centroidS5.npy")])
    assert outputs[0] == outputs[1]


def test_killed_run_resumes_to_the_same_statistics(tmp_path):
    straight, killed = tmp_path / "straight", tmp_path / "killed"
    for folder in (straight, killed):
        folder.mkdir()
        write_ini(str(folder), CARTPOLE.format(budget=0.12))
    assert run_es(["-f", "test.ini", "-s", "3"], str(straight)).returncode == 0

    process = subprocess.Popen([sys.executable, os.path.join(BIN, "es.py"), "-f", "test.ini", "-s", "3"],
                               cwd=killed, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    checkpoint = killed / "checkpointS3.npz"
    deadline = time.time() + 120
    while time.time() < deadline:
        if checkpoint.exists():
            try:
                if int(np.load(checkpoint)["generation"]) >= 3:
                    break
            except (OSError, ValueError, KeyError):
                pass
        time.sleep(0.02)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert int(np.load(checkpoint)["steps"]) < 120000, "the run ended before it could be killed"

    resumed = run_es(["-f", "test.ini", "-s", "3"], str(killed))
    assert resumed.returncode == 0, resumed.stderr
    assert "Resuming seed 3" in resumed.stdout
    for name in ("statS3.npy", "bestgS3.npy", "centroidS3.npy"):
        assert (killed / name).read_bytes() == (straight / name).read_bytes(), name
