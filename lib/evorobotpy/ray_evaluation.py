"""The same evaluation on a Ray cluster (optional: pip install -e ".[ray]").

Each actor owns an environment and a network, like a worker process; batches of jobs
go to actors as in evaluation.dispatch and results come back in job order, so a run on a cluster
writes the same files as a run on one core. With `ray_address` the run joins an
existing cluster (`ray start --head` on one machine, `ray start --address=...` on the
others); without it a local Ray instance starts with one CPU per worker.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from evorobotpy.config import Config
from evorobotpy.errors import UsageError
from evorobotpy.evaluation import Context, Job, Result, Scratch, WorkerError, dispatch, run_jobs


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise UsageError("backend = ray needs Ray: pip install -e \".[ray]\"") from None
    return ray


class RayEvaluator:
    def __init__(self, config: Config, workers: int, address: str = "") -> None:
        ray = self.ray = _import_ray()
        if not ray.is_initialized():
            options = {"address": address} if address else {"num_cpus": workers}
            # actors import evorobotpy as installed on their node (pip install evorobotpy)
            ray.init(include_dashboard=False, log_to_driver=False, **options)

        @ray.remote(num_cpus=1)
        class Worker:
            def __init__(self, config):
                from evorobotpy import problems
                self.policy = problems.make_policy(config)
                self.scratch = Scratch(self.policy.nparams)
                self.context = Context()

            def set_context(self, context):
                self.context = context
                self.policy.set_normalization_vector(context.normvector)

            def run(self, batch):
                results = run_jobs(self.policy, [job for _, job in batch], self.context, self.scratch)
                return [(index, result) for (index, _), result in zip(batch, results, strict=True)]

        self.actors = [Worker.remote(config) for _ in range(workers)]

    def set_context(self, context: Context) -> None:
        if context.family is not None:   # actors redraw the perturbations they need
            context = dataclasses.replace(context, family=context.family.with_noise(None))
        self._get([actor.set_context.remote(context) for actor in self.actors])

    def _get(self, refs: Any) -> Any:
        try:
            return self.ray.get(refs)
        except self.ray.exceptions.RayError as err:
            first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
            raise WorkerError(f"a Ray worker failed ({first}); the run stopped, its last checkpoint "
                              f"is kept: run the same command to resume") from None

    def run(self, jobs: Sequence[Job]) -> list[Result]:
        self.running = {}   # object ref -> actor index
        return dispatch(jobs, len(self.actors), self._give, self._returned)

    def _give(self, worker: int, batch: list[tuple[int, Job]]) -> None:
        self.running[self.actors[worker].run.remote(batch)] = worker

    def _returned(self, busy: list[int]) -> tuple[int, list[tuple[int, Result]]]:
        """The oldest batch of a busy actor: an actor runs its batches in order."""
        done, _ = self.ray.wait(list(self.running), num_returns=1)
        return self.running.pop(done[0]), self._get(done[0])

    def close(self) -> None:
        for actor in self.actors:
            self.ray.kill(actor)
        self.actors = []
