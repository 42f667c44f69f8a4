"""Evaluating candidates: in this process, or in long-lived worker processes.

An algorithm hands a list of Jobs to an evaluator and gets, in job order, each job's
fitness, steps and normalisation statistics. A job names its parameters either
directly or as an OpenAI-ES perturbation (generation, pair, sign) that the worker
redraws from the seed, so per generation only the centroid, seeds and fitnesses travel.
Every job runs through `run_job`, whichever evaluator runs it, and the caller folds the
results in job order: the numbers are the same for any number of workers.
"""
import dataclasses
import multiprocessing
import multiprocessing.connection
import os
import traceback

import numpy as np

import seeding
from errors import UsageError


@dataclasses.dataclass
class Job:
    ntrials: int
    seed: int                      # episode seed
    params: np.ndarray = None      # explicit parameters, or
    pair: tuple = None             # (generation, pair index, sign) of the context's centroid


@dataclasses.dataclass
class Context:
    """What all jobs of a generation share."""
    run_seed: int
    centroid: np.ndarray = None
    sigma: float = 0.0
    normvector: np.ndarray = None
    noise: np.ndarray = None       # the perturbations, when the evaluator shares our memory


@dataclasses.dataclass
class Result:
    fitness: float
    steps: int
    norm_stats: tuple = None       # (sum, sum of squares, count) collected, or None


def perturbed(centroid, sigma, noise, sign, out=None):
    """centroid + sign * sigma * noise, computed the same way in every process."""
    out = np.multiply(noise, sign * sigma, out=out)
    out += centroid
    return out


class Scratch:
    """Per-evaluator buffers: the candidate vector and the last perturbation redrawn."""

    def __init__(self, size):
        self.candidate = np.empty(size)
        self.noise = np.empty(size)
        self.noise_key = None


def job_params(job, context, scratch):
    if job.params is not None:
        return job.params
    t, index, sign = job.pair
    if context.noise is not None:
        noise = context.noise[index]
    else:   # redraw it; the two members of a pair often come one after the other
        if scratch.noise_key != (context.run_seed, t, index):
            seeding.normal_vector(context.run_seed, t, index, len(context.centroid), out=scratch.noise)
            scratch.noise_key = (context.run_seed, t, index)
        noise = scratch.noise
    return perturbed(context.centroid, context.sigma, noise, sign, out=scratch.candidate)


def run_job(policy, job, context, scratch):
    policy.set_params(job_params(job, context, scratch))
    fitness, steps = policy.rollout(job.ntrials, job.seed)
    return Result(fitness, steps, policy.collected_stats)


class SerialEvaluator:
    """Runs the jobs one after the other with the caller's own policy."""

    def __init__(self, policy):
        self.policy = policy
        self.context = None

    def set_context(self, context):
        self.context = context
        self.policy.set_normalization_vector(context.normvector)

    def run(self, jobs):
        scratch = Scratch(self.policy.nparams)
        return [run_job(self.policy, job, self.context, scratch) for job in jobs]

    def close(self):
        pass


class WorkerError(UsageError):
    """A worker process failed; the run stops with its last checkpoint intact."""


def _worker_main(connection, config):
    import problems
    try:
        policy = problems.make_policy(config)
        context, scratch = None, Scratch(policy.nparams)
        while True:
            message = connection.recv()
            if message[0] == "context":
                context = message[1]
                policy.set_normalization_vector(context.normvector)
            elif message[0] == "jobs":   # a batch of (index, job)
                connection.send(("results", [(index, run_job(policy, job, context, scratch))
                                             for index, job in message[1]]))
            else:
                return
    except EOFError:
        return
    except BaseException as err:   # report anything, then stop: the master ends the run
        connection.send(("error", f"{type(err).__name__}: {err}", traceback.format_exc()))


class ProcessEvaluator:
    """Long-lived worker processes, each with its own environment and network."""

    def __init__(self, config, workers):
        context = multiprocessing.get_context("spawn")
        self.connections, self.processes = [], []
        for _ in range(workers):
            mine, theirs = context.Pipe()
            process = context.Process(target=_worker_main, args=(theirs, config), daemon=True)
            process.start()
            theirs.close()
            self.connections.append(mine)
            self.processes.append(process)

    def set_context(self, context):
        context = dataclasses.replace(context, noise=None)   # workers redraw what they need
        for connection in self.connections:
            self._send(connection, ("context", context))

    def _send(self, connection, message):
        try:
            connection.send(message)
        except (BrokenPipeError, ConnectionResetError, EOFError):
            self._failed(self.connections.index(connection))

    def _failed(self, worker, detail=None):
        process = self.processes[worker]
        process.join(timeout=1)
        reason = detail or f"exit code {process.exitcode}"
        self.close()
        raise WorkerError(f"worker {worker} died ({reason}); the run stopped, its last checkpoint "
                          f"is kept: run the same command to resume")

    def run(self, jobs):
        """Dynamic dispatch of small batches: a worker gets the next batch as soon as it
        returns one. Batches of about a quarter of a worker's share keep the workers busy
        when episodes are short, without leaving one worker last with a long batch."""
        results = [None] * len(jobs)
        size = max(1, len(jobs) // (4 * len(self.connections)))
        batches = [[(i, jobs[i]) for i in range(start, min(start + size, len(jobs)))]
                   for start in range(0, len(jobs), size)][::-1]
        busy = set()
        for worker, connection in enumerate(self.connections):
            if batches:
                busy.add(worker)
                self._send(connection, ("jobs", batches.pop()))
        while busy:
            ready = multiprocessing.connection.wait([self.connections[w] for w in busy])
            for connection in ready:
                worker = self.connections.index(connection)
                try:
                    message = connection.recv()
                except (EOFError, ConnectionResetError):
                    self._failed(worker)
                if message[0] == "error":
                    self._failed(worker, message[1])
                for index, result in message[1]:
                    results[index] = result
                busy.discard(worker)
                if batches:
                    busy.add(worker)
                    self._send(connection, ("jobs", batches.pop()))
        return results

    def close(self):
        for connection in self.connections:
            try:
                connection.send(("stop",))
            except (BrokenPipeError, OSError):
                pass
        for process in self.processes:
            process.join(timeout=5)
            if process.is_alive():
                process.kill()
        self.connections, self.processes = [], []


def make_evaluator(config, policy, workers):
    """workers: 1 -> this process; N > 1 -> N workers; 0 -> one per core (processes backend)."""
    if config.adapt.backend == "ray":
        from ray_evaluation import RayEvaluator
        return RayEvaluator(config, workers or os.cpu_count() or 1, config.adapt.ray_address)
    if workers == 0:
        workers = os.cpu_count() or 1
    if workers == 1:
        return SerialEvaluator(policy)
    return ProcessEvaluator(config, workers)
