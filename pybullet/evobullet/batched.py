"""The locomotors' observation and torques with one PyBullet call for all joints.

The stock robots of pybullet-envs-gymnasium read each joint with its own getJointState,
each body part with its own getLinkState and set each motor with its own
setJointMotorControl2, every call through a client wrapper that builds a new partial
function: on the ant and the walker that Python work takes longer than the physics.
`RobotQueries` asks PyBullet once per step for every joint (getJointStates), every
part (getLinkStates) and every torque (setJointMotorControlArray), then computes the
observation with the stock formulas, operation for operation, so the numbers are the
stock ones to the bit (tests/test_bullet_locomotion.py compares whole episodes).
Robots whose stock calc_state or apply_action is not the one written for here keep
their own (`for_robot` returns None).

The small-array numpy calls are written out as the ufuncs they reduce to
(`np.clip(x, lo, hi)` is `minimum(maximum(x, lo), hi)`, `x.mean()` is `add.reduce(x) / n`),
which gives the same bits without the dispatch that costs more than the arithmetic here.
"""
import numpy as np
import pybullet
from pybullet_envs_gymnasium.robot_locomotors import Humanoid, WalkerBase


class RobotQueries:
    """What one robot's batched queries need, read after the robot was loaded."""

    def __init__(self, robot):
        self.robot = robot
        self.client = robot._p._client
        joints = robot.ordered_joints
        self.joint_body = joints[0].bodies[joints[0].bodyIndex]
        self.joint_ids = [j.jointIndex for j in joints]
        self.lower = np.array([j.lowerLimit for j in joints])
        self.upper = np.array([j.upperLimit for j in joints])
        self.span = self.upper - self.lower
        # the parts in the stock order (the dict's), grouped by body for the queries
        self.part_rows = {}   # body -> (rows of the parts that are links, their link ids)
        self.base_rows = []   # (row, body) of the parts that are a body's base
        for row, part in enumerate(robot.parts.values()):
            body = part.bodies[part.bodyIndex]
            if part.bodyPartIndex == -1:
                self.base_rows.append((row, body))
            else:
                rows, links = self.part_rows.setdefault(body, ([], []))
                rows.append(row)
                links.append(part.bodyPartIndex)
        self.nparts = len(robot.parts)
        body = robot.robot_body
        self.torso = body.bodies[body.bodyIndex], body.bodyPartIndex
        if isinstance(robot, Humanoid):   # its motors, in its action order and gains
            motors, gains = robot.motors, [1 * power * robot.power for power in robot.motor_power]
        else:
            motors = joints
            gains = None
        self.motor_ids = [m.jointIndex for m in motors]
        self.motor_body = motors[0].bodies[motors[0].bodyIndex]
        self.fixed_gains = None if gains is None else np.array(gains)

    @staticmethod
    def for_robot(robot):   # -> RobotQueries or None
        """The batched queries of `robot`, or None where its stock methods must stay."""
        kind = type(robot)
        if kind.calc_state is not WalkerBase.calc_state:
            return None
        if kind.apply_action not in (WalkerBase.apply_action, Humanoid.apply_action):
            return None
        joints = robot.ordered_joints
        if len({j.bodies[j.bodyIndex] for j in joints}) != 1:
            return None
        return RobotQueries(robot)

    def gains(self) -> np.ndarray:
        """Torque per unit action of each motor (power_coef may change at a reset)."""
        if self.fixed_gains is not None:
            return self.fixed_gains
        return np.array([self.robot.power * j.power_coef for j in self.robot.ordered_joints])

    def apply_action(self, action: np.ndarray) -> None:
        """The stock torques, gain times the action clipped to [-1, 1], set in one call."""
        assert np.isfinite(action).all()
        torques = self.gains() * clip(action[:len(self.motor_ids)], 1.0)
        pybullet.setJointMotorControlArray(self.motor_body, self.motor_ids, pybullet.TORQUE_CONTROL,
                                           forces=torques.tolist(), physicsClientId=self.client)

    def part_positions(self) -> np.ndarray:
        """Every part's position (the centre of mass of a link), in the stock order: one
        row per part."""
        positions = [None] * self.nparts
        for row, body in self.base_rows:
            positions[row] = pybullet.getBasePositionAndOrientation(body, physicsClientId=self.client)[0]
        for body, (rows, links) in self.part_rows.items():
            states = pybullet.getLinkStates(body, links, physicsClientId=self.client)
            for row, state in zip(rows, states, strict=True):
                positions[row] = state[0]
        return np.array(positions)

    def torso_pose_and_speed(self) -> tuple:
        """The torso's position, quaternion and linear velocity (tuples), as the stock
        get_pose() and speed() give them."""
        body, link = self.torso
        if link == -1:
            xyz, quaternion = pybullet.getBasePositionAndOrientation(body, physicsClientId=self.client)
            velocity = pybullet.getBaseVelocity(body, physicsClientId=self.client)[0]
        else:
            state = pybullet.getLinkState(body, link, computeLinkVelocity=1, physicsClientId=self.client)
            xyz, quaternion, velocity = state[0], state[1], state[6]
        return xyz, quaternion, velocity

    def calc_state(self) -> np.ndarray:
        """The stock observation, with the attributes that the rewards read set as the
        stock calc_state sets them."""
        robot = self.robot
        states = pybullet.getJointStates(self.joint_body, self.joint_ids, physicsClientId=self.client)
        position = np.array([s[0] for s in states])
        velocity = np.array([s[1] for s in states])
        joints = np.empty(2 * len(states), dtype=np.float32)
        joints[0::2] = 2 * (position - self.lower) / self.span - 1.0
        joints[1::2] = 0.1 * velocity
        robot.joint_speeds = joints[1::2]
        robot.joints_at_limit = np.count_nonzero(np.abs(joints[0::2]) > 0.99)

        parts = self.part_positions()
        xyz, quaternion, speed = self.torso_pose_and_speed()
        robot.body_real_xyz = np.array(xyz)
        robot.body_xyz = (mean(parts[:, 0]), mean(parts[:, 1]), xyz[2])   # the torso's own z
        robot.body_rpy = pybullet.getEulerFromQuaternion(quaternion)
        z = robot.body_xyz[2]
        if robot.initial_z is None:
            robot.initial_z = z
        roll, pitch, yaw = robot.body_rpy
        to_target_y = robot.walk_target_y - robot.body_xyz[1]
        to_target_x = robot.walk_target_x - robot.body_xyz[0]
        robot.walk_target_theta = np.arctan2(to_target_y, to_target_x)
        to_target = np.array([to_target_y, to_target_x])
        robot.walk_target_dist = np.sqrt(to_target.dot(to_target))   # np.linalg.norm's own steps
        heading = robot.walk_target_theta - yaw
        # the body's velocity turned into the torso's heading
        cos, sin = np.cos(-yaw), np.sin(-yaw)
        turn = np.array([[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]])
        vx, vy, vz = np.dot(turn, speed)
        more = np.array([z - robot.initial_z, np.sin(heading), np.cos(heading),
                         0.3 * vx, 0.3 * vy, 0.3 * vz, roll, pitch], dtype=np.float32)
        return clip(np.concatenate([more, joints, robot.feet_contact]), 5.0)


def clip(x: np.ndarray, bound: float) -> np.ndarray:
    """np.clip(x, -bound, bound), bit for bit (NaN stays NaN)."""
    return np.minimum(np.maximum(x, -bound), bound)


def mean(x: np.ndarray) -> np.float64:
    """x.mean() of a 1-d float64 array, bit for bit."""
    return np.add.reduce(x) / len(x)
