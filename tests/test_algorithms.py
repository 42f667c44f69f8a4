"""SSS, the hill climber and CMA-ES solve CartPole from fixed seeds within small budgets."""
import os
import re
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, run_es

CARTPOLE = os.path.join(ROOT, "xcartpole")


def ini_with_budget(tmp_path, name, budget):
    text = Path(os.path.join(CARTPOLE, name)).read_text()
    text = re.sub(r"(?m)^maxmsteps = .*$", f"maxmsteps = {budget}", text)
    (tmp_path / name).write_text(text)
    return name


# seed 3 reaches 500 after 24 k (SSS), 27 k (hill climber) and 22 k (CMA-ES) steps
@pytest.mark.parametrize("ini, algo, budget", [
    ("cartpole-sss.ini", None, 0.04),
    ("cartpole-hc.ini", None, 0.04),
    ("cartpole-sss.ini", "CMAES", 0.04),     # -a overrides the .ini's algo
])
def test_solves_cartpole(tmp_path, ini, algo, budget):
    args = ["-f", ini_with_budget(tmp_path, ini, budget), "-s", "3", "-w", "1"] + (["-a", algo] if algo else [])
    result = run_es(args, str(tmp_path))
    assert result.returncode == 0, result.stderr
    fit = Path(tmp_path / "S3.fit").read_text()
    assert float(re.search(r"bestgfit (\S+)", fit).group(1)) == 500.0
    stats = np.load(tmp_path / "statS3.npy").reshape(-1, 6)
    assert np.all(stats[:, 3] <= stats[:, 1] + 1e-9)      # a generation's best <= the best so far
    header = {"cartpole-sss.ini": "SSS: seed 3", "cartpole-hc.ini": "ssshc: seed 3"}.get(ini)
    if algo:
        header = "CMAES: seed 3"
    assert header in result.stdout


def test_sss_odd_population_is_refused(tmp_path):
    text = Path(os.path.join(CARTPOLE, "cartpole-sss.ini")).read_text().replace("sampleSize = 10", "sampleSize = 7")
    (tmp_path / "odd.ini").write_text(text)
    result = run_es(["-f", "odd.ini", "-s", "1", "-w", "1"], str(tmp_path))
    assert result.returncode == 2 and "even population" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_sss_generation_best_is_the_real_maximum(tmp_path):
    from evorobotpy.config import from_options
    from evorobotpy.runner import Runner
    from evorobotpy.sss import SSS
    from fake_policy import QuadraticPolicy
    config = from_options("t.ini", environment="Quadratic", algo="SSS", maxmsteps=1.0, samplesize=6,
                          noisestddev=0.1, sameenvcond=0, saveeach=60.0)
    policy = QuadraticPolicy(3, ntrials=1, nttrials=4)
    algo = Runner(SSS, policy, config, seed=3, outdir=str(tmp_path))
    algo.optimizer.population += np.random.default_rng(0).standard_normal(algo.optimizer.population.shape)
    before = algo.optimizer.population.copy()
    algo.generation_count = 0
    row, _ = algo.run_one_generation()
    fitness = [policy.fitness(x) for x in before]
    order = np.argsort(-np.array(fitness), kind="stable")
    assert row[3] == pytest.approx(max(fitness))
    assert policy.seeds[6][1] == 4                       # post-evaluation uses nttrials episodes
    for i in range(3):                                   # better half kept, worse half replaced
        assert np.array_equal(algo.optimizer.population[order[i]], before[order[i]])
        assert not np.array_equal(algo.optimizer.population[order[3 + i]], before[order[3 + i]])


def test_every_algorithm_runs_on_the_one_generation_loop():
    """The bookkeeping of a run is written once (evorobotpy.runs.Run): each algorithm's run
    supplies its generations, files and state, never a loop, checkpoint or resume of its own."""
    from evorobotpy import algorithms, runs
    bookkeeping = ("run", "loop", "save", "save_checkpoint", "resume", "record", "fold", "runtime")
    for name, algorithm in algorithms.BUILT_IN.items():
        run_class = getattr(algorithm.make_run, "func", algorithm.make_run)
        assert issubclass(run_class, runs.Run), name
        assert [m for m in bookkeeping if m in vars(run_class)] == [], name
