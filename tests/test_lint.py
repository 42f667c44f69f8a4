"""The code passes the linter and the type checker configured in pyproject.toml
([tool.ruff]: pycodestyle, pyflakes, bugbear, import order, pyupgrade, simplify;
[tool.mypy]: the public modules)."""
import subprocess
import sys

import pytest

from conftest import ROOT


def test_ruff_finds_nothing():
    pytest.importorskip("ruff", reason="ruff is in the test extra: pip install -e '.[test]'")
    result = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "."], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr


def test_mypy_finds_nothing_in_the_public_modules():
    pytest.importorskip("mypy", reason="mypy is in the test extra: pip install -e '.[test]'")
    # its cache (.mypy_cache) makes every run after the first take about a second
    result = subprocess.run([sys.executable, "-m", "mypy"], cwd=ROOT, capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr
