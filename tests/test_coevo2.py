"""coevo2 on ErPredprey: the selection and replacement rules on hand-made matrices, short
seeded runs (snapshot shapes, reproducibility, resuming, workers), and the P-/p-/m-/c-
test commands checked against a direct re-evaluation of the matches."""
import os
import re
import shutil

import numpy as np
import pytest

from conftest import run_es, write_ini
from evorobotpy import coevo2, config as configuration, problems

SEED = 2
N = 597   # per network: biases 5 + 2, LSTM 4 gates x 5 units x (24 inputs + 5 hiddens), W_oh 2 x 5
INI = """[ADAPT]
environment = ErPredprey
algo = coevo2
nrobots = 2
heterogeneous = {heterogeneous}
popsize = 8
selsize = 2
esiterations = 2
generations = {generations}
maxmsteps = 10
sampleSize = 2
wdecay = 1
saveeachg = 1
workers = 1
[POLICY]
maxsteps = 200
nhiddens = 5
bias = 1
architecture = 3
"""


def ini_text(generations=4, heterogeneous=1):
    return INI.format(generations=generations, heterogeneous=heterogeneous)


def evolve(folder, generations=4, extra=()):
    write_ini(folder, ini_text(generations))
    result = run_es(["-f", "test.ini", "-s", SEED, *extra], folder)
    assert result.returncode == 0, result.stderr
    return result


def snapshot_bytes(folder):
    names = sorted(f for f in os.listdir(folder) if re.fullmatch(rf"S{SEED}(Fit)?G\d+[mv]?\.npy", f))
    return {f: open(os.path.join(folder, f), "rb").read() for f in names}


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    folder = str(tmp_path_factory.mktemp("coevo2"))
    result = evolve(folder)
    return folder, result.stdout


@pytest.fixture(scope="module")
def referee(run_folder):
    """Plays one match in this process, independently of es.py and of coevo2_replay."""
    policy = problems.make_policy(configuration.load(os.path.join(run_folder[0], "test.ini")))
    episode_seed = coevo2.match_seed(SEED)

    def play(predator, prey):
        policy.set_params(np.concatenate([predator, prey]))
        return policy.rollout(1, episode_seed, collect=False)[0]

    def matrix(predators, prey):
        return np.array([[play(x, y) for y in prey] for x in predators])
    return matrix


def load(folder, name):
    return np.load(os.path.join(folder, name))


# --- the rules ---------------------------------------------------------------------
def test_diverse_competitors_on_a_hand_made_matrix():
    profiles = np.array([[0, 0, 0], [1, 1, 1], [0, 0, 1], [1, 1, 0], [0, 0, 0]], float)
    # from 2: distances [1,2,0,3,1] -> 3; sums [3,3,3,3,3] -> tie, lowest free index 0;
    # sums [3,6,4,5,3] -> 1; the last left is 4
    assert coevo2.select_competitors(profiles, 5, first=2) == [2, 3, 0, 1, 4]
    assert coevo2.select_competitors(profiles, 2, first=0) == [0, 1]
    assert coevo2.select_competitors(np.zeros((4, 3)), 3, first=2) == [2, 0, 1]   # all zero


def test_diverse_competitors_match_a_brute_force_rule():
    rng = np.random.default_rng(5)
    for _ in range(20):
        profiles = rng.integers(0, 3, size=(9, 6)) / 2.0   # many ties
        first = int(rng.integers(9))
        chosen = [first]
        while len(chosen) < 5:
            totals = {k: sum(np.abs(profiles[k] - profiles[s]).sum() for s in chosen)
                      for k in range(9) if k not in chosen}
            best = max(totals.values())
            chosen.append(min(k for k, d in totals.items() if d == best))
        assert coevo2.select_competitors(profiles, 5, first) == chosen


def make_algorithm(folder):
    write_ini(folder, ini_text())
    config = configuration.load(os.path.join(folder, "test.ini"))
    policy = problems.make_policy(config)
    algo = coevo2.Coevo2(policy, config, SEED, folder)
    P, n = 8, algo.n
    algo.genomes = np.arange(2 * P, dtype=float)[:, None] * np.ones((2 * P, n))
    algo.m, algo.v = algo.genomes * 10, algo.genomes * 100
    algo.adam_t = np.arange(2 * P)
    algo.F = np.zeros((P + 2, P + 2))
    return algo


def test_competitor_profiles_are_columns_for_predators_and_rows_for_prey(tmp_path):
    algo = make_algorithm(str(tmp_path))
    F = np.zeros((10, 10))
    F[:8, 5] = 1.0            # prey 5 is caught by every predator
    F[3, :8] = 0.5            # predator 3 catches every prey half-way
    F[8:, :] = 0.9            # candidates' rows and columns play no part
    F[:, 8:] = 0.9
    algo.F = F

    class First:
        def integers(self, high):
            return 0
    # predators evolve: the prey most different from prey 0 (column profile) is prey 5
    assert algo.select_competitors(coevo2.PREDATORS, First()) == [0, 5]
    # prey evolve: the predator most different from predator 0 (row profile) is predator 3
    assert algo.select_competitors(coevo2.PREY, First()) == [0, 3]


def test_replacement_accepts_only_progress_against_all_opponents(tmp_path):
    algo = make_algorithm(str(tmp_path))
    P, n = 8, algo.n
    F = np.zeros((P + 2, P + 2))
    F[:P] = 0.2 + 0.05 * np.arange(P)[:, None]   # predator i: mean 0.2 + 0.05 i
    F[P, :P] = 0.9            # candidate 0: better than everyone against all prey
    F[P + 1, :1] = 1.0        # candidate 1: always catches prey 0 (its competitor), no other:
                              # local progress only (mean 0.125)
    algo.F = F.copy()
    trained = [(np.full(n, 100.0), np.full(n, 1.0), np.full(n, 2.0), 7),
               (np.full(n, 200.0), np.full(n, 3.0), np.full(n, 4.0), 9)]
    accepted, gain = algo.replace(coevo2.PREDATORS, trained)
    assert accepted == 1
    assert gain == pytest.approx((0.9 - 0.2) / 2)          # over selsize learners
    # the worst predator (0) is overwritten with candidate 0: vector, moments, steps, row
    assert np.all(algo.genomes[0] == 100.0) and np.all(algo.m[0] == 1.0) and np.all(algo.v[0] == 2.0)
    assert algo.adam_t[0] == 7
    assert np.all(algo.F[0, :P] == 0.9)
    assert np.array_equal(algo.F[1:P], F[1:P])
    assert np.all(algo.genomes[1:] == np.arange(1, 2 * P)[:, None])   # the rest, prey included


def test_replacement_for_prey_uses_columns_and_keeps_residents_on_ties(tmp_path):
    algo = make_algorithm(str(tmp_path))
    P, n = 8, algo.n
    F = np.full((P + 2, P + 2), 0.5)
    F[:P, 3] = 0.8            # prey 3 is the worst prey (caught most)
    F[:P, P] = 0.1            # candidate 0: a better prey
    F[:P, P + 1] = 0.5        # candidate 1: ties with the residents, so it is not taken
    algo.F = F.copy()
    trained = [(np.full(n, -1.0), np.zeros(n), np.zeros(n), 1), (np.full(n, -2.0), np.zeros(n), np.zeros(n), 1)]
    accepted, gain = algo.replace(coevo2.PREY, trained)
    assert accepted == 1 and gain == pytest.approx((0.9 - 0.2) / 2)
    assert np.all(algo.genomes[P + 3] == -1.0)
    assert np.all(algo.F[:P, 3] == 0.1)
    assert np.all(algo.genomes[:P + 3] == np.arange(P + 3)[:, None])


# --- runs --------------------------------------------------------------------------
def test_run_writes_snapshots_of_the_right_shapes(run_folder, referee):
    folder, stdout = run_folder
    for g in range(5):
        assert load(folder, f"S{SEED}G{g}.npy").shape == (16, N)
        assert load(folder, f"S{SEED}FitG{g}.npy").shape == (10, 10)
    assert load(folder, f"S{SEED}G4m.npy").shape == load(folder, f"S{SEED}G4v.npy").shape == (16, N)
    assert not os.path.exists(os.path.join(folder, f"S{SEED}G5.npy"))    # stopped after 4
    lines = re.findall(r"gen (\d) msteps \d+ (predators|prey) popfit ([\d.]+) ([\d.]+)", stdout)
    assert [(g, side) for g, side, _, _ in lines] == [("1", "predators"), ("2", "prey"),
                                                      ("3", "predators"), ("4", "prey")]
    assert "sanity check failed" not in stdout
    # the stored matrix is what the networks do, and popfit is its mean
    for g in (0, 4):
        genomes = load(folder, f"S{SEED}G{g}.npy")
        F = load(folder, f"S{SEED}FitG{g}.npy")[:8, :8]
        assert np.array_equal(F, referee(genomes[:8], genomes[8:]))
    assert lines[-1][2] == f"{F.mean():.4f}"
    # the learners changed some vectors, the rest stayed
    g0, g4 = load(folder, f"S{SEED}G0.npy"), load(folder, f"S{SEED}G4.npy")
    changed = np.any(g0 != g4, axis=1)
    assert 1 <= changed.sum() <= 8


def test_same_seed_same_snapshots_any_workers(run_folder, tmp_path):
    folder, _ = run_folder
    evolve(str(tmp_path), extra=["-w", "2"])
    assert snapshot_bytes(str(tmp_path)) == snapshot_bytes(folder)
    assert len(snapshot_bytes(folder)) == 12


def test_resumed_run_gives_the_same_snapshots(run_folder, tmp_path):
    folder = str(tmp_path)
    evolve(folder, generations=2)
    result = evolve(folder, generations=4)   # the finished 2-generation run goes on to 4
    assert "Resuming seed 2 after generation 2" in result.stdout
    assert snapshot_bytes(folder)[f"S{SEED}G4.npy"] == snapshot_bytes(run_folder[0])[f"S{SEED}G4.npy"]
    assert snapshot_bytes(folder)[f"S{SEED}FitG4.npy"] == snapshot_bytes(run_folder[0])[f"S{SEED}FitG4.npy"]
    again = evolve(folder, generations=4)   # complete now: a new run starts, and says so
    assert f"The run of seed {SEED} in ./checkpointS{SEED}.npz is complete" in again.stdout
    assert "Resuming" not in again.stdout


def test_another_seed_gives_another_run(run_folder, tmp_path):
    write_ini(str(tmp_path), ini_text(generations=1))
    assert run_es(["-f", "test.ini", "-s", SEED + 1], str(tmp_path)).returncode == 0
    assert not np.array_equal(load(str(tmp_path), f"S{SEED + 1}G0.npy"), load(run_folder[0], f"S{SEED}G0.npy"))


# --- test commands -----------------------------------------------------------------
def best_order(F):
    return np.argsort(-F.mean(axis=1), kind="stable"), np.argsort(F.mean(axis=0), kind="stable")


def test_p_command_prints_the_replayed_table(run_folder, referee):
    folder, _ = run_folder
    result = run_es(["-f", "test.ini", "-s", SEED, "-t", "p-1-3"], folder)
    assert result.returncode == 0, result.stderr
    genomes, F = load(folder, f"S{SEED}G1.npy"), load(folder, f"S{SEED}FitG1.npy")[:8, :8]
    preds, prey = best_order(F)[0][:3], best_order(F)[1][:3]
    expected = referee(genomes[preds], genomes[8 + prey])
    table = result.stdout.split("Best 3 predators")[1]
    for a, i in enumerate(preds):
        row = re.search(rf"^pred{i} +(.*)$", table, re.M).group(1).split()
        assert [float(x) for x in row] == [round(x, 4) for x in expected[a]] + [round(expected[a].mean(), 4)]
    assert f"Average predator reward {expected.mean():.4f}" in result.stdout
    assert "warning" not in result.stdout
    matrix_rows = re.findall(r"^pred\d( +[\d.]+){9}$", result.stdout.split("Best")[0], re.M)
    assert len(matrix_rows) == 8                       # the whole stored matrix, with row means


def test_P_command_renders_each_match(run_folder, referee, monkeypatch, tmp_path):
    monkeypatch.delenv("DISPLAY", raising=False)
    folder, _ = run_folder
    frame = os.path.join(str(tmp_path), "last.png")   # drawing is slow: one match, one frame kept
    result = run_es(["-f", "test.ini", "-s", SEED, "-t", "P-4-1", "-o", frame], folder)
    assert result.returncode == 0, result.stderr
    genomes, F = load(folder, f"S{SEED}G4.npy"), load(folder, f"S{SEED}FitG4.npy")[:8, :8]
    preds, prey = best_order(F)[0][:1], best_order(F)[1][:1]
    shown = re.findall(r"^predator (\d+) against prey (\d+): ([\d.]+)$", result.stdout, re.M)
    expected = referee(genomes[preds], genomes[8 + prey])
    assert shown == [(str(i), str(j), f"{expected[a, b]:.4f}") for a, i in enumerate(preds)
                     for b, j in enumerate(prey)]
    assert os.path.getsize(frame) > 1000


def test_m_command_master_tournament(run_folder, referee, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    folder, _ = run_folder
    result = run_es(["-f", "test.ini", "-s", SEED, "-t", "m-4-2"], folder)
    assert result.returncode == 0, result.stderr
    g4 = load(folder, f"S{SEED}G4.npy")
    shown = re.findall(r"^gen 4 against gen (\d): pred ([\d.]+) pred-max: ([\d.]+) prey ([\d.]+) "
                       r"prey-max: ([\d.]+)$", result.stdout, re.M)
    assert [s[0] for s in shown] == ["4", "2", "0"]
    for h, pred, pred_max, prey, prey_max in shown:
        old = load(folder, f"S{SEED}G{h}.npy")
        A, B = referee(g4[:8], old[8:]), referee(old[:8], g4[8:])
        assert (pred, pred_max) == (f"{A.mean():.4f}", f"{A.mean(axis=1).max():.4f}")
        assert (prey, prey_max) == (f"{1 - B.mean():.4f}", f"{1 - B.mean(axis=1).max():.4f}")
    assert os.path.exists(os.path.join(folder, f"S{SEED}masterG4-2.png"))


def test_c_command_with_dashes_in_file_names(run_folder, referee):
    folder, _ = run_folder
    shutil.copy(os.path.join(folder, f"S{SEED}G0.npy"), os.path.join(folder, "run-a.npy"))
    shutil.copy(os.path.join(folder, f"S{SEED}G4.npy"), os.path.join(folder, "run-b-4.npy"))
    result = run_es(["-f", "test.ini", "-s", SEED, "-t", "c-run-a.npy-run-b-4.npy"], folder)
    assert result.returncode == 0, result.stderr
    p1, p2 = load(folder, "run-a.npy"), load(folder, "run-b-4.npy")
    r = {(a, b): referee(x[:8], y[8:]).mean() for a, x in ((1, p1), (2, p2)) for b, y in ((1, p1), (2, p2))}
    for (a, b), value in r.items():
        assert f"pred{a}/prey{b} {value:.4f}" in result.stdout
    pred_diff = (r[2, 1] - r[1, 1] + r[2, 2] - r[1, 2]) / 2
    prey_diff = (r[1, 1] - r[1, 2] + r[2, 1] - r[2, 2]) / 2
    assert f"pred diff {pred_diff:+.4f}" in result.stdout
    assert f"prey diff {prey_diff:+.4f}" in result.stdout
    assert f"tot diff {pred_diff + prey_diff:+.4f}" in result.stdout


# --- bad input ---------------------------------------------------------------------
def assert_usage_error(result, *words):
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("es.py: error:"), result.stderr
    for word in words:
        assert word in lines[0]


@pytest.mark.parametrize("command", ["x-1", "P-", "P-a", "p-1-0", "p-1-2-3", "m-3", "m-3-0", "c-"])
def test_malformed_test_commands(run_folder, command):
    folder, _ = run_folder
    assert_usage_error(run_es(["-f", "test.ini", "-s", SEED, "-t", command], folder), "test command")


def test_missing_command_wrong_generation_and_shape(run_folder, tmp_path):
    folder, _ = run_folder
    assert_usage_error(run_es(["-f", "test.ini", "-s", SEED, "-t"], folder), "-t needs a command")
    assert_usage_error(run_es(["-f", "test.ini", "-s", SEED, "-t", "p-7"], folder),
                       "no snapshot of generation 7", "saved generations: 0, 1, 2, 3, 4")
    bad = str(tmp_path)
    write_ini(bad, ini_text())
    for name in (f"S{SEED}G4.npy", f"S{SEED}FitG4.npy"):
        shutil.copy(os.path.join(folder, name), bad)
    assert_usage_error(run_es(["-f", "test.ini", "-s", SEED, "-t", "m-4-2"], bad),
                       "no snapshot of generation 2", "saved generations: 4")
    np.save(os.path.join(bad, f"S{SEED}G1.npy"), np.zeros((16, N + 1)))
    np.save(os.path.join(bad, f"S{SEED}FitG1.npy"), np.zeros((10, 10)))
    assert_usage_error(run_es(["-f", "test.ini", "-s", SEED, "-t", "p-1"], bad), f"(2 x popsize, {N})")
    np.save(os.path.join(bad, f"S{SEED}G1.npy"), np.zeros((16, N)))
    np.save(os.path.join(bad, f"S{SEED}FitG1.npy"), np.zeros((4, 10)))
    assert_usage_error(run_es(["-f", "test.ini", "-s", SEED, "-t", "p-1"], bad), "square fitness matrix")
    assert_usage_error(run_es(["-f", "test.ini", "-s", SEED, "-t", "c-nothere-either"], bad),
                       "<file1>-<file2>")


def test_coevo2_needs_two_heterogeneous_robots(tmp_path):
    folder = str(tmp_path)
    write_ini(folder, ini_text(heterogeneous=0))
    assert_usage_error(run_es(["-f", "test.ini", "-s", 1], folder), "heterogeneous = 1")
    assert_usage_error(run_es(["-f", "test.ini", "-s", 1, "-t", "p-0"], folder), "heterogeneous = 1")
    write_ini(folder, ini_text().replace("nrobots = 2", "nrobots = 1"))
    assert_usage_error(run_es(["-f", "test.ini", "-s", 1], folder), "nrobots")


def test_api_evolve_gives_coevo2_rows_with_the_columns_coevo2_declares(tmp_path):
    from evorobotpy import api
    run = api.evolve("ErPredprey", seed=3, outdir=str(tmp_path), algo="coevo2", nrobots=2, heterogeneous=1,
                     popsize=4, selsize=2, esiterations=1, generations=2, sampleSize=2, maxsteps=60, nhiddens=3)
    assert run.columns == ("steps", "side", "popfit", "local", "accepted", "gain", "weights")
    assert run.stats.shape == (2, 7) and run.stats[:, 1].tolist() == [coevo2.PREDATORS, coevo2.PREY]
    assert run.bestg is None and run.best is None
    header = (tmp_path / "statS3.csv").read_text().splitlines()[0]
    assert header == "generation," + ",".join(run.columns) + ",seconds"
