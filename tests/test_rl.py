"""rl.py trains PPO (Stable-Baselines3) from a fixed seed, saves, reloads and replays.

Skipped as a whole when the optional rl extra is not installed.
"""
import csv
import os
import re

import pytest

try:
    import stable_baselines3  # noqa: F401
    import torch  # noqa: F401
except ImportError as err:
    pytest.skip(f"the rl extra is not installed ({err}); pip install torch==2.13.0 && "
                f"pip install -e '.[rl]'", allow_module_level=True)

from conftest import run_script
from evorobotpy import rl
from evorobotpy.errors import UsageError

# PPO settings that solve CartPole-v1 in few steps (8 environments, short rollouts,
# many epochs): with seed 1 the deterministic policy already returns 500 after 20k steps.
CARTPOLE = ["--env", "CartPole-v1", "--num_env", "8", "--n_steps", "32", "--batch_size", "256",
            "--n_epochs", "20", "--lr", "1e-3", "--gamma", "0.98", "--gae_lambda", "0.8",
            "--seed", "1"]
BUDGET = 25600                    # 100 updates
STEPS_PER_UPDATE = 8 * 32
GUARANTEED_COLUMNS = ("time/total_timesteps", "time/iterations", "time/time_elapsed", "time/fps",
                      "rollout/ep_rew_mean", "rollout/ep_len_mean")
TRIAL = re.compile(r"^Trial (\d+) Fit (-?[\d.]+) Steps (\d+)$", re.M)


def trials(output):
    return [(int(k), float(f), int(s)) for k, f, s in TRIAL.findall(output)]


def run_in_process(argv, folder, capsys, monkeypatch):
    """rl.py's main() in this process: the same code path, without importing torch again."""
    monkeypatch.chdir(folder)
    capsys.readouterr()
    assert rl.main([str(a) for a in argv]) == 0
    return capsys.readouterr().out


def read_progress(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def cartpole(tmp_path_factory):
    """One training run shared by the tests below: trained, saved, checkpointed and played."""
    folder = tmp_path_factory.mktemp("ppo_cartpole")
    result = run_script("rl.py", CARTPOLE + ["--num_timesteps", BUDGET, "--save_path", "model",
                                             "--save_interval", "40", "--log_dir", "log",
                                             "--play", "--n_eval_episodes", "5"], cwd=folder)
    assert result.returncode == 0, result.stderr
    return folder, result.stdout


def test_ppo_solves_cartpole(cartpole):
    _, output = cartpole
    played = trials(output)
    assert [k for k, _, _ in played] == [0, 1, 2, 3, 4]
    mean = sum(f for _, f, _ in played) / len(played)
    assert mean >= 475
    assert all(f == s for _, f, s in played)          # CartPole pays 1 per step
    assert f"Postevaluation: Average Fitness {mean:.2f} Total Steps {sum(s for *_, s in played)}" in output


def test_model_and_statistics_are_saved(cartpole):
    folder, _ = cartpole
    assert os.path.isfile(folder / "model.zip")
    assert os.path.isfile(folder / "model.vecnorm.pkl")
    # 100 updates: checkpoints after 40 and 80 (the final model is model.zip)
    names = sorted(os.listdir(folder / "log" / "checkpoints"))
    assert names == ["update00040.vecnorm.pkl", "update00040.zip",
                     "update00080.vecnorm.pkl", "update00080.zip"]


def test_reloaded_model_plays_the_same_episodes(cartpole):
    folder, output = cartpole
    result = run_script("rl.py", ["--env", "CartPole-v1", "--seed", "1", "--load_path", "model.zip",
                                  "--play", "--n_eval_episodes", "5"], cwd=folder)
    assert result.returncode == 0, result.stderr
    assert trials(result.stdout) == trials(output)
    assert "num_timesteps 0" in result.stdout       # loading alone trains nothing


def test_checkpoint_can_be_played(cartpole, capsys, monkeypatch):
    folder, _ = cartpole
    output = run_in_process(["--env", "CartPole-v1", "--load_path", "log/checkpoints/update00040",
                             "--play", "--n_eval_episodes", "2"], folder, capsys, monkeypatch)
    assert [k for k, _, _ in trials(output)] == [0, 1]


def test_progress_csv_has_the_documented_columns(cartpole):
    folder, _ = cartpole
    rows = read_progress(folder / "log" / "progress.csv")
    assert set(GUARANTEED_COLUMNS) <= set(rows[0])
    assert len(rows) == -(-BUDGET // STEPS_PER_UPDATE)            # one row per update
    steps = [int(r["time/total_timesteps"]) for r in rows]
    assert steps == [STEPS_PER_UPDATE * (i + 1) for i in range(len(rows))]
    assert [int(r["time/iterations"]) for r in rows] == list(range(1, len(rows) + 1))
    returns = [float(r["rollout/ep_rew_mean"]) for r in rows]
    assert all(1 <= x <= 500 for x in returns)
    assert returns[-1] > returns[0] + 100                         # it learned
    lengths = [float(r["rollout/ep_len_mean"]) for r in rows]
    assert lengths == pytest.approx(returns)                      # reward 1 per step


def test_plotrl_saves_a_png(cartpole):
    folder, _ = cartpole
    result = run_script("plotrl.py", ["-o", "curve.png", "log/progress.csv"], cwd=folder)
    assert result.returncode == 0, result.stderr
    with open(folder / "curve.png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_training_is_deterministic(cartpole, tmp_path):
    """A short run from the same seed logs the same losses and returns as the first
    updates of the long one (the learning rate is constant, so the budget does not matter)."""
    folder, _ = cartpole
    result = run_script("rl.py", CARTPOLE + ["--num_timesteps", 4 * STEPS_PER_UPDATE, "--log_dir", "short"],
                        cwd=tmp_path)
    assert result.returncode == 0, result.stderr

    def without_times(rows):
        return [{k: v for k, v in row.items() if v != "" and not k.startswith("time/")} for row in rows]

    short = without_times(read_progress(tmp_path / "short" / "progress.csv"))
    long = without_times(read_progress(folder / "log" / "progress.csv"))[:4]
    assert len(short) == 4 and "train/loss" in short[-1]
    assert short == long


def test_statistics_file_of_another_environment_is_rejected(cartpole, monkeypatch):
    folder, _ = cartpole
    monkeypatch.chdir(folder)
    with pytest.raises(UsageError, match="model.vecnorm.pkl does not match this environment"):
        rl.main(["--env", "Acrobot-v1", "--load_path", "model", "--play"])


def test_import_option_registers_an_environment(tmp_path, capsys, monkeypatch):
    """--import MODULE: ids registered by any module can be trained and played."""
    import gymnasium as gym
    (tmp_path / "short_cartpole.py").write_text(
        "import gymnasium as gym\n"
        "gym.register('ShortCartPole-v0', entry_point='gymnasium.envs.classic_control:CartPoleEnv',\n"
        "             max_episode_steps=30)\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        output = run_in_process(["--import", "short_cartpole", "--env", "ShortCartPole-v0",
                                 "--num_timesteps", 64, "--n_steps", 64, "--n_epochs", 1,
                                 "--num_layers", 1, "--num_hidden", 8, "--play", "--n_eval_episodes", 2,
                                 "--log_dir", "log"], tmp_path, capsys, monkeypatch)
    finally:
        gym.registry.pop("ShortCartPole-v0", None)
    assert "PPO 1x8 tanh" in output
    played = trials(output)
    assert len(played) == 2 and all(steps <= 30 for _, _, steps in played)
