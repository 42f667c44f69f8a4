"""Gymnasium environments around the C++ Er tasks (modules ErDpole and ErDiscrim; ErPredprey
in ergym.predprey).

Each environment owns one task object (`PyErProblem`) and the NumPy buffers the task
reads and writes: a float32 observation, a float32 action and an int32 done flag (every
robot's, one after the other), registered once in the constructor. `step` copies the action into its buffer, lets the
C++ task advance, and returns a copy of the observation buffer, so what the caller
keeps is never overwritten by the next step.

Seeding: `reset(seed=s)` seeds Gymnasium's `np_random` with s and then the task's own
generator with an integer drawn from it; `reset()` without a seed continues the task's
generator (the first unseeded reset seeds it from a fresh `np_random`). Everything
random in a task (start states, sensor noise) comes from that generator, so the same
seed and actions give the same episode.

Rendering uses the toolkit's drawing code (evorobotpy.renderworld, loaded by
`ergym._renderworld`): "rgb_array" returns the frame of renderworld's Canvas (the
task's world scaled to fill the frame below the bars, its robot and objects named, the
infrared rays drawn to what they meet, a scale bar, rows of bars with a zero line and a
+-1 scale for the observation, in red, and the last action, in blue, and the step and
return); "human" shows the same frames in a pyglet window, paced at
`metadata["render_fps"]`.
"""
import time

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ergym._renderworld import load_renderworld
from evorobotpy.envnames import ER_TASKS

RENDER_DOUBLES = 1000   # room for 100 drawing records, more than either task writes


class ErTaskEnv(gym.Env):
    """What both tasks share: buffers, seeding, stepping and rendering. Subclasses set
    `task_module` and the spaces, and may add accessors for the task's state."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}
    task_module = None       # name of the compiled task (evorobotpy.envnames.ER_TASKS)
    ninputs = noutputs = 0   # per robot
    nrobots = 1

    def __init__(self, render_mode=None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"{type(self).__name__}: render_mode must be None or one of "
                             f"{self.metadata['render_modes']}, got {render_mode!r}")
        self.render_mode = render_mode
        module = ER_TASKS[self.task_module].load()   # the compiled task, from the toolkit's registry
        self.task = module.PyErProblem()
        expected = (self.ninputs, self.noutputs, self.nrobots)
        if (self.task.ninputs, self.task.noutputs, self.task.nrobots) != expected:
            raise RuntimeError(f"{self.task_module} reports {self.task.ninputs} inputs, "
                               f"{self.task.noutputs} outputs, {self.task.nrobots} robots; "
                               f"{type(self).__name__} expects {', '.join(map(str, expected))}")
        # The task keeps pointers into these arrays: they live as long as the environment.
        self._obs = np.zeros(self.ninputs * self.nrobots, dtype=np.float32)
        self._act = np.zeros(self.noutputs * self.nrobots, dtype=np.float32)
        self._done = np.zeros(1, dtype=np.int32)
        self._dobj = np.zeros(RENDER_DOUBLES, dtype=np.float64)
        self.task.copyObs(self._obs)
        self.task.copyAct(self._act)
        self.task.copyDone(self._done)
        self.task.copyDobj(self._dobj)
        self._task_seeded = False
        self._has_reset = False
        self._steps, self._return = 0, 0.0
        self._renderworld = None
        self._canvas = None
        self._window = None
        self._last_shown = None
        if render_mode is not None:
            self._renderworld = load_renderworld()
            if render_mode == "human" and not self._renderworld.display_available():
                raise RuntimeError(f"{type(self).__name__}: render_mode='human' needs a display "
                                   f"(DISPLAY or WAYLAND_DISPLAY is not set); use "
                                   f"render_mode='rgb_array' to get the frames instead")

    # --- the Gymnasium API -----------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if seed is not None or not self._task_seeded:
            self.task.seed(int(self.np_random.integers(0, 2 ** 63 - 1, dtype=np.int64)))
            self._task_seeded = True
        self._act[:] = 0.0
        self.task.reset()
        self._has_reset = True
        self._steps, self._return = 0, 0.0
        if self.render_mode == "human":
            self.render()
        return self._obs.copy(), {}

    def step(self, action):
        if not self._has_reset:
            raise gym.error.ResetNeeded(f"{type(self).__name__}: call reset() before step()")
        action = np.asarray(action, dtype=np.float32)
        if action.size != self.noutputs:
            raise ValueError(f"{type(self).__name__}.step: expected an action of {self.noutputs} "
                             f"value(s), got shape {action.shape}")
        self._act[:] = action.reshape(-1)
        reward = float(self.task.step())
        self._steps += 1
        self._return += reward
        terminated = bool(self._done[0])
        if self.render_mode == "human":
            self.render()
        return self._obs.copy(), reward, terminated, False, {}

    def render(self):
        if self.render_mode is None:
            gym.logger.warn(f"{type(self).__name__}.render() does nothing without a render_mode; "
                            f"create the environment with render_mode='rgb_array' or 'human'")
            return None
        frame = self._draw()
        if self.render_mode == "rgb_array":
            return frame
        self._show(frame)
        return None

    def close(self):
        if self._window is not None:
            self._window.close()
            self._window = None

    def _set_task_options(self, options):
        """The task's [TASK] options (module.TASK_OPTIONS), given as keywords."""
        known = ER_TASKS[self.task_module].load().TASK_OPTIONS
        for name, value in options.items():
            if name not in known:
                raise TypeError(f"{type(self).__name__}: unknown option {name!r}; the options are "
                                f"{', '.join(known)}")
            setattr(self.task, name, value)

    # --- drawing ---------------------------------------------------------------------
    def _draw(self):
        if self._canvas is None:
            self._canvas = self._renderworld.Canvas()
        self.task.render()
        return self._canvas.draw_scene(self._dobj, self._caption(), ob=self._obs, ac=self._act,
                                       step=self._steps, fitness=self._return, world=self.task_module)

    def _caption(self):
        """The name on the frame's text line."""
        return self.spec.id if self.spec else type(self).__name__

    def _show(self, frame):
        if self._window is None:
            self._window = self._renderworld.Window(caption=type(self).__name__)
        # keep to render_fps, so an episode plays at its simulated speed
        period = 1.0 / self.metadata["render_fps"]
        if self._last_shown is not None:
            wait = self._last_shown + period - time.monotonic()
            if wait > 0:
                time.sleep(wait)
        self._window.show(frame)
        self._last_shown = time.monotonic()


class ErDpoleEnv(ErTaskEnv):
    """
    ## Description

    Double pole balancing without velocity information (the non-Markovian variant of
    Wieland's benchmark): two poles of different lengths are hinged side by side on a cart
    that moves along a 4.8 m track. A force on the cart must keep both poles up and the
    cart on the track. Only positions are observed, so a policy has to infer the
    velocities from successive observations (a recurrent network, e.g. an LSTM).

    Physics (C++, lib/erdpole/dpole.cpp): cart 1 kg; long pole 0.1 kg, half-length 0.5 m;
    short pole 0.05 kg, half-length 0.25 m; hinge friction 2e-6, no cart friction;
    classical Runge-Kutta, two steps of 0.01 s per control step (0.02 s).

    ## Action Space

    `Box(-1, 1, (1,), float32)`: the force on the cart, 10 N times the action. Values
    outside [-1, 1] are clipped by the task.

    ## Observation Space

    `Box(float32)` of shape (3,):

    | Num | Observation              | Min      | Max     |
    |-----|--------------------------|----------|---------|
    | 0   | cart position x / 4.8    | -1.0     | 1.0     |
    | 1   | long pole angle / 0.52   | -2.41665 | 2.41665 |
    | 2   | short pole angle / 0.52  | -2.41665 | 2.41665 |

    Angles are in radians from the vertical, positive leaning towards +x. While an
    episode runs, |x| <= 2.4 m (observation within ±0.5) and both |angles| <= 0.628329
    rad (±1.2083); the bounds of the space are twice those limits, so the observation of
    the step that fails (which overshoots by at most one control step) is still inside.

    ## Rewards

    1 for every step after which the cart is on the track and both poles are within
    0.628329 rad (36 degrees) of the vertical; 0 for the step that fails. The return is
    the number of steps balanced, at most 1000 with the registered time limit.

    ## Starting State

    The six state variables x, x', θ1, θ1', θ2, θ2' are drawn independently and uniformly
    from (-r, r) with r = 1.944 m, 1.215 m/s, 0.10472 rad, 0.135088 rad/s, 0.10472 rad,
    0.135088 rad/s.

    ## Episode End

    1. Termination: |x| > 2.4 m, or either pole more than 0.628329 rad from the vertical
       (a NaN state, e.g. from a NaN action, counts as failure).
    2. Truncation: 1000 steps (the `max_episode_steps` of `ErDpole-v0`).

    ## Arguments

    `gymnasium.make("ErDpole-v0", render_mode=None | "rgb_array" | "human")` after
    `import ergym`. `get_state()` returns the full state [x, x', θ1, θ1', θ2, θ2'].

    ## Differences from the es.py experiment

    es.py's `xdpole/ErDpole.ini` runs the same task with 1000-step episodes and averages
    the return over 10 episodes per evaluation; here an episode is one `reset()`.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}
    task_module = "ErDpole"
    ninputs, noutputs = 3, 1
    X_SCALE, ANGLE_SCALE = 4.8, 0.52
    TRACK_LIMIT, ANGLE_LIMIT = 2.4, 0.628329

    def __init__(self, render_mode=None):
        super().__init__(render_mode)
        x_bound = 2 * self.TRACK_LIMIT / self.X_SCALE
        angle_bound = 2 * self.ANGLE_LIMIT / self.ANGLE_SCALE
        high = np.array([x_bound, angle_bound, angle_bound], dtype=np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)

    def get_state(self):
        """[x, x', θ1, θ1', θ2, θ2'] (float64 copy)."""
        return self.task.get_state()


class ErDiscrimEnv(ErTaskEnv):
    """
    ## Description

    A Khepera robot (a 55 mm disk with two wheels) in a walled 400 x 400 mm arena must
    find a small cylinder (radius 12.5 mm) that its infrared sensors barely tell from the
    walls, go to it and stay close to it without touching anything. The simulation is
    the toolkit's C++ robot simulator (lib/robot-env); doc/infrared.md describes the
    sensors.

    ## Action Space

    `Box(-1, 1, (2,), float32)`: the speeds of the left and right wheel as fractions of
    the maximum, 144 mm/s (one control step lasts 0.1 s). As in the reference task,
    values outside [-1, 1] are not clipped (`clip_actions=True` clips them).

    ## Observation Space

    `Box(-0.3606, 1.3606, (8,), float32)`: the 8 infrared proximity sensors (0 nothing
    within range, 1 saturated; range a few centimetres), each with Gaussian noise of
    standard deviation 0.03 added at every step and, as in the reference task, not
    clipped: readings run a little below 0 and above 1. The bounds are those the noise
    generator can reach (12.02 standard deviations); with `clip_observations=True` the
    space is `Box(0, 1)`. Sensors 0-5 face the front half (right to left), 6 and 7 the
    back.

    ## Rewards

    1 for every step that ends with the robot's centre less than 100 mm from the
    cylinder's centre (robot radius 27.5 + cylinder radius 12.5 + 60 mm), 0 otherwise and
    on the step that collides. The return is the number of steps spent near the cylinder,
    at most 500 with the registered time limit.

    ## Starting State

    Drawn in this order: the cylinder's centre uniformly in [100, 300] x [100, 200] mm; the
    robot's heading uniformly in [0, 2π); its centre uniformly in [150, 250] x [270, 370]
    mm (the arena's corner is at (0, 0), y up).

    ## Episode End

    1. Termination: the robot touches a wall or the cylinder (the move is undone and the
       episode ends).
    2. Truncation: 500 steps (the `max_episode_steps` of `ErDiscrim-v0`).

    ## Arguments

    `gymnasium.make("ErDiscrim-v0", render_mode=None | "rgb_array" | "human", **options)`
    after `import ergym`, where the options are the task's [TASK] options (`ir_noise`,
    `ir_rows`, `clip_observations`, `clip_actions`; ErDiscrim.TASK_OPTIONS lists them
    with their defaults). `robot_pose()` gives (x, y, heading), `cylinder()` (x, y,
    radius) and `distance_to_cylinder()` the centre distance in mm.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}
    task_module = "ErDiscrim"
    ninputs, noutputs = 8, 2
    NEAR_DISTANCE = 100.0

    def __init__(self, render_mode=None, **options):
        super().__init__(render_mode)
        self._set_task_options(options)
        low, high = self.task.observation_bounds()
        self.observation_space = spaces.Box(np.float32(low), np.float32(high), shape=(8,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def robot_pose(self):
        """(x, y, heading) of the robot, mm and rad."""
        return self.task.pose()

    def cylinder(self):
        """(x, y, radius) of the cylinder, mm."""
        return self.task.cylinder()

    def distance_to_cylinder(self):
        """Distance in mm between the robot's centre and the cylinder's centre."""
        x, y, _ = self.task.pose()
        cx, cy, _ = self.task.cylinder()
        return float(np.hypot(x - cx, y - cy))
