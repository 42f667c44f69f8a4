"""The generation loop of es.py around an ask/tell optimizer (evorobotpy.optimizer):
evaluation, post-evaluation, best/bestg bookkeeping, console lines, output files,
checkpoints and resuming.

A generation: ask the optimizer for its candidates, evaluate them (and the centre, with
evalCenter = 1) each on its own episodes, keep the best, queue for post-evaluation the
better of the centre and the best candidate, tell the optimizer the fitnesses.

Post-evaluation is overlapped: the candidate that generation t queues runs together
with the jobs of generation t+1, so that its nttrials episodes do not keep one worker
busy while the others wait. Generation t's report is made as soon as that result is in,
before generation t+1's results are folded, so its row holds what it would hold had the
post-evaluation run at once, but for one thing: a normalising network is post-evaluated
under generation t+1's normalisation vector (doc/parallel.md).
"""
import json
import os
import time

import numpy as np

from evorobotpy import files, runs, seeding
from evorobotpy.evaluation import Context, Job, Result, SerialEvaluator
from evorobotpy.optimizer import Ask
from evorobotpy.policy import Collect

NO_FITNESS = -999999999.0


class Runner:
    def __init__(self, optimizer_class, policy, config, seed: int, outdir: str = ".",
                 evaluator=None) -> None:
        self.policy, self.config, self.seed, self.outdir = policy, config, seed, outdir
        self.evaluator = evaluator or SerialEvaluator(policy)
        self.budget = int(round(config.adapt.maxmsteps * 1e6))
        self.optimizer = optimizer_class(policy.params.copy(), config, seed)
        self.generation_count = 0
        self.steps = 0
        self.bestfit, self.bestsol = NO_FITNESS, None
        self.bestgfit, self.bestgsol = NO_FITNESS, None
        self.stats = []
        self.elapsed_before = 0.0   # run time spent before the last resume
        self.started = time.time()  # reset when the generation loop starts
        self.queued = None          # the candidate queued by this generation's post_evaluate
        self.pending = None         # (generation, candidate or None, figures) awaiting its report
        self.last, self.reported = {}, 0   # figures and number of the last reported generation
        self.last_line = ""

    # --- evaluation --------------------------------------------------------------------
    def evaluate_jobs(self, jobs: list) -> np.ndarray:
        """Fitness of each job, in order; counts steps and gathers normalisation statistics.
        A post-evaluation still pending runs first, with these jobs."""
        waiting = self.pending is not None and self.pending[1] is not None
        if waiting:
            jobs = [self.post_evaluation_job(self.pending[1])] + list(jobs)
        results = self.evaluator.run(jobs)
        if waiting:
            self.fold(results[0])
            self.finish_pending(results[0].fitness)
            results = results[1:]
        fitness = np.empty(len(results))
        for i, result in enumerate(results):
            fitness[i] = self.fold(result)
        return fitness

    def fold(self, result: Result) -> float:
        self.steps += result.steps
        self.policy.absorb_stats(result.norm_stats)
        return result.fitness

    def episode_seed(self, t: int, index: int) -> int:
        """Episodes of candidate (or antithetic pair) `index` in generation t."""
        if self.config.adapt.sameenvcond == 1:
            return self.seed + t
        return seeding.derive(self.seed, seeding.EPISODES, t, index)

    def jobs(self, ask: Ask, t: int) -> list:
        """The jobs of the asked candidates, then of the centre if it is to be evaluated."""
        ntrials = self.policy.ntrials
        # normposteval leaves the statistics to the post-evaluations
        collect = Collect.NONE if self.config.adapt.normposteval else Collect.SAMPLED
        if ask.pairs:
            jobs = [Job(ntrials, self.episode_seed(t, ask.episodes(2 * b + k)), pair=(t, b, sign),
                        collect=collect)
                    for b in range(ask.pairs) for k, sign in enumerate((1.0, -1.0))]
        else:
            jobs = [Job(ntrials, self.episode_seed(t, i), params=row, collect=collect)
                    for i, row in enumerate(ask.rows)]
        if ask.center is not None and self.config.adapt.evalcenter:
            jobs.append(Job(ntrials, self.episode_seed(t, ask.episodes(ask.size)), params=ask.center,
                            collect=collect))
        return jobs

    def generation(self) -> dict:
        """One generation: ask, evaluate, keep the best, queue the post-evaluation, tell."""
        t = self.generation_count
        ask = self.optimizer.ask(t)
        self.policy.update_normalization()     # from all the statistics so far
        normvector = self.policy.normvector.copy() if self.policy.normalize else None
        self.evaluator.set_context(Context(self.seed, ask.center if ask.pairs else None, ask.sigma,
                                           normvector, ask.pairs, ask.noise))
        results = self.evaluate_jobs(self.jobs(ask, t))
        fitness = results[:ask.size]
        candidate = np.empty(self.policy.nparams) if ask.pairs else None
        for i in range(ask.size):
            if fitness[i] > self.bestfit:     # rebuild a candidate only when it is kept
                self.consider_best(fitness[i], ask.candidate(i, out=candidate))
        best = int(np.argmax(fitness))
        centroid = float("nan")
        if len(results) > ask.size:
            centroid = results[ask.size]
            self.consider_best(centroid, ask.center)
        self.post_evaluate(ask.center if centroid > fitness[best] else ask.candidate(best, out=candidate))
        figures = dict(centroid=centroid, bestsam=float(fitness[best]), avg=float(fitness.mean()))
        figures.update(self.optimizer.tell(fitness))
        if self.optimizer.center is not None:
            self.policy.set_params(self.optimizer.center)
        self.save_snapshot()
        return figures

    # --- post-evaluation ---------------------------------------------------------------
    def post_evaluate(self, params: np.ndarray) -> None:
        """Queue `params` for post-evaluation on nttrials fixed episodes (seed + 100000,
        the same every generation); it runs with the next generation's jobs."""
        if self.policy.nttrials > 0:
            self.queued = np.array(params, dtype=np.float64)

    def post_evaluation_job(self, params: np.ndarray) -> Job:
        collect = Collect.ALL if self.config.adapt.normposteval else Collect.SAMPLED
        return Job(self.policy.nttrials, self.seed + seeding.POSTEVAL_OFFSET, params=params, collect=collect,
                   posteval=True)

    def finish_pending(self, gfit: float = float("nan")) -> None:
        """The pending generation's report, now that its post-evaluated fitness is known."""
        t, params, figures = self.pending
        self.pending = None
        if params is not None:
            self.consider_bestg(gfit, params)
        row, line = self.report(t, figures, gfit)
        self.last, self.reported, self.last_line = figures, t, line
        self.stats.append(row)
        print(line, flush=True)

    def flush(self) -> None:
        """Run a pending post-evaluation on its own (at the end of a run)."""
        if self.pending is not None and self.pending[1] is not None:
            result = self.evaluator.run([self.post_evaluation_job(self.pending[1])])[0]
            self.finish_pending(self.fold(result))
        elif self.pending is not None:
            self.finish_pending()

    def consider_best(self, fitness: float, params: np.ndarray) -> None:
        if fitness > self.bestfit:
            self.bestfit = fitness
            self.policy.set_params(params)
            self.bestsol = self.policy.genotype()

    def consider_bestg(self, fitness: float, params: np.ndarray) -> None:
        if fitness > self.bestgfit:
            self.bestgfit = fitness
            self.policy.set_params(params)
            self.bestgsol = self.policy.genotype()

    # --- console lines and rows ---------------------------------------------------------
    def report(self, t: int, figures: dict, gfit: float) -> tuple:
        """(stat row, console line) of generation t; gfit is its post-evaluated fitness."""
        figures["gfit"] = float(gfit)
        row = [self.steps, self.bestfit, self.bestgfit] + [figures[c] for c in self.optimizer.stat_columns]
        return row, f"{runs.progress(self.seed, self.steps, self.budget, t)} {self.summary(row, figures)}"

    def summary(self, row, figures: dict) -> str:
        """The figures of a console line, from the generation's stat row and figures."""
        return f"bestfit {row[1]:.2f} bestgfit {row[2]:.2f} " + self.optimizer.summary.format(**figures)

    def fit_line(self) -> str:
        """S<s>.fit: the last reported generation as its stat row has it. The steps and
        best fitnesses of the generation evaluated after it, whose report still waits for
        its post-evaluation, are left out."""
        row = self.stats[-1]
        steps = int(row[0])
        if self.optimizer.fit_head == "progress":
            head = runs.progress(self.seed, steps, self.budget, self.reported)
        else:
            head = f"Seed {self.seed} gen {self.reported} eval {steps}"
        return f"{head} {self.summary(row, self.last)} runtime {self.runtime():.2f}"

    # --- the run ---------------------------------------------------------------------
    def path(self, name: str) -> str:
        return os.path.join(self.outdir, name.format(s=self.seed))

    def advance(self) -> None:
        """One generation; its report waits for its post-evaluation, if it queued one."""
        self.generation_count += 1
        self.queued = None
        figures = self.generation()
        self.pending = (self.generation_count, self.queued, figures)
        self.queued = None
        if self.pending[1] is None:
            self.finish_pending()

    def run_one_generation(self) -> tuple:
        """advance() and flush(): the generation's (row, line), for tests and benchmarks."""
        self.advance()
        self.flush()
        return self.stats[-1], self.last_line

    def finished(self) -> bool:
        return self.steps >= self.budget

    def run(self) -> None:
        """The whole run (resumed from its checkpoint if there is one)."""
        self.resume()
        print(self.optimizer.header())
        runs.generations(self, self.advance, before_end=self.flush)

    def runtime(self) -> float:
        return self.elapsed_before + time.time() - self.started

    # --- files -------------------------------------------------------------------------
    def save(self) -> None:
        """The output files of the original toolkit, each written atomically."""
        if self.bestsol is not None:
            files.save_npy(self.path("bestS{s}.npy"), self.bestsol)
        if self.bestgsol is not None:
            files.save_npy(self.path("bestgS{s}.npy"), self.bestgsol)
        files.save_npy(self.path("statS{s}.npy"), np.asarray(self.stats, dtype=np.float64).ravel())
        files.save_csv(self.path("statS{s}.csv"), self.csv_columns(),
                       [[g + 1, *row] for g, row in enumerate(self.stats)])
        if self.optimizer.center is not None:
            self.policy.set_params(self.optimizer.center)
            files.save_npy(self.path("centroidS{s}.npy"), self.policy.genotype())
        if self.reported:
            files.save_text(self.path("S{s}.fit"), self.fit_line() + "\n")
        print("save data", flush=True)

    def csv_columns(self) -> list:
        """The columns of statS<s>.csv: the generation, then those of statS<s>.npy."""
        return ["generation", "steps", "bestfit", "bestgfit", *self.optimizer.stat_columns]

    def save_snapshot(self) -> None:
        """Every saveeachg generations, the optimizer's snapshot arrays (if it has any:
        OpenAI-ES saves its centre and Adam moments) and the normalisation vector."""
        snapshot = getattr(self.optimizer, "snapshot", None)
        if snapshot is None:
            return
        g, every = self.generation_count, self.config.adapt.saveeachg
        if every <= 0 or g % every:
            return
        for suffix, array in snapshot().items():
            files.save_npy(self.path(f"S{{s}}G{g}{suffix}.npy"), array)
        if self.policy.normalize:
            files.save_npy(self.path(f"S{{s}}G{g}n.npy"), self.policy.normvector)

    # --- checkpoints -------------------------------------------------------------------
    def checkpoint_path(self) -> str:
        return self.path("checkpointS{s}.npz")

    def save_checkpoint(self) -> None:
        empty = np.zeros(0)
        t, params, figures = self.pending or (0, None, {})
        files.save_npz(
            self.checkpoint_path(), algorithm=np.array(self.optimizer.name),
            options=runs.recorded_options(self.config),
            nparams=np.int64(self.policy.nparams), generation=np.int64(self.generation_count),
            steps=np.int64(self.steps), runtime=np.float64(self.runtime()),
            bestfit=np.float64(self.bestfit), bestgfit=np.float64(self.bestgfit),
            bestsol=empty if self.bestsol is None else self.bestsol,
            bestgsol=empty if self.bestgsol is None else self.bestgsol,
            stats=np.asarray(self.stats, dtype=np.float64),
            last=np.array(json.dumps(self.last)), reported=np.int64(self.reported),
            pending_generation=np.int64(t), pending_figures=np.array(json.dumps(figures)),
            pending_params=empty if params is None else params,
            **self.policy.normalization_state(), **self.optimizer.state())

    def resume(self) -> bool:
        """Continue from this seed's checkpoint if it holds an unfinished run."""
        path = self.checkpoint_path()
        ckpt = runs.read(path)
        if ckpt is None:
            return False
        if int(ckpt.get("steps", 0)) >= self.budget and int(ckpt.get("pending_generation", 0)) == 0:
            print(runs.restarting(self.seed, path))
            return False
        try:
            runs.check_origin(ckpt, path, self.optimizer.name, self.policy.nparams)
            runs.check_options(ckpt, path, self.config)
            self.generation_count = int(ckpt["generation"])
            self.steps = int(ckpt["steps"])
            self.elapsed_before = float(ckpt["runtime"])
            self.bestfit, self.bestgfit = float(ckpt["bestfit"]), float(ckpt["bestgfit"])
            self.bestsol = ckpt["bestsol"] if ckpt["bestsol"].size else None
            self.bestgsol = ckpt["bestgsol"] if ckpt["bestgsol"].size else None
            self.stats = [row for row in ckpt["stats"]]
            self.last, self.reported = json.loads(str(ckpt["last"])), int(ckpt["reported"])
            if int(ckpt["pending_generation"]):
                params = ckpt["pending_params"]
                self.pending = (int(ckpt["pending_generation"]), params if params.size else None,
                                json.loads(str(ckpt["pending_figures"])))
            self.policy.set_normalization_state(ckpt)
            self.optimizer.set_state(ckpt)
        except KeyError as err:   # e.g. written by an older version of es.py
            raise runs.missing_entry(path, err) from None
        if self.optimizer.center is not None:
            self.policy.set_params(self.optimizer.center)
        print(runs.resuming(self.seed, self.generation_count, path))
        return True
