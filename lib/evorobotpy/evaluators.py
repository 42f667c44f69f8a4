"""Chooses the evaluator of a run: this process, worker processes or a Ray cluster."""
from __future__ import annotations

import os

from evorobotpy.config import Config
from evorobotpy.evaluation import Evaluator, ProcessEvaluator, Rollouts, SerialEvaluator
from evorobotpy.ray_evaluation import RayEvaluator


def usable_cores() -> int:
    """The cores this process may run on: its CPU affinity (taskset, cgroups' cpusets),
    not the machine's count, so `workers = 0` starts no more workers than cores."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0)) or 1
    return os.cpu_count() or 1


def make_evaluator(config: Config, policy: Rollouts, workers: int) -> Evaluator:
    """workers: 1 -> this process; N > 1 -> N workers; 0 -> one per usable core."""
    if config.adapt.backend == "ray":
        return RayEvaluator(config, workers or usable_cores(), config.adapt.ray_address)
    if workers == 0:
        workers = usable_cores()
    if workers == 1:
        return SerialEvaluator(policy)
    return ProcessEvaluator(config, workers)
