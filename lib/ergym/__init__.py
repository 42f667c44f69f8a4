"""The Er tasks as Gymnasium environments.

    import gymnasium as gym
    import ergym                      # registers the ids below
    env = gym.make("ErDpole-v0")      # or "ErDiscrim-v0", render_mode="rgb_array" / "human"

| id             | class                         | time limit |
|----------------|-------------------------------|------------|
| ErDpole-v0     | ergym.envs:ErDpoleEnv         | 1000 steps |
| ErDiscrim-v0   | ergym.envs:ErDiscrimEnv       | 500 steps  |
| ErPredprey-v0  | ergym.predprey:ErPredpreyEnv  | maxsteps (1000), by the environment itself |

ErPredprey-v0 is one side of the predator-prey task against a fixed opponent network;
both sides at once are the PettingZoo environment ergym.multiagent.ErPredpreyParallelEnv
(the `pettingzoo` extra). The class docstrings (and doc/environments.md) describe spaces,
rewards and episodes.
"""
from gymnasium.envs.registration import register, registry

ENVIRONMENTS = {
    "ErDpole-v0": ("ergym.envs:ErDpoleEnv", 1000),
    "ErDiscrim-v0": ("ergym.envs:ErDiscrimEnv", 500),
    "ErPredprey-v0": ("ergym.predprey:ErPredpreyEnv", None),
}

for _id, (_entry_point, _steps) in ENVIRONMENTS.items():
    if _id not in registry:      # importing twice (e.g. after a reload) registers once
        register(id=_id, entry_point=_entry_point, max_episode_steps=_steps)
