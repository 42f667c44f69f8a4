"""Evolution-friendly PyBullet locomotors (package evobullet).

Rewards are recomputed here from the simulator state read directly from PyBullet
(link positions, joint angles and limits, contact points), not from the values the
environment keeps, and compared with what ``step`` returns.
"""
import math

import gymnasium
import numpy as np
import pybullet
import pytest

import evobullet  # noqa: F401  (registers the ids)

DT = 0.0165  # 4 sub-steps of 0.0165 / 4 s
TARGET = (1000.0, 0.0)
FEET = {
    "Hopper": ["foot"],
    "Walker2D": ["foot", "foot_left"],
    "HalfCheetah": ["ffoot", "fshin", "fthigh", "bfoot", "bshin", "bthigh"],
    "Ant": ["front_left_foot", "front_right_foot", "left_back_foot", "right_back_foot"],
    "Humanoid": ["right_foot", "left_foot"],
}
ROBOTS = list(FEET)


def make(robot, stock=False):
    env_id = f"{robot}BulletEnv-v0" if stock else f"evorobotpy/{robot}BulletEnv-v0"
    return gymnasium.make(env_id)


class Probe:
    """Reads a robot's state straight from the PyBullet client of an env."""

    def __init__(self, env):
        u = env.unwrapped
        self.p = u._p
        self.body = u.robot.objects[0]
        self.floor = u.stadium_scene.ground_plane_mjcf[0]
        infos = [self.p.getJointInfo(self.body, j) for j in range(self.p.getNumJoints(self.body))]
        self.link = {info[12].decode(): info[0] for info in infos}  # link j hangs from joint j
        self.joint = {info[1].decode(): info[0] for info in infos}
        self.motors = [(info[0], info[8], info[9]) for info in infos
                       if info[2] in (pybullet.JOINT_REVOLUTE, pybullet.JOINT_PRISMATIC)
                       and not info[1].startswith(b"ignore")]
        self.torso_is_base = self.p.getBodyInfo(self.body)[0] == b"torso"

    def torso(self):
        if self.torso_is_base:
            return self.p.getBasePositionAndOrientation(self.body)
        return self.p.getLinkState(self.body, self.link["torso"])[:2]

    def mean_xy(self):
        # The stock robots average over every part they know: all links, the base
        # when it is the torso, and the floor (added to the parts at reset).
        points = [self.p.getLinkState(self.body, j)[0] for j in range(self.p.getNumJoints(self.body))]
        if self.torso_is_base:
            points.append(self.p.getBasePositionAndOrientation(self.body)[0])
        points.append(self.p.getBasePositionAndOrientation(self.floor)[0])
        xyz = np.array(points)
        return xyz[:, 0].mean(), xyz[:, 1].mean()

    def potential(self):
        x, y = self.mean_xy()
        return -math.hypot(TARGET[0] - x, TARGET[1] - y) / DT

    def z_pitch_yaw(self):
        position, orientation = self.torso()
        _, pitch, yaw = self.p.getEulerFromQuaternion(orientation)
        return position[2], pitch, yaw

    def joints_at_limit(self):
        count = 0
        for j, low, high in self.motors:
            q = self.p.getJointState(self.body, j)[0]
            count += abs(2.0 * (q - low) / (high - low) - 1.0) > 0.99
        return count

    def touching(self, link_name):
        return len(self.p.getContactPoints(self.body, self.floor, self.link[link_name])) > 0

    def angle_to_target(self):
        x, y = self.mean_xy()
        angle = math.atan2(TARGET[1] - y, TARGET[0] - x) - self.z_pitch_yaw()[2]
        return math.atan2(math.sin(angle), math.cos(angle))

    def drop_floor_collisions(self):
        for link in range(-1, self.p.getNumJoints(self.body)):
            self.p.setCollisionFilterPair(self.body, self.floor, link, -1, 0)


def expected_reward(robot, probe, action, progress, step):
    at_limit = probe.joints_at_limit()
    if robot in ("Hopper", "Walker2D"):
        return progress
    if robot == "HalfCheetah":
        return progress - 0.1 * at_limit
    if robot == "Ant":
        return progress + 0.01 - 0.01 * np.mean(np.square(action)) - 0.1 * at_limit
    feet_down = sum(probe.touching(f) for f in FEET["Humanoid"])
    feet = {0: -1.0, 1: 0.0, 2: -0.33}[feet_down]
    if step <= 200:
        progress = min(max(progress, -1.0), 1.0)
    return progress + 1.0 + feet - 0.1 * at_limit - 0.1 * probe.angle_to_target() ** 2


def legs_down(probe):
    return any(probe.touching(n) for n in ("fshin", "fthigh", "bshin", "bthigh"))


def expected_terminated(robot, probe, legs_before):
    """legs_before: whether a half-cheetah's thigh or shin touched the floor after the
    step before (the reference judges its fall on those contacts)."""
    z, pitch, _ = probe.z_pitch_yaw()
    if robot in ("Hopper", "Walker2D"):
        return z <= 0.8 or abs(pitch) >= 1.0
    if robot == "HalfCheetah":
        return z < 0.3 or abs(pitch) > 1.0 or legs_before
    return z <= (0.26 if robot == "Ant" else 0.78)


@pytest.mark.parametrize("robot", ROBOTS)
def test_reward_and_termination_match_the_formula_on_recorded_steps(robot):
    env = make(robot)
    env.reset(seed=3)
    probe = Probe(env)
    assert len(probe.motors) == env.action_space.shape[0]
    rng = np.random.default_rng(11)
    actions = rng.uniform(-1.0, 1.0, size=(60,) + env.action_space.shape).astype(np.float32)
    potential = probe.potential()
    legs_before = False   # the contacts are cleared at reset
    for step, action in enumerate(actions, start=1):
        _, reward, terminated, truncated, info = env.step(action)
        new_potential = probe.potential()
        progress = new_potential - potential
        potential = new_potential
        assert reward == pytest.approx(expected_reward(robot, probe, action, progress, step), abs=1e-7)
        assert reward == pytest.approx(sum(info["reward_terms"].values()), abs=1e-12)
        assert terminated == expected_terminated(robot, probe, legs_before)
        legs_before = robot == "HalfCheetah" and legs_down(probe)
        assert not truncated
        if terminated:
            break
    env.close()


def _set_planar_torso(probe, z=None, pitch=None):
    """Planar robots hang from the world by root joints: x slider, z slider, pitch hinge."""
    if z is not None:
        current = probe.z_pitch_yaw()[0]
        q = probe.p.getJointState(probe.body, 1)[0]
        probe.p.resetJointState(probe.body, 1, q + z - current)
    if pitch is not None:
        probe.p.resetJointState(probe.body, 2, pitch)


def _set_free_torso(probe, z):
    probe.p.resetBasePositionAndOrientation(probe.body, [0.0, 0.0, z], [0.0, 0.0, 0.0, 1.0])


def _one_step_from(robot, z=None, pitch=None, joints=None):
    """Terminated flag of the first step from a posed robot, with the floor not
    colliding (so only the pose rule is tested), unless joints are given (contact test)."""
    env = make(robot)
    env.reset(seed=0)
    probe = Probe(env)
    if joints is None:
        probe.drop_floor_collisions()
    else:
        for name, value in joints.items():
            probe.p.resetJointState(probe.body, probe.joint[name], value)
    if robot in ("Hopper", "Walker2D", "HalfCheetah"):
        _set_planar_torso(probe, z=z, pitch=pitch)
    else:
        _set_free_torso(probe, z)
    _, _, terminated, _, _ = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    state = probe.z_pitch_yaw()
    env.close()
    return terminated, state


@pytest.mark.parametrize("robot, threshold", [("Hopper", 0.8), ("Walker2D", 0.8), ("HalfCheetah", 0.3),
                                              ("Ant", 0.26), ("Humanoid", 0.78)])
def test_low_torso_terminates_just_below_the_stated_height(robot, threshold):
    low, (z_low, pitch_low, _) = _one_step_from(robot, z=threshold - 0.02)
    high, (z_high, _, _) = _one_step_from(robot, z=threshold + 0.02)
    assert z_low < threshold < z_high and abs(pitch_low) < 0.1
    assert low and not high


@pytest.mark.parametrize("robot", ["Hopper", "Walker2D", "HalfCheetah"])
def test_pitch_beyond_one_radian_terminates(robot):
    for sign in (1.0, -1.0):
        tilted, (z, pitch, _) = _one_step_from(robot, z=1.5, pitch=1.1 * sign)
        assert tilted and abs(pitch) > 1.0 and z > 0.8
        upright, _ = _one_step_from(robot, z=1.5, pitch=0.9 * sign)
        assert not upright


@pytest.mark.parametrize("part, ends_episode", [("fshin", True), ("bshin", True),
                                                ("ffoot", False), ("bfoot", False)])
def test_halfcheetah_ends_when_a_shin_touches_the_ground_but_not_a_foot(part, ends_episode):
    env = make("HalfCheetah")
    env.reset(seed=0)
    probe = Probe(env)
    link = probe.link[part]
    for other in range(-1, probe.p.getNumJoints(probe.body)):  # only `part` can meet the floor
        probe.p.setCollisionFilterPair(probe.body, probe.floor, other, -1, int(other == link))
    bottom = probe.p.getAABB(probe.body, link)[0][2]
    _set_planar_torso(probe, z=probe.z_pitch_yaw()[0] - bottom)  # bounding box touching the floor
    for _ in range(20):  # fall the last few millimetres
        _, _, terminated, _, _ = env.step(np.zeros(6, dtype=np.float32))
        if probe.touching(part):
            break
    z, pitch, _ = probe.z_pitch_yaw()
    assert probe.touching(part) and z >= 0.3 and abs(pitch) < 1.0
    # as in the reference, the fall is judged on the contacts of the step before
    assert not terminated
    _, _, terminated, _, _ = env.step(np.zeros(6, dtype=np.float32))
    assert probe.touching(part)
    assert terminated == ends_episode
    env.close()


def test_stock_halfcheetah_keeps_its_rule_and_never_terminates():
    env = make("HalfCheetah", stock=True)
    env.reset(seed=0)
    probe = Probe(env)
    probe.drop_floor_collisions()
    _set_planar_torso(probe, z=0.2)
    assert not env.step(np.zeros(6, dtype=np.float32))[2]
    env.close()


def test_humanoid_progress_is_clipped_only_during_the_first_200_steps():
    env = make("Humanoid")
    env.reset(seed=5)
    probe = Probe(env)
    rewards = {}
    for steps_done in (0, 200):
        env.reset(seed=5)
        env.unwrapped.episode_steps = steps_done
        probe.p.resetBaseVelocity(probe.body, [6.0, 0.0, 0.0], [0.0, 0.0, 0.0])  # a fast push forward
        before = probe.potential()
        _, reward, _, _, info = env.step(np.zeros(17, dtype=np.float32))
        progress = probe.potential() - before
        assert progress > 2.0
        assert reward == pytest.approx(expected_reward("Humanoid", probe, None, progress, steps_done + 1),
                                       abs=1e-7)
        rewards[steps_done] = info["reward_terms"]["progress"]
    assert rewards[0] == 1.0
    assert rewards[200] > 2.0
    env.close()


def test_humanoid_starts_in_the_narrow_joint_range():
    def start_angles(stock):
        env = make("Humanoid", stock=stock)
        env.reset(seed=2)
        probe = Probe(env)
        angles = [probe.p.getJointState(probe.body, j)[0] for j, _, _ in probe.motors]
        env.close()
        return np.abs(angles)

    assert start_angles(stock=False).max() <= 0.03
    assert start_angles(stock=True).max() > 0.03


def test_stock_and_evolution_ids_coexist_with_the_same_physics_and_different_rewards():
    stock, evo = make("Hopper", stock=True), make("Hopper")
    obs_s, _ = stock.reset(seed=7)
    obs_e, _ = evo.reset(seed=7)
    np.testing.assert_array_equal(obs_s, obs_e)
    rng = np.random.default_rng(0)
    for step in range(1, 6):
        action = rng.uniform(-1, 1, 3).astype(np.float32)
        obs_s, reward_s, *_ = stock.step(action)
        obs_e, reward_e, _, _, info = evo.step(action)
        np.testing.assert_array_equal(obs_s, obs_e)
        # same progress (but on the first step, where the stock start potential is
        # stale); the stock reward adds the alive bonus and motor costs to it
        alive, progress = stock.unwrapped.rewards[:2]
        assert info["reward_terms"]["progress"] == reward_e
        if step > 1:
            assert progress == reward_e
        assert alive == 1.0 and reward_s != pytest.approx(reward_e)
    stock.close()
    evo.close()


def test_evolution_envs_are_deterministic_for_a_seed():
    def rollout():
        env = make("Ant")
        obs, _ = env.reset(seed=9)
        total = 0.0
        for action in np.random.default_rng(1).uniform(-1, 1, (20, 8)).astype(np.float32):
            obs, reward, *_ = env.step(action)
            total += reward
        env.close()
        return obs, total

    (obs1, r1), (obs2, r2) = rollout(), rollout()
    np.testing.assert_array_equal(obs1, obs2)
    assert r1 == r2


def stale_contacts_after_a_fall(env, reset):
    """Contact points PyBullet holds right after `reset()` follows an episode that ended
    on the floor (a fresh environment holds none after its first reset)."""
    u = env.unwrapped
    env.reset(seed=3)
    assert u._p.getContactPoints() == ()
    for action in np.random.default_rng(0).uniform(-1, 1, (20,) + env.action_space.shape):
        if env.step(action)[2]:
            break
    assert len(u._p.getContactPoints()) > 0
    reset()
    return u._p.getContactPoints()


@pytest.mark.parametrize("robot", ["Hopper", "Walker2D", "HalfCheetah", "Ant"])
def test_an_episode_starts_without_the_contacts_of_the_one_before(robot):
    """Left over, they warm-start the first solves and made an episode's score depend on
    the episode before it (so on which worker ran what): now an episode after a fall is
    the first episode of a fresh environment, step for step."""
    env, fresh = make(robot), make(robot)
    assert stale_contacts_after_a_fall(env, lambda: env.reset(seed=3)) == ()
    fresh.reset(seed=3)
    actions = np.random.default_rng(2).uniform(-1, 1, (30,) + env.action_space.shape)
    np.testing.assert_array_equal([env.step(a)[0] for a in actions], [fresh.step(a)[0] for a in actions])
    env.close()
    fresh.close()


def test_es_episodes_of_a_stock_locomotor_start_without_old_contacts(tmp_path):
    from evorobotpy import config as configuration, problems
    ini = tmp_path / "stock.ini"
    ini.write_text("[ADAPT]\nenvironment = HopperBulletEnv-v0\n[POLICY]\nmaxsteps = 1000\n")
    policy = problems.make_policy(configuration.load(str(ini)))
    policy.seed_episodes(3)
    assert stale_contacts_after_a_fall(policy.env, policy.start_episode) == ()


@pytest.mark.parametrize("robot", ROBOTS)
def test_batched_queries_give_the_stock_observations_and_rewards_to_the_bit(robot):
    """evobullet.batched reads every joint and part and sets every torque in one call
    each: 400 steps of random actions, beyond [-1, 1] too, with the resets after falls,
    give the same bytes as the stock robot's per-joint calls."""
    runs = []
    for stock in (False, True):
        env = make(robot).unwrapped
        env.reset(seed=5)
        assert type(env.queries).__name__ == "RobotQueries"
        if stock:
            env.queries = env.robot   # the robot's own calc_state and apply_action
        actions = np.random.default_rng(3).uniform(-1.2, 1.2, (400, env.action_space.shape[0]))
        record = []
        for action in actions:
            obs, reward, terminated, _, _ = env.step(action)
            record.append((obs.tobytes(), np.float64(reward).tobytes(), terminated,
                           np.asarray(env.robot.body_xyz).tobytes(), int(env.robot.joints_at_limit)))
            if terminated:
                record.append(env.reset()[0].tobytes())
        runs.append(record)
        env.close()
    assert runs[0] == runs[1]
    assert robot == "Ant" or any(len(r) != 5 for r in runs[0])   # falls and resets compared too


def test_robots_with_their_own_state_keep_the_stock_queries():
    from pybullet_envs_gymnasium.robot_locomotors import HumanoidFlagrun

    from evobullet.batched import RobotQueries
    assert RobotQueries.for_robot(HumanoidFlagrun()) is None
