"""The C++ random numbers (lib/common/mt64.h, rng.h) against their definitions.

Compiles tests/cpp/rng_check.cpp with the compiler that built the extensions and runs it:
MT19937-64 outputs equal std::mt19937_64's, and batched Gaussian draws equal one-by-one
draws, bit for bit.
"""
import os
import shutil
import subprocess
import sysconfig

import pytest

from conftest import ROOT


def test_rng_matches_its_definitions(tmp_path):
    compiler = os.environ.get("CXX") or sysconfig.get_config_var("CXX") or "c++"
    if not shutil.which(compiler.split()[0]):
        pytest.skip(f"no C++ compiler ({compiler})")
    exe = tmp_path / "rng_check"
    build = subprocess.run(compiler.split() + ["-std=c++17", "-O2", "-ffp-contract=off",
                                               "-I", os.path.join(ROOT, "lib", "common"),
                                               os.path.join(ROOT, "tests", "cpp", "rng_check.cpp"),
                                               "-o", str(exe)], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout
    assert run.stdout.startswith("0 failures")
