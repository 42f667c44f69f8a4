"""Speed of es.py on the MuJoCo locomotors (the compiled twins, xmujoco/*.ini), side by
side with what they are measured against, all in env-steps per CPU-second of one core:

* es.py training: OpenAI-ES generations of the .ini in this process (one core: the
  episodes, the start states drawn by Gymnasium's reset, the ES step), from the .ini's
  start and, where the folder has one (xmujoco/<robot>/centroidS1.npy, or a path given
  as ROBOT=FILE), from a trained centroid, whose long episodes are where a run's time goes;
* EnvPool's random-action rate for the same task, one thread, batch size = the twin's
  slots (if envpool is installed: pip install envpool, 1.2 or later for the v5 tasks;
  no test needs it);
* Gymnasium's own environment, random actions, one Python step at a time;
* MuJoCo's own step (frame_skip mj_steps and the contact forces, random controls), the
  floor of any loop over the task;
* es.py training on the PyBullet twin of the robot (x<robot>/<robot>.ini), from its start
  and from its shipped centroid;
* two workers against one: wall time of the same generations (needs two idle cores).

Targets (issue 42): es.py >= 0.8x EnvPool; >= 2.5x PyBullet on the hopper, 8x on the
half-cheetah, 2x on the ant, 2.5x on the humanoid; 2 workers >= 1.8x one.

    python3 tests/bench/bench_mujoco.py [generations] [robot ...] [robot=centroid.npy ...]
"""
import contextlib
import io
import os
import statistics
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402
from bench_parallel import load_trained  # noqa: E402  (run from the repository root: tests/bench is first on sys.path)

from evorobotpy import (  # noqa: E402
    evaluators,
    experiment,
    problems,
)
from evorobotpy.mujoco_policy import make_env  # noqa: E402
from evorobotpy.runner import Runner  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
# robot: (MuJoCo .ini in xmujoco, PyBullet folder and .ini or None)
ROBOTS = {
    "hopper": ("hopper.ini", ("xhopper", "hopper.ini")),
    "halfcheetah": ("halfcheetah.ini", ("xhalfcheetah", "halfcheetah.ini")),
    "walker": ("walker.ini", ("xwalker", "walker.ini")),
    "ant": ("ant.ini", ("xant", "ant.ini")),
    "humanoid": ("humanoid.ini", ("xhumanoid", "humanoid.ini")),
}
TARGET_PYBULLET = {"hopper": 2.5, "halfcheetah": 8.0, "ant": 2.0, "humanoid": 2.5}
WORKER_ROUNDS = 3


def training(ini, generations, trained=None, workers=1, slots=None):
    """(env-steps per CPU-second of this process, per wall second) of `generations`
    OpenAI-ES generations after a warm-up one."""
    cfg, algorithm = experiment.configure(ini)
    if slots is not None:
        cfg.task["slots"] = str(slots)
    policy = problems.make_policy(cfg)
    policy.reset(1)
    if trained:
        load_trained(policy, trained)
    evaluator = evaluators.make_evaluator(cfg, policy, workers)
    try:
        with tempfile.TemporaryDirectory() as folder, contextlib.redirect_stdout(io.StringIO()):
            algo = Runner(algorithm.cls, policy, cfg, 1, outdir=folder, evaluator=evaluator,
                          initial=policy.params.copy())
            algo.started = time.time()
            algo.run_one_generation()
            steps0, cpu0, wall0 = algo.steps, time.process_time(), time.perf_counter()
            for _ in range(generations):
                algo.advance()
            algo.finish()
            steps = algo.steps - steps0
            return steps / (time.process_time() - cpu0), steps / (time.perf_counter() - wall0)
    finally:
        evaluator.close()


def gymnasium_rate(name, steps=3000):
    env = make_env(name, {})
    rng = np.random.default_rng(1)
    actions = rng.uniform(env.action_space.low, env.action_space.high,
                          (steps,) + env.action_space.shape).astype(np.float32)
    env.reset(seed=1)
    start = time.process_time()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    return steps / (time.process_time() - start)


def mujoco_floor(name, steps=3000):
    """MuJoCo's own stepping rate for the task: frame_skip mj_steps and the contact forces
    of one env-step, random controls, nothing else; no loop over the task can beat it."""
    import mujoco
    env = make_env(name, {}).unwrapped
    env.reset(seed=1)
    model, data = env.model, env.data
    controls = np.random.default_rng(1).uniform(-1, 1, (steps, model.nu))
    start = time.process_time()
    for control in controls:
        data.ctrl[:] = control
        mujoco.mj_step(model, data, nstep=env.frame_skip)
        mujoco.mj_rnePostConstraint(model, data)
    return steps / (time.process_time() - start)


def envpool_rate(name, batch, steps=20000):
    try:
        import envpool
    except ImportError:
        return None
    env = envpool.make_gymnasium(name, num_envs=batch, batch_size=batch, num_threads=1, seed=1)
    env.reset()
    rng = np.random.default_rng(1)
    shape = (batch,) + env.action_space.shape
    low, high = env.action_space.low, env.action_space.high
    calls = max(1, steps // batch)
    actions = [rng.uniform(low, high, shape).astype(np.float32) for _ in range(64)]
    start = time.process_time()
    for i in range(calls):
        env.step(actions[i % 64])
    return calls * batch / (time.process_time() - start)


def main(argv):
    generations = int(argv[0]) if argv and argv[0].isdigit() else 5
    words = [a for a in argv if not a.isdigit()]
    centroids = dict(a.split("=", 1) for a in words if "=" in a)
    chosen = [a for a in words if "=" not in a] or list(ROBOTS)
    for robot in chosen:
        ini_name, bullet = ROBOTS[robot]
        os.chdir(os.path.join(ROOT, "xmujoco"))
        ini = os.path.abspath(ini_name)
        cfg, _ = experiment.configure(ini)
        name, slots = cfg.adapt.environment, int(cfg.task.get("slots", 8))
        trained = centroids.get(robot) or os.path.join(ROOT, "xmujoco", robot, "centroidS1.npy")
        starts = [("start", None)] + ([("trained", os.path.abspath(trained))] if os.path.exists(trained) else [])
        pool = envpool_rate(name, slots)
        gym_loop = gymnasium_rate(name)
        floor = mujoco_floor(name)
        print(f"{name}: EnvPool random actions, batch {slots}: "
              f"{'not installed' if pool is None else f'{pool:8.0f}'}; Gymnasium's Python loop {gym_loop:8.0f}; "
              f"MuJoCo's own mj_step x frame_skip {floor:8.0f}", flush=True)
        bullet_rates = {}
        if bullet is not None and os.path.isdir(os.path.join(ROOT, bullet[0])):
            os.chdir(os.path.join(ROOT, bullet[0]))
            shipped = os.path.abspath("centroidS1.npy")
            for label, path in (("start", None), ("trained", shipped if os.path.exists(shipped) else None)):
                if label == "start" or path:
                    bullet_rates[label] = training(os.path.abspath(bullet[1]), max(1, generations // 2), path)[0]
        os.chdir(os.path.join(ROOT, "xmujoco"))
        for label, path in starts:
            cpu, _ = training(ini, generations, path)
            cpu_one, _ = training(ini, generations, path, slots=1)
            line = (f"  es.py training from the {label:7s}: {cpu:8.0f} steps/CPU-s ({slots} slots; 1 slot "
                    f"{cpu_one:8.0f}); {cpu / gym_loop:5.2f}x Gymnasium's loop")
            if pool:
                line += f"; {cpu / pool:5.2f}x EnvPool (target >= 0.8)"
            other = bullet_rates.get(label) or bullet_rates.get("start")
            if other:
                target = TARGET_PYBULLET.get(robot)
                line += f"; {cpu / other:5.2f}x PyBullet's {other:6.0f}" + (f" (target >= {target})" if target else "")
            print(line, flush=True)
        # interleaved rounds, median: one run's wall time here drifts by 20% from the next
        ratios = []
        for _ in range(WORKER_ROUNDS):
            wall_one = training(ini, generations, starts[-1][1], workers=1)[1]
            wall_two = training(ini, generations, starts[-1][1], workers=2)[1]
            ratios.append(wall_two / wall_one)
            print(f"  two workers: {wall_two / wall_one:4.2f}x one ({wall_one:.0f} -> {wall_two:.0f} steps per "
                  f"wall second)", flush=True)
        print(f"  two workers, median of {WORKER_ROUNDS}: {statistics.median(ratios):4.2f}x one (target >= 1.8; "
              f"needs two idle cores)", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
