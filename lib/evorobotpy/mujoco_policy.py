"""The policy of Gymnasium's MuJoCo locomotors (Hopper-v5, HalfCheetah-v5, Walker2d-v5,
Ant-v5, Humanoid-v5), on the compiled twin or on Gymnasium's environment.

Gymnasium's environment (made with the [TASK] options) always draws the start states:
its reset, seeded with a job's episode seed on the job's first episode and continuing
its generator for the next ones, as GymPolicy does. With engine = twin the start states
are read off it (qpos, qvel) and the twin plays the episodes in C++, many candidates
per call (run_jobs); episodes that something watches (rendering, per-episode reports)
and every episode with engine = gymnasium are played by Gymnasium's step, one Python
call per step. The twin makes the same MuJoCo calls with the same arithmetic, so both
give the same numbers (tests/test_mujoco_twins.py).

An unstable simulation ends its episode: when a step leaves MuJoCo's bad-position,
-velocity or -acceleration warning raised (MuJoCo has then reset the robot to its
model pose), or a non-finite observation or reward, the episode ends there and that
step earns nothing (it counts as a step). Both engines apply the rule, so an exploding
candidate neither crashes the run, nor scores NaN, nor profits from the reset.
"""
from __future__ import annotations

import contextlib
import dataclasses
import functools
import math
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from evorobotpy import mujoco_tasks, mujoco_twin, seeding
from evorobotpy.errors import UsageError
from evorobotpy.policy import EPISODE_SHARE, Collect, GymPolicy

if TYPE_CHECKING:
    from evorobotpy.config import Config
    from evorobotpy.policy import Report, Watcher


@dataclasses.dataclass
class Scoring:
    """One reward set-up: Gymnasium's environment with its options, and its twin."""
    env: object
    twin: object = None    # evomujoco.LocomotorTwin, or None with engine = gymnasium


@contextlib.contextmanager
def quiet_mujoco() -> Iterator[None]:
    """MuJoCo's warnings dropped, rather than printed and written to MUJOCO_LOG.TXT in the
    user's folder: those about Gymnasium's own model files (the humanoid's uses a
    deprecated attribute) are not the user's to act on, and an unstable simulation is
    handled by the rule above (MuJoCo still counts its warnings in mjData)."""
    import mujoco
    mujoco.set_mju_user_warning(lambda message: None)
    try:
        yield
    finally:
        mujoco.set_mju_user_warning(None)


def make_env(name: str, options: dict, render_mode: str | None = None) -> Any:
    """Gymnasium's environment, made quietly."""
    import gymnasium as gym
    with quiet_mujoco():
        return gym.make(name, render_mode=render_mode, **options)


@functools.cache
def bad_state_warnings() -> tuple[int, ...]:
    """The indices in mjData.warning of MuJoCo's bad-position, -velocity and -acceleration
    warnings (looked up once: the rule is checked every step)."""
    import mujoco
    kinds = mujoco.mjtWarning
    return tuple(int(w) for w in (kinds.mjWARN_BADQPOS, kinds.mjWARN_BADQVEL, kinds.mjWARN_BADQACC))


def unstable(warning_counts: np.ndarray, obs: np.ndarray, reward: float) -> bool:
    """The rule above, on Gymnasium's side (`warning_counts`: mjData.warning.number, a view
    that MuJoCo's steps update)."""
    return (any(warning_counts[i] for i in bad_state_warnings()) or not math.isfinite(reward)
            or not np.isfinite(obs).all())


class MujocoPolicy(GymPolicy):
    def __init__(self, config: Config, task: mujoco_tasks.TaskSettings, render_mode: str | None = None) -> None:
        mujoco_twin.require_mujoco(task.name)
        self.task = task
        module = mujoco_twin.load(task.name) if task.engine == "twin" else None
        env = make_env(task.name, task.gym_options, render_mode)
        super().__init__(config, env)
        self.training = self._scoring(env, task.gym_options, module)
        self.posteval = self.training
        if task.posteval_standard and task.standard_options != task.gym_options:
            self.posteval = self._scoring(make_env(task.name, task.standard_options, render_mode),
                                          task.standard_options, module)
        self.time_limit = env.spec.max_episode_steps if env.spec is not None else None
        self.definition = self.net.definition()
        self.unstable_episodes = 0   # ended by the rule above, since the policy was made
        self.warning_counts = env.unwrapped.data.warning.number   # MuJoCo's, of the episode's environment

    def _scoring(self, env, options, module) -> Scoring:
        if module is None:
            return Scoring(env)
        twin = module.LocomotorTwin(self.task.robot, env.unwrapped.fullpath, dict(options))
        if twin.nobs != self.ninputs or twin.nu != self.noutputs:
            raise UsageError(f"{self.task.name}: the twin sees {twin.nobs} inputs and {twin.nu} actions, "
                             f"Gymnasium's environment {self.ninputs} and {self.noutputs}")
        return Scoring(env, twin)

    @property
    def engine(self) -> str:
        return "twin" if self.training.twin is not None else "gymnasium"

    def episode_limit(self) -> int:
        return min(self.maxsteps, self.time_limit) if self.time_limit else self.maxsteps

    @contextlib.contextmanager
    def scored(self, posteval: bool) -> Iterator[Scoring]:
        """Gymnasium's side (self.env) set to the post-evaluation's reward or training's."""
        scoring = self.posteval if posteval else self.training
        kept, self.env = self.env, scoring.env
        try:
            yield scoring
        finally:
            self.env = kept

    # --- evaluation --------------------------------------------------------------------
    def rollout(self, ntrials: int, seed: int, collect: int = Collect.SAMPLED, watcher: Watcher | None = None,
                report: Report | None = None, posteval: bool = False) -> tuple[float, int]:
        """As Policy.rollout; `posteval` scores on posteval_reward's reward."""
        with self.scored(posteval) as scoring:
            if scoring.twin is None or watcher is not None or report is not None:
                return super().rollout(ntrials, seed, collect, watcher, report)
            fitness, steps, stats = self._twin_jobs(scoring, [(ntrials, seed, collect)], self.params[None, :])[0]
            self.collected_stats = stats
            return fitness, steps

    def run_jobs(self, jobs: list, params: np.ndarray) -> list:
        """[(fitness, steps, normalisation statistics or None)] of evaluation.Jobs, in order;
        row i of `params` holds job i's parameters. Consecutive jobs of the same reward
        go to the twin in one call."""
        out, start = [], 0
        while start < len(jobs):
            posteval = jobs[start].posteval
            stop = start + 1
            while stop < len(jobs) and jobs[stop].posteval == posteval:
                stop += 1
            group = [(job.ntrials, job.seed, job.collect) for job in jobs[start:stop]]
            with self.scored(posteval) as scoring:
                if scoring.twin is None:
                    for i, (ntrials, seed, collect) in enumerate(group):
                        self.set_params(params[start + i])
                        fitness, steps = super().rollout(ntrials, seed, collect)
                        out.append((fitness, steps, self.collected_stats))
                else:
                    out += self._twin_jobs(scoring, group, params[start:stop])
            start = stop
        return out

    def _twin_jobs(self, scoring: Scoring, group: list, params: np.ndarray) -> list:
        qpos, qvel, gather = [], [], []
        for ntrials, seed, collect in group:
            share = EPISODE_SHARE[Collect(collect)] if self.normalize else 0.0
            picks = seeding.generator(seed, seeding.NORMALIZE).random(ntrials) if share > 0.0 else None
            for trial in range(ntrials):
                scoring.env.reset(seed=seed if trial == 0 else None)
                data = scoring.env.unwrapped.data
                qpos.append(data.qpos.copy())
                qvel.append(data.qvel.copy())
                gather.append(picks is not None and picks[trial] < share)
        fitness, steps, unstable_counts, stats = scoring.twin.run_jobs(
            self.definition, self.task.slots, np.ascontiguousarray(params, dtype=np.float64),
            np.array([seed for _, seed, _ in group], dtype=np.uint64),
            np.array([ntrials for ntrials, _, _ in group], dtype=np.int64),
            np.array(qpos), np.array(qvel), np.array(gather, dtype=np.uint8), self.episode_limit(),
            self.normvector if self.normalize else None)
        self.unstable_episodes += int(unstable_counts.sum())
        return [(float(f), int(s), st) for f, s, st in zip(fitness, steps, stats, strict=True)]

    def episode(self, trial: int, watcher: Watcher | None) -> tuple[float, int]:
        self.warning_counts = self.env.unwrapped.data.warning.number   # of the environment scoring it
        with quiet_mujoco():
            return super().episode(trial, watcher)

    def step_failed(self, obs: np.ndarray, reward: float) -> bool:
        """The rule above, on Gymnasium's side; counted in unstable_episodes."""
        if not unstable(self.warning_counts, obs, reward):
            return False
        self.unstable_episodes += 1
        return True


def make_policy(config: Config, name: str, render_mode: str | None = None) -> MujocoPolicy:
    task = mujoco_tasks.settings(config, name)
    if config.adapt.nrobots != 1:
        raise UsageError(f"{config.path}: {name} has one agent but [ADAPT] nrobots = {config.adapt.nrobots}")
    return MujocoPolicy(config, task, render_mode)
