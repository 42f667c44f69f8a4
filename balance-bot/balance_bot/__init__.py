"""Two-wheeled balancing robot for Gymnasium and PyBullet.

``import balance_bot`` registers

* ``BalancebotBulletEnv-v0``: continuous action (wheel velocity change in [-1, 1] rad/s);
* ``balancebot-v0``: the same task with 9 discrete velocity changes.

Both end after 500 steps. See :class:`balance_bot.envs.BalancebotEnv` for the details
(importing this package registers the ids only; PyBullet is loaded by the first ``make``).
"""
import gymnasium

ENV_IDS = {
    "BalancebotBulletEnv-v0": {"discrete_actions": False},
    "balancebot-v0": {"discrete_actions": True},
}
EPISODE_STEPS = 500

for _env_id, _kwargs in ENV_IDS.items():
    if _env_id not in gymnasium.registry:  # importing twice must not warn
        gymnasium.register(id=_env_id, entry_point="balance_bot.envs.balancebot_env:BalancebotEnv",
                           kwargs=_kwargs, max_episode_steps=EPISODE_STEPS)
