"""Shared test helpers: run the scripts of bin/ as a user does, import an exercise script."""
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
EXERCISES = os.path.join(ROOT, "exercises")
# Measured data beside the checkout (../shared/data, each folder with its README); tests
# that read it skip, saying why, when it is absent.
SHARED_DATA = os.path.join(os.path.dirname(ROOT), "shared", "data")
# runs committed with their checkpoints to be resumed (xmujoco/README.md): (folder, seed),
# not shipped robots yet
RUNS_UNDER_WAY: set[tuple[str, int]] = set()


def run_script(script, args, cwd, timeout=600):
    """Run bin/<script> with `args` in `cwd`; returns the CompletedProcess (text output)."""
    return subprocess.run([sys.executable, os.path.join(BIN, script), *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def import_exercise(name):
    """exercises/<name>.py imported as module `name`, by its path: the exercises are scripts,
    not a package. Imported once; an exercise that imports another finds it if that one was
    imported first."""
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, os.path.join(EXERCISES, name + ".py"))
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]


def run_es(args, cwd, timeout=600):
    return run_script("es.py", args, cwd, timeout)


def fit_value(folder, seed, key):
    """A number of the S<seed>.fit line, e.g. fit_value(folder, 1, "bestgfit")."""
    text = Path(os.path.join(folder, f"S{seed}.fit")).read_text()
    return float(re.search(rf"{key} (-?[\d.]+)", text).group(1))


def write_ini(folder, text, name="test.ini"):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        f.write(text)
    return path


@pytest.fixture
def workdir(tmp_path):
    return str(tmp_path)
