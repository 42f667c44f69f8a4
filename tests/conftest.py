"""Shared test helpers: the bin/ folder on sys.path and a way to run es.py as a user does."""
import os
import re
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
if BIN not in sys.path:
    sys.path.insert(0, BIN)


def run_script(script, args, cwd, timeout=600):
    """Run bin/<script> with `args` in `cwd`; returns the CompletedProcess (text output)."""
    return subprocess.run([sys.executable, os.path.join(BIN, script), *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def run_es(args, cwd, timeout=600):
    return run_script("es.py", args, cwd, timeout)


def fit_value(folder, seed, key):
    """A number of the S<seed>.fit line, e.g. fit_value(folder, 1, "bestgfit")."""
    text = open(os.path.join(folder, f"S{seed}.fit")).read()
    return float(re.search(rf"{key} (-?[\d.]+)", text).group(1))


def write_ini(folder, text, name="test.ini"):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        f.write(text)
    return path


@pytest.fixture
def workdir(tmp_path):
    return str(tmp_path)
