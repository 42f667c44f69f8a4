"""The same evaluation on a Ray cluster (optional: pip install -e ".[ray]").

Each actor owns an environment and a network, like a worker process; batches of jobs
go to actors as in evaluation.dispatch and results come back in job order, so a run on a cluster
writes the same files as a run on one core. With `ray_address` the run joins an
existing cluster (`ray start --head` on one machine, `ray start --address=...` on the
others); without it a local Ray instance starts with one CPU per worker.
"""
import dataclasses

from evorobotpy.errors import UsageError
from evorobotpy.evaluation import Scratch, WorkerError, dispatch, run_jobs


def _import_ray():
    try:
        import ray
    except ImportError:
        raise UsageError("backend = ray needs Ray: pip install -e \".[ray]\"") from None
    return ray


class RayEvaluator:
    def __init__(self, config, workers, address=""):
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
                self.context = None

            def set_context(self, context):
                self.context = context
                self.policy.set_normalization_vector(context.normvector)

            def run(self, batch):
                results = run_jobs(self.policy, [job for _, job in batch], self.context, self.scratch)
                return [(index, result) for (index, _), result in zip(batch, results)]

        self.actors = [Worker.remote(config) for _ in range(workers)]

    def set_context(self, context) -> None:
        context = dataclasses.replace(context, noise=None)   # actors redraw what they need
        self._get([actor.set_context.remote(context) for actor in self.actors])

    def _get(self, refs):
        try:
            return self.ray.get(refs)
        except self.ray.exceptions.RayError as err:
            first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
            raise WorkerError(f"a Ray worker failed ({first}); the run stopped, its last checkpoint "
                              f"is kept: run the same command to resume") from None

    def run(self, jobs: list) -> list:
        self.running = {}   # object ref -> actor index
        return dispatch(jobs, len(self.actors), self._give, self._returned)

    def _give(self, worker, batch):
        self.running[self.actors[worker].run.remote(batch)] = worker

    def _returned(self, busy):
        """The oldest batch of a busy actor: an actor runs its batches in order."""
        done, _ = self.ray.wait(list(self.running), num_returns=1)
        return self.running.pop(done[0]), self._get(done[0])

    def close(self) -> None:
        for actor in self.actors:
            self.ray.kill(actor)
        self.actors = []
