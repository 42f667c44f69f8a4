#!/usr/bin/env python3
"""Plot the progress of evolution stored in statS<seed>.npy files (the code: evorobotpy.plotstat)."""
from evorobotpy.plotstat import run

if __name__ == "__main__":
    run()
