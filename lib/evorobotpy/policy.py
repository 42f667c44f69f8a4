"""Policies: an evonet network plus the loop that runs it in one kind of environment.

A Policy owns persistent observation/action buffers registered with the network (the
network reads and writes them in place, no copies per step). `rollout` evaluates the
current parameters over several episodes and returns (mean return, steps).

Kinds: GymPolicy (Box actions), GymPolicyDiscr (discrete actions: argmax of the
outputs), BulletPolicy (PyBullet locomotors, Box actions) and ErPolicy (the C++ Er
tasks, which read and write the same buffers and can run a whole episode in C++).
"""
from __future__ import annotations

import enum
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

import net
from evorobotpy import classic_twins, files, seeding
from evorobotpy.errors import UsageError

if TYPE_CHECKING:
    from evorobotpy.config import Config

# watcher(trial, step, reward, return so far), called after every step of a watched episode
Watcher = Callable[[int, int, float, float], None]
# report(trial, return, steps), called after every episode
Report = Callable[[int, float, int], None]

NORMALIZATION_EPISODE_PROBABILITY = 0.01
# the statistics' priors (sum of squares and count), and the smallest variance used: they
# keep the first stds finite and no input is blown up by a near-constant one
NORMALIZATION_PRIOR = 0.01
MIN_VARIANCE = 0.01


class Collect(enum.IntEnum):
    """Which episodes of a rollout feed the normalisation statistics (False and True
    mean NONE and SAMPLED)."""
    NONE = 0
    SAMPLED = 1   # each with probability NORMALIZATION_EPISODE_PROBABILITY, as the original
    ALL = 2       # every one (the original's later revision: its post-evaluations)


EPISODE_SHARE = {Collect.NONE: 0.0, Collect.SAMPLED: NORMALIZATION_EPISODE_PROBABILITY, Collect.ALL: 1.0}
DISPLAY_DOUBLES = 1000      # room for 100 drawing records of an Er task


class Policy:
    def __init__(self, config: Config, ninputs: int, noutputs: int, low: float, high: float, nrobots: int = 1,
                 heterogeneous: int = 0) -> None:
        p = config.policy
        self.ninputs, self.noutputs, self.nrobots = ninputs, noutputs, nrobots
        self.ntrials, self.nttrials, self.maxsteps = p.ntrials, p.nttrials, p.maxsteps
        self.normalize = bool(p.normalize)
        self.net = net.PyEvonet(nrobots, heterogeneous, ninputs, p.nhiddens * p.nlayers, noutputs,
                                p.nlayers, p.nhiddens2, p.bias, p.architecture, p.afunction,
                                p.out_type, p.winit, p.clip, p.normalize, p.action_noise,
                                p.action_noise_range, p.wrange, p.nbins, low, high)
        self.nparams = self.net.computeParameters()
        self.params = np.zeros(self.nparams, dtype=np.float64)
        self.ob = np.zeros(ninputs * nrobots, dtype=np.float32)
        self.ac = np.zeros(noutputs * nrobots, dtype=np.float32)
        self.nact = np.zeros(self.net.nneurons() * nrobots, dtype=np.float64)   # activations
        self.output_neurons = noutputs * max(1, p.nbins)
        self.normvector = np.zeros(2 * ninputs, dtype=np.float64)
        self.net.copyGenotype(self.params)
        self.net.copyInput(self.ob)
        self.net.copyOutput(self.ac)
        self.net.copyNeuronact(self.nact)
        if self.normalize:
            self.net.copyNormalization(self.normvector)
        self.collected_stats: tuple | None = None   # what the last rollout gathered
        self.reset_normalization()

    def hidden_activations(self) -> np.ndarray:
        """Every robot's hidden neurons' activations (a network's neurons run inputs,
        hidden, outputs), for the drawing's hidden bars."""
        per_robot = self.nact.reshape(self.nrobots, -1)
        return per_robot[:, self.ninputs:per_robot.shape[1] - self.output_neurons].reshape(-1)

    def describe(self) -> str:
        return (f"{self.net.description()}\nEvaluation: Episodes {self.ntrials} "
                f"Test Episodes {self.nttrials} MaxSteps {self.maxsteps}")

    # --- parameters ------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        """Fresh initial weights drawn with `seed`, normalisation statistics cleared."""
        self.net.seed(seed)
        self.net.initWeights()
        self.reset_normalization()

    def set_params(self, x: np.ndarray) -> None:
        np.copyto(self.params, x)   # same buffer: the network keeps reading it

    def genotype(self) -> np.ndarray:
        """What is saved: the parameters, then the normalisation means and stds if used."""
        if self.normalize:
            return np.concatenate([self.params, self.normvector])
        return self.params.copy()

    def load_genotype(self, values: np.ndarray, source: str = "the policy file") -> None:
        """A saved genotype (genotype()'s layout) into the network; UsageError, one line,
        if it has the wrong size, values that are not finite, or a normalisation
        standard deviation that is not positive (which no run writes)."""
        values = np.asarray(values, dtype=np.float64).ravel()
        expected = self.nparams + (2 * self.ninputs if self.normalize else 0)
        if values.size != expected:
            extra = f" ({self.nparams} parameters + {2 * self.ninputs} normalisation values)" \
                if self.normalize else ""
            raise UsageError(f"{source} holds {values.size} values but this network needs "
                             f"{expected}{extra}: check the [POLICY] options")
        problem = files.non_finite(values)
        if problem:
            raise UsageError(f"{source} holds {problem}: not a genotype a run writes")
        stds = values[self.nparams + self.ninputs:expected]
        if np.any(stds <= 0):
            first = int(np.flatnonzero(stds <= 0)[0])
            raise UsageError(f"{source}: its normalisation standard deviations (its last {self.ninputs} values) "
                             f"must be positive; value {self.nparams + self.ninputs + first} is {stds[first]:g}")
        self.set_params(values[:self.nparams])
        self.set_normalization_vector(values[self.nparams:expected])

    # --- normalisation -------------------------------------------------------------
    # The run's statistics live here, and only here: sum, sum of squares and count per
    # input, with small priors. A rollout collects into the network's accumulator (zeroed
    # first) and leaves what it gathered in `collected_stats`; the run folds them in with
    # `absorb_stats` in candidate order, so the totals do not depend on which process ran
    # which episode. Each generation the means and stds are computed from the totals into
    # `normvector`, the buffer the network shares, and the network takes them from there
    # once (set_normalization_vector, called by the evaluator with the generation's
    # vector): one transfer per generation, the statistics never.
    def reset_normalization(self) -> None:
        """No statistics but the priors; inputs unchanged (means 0, stds 1)."""
        self.norm_sum = np.zeros(self.ninputs)
        self.norm_sumsq = np.full(self.ninputs, NORMALIZATION_PRIOR)
        self.norm_count = NORMALIZATION_PRIOR
        if self.normalize:
            self.normvector[:self.ninputs] = 0.0
            self.normvector[self.ninputs:] = 1.0
            self.net.setNormalizationVectors()

    def absorb_stats(self, stats: tuple | None) -> None:
        if stats is not None:
            self.norm_sum += stats[0]
            self.norm_sumsq += stats[1]
            self.norm_count += stats[2]

    def update_normalization(self) -> None:
        """Means and stds from all statistics so far into `normvector` (the evaluator
        hands it to the networks that run the episodes). The arithmetic is the
        network's own (evonet's updateNormalizationVectors), operation by operation, so
        the vector is the same to the bit."""
        if self.normalize:
            mean = self.norm_sum / self.norm_count
            variance = self.norm_sumsq / self.norm_count - mean * mean
            self.normvector[:self.ninputs] = mean
            self.normvector[self.ninputs:] = np.sqrt(np.where(variance < MIN_VARIANCE, MIN_VARIANCE, variance))

    def set_normalization_vector(self, vector: np.ndarray | None) -> None:
        """The means and stds the network normalises its inputs with from now on."""
        if self.normalize and vector is not None:
            self.normvector[:] = vector
            self.net.setNormalizationVectors()

    def normalization_state(self) -> dict:
        if not self.normalize:
            return {}
        return {"norm_sum": self.norm_sum, "norm_sumsq": self.norm_sumsq,
                "norm_count": np.float64(self.norm_count), "norm_vector": self.normvector.copy()}

    def set_normalization_state(self, state: Mapping[str, Any]) -> None:
        if self.normalize:
            self.norm_sum = np.array(state["norm_sum"])
            self.norm_sumsq = np.array(state["norm_sumsq"])
            self.norm_count = float(state["norm_count"])
            self.set_normalization_vector(state["norm_vector"])

    # --- evaluation ----------------------------------------------------------------
    def rollout(self, ntrials: int, seed: int, collect: int = Collect.SAMPLED, watcher: Watcher | None = None,
                report: Report | None = None, posteval: bool = False) -> tuple[float, int]:
        """Mean return and total steps over `ntrials` episodes.

        `seed` seeds the environment, the network's noise and the choice of the episodes
        that feed the normalisation statistics (`collect` says which may). `watcher(trial,
        step, reward, total)` is called after every step (rendering) and `report(trial,
        return, steps)` after every episode, when given. `posteval` says the episodes
        are a post-evaluation or a replay (a task may score those otherwise: MujocoPolicy).
        """
        self.seed_episodes(seed)
        share = EPISODE_SHARE[Collect(collect)] if self.normalize else 0.0
        gathering = share > 0.0
        picks = seeding.generator(seed, seeding.NORMALIZE).random(ntrials) if gathering else None
        total_return, total_steps = 0.0, 0
        self.collected_stats = None
        zeros = np.zeros(self.ninputs)
        batch = None if gathering or watcher else self.all_episodes(ntrials)
        for trial in range(ntrials):
            gather = gathering and picks[trial] < share   # picks are in [0, 1)
            if gather:
                if self.collected_stats is None:
                    self.net.setNormalizationStats(zeros, zeros, 0.0)
                self.net.normphase(1)
            episode_return, steps = batch[trial] if batch else self.episode(trial, watcher)
            if gather:
                self.net.normphase(0)
                self.collected_stats = self.net.getNormalizationStats()
            total_return += episode_return
            total_steps += steps
            if report:
                report(trial, episode_return, steps)
        return total_return / ntrials, total_steps

    def seed_episodes(self, seed: int) -> None:
        self.net.seed(seed)

    def all_episodes(self, ntrials: int) -> list[tuple[float, int]] | None:
        """[(return, steps)] of the ntrials episodes in one call, where the environment
        can (the same numbers as `episode` one by one), else None."""
        return None

    def episode(self, trial: int, watcher: Watcher | None) -> tuple[float, int]:
        raise NotImplementedError


class GymPolicy(Policy):
    """Gymnasium environments with continuous (Box) actions; actions are passed unclipped.
    Episodes that nothing watches run in the environment's compiled twin when it has one
    (classic_twins: CartPole-v1, Acrobot-v1, Pendulum-v1), with the same numbers."""

    def __init__(self, config: Config, env: Any, **kwargs: int) -> None:
        self.env = env
        space = env.action_space
        super().__init__(config, int(np.prod(env.observation_space.shape)), int(np.prod(space.shape)),
                         float(np.ravel(space.low)[0]), float(np.ravel(space.high)[0]), **kwargs)
        self._next_seed = None
        self.twin = self._attach_twin()

    def _attach_twin(self) -> classic_twins.ClassicTwin | None:
        twin = classic_twins.twin_for(self.env)
        if twin is not None:
            twin.attach(self.net, self.ob, self.ac)
        return twin

    def seed_episodes(self, seed: int) -> None:
        super().seed_episodes(seed)
        self._next_seed = seed   # Gymnasium seeds the environment through its next reset

    def action(self) -> np.ndarray:
        return self.ac

    def start_episode(self) -> np.ndarray:
        """The first observation: the environment reset (seeded on the first episode)."""
        obs, _ = self.env.reset(seed=self._next_seed)
        self._next_seed = None
        return obs

    def episode(self, trial: int, watcher: Watcher | None) -> tuple[float, int]:
        obs = self.start_episode()
        if self.twin is not None and watcher is None and self.twin.applies():
            return self.twin.episode(obs, self.maxsteps)
        self.net.resetNet()
        total, steps = 0.0, 0
        while steps < self.maxsteps:
            self.ob[:] = np.ravel(obs)
            self.net.updateNet()
            obs, reward, terminated, truncated, _ = self.env.step(self.action())
            steps += 1
            if self.step_failed(obs, reward):
                if watcher:
                    watcher(trial, steps, 0.0, total)
                break
            total += reward
            if watcher:
                watcher(trial, steps, reward, total)
            if terminated or truncated:
                break
        return total, steps

    def step_failed(self, obs: np.ndarray, reward: float) -> bool:
        """Whether the step just taken broke the simulation: the episode then ends there
        and the step earns nothing (MujocoPolicy's rule); no other environment has one."""
        return False


class GymPolicyDiscr(GymPolicy):
    """Gymnasium environments with discrete actions: the most active output wins."""

    def __init__(self, config: Config, env: Any, **kwargs: int) -> None:
        self.env = env
        Policy.__init__(self, config, int(np.prod(env.observation_space.shape)),
                        int(env.action_space.n), 0.0, 0.0, **kwargs)
        self._next_seed = None
        self.twin = self._attach_twin()

    def action(self) -> int:
        return int(np.argmax(self.ac))


class BulletPolicy(GymPolicy):
    """PyBullet locomotors: Box actions that the robot clips to [-1, 1] itself. Each
    episode starts without the contacts PyBullet kept from the one before (evobullet's
    environments do this in their reset; the stock ones are helped here), so that an
    episode's numbers do not depend on which episode a worker ran before it."""

    def start_episode(self) -> np.ndarray:
        obs = super().start_episode()
        env = self.env.unwrapped
        if hasattr(getattr(env, "robot", None), "robot_body"):
            from evobullet.locomotion import EvolutionStepMixin, forget_contacts
            if not isinstance(env, EvolutionStepMixin):   # whose reset has done it
                forget_contacts(env)
        return obs


class ErPolicy(Policy):
    """The C++ Er tasks. Observation and action buffers are shared by task and network."""

    def __init__(self, config: Config, env: Any, nrobots: int = 1, heterogeneous: int = 0) -> None:
        self.env = env
        super().__init__(config, env.ninputs, env.noutputs, env.low, env.high,
                         nrobots=nrobots, heterogeneous=heterogeneous)
        self.done = np.zeros(1, dtype=np.int32)
        self.dobj = np.zeros(DISPLAY_DOUBLES, dtype=np.float64)   # what render() draws
        env.copyObs(self.ob)
        env.copyAct(self.ac)
        env.copyDone(self.done)
        env.copyDobj(self.dobj)

    def seed_episodes(self, seed: int) -> None:
        super().seed_episodes(seed)
        self.env.seed(seed)

    def all_episodes(self, ntrials: int) -> list[tuple[float, int]]:
        # a candidate's episodes in one compiled call (ErDpole: in lock-step)
        return self.env.run_episodes(self.net, ntrials, self.maxsteps)

    def episode(self, trial: int, watcher: Watcher | None) -> tuple[float, int]:
        if watcher is None:   # nothing watches each step: the whole episode runs in C++
            total, steps = self.env.run_episode(self.net, self.maxsteps)
            return total, steps
        self.env.reset()
        self.net.resetNet()
        total, steps = 0.0, 0
        while steps < self.maxsteps:
            self.net.updateNet()
            reward = self.env.step()
            total += reward
            steps += 1
            watcher(trial, steps, reward, total)
            if self.done[0]:
                break
        return total, steps
