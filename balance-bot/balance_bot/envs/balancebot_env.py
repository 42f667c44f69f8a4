"""A two-wheeled robot that must keep its tall body upright (PyBullet, Gymnasium API)."""
import math
import os
import sys
import time
from pathlib import Path

import gymnasium
import numpy as np
import pybullet
import pybullet_data
from gymnasium import logger, spaces
from pybullet_utils import bullet_client

URDF_PATH = Path(__file__).resolve().parent.parent / "data" / "balancebot.urdf"


class BalancebotEnv(gymnasium.Env):
    """
    ## Description

    A box-shaped body (0.2 x 0.05 x 0.4 m, 0.8 kg) stands on two wheels (radius 0.1 m)
    that share one axle. The wheels are driven by velocity-controlled motors; the
    controller does not set the velocity directly but changes it a little at every
    step, as a throttle would. The goal is to keep the body from falling over while
    keeping the wheels slow.

    ## Action Space

    * ``BalancebotBulletEnv-v0`` (``discrete_actions=False``): ``Box(-1, 1, (1,), float32)``,
      the change of the wheel velocity in rad/s for this step. Values outside [-1, 1] are
      clipped. A continuous action suits evolutionary strategies, whose networks emit
      real numbers.
    * ``balancebot-v0`` (``discrete_actions=True``): ``Discrete(9)``, action ``k`` adds
      ``VELOCITY_STEPS[k]`` = -1, -0.5, -0.2, -0.01, 0, 0.01, 0.2, 0.5 or 1 rad/s.

    The commanded velocity is kept within [-24.6, 24.6] rad/s and applied to both wheels.

    ## Observation Space

    ``Box(float32)`` of shape (3,):

    | index | observation | min | max |
    |-------|-------------|-----|-----|
    | 0 | roll of the body (rotation about the axle), rad | -pi | pi |
    | 1 | roll rate, rad/s (clipped) | -50 | 50 |
    | 2 | commanded wheel velocity, rad/s | -24.6 | 24.6 |

    ## Rewards

    Every step gives ``1 - 0.05 |v|`` with ``v`` the wheel velocity commanded in that step:
    staying up is rewarded, racing the wheels to stay up is less so.

    ## Starting State

    Upright except for a roll drawn from U(-0.3, 0.3) rad with the env's ``np_random``,
    wheels on the ground, everything at rest, commanded velocity 0.

    ## Episode End

    * Termination: the body's centre of mass drops below z = 0.15 m (the robot fell).
    * Truncation: 500 steps (set by the registration, ``max_episode_steps=500``).

    ## Physics

    Gravity -10 m/s^2, one PyBullet step of 0.01 s per env step, motor torque at most
    ``MAX_MOTOR_FORCE`` N m. Each env owns its PyBullet client.

    ## Rendering

    ``render_mode="human"`` opens the PyBullet GUI and follows the robot in real time
    (on Linux without a ``DISPLAY`` it warns and simulates without a window);
    ``"rgb_array"`` returns a 240 x 320 x 3 uint8 picture from PyBullet's software
    (tiny) renderer, which needs no display.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 100}

    TIME_STEP = 0.01
    GRAVITY = -10.0
    MAX_WHEEL_SPEED = 24.6
    MAX_ROLL_RATE = 50.0  # far above what a fall reaches; keeps the space bounded
    MAX_MOTOR_FORCE = 10.0
    MAX_START_ROLL = 0.3
    FALLEN_HEIGHT = 0.15
    SPEED_COST = 0.05
    VELOCITY_STEPS = (-1.0, -0.5, -0.2, -0.01, 0.0, 0.01, 0.2, 0.5, 1.0)
    AXLE_HEIGHT = 0.1  # wheel radius: the axle's height when the wheels touch the ground
    RENDER_WIDTH, RENDER_HEIGHT = 320, 240

    def __init__(self, render_mode=None, discrete_actions=False):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, "
                             f"got {render_mode!r}")
        self.render_mode = render_mode
        self.discrete_actions = discrete_actions
        if discrete_actions:
            self.action_space = spaces.Discrete(len(self.VELOCITY_STEPS))
        else:
            self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        high = np.array([math.pi, self.MAX_ROLL_RATE, self.MAX_WHEEL_SPEED], dtype=np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)

        self._p = bullet_client.BulletClient(connection_mode=self._connection_mode())
        self.robot = None
        self.wheel_speed = 0.0

    def _connection_mode(self):
        if self.render_mode != "human":
            return pybullet.DIRECT
        if sys.platform.startswith(("linux", "freebsd")) and not os.environ.get("DISPLAY"):
            # PyBullet's GUI would abort the whole process without an X server
            logger.warn("render_mode='human' needs a display (DISPLAY is not set); "
                        "simulating without a window")
            return pybullet.DIRECT
        return pybullet.GUI

    # simulation ---------------------------------------------------------------------

    def _build_world(self, roll):
        p = self._p
        p.resetSimulation()
        p.setGravity(0, 0, self.GRAVITY)
        p.setTimeStep(self.TIME_STEP)
        p.setAdditionalSearchPath(pybullet_data.getDataPath())
        p.loadURDF("plane.urdf")
        # turn the robot about its axle, so that the wheels still just touch the ground
        base = [0.0, self.AXLE_HEIGHT * math.sin(roll), self.AXLE_HEIGHT * (1.0 - math.cos(roll))]
        self.robot = p.loadURDF(str(URDF_PATH), base, p.getQuaternionFromEuler([roll, 0.0, 0.0]))
        self.wheels = list(range(p.getNumJoints(self.robot)))
        for link in [-1] + self.wheels:  # no damping: only the motors brake the wheels
            p.changeDynamics(self.robot, link, linearDamping=0.0, angularDamping=0.0)

    def _observation(self):
        _, orientation = self._p.getBasePositionAndOrientation(self.robot)
        _, angular_velocity = self._p.getBaseVelocity(self.robot)
        roll = self._p.getEulerFromQuaternion(orientation)[0]
        roll_rate = min(max(angular_velocity[0], -self.MAX_ROLL_RATE), self.MAX_ROLL_RATE)
        return np.array([roll, roll_rate, self.wheel_speed], dtype=np.float32)

    def body_height(self):
        """Height of the body's centre of mass, m."""
        return self._p.getBasePositionAndOrientation(self.robot)[0][2]

    def velocity_change(self, action):
        if self.discrete_actions:
            if not self.action_space.contains(action):
                raise ValueError(f"action must be an integer in [0, {self.action_space.n}), got {action!r}")
            return self.VELOCITY_STEPS[int(action)]
        value = np.asarray(action, dtype=np.float64).reshape(-1)
        if value.size != 1:
            raise ValueError(f"action must hold one number, got shape {np.shape(action)}")
        return float(np.clip(value[0], -1.0, 1.0))

    # Gymnasium API ------------------------------------------------------------------

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        roll = float(self.np_random.uniform(-self.MAX_START_ROLL, self.MAX_START_ROLL))
        self._build_world(roll)
        self.wheel_speed = 0.0
        if self.render_mode == "human":
            self.render()
        return self._observation(), {}

    def step(self, action):
        if self.robot is None:
            raise RuntimeError("call reset() before step()")
        self.wheel_speed = float(np.clip(self.wheel_speed + self.velocity_change(action),
                                         -self.MAX_WHEEL_SPEED, self.MAX_WHEEL_SPEED))
        for wheel in self.wheels:
            self._p.setJointMotorControl2(self.robot, wheel, pybullet.VELOCITY_CONTROL,
                                          targetVelocity=self.wheel_speed, force=self.MAX_MOTOR_FORCE)
        self._p.stepSimulation()
        observation = self._observation()
        reward = 1.0 - self.SPEED_COST * abs(self.wheel_speed)
        terminated = self.body_height() < self.FALLEN_HEIGHT
        if self.render_mode == "human":
            self.render()
        return observation, reward, terminated, False, {}

    def render(self):
        if self.render_mode is None or self.robot is None:
            return None
        target = self._p.getBasePositionAndOrientation(self.robot)[0]
        if self.render_mode == "human":
            if self._p.getConnectionInfo()["connectionMethod"] == pybullet.GUI:
                self._p.resetDebugVisualizerCamera(1.2, 90.0, -20.0, target)
            time.sleep(self.TIME_STEP)
            return None
        view = self._p.computeViewMatrixFromYawPitchRoll(cameraTargetPosition=target, distance=1.2,
                                                         yaw=90.0, pitch=-20.0, roll=0.0, upAxisIndex=2)
        projection = self._p.computeProjectionMatrixFOV(
            fov=60.0, aspect=self.RENDER_WIDTH / self.RENDER_HEIGHT, nearVal=0.05, farVal=20.0)
        _, _, rgba, _, _ = self._p.getCameraImage(self.RENDER_WIDTH, self.RENDER_HEIGHT, view, projection,
                                                  renderer=pybullet.ER_TINY_RENDERER)
        rgba = np.asarray(rgba, dtype=np.uint8).reshape(self.RENDER_HEIGHT, self.RENDER_WIDTH, 4)
        return np.ascontiguousarray(rgba[:, :, :3])

    def close(self):
        if self._p is not None:
            self._p.disconnect()
            self._p = None
            self.robot = None
