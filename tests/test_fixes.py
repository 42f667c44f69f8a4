"""Fixes of issue 11, item 7: workers = 0 counts the usable cores, numeric options must
be finite and sizes non-zero, es.py's help lists every option, rl.py takes the
baselines' command lines."""
import os
import subprocess
import sys
import types

import pytest

from conftest import ROOT, run_es, write_ini
from evorobotpy import config, evaluators
from evorobotpy.errors import UsageError

MINIMAL = "[ADAPT]\nenvironment = CartPole-v1\n"


def test_workers_zero_counts_the_cores_this_process_may_use():
    code = ("import os; os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]}); "
            "from evorobotpy import evaluators; print(evaluators.usable_cores())")
    if not hasattr(os, "sched_setaffinity"):
        pytest.skip("no CPU affinity on this system")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "1"


def test_workers_zero_on_one_usable_core_evaluates_in_this_process(monkeypatch):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {3}, raising=False)
    cfg = types.SimpleNamespace(adapt=types.SimpleNamespace(backend="processes"))
    policy = object()
    evaluator = evaluators.make_evaluator(cfg, policy, 0)
    assert type(evaluator).__name__ == "SerialEvaluator" and evaluator.policy is policy


@pytest.mark.parametrize("line", ["maxmsteps = nan", "stepsize = inf", "noiseStdDev = -inf",
                                  "saveeach = NaN"])
def test_numeric_options_must_be_finite(workdir, line):
    with pytest.raises(UsageError, match="expected a finite number"):
        config.load(write_ini(workdir, MINIMAL + line + "\n"))


@pytest.mark.parametrize("architecture, ok", [(0, True), (1, False), (2, True), (3, False)])
def test_zero_hidden_units_only_where_a_network_remains(workdir, architecture, ok):
    text = MINIMAL + f"[POLICY]\nnhiddens = 0\narchitecture = {architecture}\n"
    if ok:
        assert config.load(write_ini(workdir, text)).policy.nhiddens == 0
    else:
        with pytest.raises(UsageError, match=f"nhiddens must be >= 1 with architecture = {architecture}"):
            config.load(write_ini(workdir, text))


def test_a_non_finite_option_is_one_line_and_exit_2(workdir):
    write_ini(workdir, MINIMAL + "maxmsteps = inf\n")
    result = run_es(["-f", "test.ini", "-s", "1"], workdir)
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
    assert "maxmsteps = 'inf': expected a finite number" in result.stderr


def test_es_py_without_arguments_lists_every_option(workdir):
    result = run_es([], workdir)
    assert result.returncode == 0
    for section, options in config.SECTIONS.items():
        assert f"[{section}]" in result.stdout
        for option in options:
            line = next(li for li in result.stdout.splitlines() if li.strip().startswith(option.name + " "))
            assert option.type_name in line and option.default_text in line and option.help in line


def test_rl_takes_the_baselines_network_and_log_variables(monkeypatch, tmp_path):
    from evorobotpy import rl
    monkeypatch.setenv("OPENAI_LOGDIR", str(tmp_path / "logs"))
    monkeypatch.setenv("OPENAI_LOG_FORMAT", "csv")
    args = rl.parse_arguments(["--alg=ppo2", "--env=CartPole-v1", "--network=mlp", "--num_timesteps=1e4"])
    assert args.log_dir == str(tmp_path / "logs") and args.log_format == ["csv"]
    args = rl.parse_arguments(["--env=CartPole-v1", "--log_dir", "here"])
    assert args.log_dir == "here"                      # the option wins over the variable
    monkeypatch.delenv("OPENAI_LOGDIR")
    monkeypatch.delenv("OPENAI_LOG_FORMAT")
    args = rl.parse_arguments(["--env=CartPole-v1"])
    assert args.log_dir == "ppo_CartPole-v1_s1" and args.log_format == ["stdout", "csv"]


@pytest.mark.parametrize("argv, environ, words", [
    (["--env=CartPole-v1", "--network=cnn"], {}, ["--network cnn", "only mlp"]),
    (["--env=CartPole-v1"], {"OPENAI_LOG_FORMAT": "csv,xml"}, ["OPENAI_LOG_FORMAT=csv,xml", "stdout, log, csv"]),
])
def test_rl_refuses_what_it_cannot_do_in_one_line(workdir, argv, environ, words):
    env = dict(os.environ, **environ)
    result = subprocess.run([sys.executable, os.path.join(ROOT, "bin", "rl.py"), *argv], cwd=workdir,
                            env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1, result.stderr
    for word in words:
        assert word in result.stderr


@pytest.mark.parametrize("script", ["setupevonet.py", "setupErDiscrim.py", "setupErDpole.py",
                                    "setupErPredprey.py"])
def test_the_original_per_module_build_commands_say_what_to_run(script):
    result = subprocess.run([sys.executable, script, "build_ext", "--inplace"], cwd=os.path.join(ROOT, "lib"),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.startswith(f"{script}: ") and "pip install -e ." in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("algo, columns", [
    ("Salimans", ["avg", "centroid", "bestsam"]),
    ("SSS", ["bestsam", "gfit", "avg"]),
])
def test_statS_csv_holds_the_rows_of_statS_npy_with_named_columns(workdir, algo, columns):
    import csv

    import numpy as np
    write_ini(workdir, MINIMAL + f"algo = {algo}\nmaxmsteps = 0.004\nsampleSize = 4\nevalCenter = 0\n"
                                 "[POLICY]\nntrials = 1\nnttrials = 2\nmaxsteps = 100\nnhiddens = 3\n")
    result = run_es(["-f", "test.ini", "-s", "2", "-w", "1"], workdir)
    assert result.returncode == 0, result.stderr
    stats = np.load(os.path.join(workdir, "statS2.npy")).reshape(-1, 6)
    with open(os.path.join(workdir, "statS2.csv"), newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["generation", "steps", "bestfit", "bestgfit", *columns, "seconds"]
    table = np.array([[float(x) for x in row] for row in rows[1:]])
    assert np.array_equal(table[:, 0], np.arange(1, len(stats) + 1))
    assert np.array_equal(table[:, 1:-1], stats, equal_nan=True)  # exactly, NaN included
    assert rows[1][1] == str(int(stats[0, 0]))                      # whole numbers stay whole
    seconds = table[:, -1]                                          # the run's time: rising, and no more than it took
    with open(os.path.join(workdir, "S2.fit")) as f:
        fit_runtime = float(f.read().split("runtime")[1])
    assert np.all(seconds >= 0) and np.all(np.diff(seconds) >= 0) and seconds[-1] <= fit_runtime + 0.01
