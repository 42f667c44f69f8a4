"""balance-bot installs as a package of its own, and its tests pass against the installed copy."""
import site
import subprocess
import sys
import venv
from pathlib import Path

BALANCE_BOT = Path(__file__).resolve().parent.parent / "balance-bot"


def run(command, **kwargs):
    result = subprocess.run([str(c) for c in command], capture_output=True, text=True, timeout=300, **kwargs)
    assert result.returncode == 0, f"{command}\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}"
    return result.stdout


def build_tools_present():
    """setuptools >= 70.1 builds wheels by itself; older ones need the wheel package."""
    try:
        import setuptools
    except ImportError:
        return False
    try:
        import wheel  # noqa: F401
        return True
    except ImportError:
        major, minor = (int(part) for part in setuptools.__version__.split(".")[:2])
        return (major, minor) >= (70, 1)


def test_balance_bot_installs_into_a_new_venv_and_passes_its_tests_there(tmp_path):
    wheels = tmp_path / "wheels"
    # build with the tools at hand when possible, else let pip fetch them
    isolation = ["--no-build-isolation"] if build_tools_present() else []
    run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", wheels, *isolation, BALANCE_BOT])
    (wheel,) = wheels.glob("balance_bot-*.whl")

    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=False)
    new_python = env_dir / "bin" / "python"
    new_site = Path(run([new_python, "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"]).strip())
    # The dependencies (gymnasium, pybullet, numpy, pytest) come from this interpreter,
    # placed after the new venv's own packages so that the installed copy wins.
    (new_site / "outer_packages.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    run([sys.executable, "-m", "pip", "--python", new_python, "install", "--no-deps", "--no-index", "-q", wheel])

    where = run([new_python, "-c", "import balance_bot, pathlib; print(pathlib.Path(balance_bot.__file__).parent)"],
                cwd=tmp_path).strip()
    assert Path(where) == new_site / "balance_bot"
    assert (new_site / "balance_bot" / "data" / "balancebot.urdf").is_file()
    output = run([new_python, "-m", "pytest", "-q", "-p", "no:cacheprovider", BALANCE_BOT / "tests"], cwd=tmp_path)
    assert " passed" in output and "failed" not in output
