"""What every evolutionary algorithm shares: evaluation bookkeeping, the generation loop,
output files, checkpoints and resuming.

An algorithm subclass implements `start()` (initial state), `generation()` (one
generation; returns a dict of its figures), `report(t, figures, gfit)` (the stat row
and console line of generation t, once its post-evaluated fitness gfit is known),
`state()`/`set_state()` (what its checkpoint must hold) and may add files through
`extra_files()`.

Post-evaluation is overlapped: the candidate that generation t queues with
`post_evaluate` runs together with the jobs of generation t+1, so that its nttrials
episodes do not keep one worker busy while the others wait. Generation t's report is
made as soon as that result is in, before generation t+1's results are folded, so
its row holds what it would hold had the post-evaluation run at once.
"""
import json
import os
import time

import numpy as np

from evorobotpy import files
from evorobotpy import seeding
from evorobotpy.errors import UsageError
from evorobotpy.evaluation import Context, Job, SerialEvaluator

NO_FITNESS = -999999999.0


class EvoAlgo:
    name = "evoalgo"

    def __init__(self, policy, config, seed, outdir=".", evaluator=None):
        self.policy, self.config, self.seed, self.outdir = policy, config, seed, outdir
        self.evaluator = evaluator or SerialEvaluator(policy)
        self.budget = int(round(config.adapt.maxmsteps * 1e6))
        self.reset()

    def reset(self):
        """Bookkeeping for a new run (also between replications)."""
        self.generation_count = 0
        self.steps = 0
        self.bestfit, self.bestsol = NO_FITNESS, None
        self.bestgfit, self.bestgsol = NO_FITNESS, None
        self.stats = []
        self.elapsed_before = 0.0   # run time spent before the last resume
        self.queued = None          # the candidate queued by this generation's post_evaluate
        self.pending = None         # (generation, candidate or None, figures) awaiting its report
        self.last, self.reported = {}, 0   # figures and number of the last reported generation
        self.last_line = ""

    # --- evaluation --------------------------------------------------------------------
    def begin_generation(self, centroid=None, sigma=0.0, noise=None, pairs=0):
        """Normalisation from all statistics so far; tell the evaluator what jobs share."""
        self.policy.update_normalization()
        normvector = self.policy.normvector.copy() if self.policy.normalize else None
        self.evaluator.set_context(Context(self.seed, centroid, sigma, normvector, pairs, noise))

    def evaluate_jobs(self, jobs):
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

    def fold(self, result):
        self.steps += result.steps
        self.policy.absorb_stats(result.norm_stats)
        return result.fitness

    def evaluate(self, params, ntrials, episode_seed):
        """Fitness of `params` over `ntrials` episodes."""
        return self.evaluate_jobs([Job(ntrials, episode_seed, params=params)])[0]

    def episode_seed(self, t, index):
        """Episodes of candidate (or antithetic pair) `index` in generation t."""
        if self.config.adapt.sameenvcond == 1:
            return self.seed + t
        return seeding.derive(self.seed, seeding.EPISODES, t, index)

    def evaluate_population(self, population, t):
        """Fitness of each row of `population`, each on its own episodes."""
        fitness = self.evaluate_jobs([Job(self.policy.ntrials, self.episode_seed(t, i), params=params)
                                      for i, params in enumerate(population)])
        for i, params in enumerate(population):
            self.consider_best(fitness[i], params)
        return fitness

    # --- post-evaluation ---------------------------------------------------------------
    def post_evaluate(self, params):
        """Queue `params` for post-evaluation on nttrials fixed episodes (seed + 100000,
        the same every generation); it runs with the next generation's jobs."""
        if self.policy.nttrials > 0:
            self.queued = np.array(params, dtype=np.float64)

    def post_evaluation_job(self, params):
        return Job(self.policy.nttrials, self.seed + seeding.POSTEVAL_OFFSET, params=params)

    def finish_pending(self, gfit=float("nan")):
        """The pending generation's report, now that its post-evaluated fitness is known."""
        t, params, figures = self.pending
        self.pending = None
        if params is not None:
            self.consider_bestg(gfit, params)
        row, line = self.report(t, figures, gfit)
        self.last, self.reported, self.last_line = figures, t, line
        self.stats.append(row)
        print(line, flush=True)

    def flush(self):
        """Run a pending post-evaluation on its own (at the end of a run)."""
        if self.pending is not None and self.pending[1] is not None:
            result = self.evaluator.run([self.post_evaluation_job(self.pending[1])])[0]
            self.finish_pending(self.fold(result))
        elif self.pending is not None:
            self.finish_pending()

    def consider_best(self, fitness, params):
        if fitness > self.bestfit:
            self.bestfit = fitness
            self.policy.set_params(params)
            self.bestsol = self.policy.genotype()

    def consider_bestg(self, fitness, params):
        if fitness > self.bestgfit:
            self.bestgfit = fitness
            self.policy.set_params(params)
            self.bestgsol = self.policy.genotype()

    # --- the run ---------------------------------------------------------------------
    def path(self, name):
        return os.path.join(self.outdir, name.format(s=self.seed))

    def advance(self):
        """One generation; its report waits for its post-evaluation, if it queued one."""
        self.generation_count += 1
        self.queued = None
        figures = self.generation()
        self.pending = (self.generation_count, self.queued, figures)
        self.queued = None
        if self.pending[1] is None:
            self.finish_pending()

    def run_one_generation(self):
        """advance() and flush(): the generation's (row, line), for tests and benchmarks."""
        self.advance()
        self.flush()
        return self.stats[-1], self.last_line

    def finished(self):
        return self.steps >= self.budget

    def run(self):
        if not self.resume():
            self.start()
        print(self.header())
        self.started = time.time()
        last_save = time.time()
        while not self.finished():
            self.advance()
            self.save_checkpoint()
            if time.time() - last_save > self.config.adapt.saveeach * 60:
                self.save()
                last_save = time.time()
        self.flush()
        self.save_checkpoint()
        self.save()
        minutes, seconds = divmod(int(self.runtime()), 60)
        print(f"Simulation time: {minutes}m{seconds}s")

    def runtime(self):
        return self.elapsed_before + time.time() - self.started

    def progress(self, t):
        return f"Seed {self.seed} ({100.0 * self.steps / self.budget:.1f}%) gen {t} " \
               f"msteps {self.steps // 1000000}"

    # --- files -------------------------------------------------------------------------
    def save(self):
        """The output files of the original toolkit, each written atomically."""
        if self.bestsol is not None:
            files.save_npy(self.path("bestS{s}.npy"), self.bestsol)
        if self.bestgsol is not None:
            files.save_npy(self.path("bestgS{s}.npy"), self.bestgsol)
        files.save_npy(self.path("statS{s}.npy"), np.asarray(self.stats, dtype=np.float64).ravel())
        for name, array in self.extra_files().items():
            files.save_npy(self.path(name), array)
        if self.reported:
            files.save_text(self.path("S{s}.fit"), self.fit_line() + "\n")
        print("save data", flush=True)

    def extra_files(self):
        return {}

    # --- checkpoints -------------------------------------------------------------------
    def checkpoint_path(self):
        return self.path("checkpointS{s}.npz")

    def save_checkpoint(self):
        empty = np.zeros(0)
        t, params, figures = self.pending or (0, None, {})
        files.save_npz(
            self.checkpoint_path(), algorithm=np.array(self.name),
            nparams=np.int64(self.policy.nparams), generation=np.int64(self.generation_count),
            steps=np.int64(self.steps), runtime=np.float64(self.runtime()),
            bestfit=np.float64(self.bestfit), bestgfit=np.float64(self.bestgfit),
            bestsol=empty if self.bestsol is None else self.bestsol,
            bestgsol=empty if self.bestgsol is None else self.bestgsol,
            stats=np.asarray(self.stats, dtype=np.float64),
            last=np.array(json.dumps(self.last)), reported=np.int64(self.reported),
            pending_generation=np.int64(t), pending_figures=np.array(json.dumps(figures)),
            pending_params=empty if params is None else params,
            **self.policy.normalization_state(), **self.state())

    def resume(self):
        """Continue from this seed's checkpoint if it holds an unfinished run."""
        path = self.checkpoint_path()
        if not os.path.exists(path):
            return False
        try:
            ckpt = dict(np.load(path, allow_pickle=False))
        except (OSError, ValueError) as err:
            raise UsageError(f"cannot read the checkpoint {path} ({err}); delete it to start afresh")
        if int(ckpt.get("steps", 0)) >= self.budget and int(ckpt.get("pending_generation", 0)) == 0:
            return False   # that run is complete: start a new one
        try:
            if str(ckpt["algorithm"]) != self.name or int(ckpt["nparams"]) != self.policy.nparams:
                raise UsageError(f"the checkpoint {path} is from another algorithm or network "
                                 f"({ckpt['algorithm']}, {int(ckpt['nparams'])} parameters); "
                                 f"delete it to start afresh")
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
            self.set_state(ckpt)
        except KeyError as err:   # e.g. written by an older version of es.py
            raise UsageError(f"the checkpoint {path} lacks {err}; delete it to start afresh") from None
        print(f"Resuming seed {self.seed} after generation {self.generation_count} from {path} "
              f"(delete it to start afresh)")
        return True

    # --- to be provided by each algorithm ---------------------------------------------
    def start(self):
        raise NotImplementedError

    def generation(self):
        raise NotImplementedError

    def state(self):
        return {}

    def set_state(self, ckpt):
        pass

    def report(self, t, figures, gfit):
        """(stat row, console line) of generation t; gfit is its post-evaluated fitness."""
        raise NotImplementedError

    def header(self):
        return ""

    def fit_line(self):
        raise NotImplementedError
