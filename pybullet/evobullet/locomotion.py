"""Evolution-friendly variants of the PyBullet locomotors.

The stock rewards of pybullet-envs-gymnasium add an alive bonus and motor costs
that help gradient-based reinforcement learning but let an evolved walker score
well by standing still. The classes below reuse the stock robots, scenes and
observations unchanged and replace only the step: reward and termination.

Shared definitions (all per step of 4 physics sub-steps, dt = 0.0165 s):

* ``progress``: increase of the potential ``-distance_to_target / dt``, where the
  distance is measured in the xy plane from the mean position of the robot's
  parts to a target 1 km ahead on +x. (As in the stock code, the floor is one
  of the parts that enter the mean.)
* ``joints_at_limit``: number of joints whose position, rescaled to [-1, 1]
  between its limits, exceeds 0.99 in absolute value.
* ``z`` and ``pitch``: height and pitch of the torso.
* ground contacts of the feet (floor contacts only) are measured after the
  physics step; the observation carries those of the step before, as in the
  stock layout. The half-cheetah's fall is judged, as in the reference toolkit,
  on the contacts of the step before too (so a thigh or shin on the floor ends
  the episode one step after the touch); the other bodies use this step's.

| env | reward | terminated when |
|-----|--------|-----------------|
| Hopper, Walker2D | progress | z <= 0.8 or abs(pitch) >= 1.0 |
| HalfCheetah | progress - 0.1 joints_at_limit | z < 0.3, abs(pitch) > 1.0, or a thigh or shin down a step before |
| Ant | progress + 0.01 - 0.01 mean(a^2) - 0.1 joints_at_limit | z <= 0.26 |
| Humanoid | progress' + 1 + feet - 0.1 joints_at_limit - 0.1 angle_to_target^2 | z <= 0.78 |

Humanoid: progress' is progress clipped to [-1, 1] during the first 200 steps of
an episode; feet is -1 when no foot touches the ground, -0.33 when both do and 0
with one; initial joint positions are drawn from U(-0.03, 0.03) instead of
U(-0.1, 0.1), which avoids starting in self-collision.

Every episode also terminates if the observation stops being finite (the reference
skips that check for the half-cheetah; it only matters once the simulation has blown up).
"""
import numpy as np
import pybullet
from pybullet_envs_gymnasium.gym_locomotion_envs import (
    AntBulletEnv,
    HalfCheetahBulletEnv,
    HopperBulletEnv,
    HumanoidBulletEnv,
    Walker2DBulletEnv,
)
from pybullet_envs_gymnasium.robot_locomotors import Humanoid

from evobullet.batched import RobotQueries

JOINT_LIMIT_COST = 0.1


def wrap_angle(angle):
    """Angle in (-pi, pi]."""
    return float(np.arctan2(np.sin(angle), np.cos(angle)))


FAR_AWAY = (0.0, 0.0, 1.0e4)   # metres: no contact can survive a move there


def forget_contacts(env):
    """Drop the contact points PyBullet keeps from the previous episode.

    The stock reset restores the saved start state and re-draws the joints, but the
    contact manifolds of the last step before it survive, with the impulses that warm-
    start the next solve: the first steps of an episode then depend on how the episode
    before it ended (measured: one hopper episode scored 24.67 or 24.50 depending on its
    predecessor), so results depended on the order in which a worker ran its episodes.
    Lifting the robot out of reach and back, with a collision pass in between, frees
    the manifolds: every episode starts as the first one of a fresh environment, and
    positions and velocities are set back exactly."""
    bullet, part = env._p, env.robot.robot_body
    body = part.bodies[part.bodyIndex]   # the robot alone: an MJCF file may bring a floor too
    position, orientation = bullet.getBasePositionAndOrientation(body)
    bullet.resetBasePositionAndOrientation(body, FAR_AWAY, orientation)
    bullet.performCollisionDetection()
    bullet.resetBasePositionAndOrientation(body, position, orientation)


class EvolutionStepMixin:
    """Physics step shared by the evolution-friendly envs; subclasses define
    ``reward_terms(action, progress)`` (a dict of named terms that sum to the
    reward) and ``has_fallen()``."""

    reward_summary = ""
    # Whether has_fallen() sees the feet contacts of the step before (the reference's
    # half-cheetah) or of this step.
    falls_on_previous_contacts = False
    queries = None   # the robot's batched queries (evobullet.batched), once it is loaded
    feet_links = None

    def reset(self, seed=None, options=None):
        _, info = super().reset(seed=seed, options=options)
        forget_contacts(self)
        if self.queries is None:
            self.queries = RobotQueries.for_robot(self.robot) or self.robot
        # The stock reset reads the part positions before PyBullet has refreshed them
        # after the joints were re-drawn, so its start potential is off and the first
        # step's progress with it. Read the state again now that it is current.
        state = self.queries.calc_state()
        self.potential = self.robot.calc_potential()
        self.episode_steps = 0
        self.angle_to_target = self._current_angle_to_target()
        return state.astype(np.float32), info

    def step(self, action):
        action = np.asarray(action, dtype=np.float64)
        self.queries.apply_action(action)
        self.scene.global_step()
        state = self.queries.calc_state()  # also updates body_xyz and joints_at_limit
        if self.falls_on_previous_contacts:
            fallen = bool(self.has_fallen())
            self._update_feet_contact()
        else:
            self._update_feet_contact()

        previous_potential = self.potential
        self.potential = self.robot.calc_potential()
        progress = float(self.potential - previous_potential)
        self.episode_steps += 1
        self.angle_to_target = self._current_angle_to_target()

        terms = self.reward_terms(action, progress)
        reward = float(sum(terms.values()))
        if not self.falls_on_previous_contacts:
            fallen = bool(self.has_fallen())
        terminated = fallen or not bool(np.isfinite(state).all())
        self.rewards = list(terms.values())
        self.reward += reward
        return state, reward, terminated, False, {"reward_terms": terms}

    # robot state used by the rules ---------------------------------------------------

    def torso_height(self):
        return float(self.robot.body_xyz[2])

    def torso_pitch(self):
        return float(self.robot.body_rpy[1])

    def joint_limit_cost(self):
        return -JOINT_LIMIT_COST * float(self.robot.joints_at_limit)

    def feet_on_ground(self):
        """Names of the robot's tracked parts that touch the ground now."""
        return [name for name, contact in zip(self.robot.foot_list, self.robot.feet_contact, strict=True) if contact]

    def _update_feet_contact(self):
        client = self._p._client
        if self.feet_links is None:   # (body, link) of each foot, read once the robot is loaded
            self.feet_links = [(foot.bodies[foot.bodyIndex], foot.bodyPartIndex) for foot in self.robot.feet]
        for i, (body, link) in enumerate(self.feet_links):
            # the stock foot.contact_list(), without its client wrapper
            points = pybullet.getContactPoints(body, -1, link, -1, physicsClientId=client)
            touched = {(c[2], c[4]) for c in points}  # (other body, other link)
            self.robot.feet_contact[i] = 1.0 if touched & self.ground_ids else 0.0

    def _current_angle_to_target(self):
        return wrap_angle(self.robot.walk_target_theta - self.robot.body_rpy[2])


class EvoHopperEnv(EvolutionStepMixin, HopperBulletEnv):
    reward_summary = "reward = progress; terminated when z <= 0.8 or |pitch| >= 1.0"

    def reward_terms(self, action, progress):
        return {"progress": progress}

    def has_fallen(self):
        return self.torso_height() <= 0.8 or abs(self.torso_pitch()) >= 1.0


class EvoWalker2DEnv(EvolutionStepMixin, Walker2DBulletEnv):
    reward_summary = "reward = progress; terminated when z <= 0.8 or |pitch| >= 1.0"

    def reward_terms(self, action, progress):
        return {"progress": progress}

    def has_fallen(self):
        return self.torso_height() <= 0.8 or abs(self.torso_pitch()) >= 1.0


class EvoHalfCheetahEnv(EvolutionStepMixin, HalfCheetahBulletEnv):
    reward_summary = ("reward = progress - 0.1 joints_at_limit; terminated when z < 0.3, "
                      "|pitch| > 1.0 or a thigh or shin touched the ground in the step before")
    FORBIDDEN_CONTACTS = ("fshin", "fthigh", "bshin", "bthigh")
    falls_on_previous_contacts = True

    def reward_terms(self, action, progress):
        return {"progress": progress, "joints_at_limit": self.joint_limit_cost()}

    def has_fallen(self):
        if self.torso_height() < 0.3 or abs(self.torso_pitch()) > 1.0:
            return True
        return any(name in self.FORBIDDEN_CONTACTS for name in self.feet_on_ground())


class EvoAntEnv(EvolutionStepMixin, AntBulletEnv):
    reward_summary = ("reward = progress + 0.01 - 0.01 mean(a^2) - 0.1 joints_at_limit; "
                      "terminated when z <= 0.26")

    def reward_terms(self, action, progress):
        return {"progress": progress, "alive": 0.01,
                "action_cost": -0.01 * float(np.mean(np.square(action))),
                "joints_at_limit": self.joint_limit_cost()}

    def has_fallen(self):
        return self.torso_height() <= 0.26


class NarrowStartHumanoid(Humanoid):
    """Stock humanoid whose joints start in U(-0.03, 0.03) rather than U(-0.1, 0.1)."""

    initial_joint_halfrange = 0.03

    def robot_specific_reset(self, bullet_client):
        super().robot_specific_reset(bullet_client)  # draws the stock start, sets up motors
        r = self.initial_joint_halfrange
        for joint in self.ordered_joints:  # redraw before any physics step has run
            joint.reset_current_position(self.np_random.uniform(low=-r, high=r), 0)


class EvoHumanoidEnv(EvolutionStepMixin, HumanoidBulletEnv):
    reward_summary = ("reward = progress (clipped to [-1, 1] for 200 steps) + 1 + feet "
                      "- 0.1 joints_at_limit - 0.1 angle_to_target^2; terminated when z <= 0.78")
    CLIPPED_PROGRESS_STEPS = 200

    def __init__(self, render_mode=None):
        super().__init__(robot=NarrowStartHumanoid(), render_mode=render_mode)

    def feet_term(self):
        touching = len(self.feet_on_ground())
        return {0: -1.0, 1: 0.0}.get(touching, -0.33)

    def reward_terms(self, action, progress):
        if self.episode_steps <= self.CLIPPED_PROGRESS_STEPS:
            progress = min(max(progress, -1.0), 1.0)   # np.clip's result, without its dispatch
        return {"progress": progress, "alive": 1.0, "feet": self.feet_term(),
                "joints_at_limit": self.joint_limit_cost(),
                "angle": -0.1 * self.angle_to_target ** 2}

    def has_fallen(self):
        return self.torso_height() <= 0.78
