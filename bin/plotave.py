#!/usr/bin/env python3
"""Average post-evaluated fitness over the replications in this folder (the code: evorobotpy.plotave)."""
from evorobotpy.plotave import run

if __name__ == "__main__":
    run()
