"""Per-generation cost of the OpenAI-ES machinery (everything but the episodes).

Uses a policy whose rollout costs nothing, so the time is the perturbations, candidate
vectors, ranks, gradient, Adam step and checkpoint. Target: under 50 ms for 100,000
parameters with 20 pairs. Measured as CPU time of this process (the best of 10
generations), so other programs on the machine do not inflate it.

    python3 tests/bench/bench_es.py
"""
import contextlib
import io
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # CPU time of one thread, like the episodes
import runpy  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

from evorobotpy.config import from_options  # noqa: E402
from evorobotpy.runner import Runner  # noqa: E402
from evorobotpy.salimans import Salimans  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
# the tests' policy whose rollout costs nothing (tests/ is not a package: read by path)
QuadraticPolicy = runpy.run_path(os.path.join(HERE, "..", "fake_policy.py"))["QuadraticPolicy"]


def per_generation_ms(nparams, pairs=20, generations=10):
    config = from_options("bench", environment="Quadratic", maxmsteps=1e9, samplesize=pairs,
                          stepsize=0.01, noisestddev=0.02, wdecay=1)
    with tempfile.TemporaryDirectory() as folder:
        algo = Runner(Salimans, QuadraticPolicy(nparams, record=False), config, seed=1, outdir=folder)
        algo.started = time.time()
        best = float("inf")
        for _ in range(generations):
            t0 = time.process_time()
            with contextlib.redirect_stdout(io.StringIO()):   # its generation lines
                algo.advance()
            algo.save_checkpoint()
            best = min(best, time.process_time() - t0)
    return best * 1000


if __name__ == "__main__":
    for n in (1000, 100000):
        print(f"OpenAI-ES overhead, {n:>6} parameters, 20 pairs: {per_generation_ms(n):7.2f} ms/generation "
              f"(target < 50 ms at 100,000)")
