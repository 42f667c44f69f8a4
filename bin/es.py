#!/usr/bin/env python3
"""Train or test a robot policy: python3 ../bin/es.py -f FILE.ini [-s SEED] [-t FILE]; -h lists
the flags (the code: evorobotpy.cli)."""
from evorobotpy.cli import run

if __name__ == "__main__":
    run()
