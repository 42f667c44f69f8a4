"""bin/testnet.py runs from another folder and prints 10 steps."""
import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / "bin" / "testnet.py"


def test_demo_runs_from_any_folder(tmp_path):
    proc = subprocess.run([sys.executable, str(SCRIPT)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert out.startswith("Network 4->10->2 fully recurrent with bias hidden:tanh output:linear")
    assert "204 parameters" in out                 # (10 + 2) biases + 12 * 16 weights
    assert out.count("step ") == 10 and out.count("activation") == 10
