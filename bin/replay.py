"""Test mode (-t / -T): replay a saved genotype, or a random policy, and show it.

Episodes are seeded with seed + 100000, the seed of the post-evaluation, so replaying
bestgS<s>.npy of a deterministic task gives back its bestgfit. Rendering: a window when
a display exists, a GIF/MP4 when a video file is given (-o), numbers only otherwise.
"""
import os
import sys

import numpy as np

import seeding
from errors import UsageError


def has_display():
    return sys.platform in ("darwin", "win32") or bool(os.environ.get("DISPLAY"))


def load_genotype_file(path):
    if not os.path.isfile(path):
        raise UsageError(f"the policy file {path} does not exist")
    try:
        values = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as err:
        raise UsageError(f"{path} is not a genotype file saved by es.py ({err})") from None
    if values.dtype.kind != "f" or values.ndim != 1:
        raise UsageError(f"{path} is not a genotype file: expected a 1-d float array, "
                         f"got {values.dtype} of shape {values.shape}")
    return values


class Frames:
    """Collects RGB frames and writes them as a GIF or MP4."""

    def __init__(self, path):
        ext = os.path.splitext(path)[1].lower()
        if ext not in (".gif", ".mp4"):
            raise UsageError(f"cannot record to {path}: use a .gif or .mp4 file name")
        self.path, self.frames = path, []

    def add(self, frame):
        if frame is not None:
            self.frames.append(np.asarray(frame, dtype=np.uint8))

    def write(self):
        import imageio.v2 as imageio
        if not self.frames:
            raise UsageError("nothing was rendered to record")
        if self.path.lower().endswith(".mp4"):
            try:
                imageio.mimsave(self.path, self.frames, fps=30)
            except (ImportError, ValueError, RuntimeError) as err:
                raise UsageError(f"cannot write MP4 ({err}); pip install imageio-ffmpeg or use .gif") from None
        else:
            imageio.mimsave(self.path, self.frames, duration=1000 / 30, loop=0)
        print(f"wrote {len(self.frames)} frames to {self.path}")


def test(policy, seed, genotype_path=None, watcher=None, frames=None):
    """Run the test episodes and print the reference's lines; return the mean fitness."""
    if genotype_path:
        policy.load_genotype(load_genotype_file(genotype_path), source=genotype_path)
    else:
        policy.reset(seed)
    ntrials = policy.nttrials if policy.nttrials > 0 else policy.ntrials

    def report(trial, fitness, steps):
        print(f"Trial {trial} Fit {fitness:.2f} Steps {steps}", flush=True)

    fitness, steps = policy.rollout(ntrials, seed + seeding.POSTEVAL_OFFSET, collect=False,
                                    watcher=watcher, report=report)
    if ntrials > 1:
        print(f"Average Fit {fitness:.2f} Steps {steps / ntrials:.2f}")
    print(f"Postevaluation: Average Fitness {fitness:.2f} Total Steps {steps}")
    if frames is not None:
        frames.write()
    return fitness


def run(config, args):
    """es.py -t / -T: build the problem with the right rendering and replay."""
    import problems
    path = os.path.join(args.outdir, args.testfile) if args.testfile else None
    frames = Frames(args.video) if args.video else None
    is_er = config.adapt.environment in problems.ER_TASKS
    render_mode = None
    if not is_er and args.test == 1:
        render_mode = "rgb_array" if frames else ("human" if has_display() else None)
    policy = problems.make_policy(config, render_mode=render_mode)
    print(policy.describe())
    watcher = None
    if frames is not None and render_mode == "rgb_array":
        watcher = lambda trial, step, reward, total: frames.add(policy.env.render())  # noqa: E731
    elif render_mode is None and frames is None and not has_display():
        print("No display: showing numbers only (use -o episode.gif to record the episodes)")
    test(policy, args.seed, path, watcher=watcher, frames=frames)
