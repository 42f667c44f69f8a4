"""OpenAI-ES (Salimans et al. 2017): antithetic Gaussian perturbations of a centroid,
centred-rank fitness shaping and an Adam step along the estimated gradient.

Generation t, with B pairs and noise std sigma:
  1. perturbations e_b ~ N(0, I), candidates theta + sigma e_b and theta - sigma e_b;
  2. both members of a pair see the same episodes (all candidates do if sameenvcond);
  3. utilities u = rank/(2B-1) - 0.5 (rank 0 = worst), pair weight w_b = u+ - u-;
  4. the centroid is evaluated (unless evalCenter = 0) and the better of it and the
     best sample is post-evaluated on nttrials fixed episodes (seed + 100000);
  5. gradient g = sum_b w_b e_b / (2 B sigma); descent direction -g (+ 0.005 theta with
     wdecay); Adam with bias correction moves theta.
"""
import math

import numpy as np

from evorobotpy import files
from evorobotpy import seeding
from evorobotpy.evaluation import Job, perturbed
from evorobotpy.evoalgo import EvoAlgo

ADAM_BETA1, ADAM_BETA2, ADAM_EPSILON = 0.9, 0.999, 1e-8
WEIGHT_DECAY = 0.005


def centered_ranks(fitness):
    """Utilities in [-0.5, 0.5] by ascending rank; ties: the lower index ranks lower."""
    ranks = np.empty(len(fitness), dtype=np.float64)
    ranks[np.argsort(fitness, kind="stable")] = np.arange(len(fitness))
    return ranks / (len(fitness) - 1) - 0.5


class Adam:
    def __init__(self, size, stepsize):
        self.m = np.zeros(size)
        self.v = np.zeros(size)
        self.t = 0
        self.stepsize = stepsize

    def step(self, direction):
        """The change to add to the parameters to descend along `direction`."""
        self.t += 1
        a = self.stepsize * math.sqrt(1 - ADAM_BETA2 ** self.t) / (1 - ADAM_BETA1 ** self.t)
        self.m *= ADAM_BETA1
        self.m += (1 - ADAM_BETA1) * direction
        self.v *= ADAM_BETA2
        self.v += (1 - ADAM_BETA2) * direction * direction
        return -a * self.m / (np.sqrt(self.v) + ADAM_EPSILON)


class Salimans(EvoAlgo):
    name = "Salimans"

    def __init__(self, policy, config, seed, outdir=".", evaluator=None):
        super().__init__(policy, config, seed, outdir, evaluator)
        size = config.adapt.samplesize
        self.pairs = size if size > 0 else 4 + int(math.floor(3 * math.log(policy.nparams)))
        self.sigma = config.adapt.noisestddev

    def start(self):
        self.theta = self.policy.params.copy()
        self.adam = Adam(self.policy.nparams, self.config.adapt.stepsize)

    def header(self):
        a = self.config.adapt
        return (f"Salimans: seed {self.seed} maxmsteps {a.maxmsteps:g} batchSize {self.pairs} "
                f"stepsize {a.stepsize:g} noiseStdDev {self.sigma:g} wdecay {a.wdecay} "
                f"sameEnvCond {a.sameenvcond} nparams {self.policy.nparams}")

    def perturbations(self, t):
        """One row per pair; any process can redraw them from (seed, t)."""
        return seeding.perturbations(self.seed, t, self.pairs, self.policy.nparams)

    def generation(self):
        t, B, sigma, policy = self.generation_count, self.pairs, self.sigma, self.policy
        noise = self.perturbations(t)
        self.begin_generation(self.theta, sigma, noise, B)
        jobs = [Job(policy.ntrials, self.episode_seed(t, b), pair=(t, b, sign))
                for b in range(B) for sign in (1.0, -1.0)]
        if self.config.adapt.evalcenter:   # its episodes: those of a pair index after the last
            jobs.append(Job(policy.ntrials, self.episode_seed(t, B), params=self.theta))
        results = self.evaluate_jobs(jobs)
        fitness = results[:2 * B]
        candidate = np.empty_like(self.theta)
        for i, job in enumerate(jobs[:2 * B]):
            if fitness[i] > self.bestfit:     # rebuild the candidate only when it is kept
                perturbed(self.theta, sigma, noise[i // 2], job.pair[2], out=candidate)
                self.consider_best(fitness[i], candidate)
        best_index = int(np.argmax(fitness))
        bestsam = fitness[best_index]
        centroidfit = float("nan")
        if self.config.adapt.evalcenter:
            centroidfit = results[2 * B]
            self.consider_best(centroidfit, self.theta)
        if centroidfit > bestsam:
            self.post_evaluate(self.theta)
        else:
            self.post_evaluate(perturbed(self.theta, sigma, noise[best_index // 2],
                                         jobs[best_index].pair[2], out=candidate))

        utilities = centered_ranks(fitness)
        weights = utilities[0::2] - utilities[1::2]
        gradient = weights @ noise / (2 * B * sigma)
        direction = -gradient
        if self.config.adapt.wdecay == 1:
            direction += WEIGHT_DECAY * self.theta
        self.theta += self.adam.step(direction)
        policy.set_params(self.theta)
        self.save_snapshot()
        return dict(centroid=centroidfit, bestsam=float(bestsam), avg=float(fitness.mean()),
                    weightsize=float(np.mean(np.abs(self.theta))))

    def report(self, t, figures, gfit):
        row = [self.steps, self.bestfit, self.bestgfit, figures["avg"], figures["centroid"],
               figures["bestsam"]]
        return row, f"{self.progress(t)} {self.summary(figures)}"

    def summary(self, s):
        return (f"bestfit {self.bestfit:.2f} bestgfit {self.bestgfit:.2f} centroid {s['centroid']:.2f} "
                f"bestsam {s['bestsam']:.2f} avg {s['avg']:.2f} weightsize {s['weightsize']:.2f}")

    def fit_line(self):
        return (f"Seed {self.seed} gen {self.reported} eval {self.steps} {self.summary(self.last)} "
                f"runtime {self.runtime():.2f}")

    def extra_files(self):
        self.policy.set_params(self.theta)
        return {"centroidS{s}.npy": self.policy.genotype()}

    def save_snapshot(self):
        """Every saveeachg generations: centroid, Adam moments (and normalisation) on their own."""
        g = self.generation_count
        every = self.config.adapt.saveeachg
        if every > 0 and g % every == 0:
            files.save_npy(self.path(f"S{{s}}G{g}.npy"), self.theta)
            files.save_npy(self.path(f"S{{s}}G{g}m.npy"), self.adam.m)
            files.save_npy(self.path(f"S{{s}}G{g}v.npy"), self.adam.v)
            if self.policy.normalize:
                files.save_npy(self.path(f"S{{s}}G{g}n.npy"), self.policy.normvector)

    def state(self):
        return {"theta": self.theta, "adam_m": self.adam.m, "adam_v": self.adam.v,
                "adam_t": np.int64(self.adam.t)}

    def set_state(self, ckpt):
        self.start()
        self.theta[:] = ckpt["theta"]
        self.adam.m[:] = ckpt["adam_m"]
        self.adam.v[:] = ckpt["adam_v"]
        self.adam.t = int(ckpt["adam_t"])
        self.policy.set_params(self.theta)

