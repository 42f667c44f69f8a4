"""Test commands for co-evolved predators and prey (es.py -t CMD with algo = coevo2).

  P-<g>[-<k>]    the best k predators of generation g against its best k prey, one
                 rendered episode per pair (k defaults to the whole population)
  p-<g>[-<k>]    the same matches, printed as a k x k table
  m-<g>-<step>   master tournament: generation g against generations g, g-step, ... >= 0
  c-<f1>-<f2>    cross test of two population files (names may contain dashes)

The snapshots S<s>G<g>.npy / S<s>FitG<g>.npy are read from the -d folder; the matches
use the run's episode seed, so they give back the stored matrix exactly. Predator
results are the predator's reward; a prey's result is 1 minus it.
"""
from __future__ import annotations

import os
import re
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from evorobotpy import coevo2, display, evaluation, evaluators, files, problems, replay
from evorobotpy.errors import UsageError

if TYPE_CHECKING:
    from evorobotpy.config import Config
    from evorobotpy.policy import Watcher
    from evorobotpy.replay import Arguments

USAGE = ("coevo2 test commands: -t P-<g>[-<k>] (render the best k predators against the best k "
         "prey of generation g), p-<g>[-<k>] (the same as a table), m-<g>-<step> (master "
         "tournament), c-<file1>-<file2> (cross test of two population files)")


def parse_command(text: str | None) -> tuple:
    """('P'|'p', g, k or None), ('m', g, step) or ('c', 'file1-file2')."""
    if not text:
        raise UsageError(f"-t needs a command. {USAGE}")
    kind, dash, rest = text.partition("-")
    if kind == "c" and dash and rest:
        return "c", rest
    numbers = rest.split("-") if rest else []
    if not all(re.fullmatch(r"\d+", x) for x in numbers):
        numbers = None
    if kind in ("P", "p") and numbers and len(numbers) <= 2:
        g, k = int(numbers[0]), int(numbers[1]) if len(numbers) == 2 else None
        if k is None or k >= 1:
            return kind, g, k
    if kind == "m" and numbers and len(numbers) == 2 and int(numbers[1]) >= 1:
        return "m", int(numbers[0]), int(numbers[1])
    raise UsageError(f"malformed test command {text!r}. {USAGE}")


# --- files -------------------------------------------------------------------------
def load_population(path: str, n: int) -> np.ndarray:
    """A population file: predators then prey, one row of n parameters each."""
    genomes = files.load_floats(path, "population file")
    if genomes.ndim != 2 or genomes.shape[0] % 2 or \
            genomes.shape[0] < 2 or genomes.shape[1] != n:
        raise UsageError(f"{path}: expected a population of shape (2 x popsize, {n}) (predators, "
                         f"then prey), got {genomes.dtype} of shape {genomes.shape}")
    return genomes


def saved_generations(folder: str, seed: int) -> list[int]:
    pattern = re.compile(rf"S{seed}G(\d+)\.npy$")
    return sorted(int(m.group(1)) for m in map(pattern.match, os.listdir(folder)) if m)


def snapshot_path(folder: str, seed: int, g: int) -> str:
    path = os.path.join(folder, f"S{seed}G{g}.npy")
    if not os.path.isfile(path):
        saved = ", ".join(map(str, saved_generations(folder, seed))) or "none"
        raise UsageError(f"no snapshot of generation {g} for seed {seed}: {path} does not exist "
                         f"(saved generations: {saved})")
    return path


def load_snapshot(folder: str, seed: int, g: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(genomes, F) of generation g; F's top-left popsize x popsize block is the residents'."""
    genomes = load_population(snapshot_path(folder, seed, g), n)
    path = os.path.join(folder, f"S{seed}FitG{g}.npy")
    F = files.load_floats(path, f"fitness matrix of generation {g}")
    popsize = len(genomes) // 2
    if F.ndim != 2 or F.shape[0] != F.shape[1] or F.shape[0] < popsize:
        raise UsageError(f"{path}: expected a square fitness matrix of at least {popsize} x "
                         f"{popsize}, got {F.dtype} of shape {F.shape}")
    return genomes, F[:popsize, :popsize]


def split_file_pair(folder: str, text: str) -> tuple[str, str]:
    """'a-b-c-d' -> the one way of cutting it at a dash into two existing files."""
    cuts = [(text[:i], text[i + 1:]) for i, ch in enumerate(text) if ch == "-"]
    found = [(a, b) for a, b in cuts if a and b and os.path.isfile(os.path.join(folder, a))
             and os.path.isfile(os.path.join(folder, b))]
    if not found:
        raise UsageError(f"c-{text}: no way of reading it as <file1>-<file2> with both files in "
                         f"{folder}")
    if len(found) > 1:
        raise UsageError(f"c-{text}: ambiguous, both {' and '.join(f'{a!r}+{b!r}' for a, b in found)} "
                         f"exist")
    return found[0]


# --- matches -----------------------------------------------------------------------
class Arena:
    """Plays matches with the run's episode seed, through the (possibly parallel) evaluator."""

    def __init__(self, config: Config, seed: int, workers: int | None = None) -> None:
        self.config, self.seed = config, seed
        self.policy = problems.make_policy(config)
        self.n = self.policy.nparams // 2
        self.episode_seed = coevo2.match_seed(seed)
        self.workers = config.adapt.workers if workers is None else workers
        self.evaluator = None

    def play(self, predators: Sequence[np.ndarray], prey: Sequence[np.ndarray]) -> np.ndarray:
        """Predator reward of every (predator, prey) pair: a len(predators) x len(prey) matrix."""
        if self.evaluator is None:
            self.evaluator = evaluators.make_evaluator(self.config, self.policy, self.workers)
            self.evaluator.set_context(evaluation.Context())
        results = self.evaluator.run(coevo2.match_jobs(self.episode_seed, predators, prey))
        return np.array([r.fitness for r in results]).reshape(len(predators), len(prey))

    def play_one(self, predator: np.ndarray, prey: np.ndarray, watcher: Watcher | None = None) -> float:
        """One match in this process (watched step by step when rendering)."""
        self.policy.set_params(np.concatenate([predator, prey]))
        fitness, _ = self.policy.rollout(1, self.episode_seed, collect=False, watcher=watcher)
        return fitness

    def close(self) -> None:
        if self.evaluator is not None:
            self.evaluator.close()


def print_table(matrix: np.ndarray, row_names: list[str], col_names: list[str], digits: int) -> None:
    """The matrix with its row means (right) and column means (bottom)."""
    width = max(digits + 3, max(len(c) for c in col_names) + 1)
    label = max(len(r) for r in row_names + ["mean"])
    print(" " * label + "".join(f"{c:>{width}}" for c in col_names) + f"{'mean':>{width + 2}}")
    for name, values in zip(row_names, matrix, strict=True):
        print(f"{name:<{label}}" + "".join(f"{x:>{width}.{digits}f}" for x in values)
              + f"{values.mean():>{width + 2}.{digits}f}")
    print(f"{'mean':<{label}}" + "".join(f"{x:>{width}.{digits}f}" for x in matrix.mean(axis=0))
          + f"{matrix.mean():>{width + 2}.{digits}f}")


# --- the commands ------------------------------------------------------------------
def best_against_best(arena: Arena, args: Arguments, g: int, k: int | None, render: bool) -> None:
    genomes, F = load_snapshot(args.outdir, args.seed, g, arena.n)
    P = len(genomes) // 2
    k = P if k is None else min(k, P)
    print(f"Generation {g}: predator rewards (rows: predators, columns: prey; row mean = "
          f"predator quality, lower column mean = better prey)")
    print_table(F, [f"pred{i}" for i in range(P)], [f"prey{j}" for j in range(P)], 2)
    best_pred = np.argsort(-F.mean(axis=1), kind="stable")[:k]
    best_prey = np.argsort(F.mean(axis=0), kind="stable")[:k]
    predators, prey = genomes[best_pred], genomes[P + best_prey]
    print(f"Best {k} predators {list(map(int, best_pred))} against best {k} prey "
          f"{list(map(int, best_prey))}")
    if render:
        results = render_matches(arena, args, predators, prey, best_pred, best_prey)
    else:
        results = arena.play(predators, prey)
        print_table(results, [f"pred{i}" for i in best_pred], [f"prey{j}" for j in best_prey], 4)
    stored = F[np.ix_(best_pred, best_prey)]
    for a, b in zip(*np.nonzero(results != stored), strict=True):
        print(f"warning: predator {best_pred[a]} against prey {best_prey[b]} gives "
              f"{results[a, b]:.4f}, the snapshot holds {stored[a, b]:.4f}")
    print(f"Average predator reward {results.mean():.4f} prey {1 - results.mean():.4f}")


def render_matches(arena: Arena, args: Arguments, predators: np.ndarray, prey: np.ndarray,
                   pred_ids: np.ndarray, prey_ids: np.ndarray) -> np.ndarray:
    from evorobotpy import renderworld
    recorder = replay.make_recorder(args.video) if args.video else None
    renderer = renderworld.Renderer(window=display.available(), recorder=recorder, world="ErPredprey")
    policy, results = arena.policy, np.empty((len(predators), len(prey)))
    try:
        for a, predator in enumerate(predators):
            for b, one_prey in enumerate(prey):
                def watcher(trial, step, reward, total, a=a, b=b):
                    objs = None
                    if args.test == 1:
                        policy.env.render()
                        objs = policy.dobj
                    renderer.update(objs, f"pred{pred_ids[a]} vs prey{prey_ids[b]} Step {step} "
                                    f"Fit {total:.2f}", policy.ob, policy.ac, policy.nact)
                results[a, b] = arena.play_one(predator, one_prey, watcher)
                print(f"predator {pred_ids[a]} against prey {prey_ids[b]}: {results[a, b]:.4f}",
                      flush=True)
    finally:
        renderer.close()
    if args.video:
        print(f"wrote {args.video}")
    return results


def master_tournament(arena: Arena, args: Arguments, g: int, step: int) -> None:
    """Generation g's predators against earlier prey and its prey against earlier predators:
    rising predator and prey results towards older generations mean historical progress."""
    generations = list(range(g, -1, -step))
    snapshots = {h: load_snapshot(args.outdir, args.seed, h, arena.n)[0] for h in generations}
    P = len(snapshots[g]) // 2
    pred_g, prey_g = snapshots[g][:P], snapshots[g][P:]
    rows = []
    for h in generations:
        Q = len(snapshots[h]) // 2
        against_prey = arena.play(pred_g, snapshots[h][Q:])
        against_pred = against_prey if h == g else arena.play(snapshots[h][:Q], prey_g)
        row = (h, against_prey.mean(), against_prey.mean(axis=1).max(),
               1 - against_pred.mean(), 1 - against_pred.mean(axis=1).max())
        rows.append(row)
        print(f"gen {g} against gen {h}: pred {row[1]:.4f} pred-max: {row[2]:.4f} "
              f"prey {row[3]:.4f} prey-max: {row[4]:.4f}", flush=True)
    plot_tournament(args, g, step, np.array(rows))


def plot_tournament(args: Arguments, g: int, step: int, rows: np.ndarray) -> None:
    from evorobotpy import plotting
    plt = plotting.pyplot()
    plt.figure(figsize=(7, 4))
    plt.plot(rows[:, 0], rows[:, 1], "r-o", label=f"gen {g} predators: mean reward")
    plt.plot(rows[:, 0], rows[:, 3], "b-o", label=f"gen {g} prey: mean 1 - reward")
    plt.xlabel("opponents' generation")
    plt.ylabel("mean result")
    plt.ylim(-0.02, 1.02)
    plt.title(f"Master tournament, seed {args.seed}")
    plt.legend()
    plotting.show_or_save(plt, os.path.join(args.outdir, f"S{args.seed}masterG{g}-{step}.png"))


def cross_test(arena: Arena, args: Arguments, text: str) -> None:
    """Each population's predators and prey against both populations' opponents."""
    name1, name2 = split_file_pair(args.outdir, text)
    pop1 = load_population(os.path.join(args.outdir, name1), arena.n)
    pop2 = load_population(os.path.join(args.outdir, name2), arena.n)
    P1, P2 = len(pop1) // 2, len(pop2) // 2
    pred1, prey1, pred2, prey2 = pop1[:P1], pop1[P1:], pop2[:P2], pop2[P2:]
    r11, r12 = arena.play(pred1, prey1).mean(), arena.play(pred1, prey2).mean()
    r21, r22 = arena.play(pred2, prey1).mean(), arena.play(pred2, prey2).mean()
    print(f"1 = {name1}, 2 = {name2}: mean predator reward")
    for label, value in (("pred1/prey1", r11), ("pred1/prey2", r12), ("pred2/prey1", r21),
                         ("pred2/prey2", r22)):
        print(f"{label} {value:.4f}")
    pred_diff = ((r21 - r11) + (r22 - r12)) / 2     # > 0: predators 2 catch more, either prey
    prey_diff = ((r11 - r12) + (r21 - r22)) / 2     # > 0: prey 2 are caught less, either predators
    print(f"pred diff {pred_diff:+.4f} (predators 2 minus predators 1)")
    print(f"prey diff {prey_diff:+.4f} (prey 2 minus prey 1)")
    print(f"tot diff {pred_diff + prey_diff:+.4f} (population 2 minus population 1)")


def run(config: Config, args: Arguments) -> None:
    coevo2.check_config(config)
    command = parse_command(args.testfile)
    if not os.path.isdir(args.outdir):
        raise UsageError(f"the folder {args.outdir} does not exist")
    arena = Arena(config, args.seed, args.workers)
    print(arena.policy.describe())
    try:
        if command[0] in ("P", "p"):
            best_against_best(arena, args, command[1], command[2], render=command[0] == "P")
        elif command[0] == "m":
            master_tournament(arena, args, command[1], command[2])
        else:
            cross_test(arena, args, command[1])
    finally:
        arena.close()
