#!/usr/bin/env python3
"""Train PPO (Stable-Baselines3) on a problem es.py knows, for comparison; -h lists the options
(the code: evorobotpy.rl)."""
from evorobotpy.rl import run

if __name__ == "__main__":
    run()
