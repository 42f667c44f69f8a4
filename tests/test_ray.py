"""The Ray backend: a local Ray instance with 2 CPUs writes the same files as one process."""
import pytest

from conftest import run_es, write_ini

pytest.importorskip("ray", reason="the ray extra is not installed (pip install -e \".[ray]\")")

CARTPOLE = """[ADAPT]
environment = CartPole-v1
maxmsteps = 0.03
sampleSize = 6
{backend}
[POLICY]
ntrials = 2
nttrials = 2
maxsteps = 300
nhiddens = 5
bias = 1
out_type = 3
normalize = 1
"""


def test_ray_backend_matches_one_process(tmp_path):
    files = {}
    for name, backend, workers in (("serial", "", 1), ("ray", "backend = ray", 2)):
        folder = tmp_path / name
        folder.mkdir()
        write_ini(str(folder), CARTPOLE.format(backend=backend))
        result = run_es(["-f", "test.ini", "-s", "3", "-w", workers], str(folder), timeout=300)
        assert result.returncode == 0, result.stderr[-2000:]
        files[name] = [(folder / f).read_bytes() for f in ("statS3.npy", "bestgS3.npy", "centroidS3.npy")]
    assert files["serial"] == files["ray"]
