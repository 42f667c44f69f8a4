"""ErPredprey for reinforcement-learning libraries: one side (predator or prey) learns
against an opponent whose network is fixed, as a Gymnasium environment, `ErPredprey-v0`.
Both sides learning at once is the PettingZoo environment of ergym.multiagent, which
runs on this one's task.

    import gymnasium as gym, ergym
    env = gym.make("ErPredprey-v0", side="prey", opponent="S1G30.npy")

The opponent is a genotype: one robot's parameters (a 1-d array or .npy file), or a
population file of coevo2 (S<s>G<g>.npy: predators, then prey, one row each), of which
`opponent_index` picks a row of the opponent's side. Its network is the [POLICY] of
`network` (an .ini file, or a dict of [POLICY] options), by default that of
xpredprey/ErPredprey.ini (an LSTM of 25 units). Without an opponent the other robot
stands still.
"""
import os

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ergym.envs import ErTaskEnv

SIDES = ("predator", "prey")
# [POLICY] of xpredprey/ErPredprey.ini: the network of the shipped co-evolved robots
OPPONENT_NETWORK = {"nhiddens": 25, "bias": 1, "architecture": 3, "afunction": 2, "out_type": 2, "winit": 0}
INPUTS, OUTPUTS = 24, 2

# The ground sensors read 0.5 + 10 (v - mean v), v a sensor's distance from the arena's centre
# over its half diagonal: the four sensors lie within 1.8 robot radii (153 mm) of each other,
# so a reading strays from 0.5 by at most 10 * 3/4 * 153 / 2121 = 0.54.
GROUND_SPREAD = 0.55


def robot_observation_space():
    """One robot's 24 inputs: 8 infrared [0, 1], 8 camera sectors [0, 1], the opponent's
    apparent size [0, 1] (the robots never overlap), 4 ground sensors 0.5 +- GROUND_SPREAD,
    their mean [0, 1], the elapsed fraction t/T [0, 1], and a constant 1 (bounded by [0, 1]:
    a Box with equal bounds is taken for a mistake)."""
    low = np.array([0.0] * 17 + [0.5 - GROUND_SPREAD] * 4 + [0.0, 0.0, 0.0], dtype=np.float32)
    high = np.array([1.0] * 17 + [0.5 + GROUND_SPREAD] * 4 + [1.0, 1.0, 1.0], dtype=np.float32)
    return spaces.Box(low, high, dtype=np.float32)


def check_side(side):
    if side not in SIDES:
        raise ValueError(f"side must be one of {', '.join(SIDES)}, got {side!r}")
    return SIDES.index(side)


class Opponent:
    """A fixed network playing robot `robot` (0 predator, 1 prey)."""

    def __init__(self, genotype, robot, index=0, network=None):
        from evorobotpy.policy import Policy
        config = opponent_config(network)
        self.policy = Policy(config, INPUTS, OUTPUTS, -1.0, 1.0)
        self.policy.set_params(opponent_genotype(genotype, robot, index, self.policy.nparams))

    def reset(self, seed):
        """A new episode: the network's state cleared, its action noise (if any) seeded."""
        self.policy.net.seed(seed)
        self.policy.net.resetNet()

    def act(self, observation):
        """The action (2 wheel speeds) for one observation (24 inputs)."""
        np.copyto(self.policy.ob, observation)
        self.policy.net.updateNet()
        return self.policy.ac


def opponent_config(network):
    """The Config whose [POLICY] describes the opponent's network."""
    from evorobotpy import config
    if network is None or isinstance(network, dict):
        options = dict(OPPONENT_NETWORK if network is None else network)
        cfg = config.from_options(label="ErPredprey-v0 network", environment="ErPredprey", nrobots=2,
                                  heterogeneous=1, **options)
    else:
        cfg = config.load(os.fspath(network))
    if cfg.policy.normalize:
        raise ValueError("the opponent's network: [POLICY] normalize = 1 is not supported (co-evolved "
                         "networks are not normalised)")
    return cfg


def opponent_genotype(genotype, robot, index, nparams):
    """The opponent's parameters from a genotype (array or .npy path): one robot's
    parameters, or a population of predators then prey whose row `index` of the opponent's
    side is taken."""
    source = "the opponent genotype"
    if isinstance(genotype, (str, os.PathLike)):
        source = os.fspath(genotype)
        if not os.path.isfile(source):
            raise FileNotFoundError(f"opponent genotype file {source} does not exist")
        genotype = np.load(source, allow_pickle=False)
    values = np.asarray(genotype, dtype=np.float64)
    if values.ndim == 2 and values.shape[1] == nparams and values.shape[0] % 2 == 0 and len(values):
        size = values.shape[0] // 2
        if not 0 <= index < size:
            raise ValueError(f"{source}: opponent_index must be in [0, {size}) (the population holds "
                             f"{size} {SIDES[robot]}s), got {index}")
        values = values[robot * size + index]
    elif values.ndim != 1 or values.size != nparams:
        raise ValueError(f"{source}: expected {nparams} parameters (one robot of the opponent's network) "
                         f"or a population of shape (2 x popsize, {nparams}), got shape {values.shape}")
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{source}: the opponent's parameters are not all finite")
    return values


class ErPredpreyEnv(ErTaskEnv):
    """
    ## Description

    Two MarXbot robots (radius 85 mm) in a walled 3 x 3 m arena: the predator (at most
    400 mm/s) must touch the prey (500 mm/s) as early as possible, the prey must keep
    away. This environment is one side, `side="predator"` or `"prey"`; the other robot
    is driven by a fixed network (`opponent`), or stands still. The C++ task is
    lib/robot-env/erpredprey.cpp; doc/environments.md describes it.

    ## Action Space

    `Box(-1, 1, (2,), float32)`: the robot's left and right wheel speeds as fractions of
    its maximum (one control step lasts 0.1 s); not clipped unless `clip_actions=True`.

    ## Observation Space

    `Box(float32)` of shape (24,), the robot's own inputs: 8 infrared sensors, 8 camera
    sectors of 45 degrees (1 when the other robot is at a sector's centre), the other
    robot's apparent size, 4 ground sensors and their mean (how far the robot is from the
    arena's centre), the elapsed fraction of the episode t/T, and a constant 1.

    ## Rewards

    Predator: 1 - t/T on the step t at which it touches the prey (the episode then ends),
    0 otherwise. Prey: 1/T for every step, so its return is t/T when caught at step t and
    1 when never caught: 1 minus the predator's, as co-evolution scores them.

    ## Starting State

    Always the same: the predator at (1000, 1500) mm facing +x, the prey at (2000, 1500)
    facing it. The task draws no random numbers; `reset(seed=...)` seeds only the
    opponent's action noise, when its network has any.

    ## Episode End

    1. Termination: the robots touch.
    2. Truncation: T = `maxsteps` steps (default 1000). T is also in the observation
       (t/T) and the rewards, so the environment truncates by itself rather than by a
       TimeLimit wrapper.

    ## Arguments

    `gymnasium.make("ErPredprey-v0", side="predator" | "prey", opponent=None | array |
    path, opponent_index=0, network=None | path of an .ini | dict of [POLICY] options,
    maxsteps=1000, render_mode=None | "rgb_array" | "human", **options)` after `import
    ergym`; the options are the task's [TASK] options (`ir_rows`, `clip_actions`).
    `poses()` gives both robots' (x, y, heading).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}
    task_module = "ErPredprey"
    ninputs, noutputs, nrobots = INPUTS, OUTPUTS, 2

    def __init__(self, side="predator", opponent=None, opponent_index=0, network=None, maxsteps=1000,
                 render_mode=None, **options):
        self.robot = check_side(side)
        self.side = side
        if isinstance(maxsteps, bool) or int(maxsteps) != maxsteps or maxsteps < 1:
            raise ValueError(f"maxsteps must be a positive integer, got {maxsteps!r}")
        super().__init__(render_mode)
        self._set_task_options(options)
        self.maxsteps = int(maxsteps)
        self.task.maxsteps = self.maxsteps
        self.opponent = None if opponent is None else Opponent(opponent, 1 - self.robot, opponent_index, network)
        self.observation_space = robot_observation_space()
        self.action_space = spaces.Box(-1.0, 1.0, shape=(OUTPUTS,), dtype=np.float32)
        self.caption = None       # the frame's text line, if not the default
        self._over = False

    # --- the Gymnasium API -----------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        seeding = seed is not None or not self._task_seeded
        super().reset(seed=seed, options=options)
        self._over = False
        if self.opponent is not None and seeding:
            self.opponent.reset(int(self.np_random.integers(0, 2 ** 63 - 1, dtype=np.int64)))
        elif self.opponent is not None:
            self.opponent.policy.net.resetNet()
        return self.observation(self.robot), {}

    def step(self, action):
        action = self._checked_action(action)
        other = 1 - self.robot
        actions = np.zeros((2, OUTPUTS), dtype=np.float32)
        actions[self.robot] = action
        if self.opponent is not None:
            actions[other] = self.opponent.act(self.observation(other))
        predator_reward, caught, time_up = self._play(actions)
        reward = predator_reward if self.robot == 0 else 1.0 / self.maxsteps
        self._return += reward
        if self.render_mode == "human":
            self.render()
        return self.observation(self.robot), reward, caught, time_up, {}

    # --- what the PettingZoo environment builds on -------------------------------------
    def observation(self, robot):
        """A copy of robot `robot`'s 24 inputs (0 predator, 1 prey)."""
        return self._obs[INPUTS * robot:INPUTS * (robot + 1)].copy()

    def _checked_action(self, action, who=None):
        if not self._has_reset:
            raise gym.error.ResetNeeded(f"{type(self).__name__}: call reset() before step()")
        if self._over:
            raise gym.error.ResetNeeded(f"{type(self).__name__}: the episode is over; call reset()")
        action = np.asarray(action, dtype=np.float32)
        if action.size != OUTPUTS:
            raise ValueError(f"{type(self).__name__}.step: expected an action of {OUTPUTS} values"
                             f"{f' for the {who}' if who else ''}, got shape {action.shape}")
        return action.reshape(-1)

    def _play(self, actions):
        """Both robots' actions (2 x 2) for one step: (the predator's reward, caught, the
        time is up)."""
        self._act[:] = np.asarray(actions, dtype=np.float32).reshape(-1)
        predator_reward = float(self.task.step())
        self._steps += 1
        caught = bool(self._done[0])
        time_up = not caught and self._steps >= self.maxsteps
        self._over = caught or time_up
        return predator_reward, caught, time_up

    def poses(self):
        """((x, y, heading) of the predator, of the prey), mm and rad."""
        return self.task.pose(0), self.task.pose(1)

    def _caption(self):
        if self.caption:
            return self.caption
        name = super()._caption()
        against = "a fixed" if self.opponent is not None else "a still"
        return f"{name}: {self.side} against {against} {SIDES[1 - self.robot]}"
