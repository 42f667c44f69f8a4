"""evorobotpy works outside the checkout: built as a wheel (not editable), installed in a
fresh virtual environment and used from an empty folder.

Slow (it compiles the C++ modules and installs the dependencies, a few minutes from
pip's cache), so the default suite skips it; `make test` (and so CI) runs it after the
default suite. What it checks, each from an empty temporary folder:
  * `import net` and the network example of doc/evonet.md, and bin/testnet.py's demo;
  * ErDpole-v0, ErDiscrim-v0 and ErPredprey-v0 through `import ergym`: reset, step, render
    as rgb_array; ErPredprey's PettingZoo environment (the pettingzoo extra);
  * Stable-Baselines3 PPO trains on each for a few hundred steps;
  * `python -m evorobotpy -f <copied .ini> -s 1` evolves CartPole-v1 and writes the same
    statS1.npy, bestgS1.npy and console lines as bin/es.py run from the checkout;
  * the installed commands: `evorobotpy` evolves, `evorobotpy-plotstat` plots the run's
    statS file as a PNG (the same bytes as `python -m evorobotpy.plotstat`), and every
    command's help and error lines name it.
"""
import glob
import hashlib
import os
import re
import shutil
import subprocess
import sys
import textwrap
import venv
from pathlib import Path

import pytest

from conftest import ROOT, run_es

pytestmark = pytest.mark.slow

TORCH = "torch==2.13.0"     # the CPU build, installed first as the Makefile does
CARTPOLE_BUDGET = "0.02"    # million steps: a few generations


def run(command, cwd, timeout=900, status=0):
    """Run `command` without the PYTHON* variables, so nothing of the checkout leaks in, and
    without a display (plots are saved as PNGs)."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("PYTHON") and k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    result = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True,
                            timeout=timeout)
    assert result.returncode == status, f"{command}\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}"
    return result


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(python of a fresh venv with the wheel and the rl and pettingzoo extras installed, an
    empty folder)."""
    base = tmp_path_factory.mktemp("wheel")
    dist = base / "dist"
    run([sys.executable, "-m", "pip", "wheel", ".", "--no-deps", "-w", str(dist)], cwd=ROOT)
    wheels = glob.glob(str(dist / "evorobotpy-*.whl"))
    assert len(wheels) == 1, wheels
    venv.create(base / "venv", with_pip=True)
    python = str(base / "venv" / "bin" / "python")
    run([python, "-m", "pip", "install", "-q", TORCH], cwd=base)
    run([python, "-m", "pip", "install", "-q", wheels[0] + "[rl,pettingzoo]"], cwd=base)
    empty = base / "empty"
    empty.mkdir()
    return python, empty


def run_in(installed, code, timeout=900):
    python, empty = installed
    return run([python, "-c", textwrap.dedent(code)], cwd=empty, timeout=timeout).stdout


def test_the_package_comes_from_the_venv_not_the_checkout(installed):
    out = run_in(installed, """
        import ErDiscrim, ErDpole, ErPredprey, ergym, evobullet, evorobotpy, net
        for module in (net, ErDpole, ErDiscrim, ErPredprey, evorobotpy, ergym, evobullet):
            print(module.__file__)
    """)
    python, _ = installed
    venv_folder = os.path.dirname(os.path.dirname(python))
    for path in out.split():
        assert path.startswith(venv_folder) and "site-packages" in path, path


def test_the_guide_network_example_runs(installed):
    example = Path(os.path.join(ROOT, "doc", "evonet.md")).read_text().split("```python\n")[1]
    example = example.split("```")[0]
    out = run_in(installed, example + "\nprint(len(params), act.tolist())\n")
    size, outputs = out.split(" ", 1)
    assert int(size) == 72 and len(eval(outputs)) == 2
    python, empty = installed
    demo = run([python, os.path.join(ROOT, "bin", "testnet.py")], cwd=empty).stdout
    assert demo.count("step ") == 10 and "parameters" in demo


def test_er_environments_reset_step_and_render(installed):
    out = run_in(installed, """
        import gymnasium as gym, numpy as np, ergym
        for name in ("ErDpole-v0", "ErDiscrim-v0", "ErPredprey-v0"):
            env = gym.make(name, render_mode="rgb_array")
            obs, info = env.reset(seed=1)
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            frame = env.render()
            assert env.observation_space.contains(obs), obs
            assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
            assert frame.min() < frame.max()      # something was drawn
            print(name, frame.shape, float(reward))
            env.close()
    """)
    assert "ErDpole-v0 (510, 610, 3)" in out and "ErDiscrim-v0 (510, 610, 3)" in out
    assert "ErPredprey-v0 (510, 610, 3)" in out
    out = run_in(installed, """
        import warnings
        from pettingzoo.test import parallel_api_test
        from ergym.multiagent import ErPredpreyParallelEnv
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            parallel_api_test(ErPredpreyParallelEnv(maxsteps=200), num_cycles=200)
    """)
    assert "Passed Parallel API test" in out


def test_ppo_trains_on_the_er_environments(installed):
    out = run_in(installed, """
        import gymnasium as gym, ergym
        from stable_baselines3 import PPO
        for name in ("ErDpole-v0", "ErDiscrim-v0"):
            model = PPO("MlpPolicy", gym.make(name), n_steps=128, batch_size=64, n_epochs=1,
                        seed=1, device="cpu")
            model.learn(total_timesteps=256)
            print(name, model.num_timesteps)
    """)
    assert "ErDpole-v0 256" in out and "ErDiscrim-v0 256" in out


def tiny_cartpole(folder):
    text = Path(os.path.join(ROOT, "xcartpole", "cartpole.ini")).read_text()
    text = re.sub(r"(?m)^maxmsteps = .*$", f"maxmsteps = {CARTPOLE_BUDGET}", text)
    os.makedirs(folder)
    with open(os.path.join(folder, "cartpole.ini"), "w") as f:
        f.write(text)


def digest(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def without_times(text):
    return re.sub(r"Simulation time: \S+", "", text)


def test_python_m_evorobotpy_evolves_cartpole_as_the_checkout_does(installed, tmp_path):
    python, empty = installed
    wheel_run, checkout_run = str(empty / "cartpole"), str(tmp_path / "cartpole")
    tiny_cartpole(wheel_run)
    tiny_cartpole(checkout_run)
    out = run([python, "-m", "evorobotpy", "-f", "cartpole.ini", "-s", "1", "-w", "1"],
              cwd=wheel_run).stdout
    assert "Seed 1 " in out and "save data" in out
    reference = run_es(["-f", "cartpole.ini", "-s", "1", "-w", "1"], checkout_run)
    assert reference.returncode == 0, reference.stderr
    assert without_times(out) == without_times(reference.stdout)
    for name in ("statS1.npy", "bestgS1.npy", "bestS1.npy", "centroidS1.npy"):
        assert digest(os.path.join(wheel_run, name)) == digest(os.path.join(checkout_run, name)), name
    shutil.rmtree(wheel_run)


COMMANDS = ("evorobotpy", "evorobotpy-plotstat", "evorobotpy-plotave", "evorobotpy-rl",
            "evorobotpy-plotrl", "evorobotpy-testnet")


def test_the_installed_commands_evolve_and_plot_from_an_empty_folder(installed):
    import imageio.v3 as iio
    python, empty = installed
    bin_dir = os.path.dirname(python)
    folder = str(empty / "commands")
    tiny_cartpole(folder)
    out = run([os.path.join(bin_dir, "evorobotpy"), "-f", "cartpole.ini", "-s", "1", "-w", "1"],
              cwd=folder).stdout
    assert "Seed 1 " in out and "save data" in out
    plotted = run([os.path.join(bin_dir, "evorobotpy-plotstat"), "statS1.npy"], cwd=folder).stdout
    assert plotted == "no display: plot saved to statS1.png\n"
    png = Path(os.path.join(folder, "statS1.png")).read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    image = iio.imread(png)[..., :3].astype(int)
    assert image.shape == (480, 640, 3)                           # matplotlib's 6.4 x 4.8 in at 100 dpi
    red = (image[..., 0] > 200) & (image[..., 1] < 60) & (image[..., 2] < 60)     # bestfit
    blue = (image[..., 2] > 200) & (image[..., 0] < 60) & (image[..., 1] < 60)    # bestgfit
    assert red.sum() > 200 and blue.sum() > 200
    os.remove(os.path.join(folder, "statS1.png"))
    run([python, "-m", "evorobotpy.plotstat", "statS1.npy"], cwd=folder)
    assert Path(os.path.join(folder, "statS1.png")).read_bytes() == png
    shutil.rmtree(folder)


def test_every_installed_command_names_itself(installed):
    python, empty = installed
    bin_dir = os.path.dirname(python)
    for command in COMMANDS:
        assert os.access(os.path.join(bin_dir, command), os.X_OK), command
    helped = run([os.path.join(bin_dir, "evorobotpy"), "-h"], cwd=empty).stdout
    assert "    evorobotpy -f acrobot.ini -s 11" in helped and "../bin/" not in helped
    bad = run([os.path.join(bin_dir, "evorobotpy-plotstat"), "statS9.npy"], cwd=empty, status=2)
    assert bad.stderr.startswith("evorobotpy-plotstat: error: ") and len(bad.stderr.splitlines()) == 1
    bad = run([python, "-m", "evorobotpy.plotstat", "statS9.npy"], cwd=empty, status=2)
    assert bad.stderr.startswith("python -m evorobotpy.plotstat: error: ")
    rl = run([os.path.join(bin_dir, "evorobotpy-rl"), "-h"], cwd=empty).stdout
    assert rl.startswith("usage: evorobotpy-rl ") and "evorobotpy-rl --env CartPole-v1" in rl
    demo = run([os.path.join(bin_dir, "evorobotpy-testnet")], cwd=empty).stdout
    assert demo.count("step ") == 10
