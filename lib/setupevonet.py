#!/usr/bin/env python3
"""The original guide built each compiled module on its own, from lib/:

    python3 setupevonet.py build_ext --inplace      (and setupErDiscrim.py, setupErDpole.py,
                                                     setupErPredprey.py)

The modules are now built together, by the checkout's setup.py. This script (the other
three names link to it) says what to run instead."""
import os
import sys

if __name__ == "__main__":
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    print(f"{os.path.basename(sys.argv[0])}: the compiled modules (net, ErDpole, ErDiscrim, ErPredprey) "
          f"are built together now: run `pip install -e .` in {root} (doc/install.md)", file=sys.stderr)
    sys.exit(2)
