"""Chooses the evaluator of a run: this process, worker processes or a Ray cluster."""
import os

from evorobotpy.evaluation import ProcessEvaluator, SerialEvaluator
from evorobotpy.ray_evaluation import RayEvaluator


def make_evaluator(config, policy, workers):
    """workers: 1 -> this process; N > 1 -> N workers; 0 -> one per core (processes backend)."""
    if config.adapt.backend == "ray":
        return RayEvaluator(config, workers or os.cpu_count() or 1, config.adapt.ray_address)
    if workers == 0:
        workers = os.cpu_count() or 1
    if workers == 1:
        return SerialEvaluator(policy)
    return ProcessEvaluator(config, workers)
