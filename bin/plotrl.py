#!/usr/bin/env python3
"""Plot the learning curves in the progress.csv files written by rl.py (the code: evorobotpy.plotrl)."""
from evorobotpy.plotrl import run

if __name__ == "__main__":
    run()
