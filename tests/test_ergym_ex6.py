"""Exercise 6 (exercises/ex6_discrim.py): its pieces and a tiny end-to-end run."""
import configparser
import os
import re
import subprocess
import sys

import pytest

from conftest import EXERCISES, ROOT, import_exercise

ex6_discrim = import_exercise("ex6_discrim")


def test_experiment_file_is_the_shipped_one_with_the_changes(tmp_path):
    path = ex6_discrim.write_experiment(str(tmp_path / "e.ini"), 0.5, hiddens=4, architecture=1,
                                        overrides={("ADAPT", "stepsize"): 0.05})
    written, shipped = configparser.ConfigParser(), configparser.ConfigParser()
    written.read(path)
    shipped.read(ex6_discrim.BASE_INI)
    assert written["ADAPT"]["maxmsteps"] == "0.5" and written["ADAPT"]["stepsize"] == "0.05"
    assert written["POLICY"]["nhiddens"] == "4" and written["POLICY"]["architecture"] == "1"
    for option in ("environment", "sampleSize", "noiseStdDev"):
        assert written["ADAPT"][option] == shipped["ADAPT"][option]
    for option in ("ntrials", "nttrials", "maxsteps", "action_noise"):
        assert written["POLICY"][option] == shipped["POLICY"][option]
    short = configparser.ConfigParser()
    short.read(ex6_discrim.write_experiment(str(tmp_path / "s.ini"), 10))    # the short-run default
    assert short["ADAPT"]["stepsize"] == short["ADAPT"]["noiseStdDev"] == "0.05"


def test_test_episodes_match_es_py_and_report_final_distances(tmp_path):
    ini = ex6_discrim.write_experiment(str(tmp_path / "e.ini"), 0.1)
    policy = ex6_discrim.make_discrim_policy(ini, None, seed=3)
    results = ex6_discrim.test_episodes(policy, 3, ntrials=5)
    # the same episodes as the compiled loop of es.py -t (seed + 100000)
    policy.reset(3)
    mean, steps = policy.rollout(5, 3 + 100000, collect=False)
    assert sum(r for r, _, _ in results) / 5 == pytest.approx(mean, abs=1e-12)
    assert sum(s for _, s, _ in results) == steps
    # the last distance is the task's: robot and cylinder positions after the last step
    (x, y, _), (cx, cy, _) = policy.env.pose(), policy.env.cylinder()
    assert results[-1][2] == pytest.approx(((x - cx) ** 2 + (y - cy) ** 2) ** 0.5)
    assert ex6_discrim.near_fraction([(0, 1, 99.9), (0, 1, 100.0), (0, 1, 150), (0, 1, 20)]) == 0.5
    noisy = ex6_discrim.test_episodes(policy, 3, ntrials=5, test_noise=0.2)
    assert noisy != results


def test_script_runs_a_tiny_experiment(tmp_path):
    out = subprocess.run([sys.executable, os.path.join(EXERCISES, "ex6_discrim.py"), "--budget", "0.02",
                          "--episodes", "3", "--outdir", str(tmp_path)], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    assert len(re.findall(r"^test episode", out.stdout, re.M)) == 3
    assert re.search(r"near the cylinder at the end of \d of 3 test episodes", out.stdout)
    assert os.path.isfile(tmp_path / "bestgS1.npy")
    again = subprocess.run([sys.executable, os.path.join(EXERCISES, "ex6_discrim.py"), "--genotype",
                            str(tmp_path / "bestgS1.npy"), "--episodes", "3", "--test-noise", "0.1"],
                           cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr
    assert "extra sensor noise 0.1" in again.stdout
