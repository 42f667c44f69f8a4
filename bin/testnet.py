#!/usr/bin/env python3
"""Demo of the network library: a small recurrent network over 10 steps of random input
(the code: evorobotpy.testnet)."""
from evorobotpy.testnet import run

if __name__ == "__main__":
    run()
