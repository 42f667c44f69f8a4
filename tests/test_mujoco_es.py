"""es.py on the MuJoCo locomotors: the compiled twin and Gymnasium's environment write the
same files; the files do not depend on the twin's slots nor on the workers; a killed run
resumes exactly; bad [TASK] input is one line and exit 2."""
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import BIN, run_es, write_ini

pytest.importorskip("mujoco")

HOPPER = """[ADAPT]
environment = Hopper-v5
maxmsteps = {budget}
sampleSize = 10
stepsize = 0.02
noiseStdDev = 0.02
saveeach = 1
[POLICY]
ntrials = 2
nttrials = 3
maxsteps = 1000
nhiddens = {nhiddens}
bias = 1
out_type = 3
winit = 2
wrange = 0.1
normalize = 1
action_noise = {noise}
[TASK]
healthy_reward = 0
posteval_reward = standard
"""
FILES = ("statS1.npy", "bestgS1.npy", "bestS1.npy", "centroidS1.npy")


def hopper_run(folder, budget=0.01, extra="", args=(), nhiddens=0, noise=0):
    os.makedirs(folder, exist_ok=True)
    write_ini(folder, HOPPER.format(budget=budget, nhiddens=nhiddens, noise=noise) + extra)
    result = run_es(["-f", "test.ini", "-s", "1", *args], folder)
    assert result.returncode == 0, result.stderr
    return result


def same_files(a, b):
    return all(open(os.path.join(a, n), "rb").read() == open(os.path.join(b, n), "rb").read() for n in FILES)


def test_the_twin_and_gymnasium_write_the_same_files_and_say_which_ran(tmp_path):
    twin = hopper_run(str(tmp_path / "twin"), args=("-w", "1"))
    gymnasium = hopper_run(str(tmp_path / "gym"), extra="engine = gymnasium\n", args=("-w", "1"))
    assert twin.stdout.splitlines()[0].endswith("engine twin (evomujoco)")
    assert gymnasium.stdout.splitlines()[0].endswith("engine gymnasium")
    assert same_files(str(tmp_path / "twin"), str(tmp_path / "gym"))


def test_the_files_do_not_depend_on_the_slots_nor_on_the_workers(tmp_path):
    """With a hidden layer and action noise (each job's noise stream is its own), every
    episode gathering normalisation statistics with probability 0.01."""
    reference = str(tmp_path / "k1w1")
    hopper_run(reference, budget=0.02, extra="slots = 1\n", args=("-w", "1"), nhiddens=5, noise=1)
    for slots, workers in ((3, 1), (8, 2)):
        folder = str(tmp_path / f"k{slots}w{workers}")
        hopper_run(folder, budget=0.02, extra=f"slots = {slots}\n", args=("-w", str(workers)), nhiddens=5, noise=1)
        assert same_files(folder, reference), (slots, workers)


def test_a_killed_run_resumes_to_the_same_files(tmp_path):
    from test_training import wait_for_generation
    straight, killed = str(tmp_path / "straight"), str(tmp_path / "killed")
    hopper_run(straight, budget=0.06)
    os.makedirs(killed)
    write_ini(killed, HOPPER.format(budget=0.06, nhiddens=0, noise=0))
    process = subprocess.Popen([sys.executable, os.path.join(BIN, "es.py"), "-f", "test.ini", "-s", "1"],
                               cwd=killed, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    checkpoint = tmp_path / "killed" / "checkpointS1.npz"
    wait_for_generation(checkpoint, 3)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert int(np.load(checkpoint)["steps"]) < 0.06e6, "the run ended before it could be killed"
    resumed = run_es(["-f", "test.ini", "-s", "1"], killed)
    assert resumed.returncode == 0 and "Resuming seed 1" in resumed.stdout, resumed.stderr
    assert same_files(killed, straight)


def assert_one_line(result, *words):
    assert result.returncode == 2, result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    for word in words:
        assert word in lines[0], lines[0]


@pytest.mark.parametrize("task, words", [
    ("healthy_rewrd = 0", ["unknown option [TASK] healthy_rewrd for Hopper-v5", "did you mean healthy_reward?"]),
    ("contact_cost_weight = 1", ["unknown option [TASK] contact_cost_weight for Hopper-v5"]),
    ("engine = envpool", ["[TASK] engine = 'envpool'", "twin, gymnasium"]),
    ("healthy_z_range = 0.7", ["[TASK] healthy_z_range", "two numbers"]),
    ("ctrl_cost_weight = lots", ["[TASK] ctrl_cost_weight", "expected a number"]),
    ("slots = 0", ["[TASK] slots must be >= 1"]),
    ("reset_noise_scale = -0.1", ["[TASK] reset_noise_scale must be >= 0"]),
])
def test_bad_task_options_are_one_line(workdir, task, words):
    write_ini(workdir, HOPPER.format(budget=0.01, nhiddens=0, noise=0).replace("healthy_reward = 0", task))
    assert_one_line(run_es(["-f", "test.ini"], workdir), *words)


def test_a_mujoco_task_without_a_twin_says_which_have_one(workdir):
    text = HOPPER.format(budget=0.01, nhiddens=0, noise=0).replace("Hopper-v5", "Swimmer-v5")
    write_ini(workdir, text)
    assert_one_line(run_es(["-f", "test.ini"], workdir), "Swimmer-v5 takes no [TASK] options",
                    "no compiled twin", "Hopper-v5")


NO_MUJOCO = """
import sys


class NoMujoco:   # an import finder that refuses mujoco, as if it were not installed
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] == "mujoco":
            raise ImportError("No module named 'mujoco'")


sys.meta_path.insert(0, NoMujoco())
sys.argv = ["es.py", "-f", "test.ini"]
from evorobotpy.cli import run
run()
"""


def test_without_mujoco_installed_the_task_says_how_to_install_it(workdir):
    write_ini(workdir, HOPPER.format(budget=0.01, nhiddens=0, noise=0))
    result = subprocess.run([sys.executable, "-c", NO_MUJOCO], cwd=workdir, capture_output=True, text=True,
                            timeout=120)
    assert_one_line(result, "Hopper-v5 needs MuJoCo", 'pip install -e ".[mujoco]"')


def test_the_hopper_learns_to_hop_on_the_twin(tmp_path):
    """xmujoco/hopper.ini for 0.12 M steps: trained without the standing bonus, its best
    robot scores on the standard v5 reward well above the 146 of a robot that does
    nothing (it stands until it tips over); 275.8 here."""
    from conftest import ROOT, fit_value
    text = Path(os.path.join(ROOT, "xmujoco", "hopper.ini")).read_text().replace("maxmsteps = 20", "maxmsteps = 0.12")
    write_ini(str(tmp_path), text)
    result = run_es(["-f", "test.ini", "-s", "1", "-w", "1"], str(tmp_path))
    assert result.returncode == 0, result.stderr
    assert fit_value(str(tmp_path), 1, "bestgfit") > 250


@pytest.mark.slow
def test_a_ray_cluster_writes_the_same_files_as_one_process(tmp_path):
    pytest.importorskip("ray", reason="the ray extra is not installed (pip install -e \".[ray]\")")
    hopper_run(str(tmp_path / "serial"), args=("-w", "1"))
    os.makedirs(tmp_path / "ray")
    write_ini(str(tmp_path / "ray"), HOPPER.format(budget=0.01, nhiddens=0, noise=0).replace(
        "[POLICY]", "backend = ray\n[POLICY]"))
    result = run_es(["-f", "test.ini", "-s", "1", "-w", "2"], str(tmp_path / "ray"), timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    assert same_files(str(tmp_path / "serial"), str(tmp_path / "ray"))


def test_posteval_reward_standard_scores_post_evaluations_on_the_v5_defaults(tmp_path):
    """Trained without the healthy bonus, post-evaluated (and replayed) with it: the
    post-evaluation's score is that of a policy made with every default option."""
    from evorobotpy import config, problems
    base = HOPPER.format(budget=0.01, nhiddens=0, noise=0)
    policies = {}
    for name, task in (("trained", "healthy_reward = 0\nposteval_reward = standard"), ("standard", "")):
        path = write_ini(str(tmp_path), base.replace("healthy_reward = 0\nposteval_reward = standard", task),
                         f"{name}.ini")
        policies[name] = problems.make_policy(config.load(path))
    params = np.random.default_rng(3).normal(0, 0.3, policies["trained"].nparams)
    scores = {}
    for name, policy in policies.items():
        policy.set_params(params)
        scores[name] = [policy.rollout(2, 100001, collect=0, posteval=p)[0] for p in (False, True)]
    assert scores["trained"][1] == scores["standard"][0] == scores["standard"][1]
    assert scores["trained"][0] < scores["trained"][1]     # the bonus is missing in training


def test_an_exploding_simulation_ends_its_episodes_alike_on_both_engines(tmp_path, monkeypatch):
    """Start states far out (reset noise 1000, no termination): MuJoCo raises its bad-state
    warnings within a few steps; each episode ends there, with the same return and steps
    on the twin and in Gymnasium's loop, and a finite return."""
    from evorobotpy import experiment, problems
    monkeypatch.chdir(tmp_path)
    outcomes = []
    for engine in ("twin", "gymnasium"):
        write_ini(str(tmp_path), "[ADAPT]\nenvironment = Hopper-v5\n[POLICY]\nntrials = 3\nnhiddens = 0\n"
                  "out_type = 3\nwinit = 2\n[TASK]\nreset_noise_scale = 1000\nterminate_when_unhealthy = 0\n"
                  f"engine = {engine}\n")
        config, _ = experiment.configure(str(tmp_path / "test.ini"))
        policy = problems.make_policy(config)
        policy.reset(1)
        fitness, steps = policy.rollout(3, 5)
        assert policy.unstable_episodes == 3 and steps < 3 * 10, engine
        assert not os.path.exists("MUJOCO_LOG.TXT"), "MuJoCo's warnings are dropped, not logged"
        outcomes.append((float(fitness), steps))
    assert outcomes[0] == outcomes[1] and np.isfinite(outcomes[0][0])
