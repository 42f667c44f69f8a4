"""Exercise 7 end to end on a tiny budget: ES and PPO on the hopper, one plot."""
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT

try:
    import stable_baselines3  # noqa: F401
except ImportError as err:
    pytest.skip(f"the rl extra is not installed ({err}); pip install torch==2.13.0 && "
                f"pip install -e '.[rl]'", allow_module_level=True)

from evorobotpy import plotrl  # noqa: E402

EXERCISE = os.path.join(ROOT, "exercises", "ex7_es_vs_ppo.py")


def test_tiny_es_vs_ppo_run(tmp_path):
    out = tmp_path / "ex7"
    result = subprocess.run([sys.executable, EXERCISE, "--tiny", "--out", str(out)], capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    ini = (out / "es" / "experiment.ini").read_text()
    assert "maxmsteps = 0.004" in ini and "environment = evorobotpy/HopperBulletEnv-v0" in ini
    stats = np.load(out / "es" / "statS1.npy").reshape(-1, 6)
    assert len(stats) >= 2 and 4000 <= stats[-1, 0] < 6000      # the ES budget was used, not more
    steps, returns = plotrl.load_progress(out / "ppo" / "progress.csv")
    assert steps[-1] == 4096                                      # 16 PPO updates of 256 steps
    assert len(returns) == 16 and all(r > 0 for r in returns)
    with open(out / "es_vs_ppo.png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert "ES  final steps" in result.stdout and "PPO final steps 4096" in result.stdout


def test_refuses_a_used_output_folder(tmp_path):
    (tmp_path / "old.txt").write_text("results of another run")
    result = subprocess.run([sys.executable, EXERCISE, "--tiny", "--out", str(tmp_path)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert "is not empty" in result.stderr
