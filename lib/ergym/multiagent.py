"""ErPredprey as a PettingZoo ParallelEnv: the predator and the prey act at once, each with
its own observation, action and reward (needs the `pettingzoo` extra).

    from ergym.multiagent import ErPredpreyParallelEnv
    env = ErPredpreyParallelEnv(render_mode="rgb_array")
    observations, infos = env.reset(seed=1)
    while env.agents:
        actions = {agent: env.action_space(agent).sample() for agent in env.agents}
        observations, rewards, terminations, truncations, infos = env.step(actions)

It runs on the task of the Gymnasium environment ErPredprey-v0 (ergym.predprey), with
the same spaces and rewards for each side: the predator earns 1 - t/T when it touches
the prey at step t, the prey 1/T per step, so the two returns always add up to 1.
"""
try:
    from pettingzoo import ParallelEnv
except ImportError as err:       # the optional extra
    raise ImportError(f"{err}: ergym.multiagent needs PettingZoo: pip install \"evorobotpy[pettingzoo]\" "
                      f"(or pip install -e \".[pettingzoo]\" in the checkout)") from None
import numpy as np
from gymnasium import spaces

from ergym.predprey import INPUTS, OUTPUTS, ErPredpreyEnv, robot_observation_space

AGENTS = ("predator_0", "prey_0")    # PettingZoo's <descriptor>_<number> names


class ErPredpreyParallelEnv(ParallelEnv):
    """The predator and the prey of ErPredprey as two agents, "predator_0" and "prey_0".

    Both act at every step and both end together: terminated when the predator touches
    the prey, truncated after `maxsteps` steps (default 1000). Observations (24 each) and
    actions (2 wheel speeds each) are those of ErPredprey-v0; `state()` is both
    observations, predator first. `render_mode` "rgb_array" returns the frame (both
    robots, named, and both rows of bars); "human" shows it in a window. Keyword options
    are the task's [TASK] options (`ir_rows`, `clip_actions`).
    """

    metadata = {"name": "erpredprey_v0", "render_modes": ["human", "rgb_array"], "render_fps": 10,
                "is_parallelizable": True}
    possible_agents = list(AGENTS)

    def __init__(self, maxsteps=1000, render_mode=None, **options):
        self._task = ErPredpreyEnv(maxsteps=maxsteps, render_mode=render_mode, **options)
        self._task.caption = "ErPredprey: predator and prey (PettingZoo)"
        self.render_mode = render_mode
        self.maxsteps = self._task.maxsteps
        self.agents = []
        self._observation_spaces = {agent: robot_observation_space() for agent in AGENTS}
        self._action_spaces = {agent: spaces.Box(-1.0, 1.0, shape=(OUTPUTS,), dtype=np.float32)
                               for agent in AGENTS}
        one = robot_observation_space()
        self.state_space = spaces.Box(np.tile(one.low, 2), np.tile(one.high, 2), dtype=np.float32)

    def observation_space(self, agent):
        return self._observation_spaces[agent]

    def action_space(self, agent):
        return self._action_spaces[agent]

    def reset(self, seed=None, options=None):
        self._task.reset(seed=seed)
        self.agents = list(AGENTS)
        return self._observations(), {agent: {} for agent in self.agents}

    def step(self, actions):
        if not self.agents:
            raise RuntimeError(f"{type(self).__name__}.step: no live agents (the episode is over, or "
                               f"reset() was not called)")
        missing = [agent for agent in self.agents if agent not in actions]
        if missing:
            raise KeyError(f"{type(self).__name__}.step: no action for {', '.join(missing)} "
                           f"(every live agent acts at every step)")
        both = np.stack([self._task._checked_action(actions[agent], agent) for agent in AGENTS])
        predator_reward, caught, time_up = self._task._play(both)
        self._task._return += predator_reward          # the frame shows the predator's return
        rewards = {"predator_0": predator_reward, "prey_0": 1.0 / self.maxsteps}
        observations = self._observations()
        terminations = {agent: caught for agent in AGENTS}
        truncations = {agent: time_up for agent in AGENTS}
        infos = {agent: {} for agent in AGENTS}
        if caught or time_up:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def _observations(self):
        return {agent: self._task.observation(robot) for robot, agent in enumerate(AGENTS)}

    def state(self):
        """Both robots' observations, predator first (48 values)."""
        return self._task._obs[:2 * INPUTS].copy()

    def render(self):
        return self._task.render()

    def close(self):
        self._task.close()

    def poses(self):
        """((x, y, heading) of the predator, of the prey), mm and rad."""
        return self._task.poses()
