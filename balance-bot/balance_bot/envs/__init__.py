from balance_bot.envs.balancebot_env import BalancebotEnv

__all__ = ["BalancebotEnv"]
