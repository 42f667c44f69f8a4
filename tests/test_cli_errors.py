"""Bad input to es.py: one clear line on stderr, exit status 2, never a traceback."""
from pathlib import Path

import numpy as np
import pytest

from conftest import run_es, write_ini

CARTPOLE = """[ADAPT]
environment = CartPole-v1
maxmsteps = 0.002
sampleSize = 2
[POLICY]
nhiddens = 3
bias = 1
"""


def assert_clean_error(result, *words):
    assert result.returncode == 2, result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    for word in words:
        assert word in lines[0], lines[0]


@pytest.mark.parametrize("args, words", [
    ([], None),                                          # help, exit 0
    (["-s", "3"], ["-f FILE.ini"]),
    (["-f", "missing.ini"], ["missing.ini", "does not exist"]),
    (["-f", "test.ini", "-s", "0"], ["seed greater than 0"]),
    (["-f", "test.ini", "-s", "x"], ["-s expects an integer"]),
    (["-f", "test.ini", "-a", "Foo"], ["unknown algorithm 'Foo'", "Salimans"]),
    (["-f", "test.ini", "-q"], ["unrecognised argument '-q'"]),
    (["-f", "test.ini", "-t", "nothere.npy"], ["nothere.npy", "does not exist"]),
    (["-f", "test.ini", "-d", "nofolder"], ["nofolder", "does not exist"]),
    (["-f", "test.ini", "-t", "-o", "movie.avi"], [".gif or .mp4"]),
])
def test_command_line_errors(workdir, args, words):
    write_ini(workdir, CARTPOLE)
    result = run_es(args, workdir)
    if words is None:
        assert result.returncode == 0 and "-f FILE" in result.stdout
    else:
        assert_clean_error(result, *words)


@pytest.mark.parametrize("extra, words", [
    ("sampelSize = 3\n", ["test.ini", "[ADAPT] sampelsize", "did you mean sampleSize"]),
    ("environment = NoSuchEnv-v9\n", ["unknown environment 'NoSuchEnv-v9'"]),
    ("algo = xNES\n", ["unknown algorithm 'xNES'"]),
])
def test_ini_errors(workdir, extra, words):
    text = CARTPOLE.replace("[POLICY]", extra + "[POLICY]")
    if extra.startswith("environment"):
        text = text.replace("environment = CartPole-v1\n", "")
    write_ini(workdir, text)
    assert_clean_error(run_es(["-f", "test.ini"], workdir), *words)


def test_policy_file_of_wrong_size_says_both_numbers(workdir):
    write_ini(workdir, CARTPOLE)
    # CartPole: 4 inputs, 3 hidden, 2 outputs, biases -> 3*4 + 2*3 + 3 + 2 = 23 parameters
    np.save(f"{workdir}/wrong.npy", np.zeros(17))
    result = run_es(["-f", "test.ini", "-t", "wrong.npy"], workdir)
    assert_clean_error(result, "wrong.npy", "17", "23")


def test_policy_file_that_is_not_a_genotype(workdir):
    write_ini(workdir, CARTPOLE)
    with open(f"{workdir}/junk.npy", "w") as f:
        f.write("not numpy")
    assert_clean_error(run_es(["-f", "test.ini", "-t", "junk.npy"], workdir), "junk.npy")


def test_unfinished_checkpoint_without_the_queued_post_evaluation(workdir):
    """A checkpoint of an older es.py (no pending_* entries) cannot be resumed: say so."""
    write_ini(workdir, CARTPOLE)
    np.savez(f"{workdir}/checkpointS1.npz", algorithm=np.array("Salimans"), nparams=np.int64(23),
             generation=np.int64(1), steps=np.int64(10), runtime=np.float64(1.0),
             bestfit=np.float64(9.0), bestgfit=np.float64(9.0), bestsol=np.zeros(23),
             bestgsol=np.zeros(23), stats=np.zeros((1, 6)))
    assert_clean_error(run_es(["-f", "test.ini", "-s", "1"], workdir), "checkpointS1.npz",
                       "lacks", "delete it")


def test_resuming_with_other_options_names_them(workdir):
    """A checkpoint records the options that shape the run: resuming it with another .ini
    is refused, naming each difference; a raised budget (maxmsteps) or other workers are
    not differences, so a finished run can be extended."""
    write_ini(workdir, CARTPOLE)
    assert run_es(["-f", "test.ini", "-s", "1"], workdir).returncode == 0
    longer = CARTPOLE.replace("maxmsteps = 0.002", "maxmsteps = 0.004")
    write_ini(workdir, longer.replace("nhiddens = 3", "nhiddens = 3\nnttrials = 2\n")
              .replace("[POLICY]", "pairsameenv = 0\nworkers = 2\n[POLICY]"))
    assert_clean_error(run_es(["-f", "test.ini", "-s", "1"], workdir), "checkpointS1.npz",
                       "[ADAPT] pairsameenv = 1 there, 0 here", "[POLICY] nttrials = 0 there, 2 here",
                       "the .ini that started it")
    write_ini(workdir, longer.replace("[POLICY]", "workers = 2\n[POLICY]"))
    resumed = run_es(["-f", "test.ini", "-s", "1"], workdir)
    assert resumed.returncode == 0 and "Resuming seed 1" in resumed.stdout, resumed.stderr


def test_an_option_the_checkpoint_does_not_record_counts_as_its_default(workdir):
    """A checkpoint written before an option existed: the option had its default then."""
    import json

    from evorobotpy import checkpoints
    from evorobotpy.config import from_options
    config = from_options(environment="CartPole-v1", nhiddens=3)
    record = checkpoints.options_of(config)
    del record["ADAPT"]["pairsameenv"]
    ckpt = {"options": np.array(json.dumps(record))}
    assert checkpoints.option_differences(ckpt, config) == []
    assert checkpoints.option_differences(ckpt, from_options(environment="CartPole-v1", nhiddens=3,
                                                             pairsameenv=0)) == [
        "[ADAPT] pairsameenv = 1 there, 0 here"]
    assert checkpoints.option_differences({}, from_options(environment="Acrobot-v1")) == []   # no record


def test_the_options_left_out_of_the_record_are_options():
    """A misspelt name in NEUTRAL_OPTIONS would leave that option checked by mistake."""
    from evorobotpy import checkpoints
    from evorobotpy.config import SECTIONS
    names = {o.name.lower() for options in SECTIONS.values() for o in options}
    assert names >= checkpoints.NEUTRAL_OPTIONS, checkpoints.NEUTRAL_OPTIONS - names


DISCRIM = """[ADAPT]
environment = ErDiscrim
maxmsteps = 0.01
sampleSize = 2
[POLICY]
ntrials = 1
nttrials = 1
maxsteps = 20
nhiddens = 2
[TASK]
"""


@pytest.mark.parametrize("task, words", [
    ("ir_nosie = 0.1\n", ["[TASK] ir_nosie", "ErDiscrim", "did you mean ir_noise"]),
    ("ir_noise = -1\n", ["[TASK] ir_noise", "ir_noise must be"]),
    ("ir_noise = nan\n", ["[TASK] ir_noise", "finite"]),
    ("ir_noise = lots\n", ["[TASK] ir_noise = 'lots'"]),
    ("ir_rows = sideways\n", ["[TASK] ir_rows", "original", "header"]),
    ("clip_actions = maybe\n", ["[TASK] clip_actions = 'maybe'", "0 or 1"]),
])
def test_task_option_errors(workdir, task, words):
    write_ini(workdir, DISCRIM + task)
    assert_clean_error(run_es(["-f", "test.ini"], workdir), *words)


def test_task_options_of_a_task_without_any(workdir):
    write_ini(workdir, CARTPOLE + "[TASK]\nir_noise = 0.1\n")
    assert_clean_error(run_es(["-f", "test.ini"], workdir), "[TASK] ir_noise", "CartPole-v1 takes no [TASK] options")


def test_task_options_change_the_run(workdir):
    """The same seed gives another run when the options change what the robot senses."""
    fits = {}
    for task in ("", "ir_noise = 0.2\nclip_observations = 1\n"):
        write_ini(workdir, DISCRIM + task)
        result = run_es(["-f", "test.ini", "-s", "1", "-w", "1"], workdir)
        assert result.returncode == 0, result.stderr
        fits[task] = Path(f"{workdir}/S1.fit").read_text().split(" runtime")[0]
    assert len(set(fits.values())) == 2
