#!/usr/bin/env python3
"""Average post-evaluated fitness over the replications in this folder.

Reads the bestgfit of every S<seed>.fit file here, prints mean and standard deviation,
and writes the values, one per line, to <folder name>.st (for statistical tests).
"""
import glob
import os
import sys
from pathlib import Path

import numpy as np

from evorobotpy.errors import run_script
from evorobotpy.invocation import program_name, usage

SCRIPT = "plotave.py"    # the script in bin/


def bestgfit(path: str) -> float:
    tokens = Path(path).read_text().split()
    return float(tokens[tokens.index("bestgfit") + 1])


def main(argv: list[str]) -> int:
    if argv[:1] in (["-h"], ["--help"]):
        print(usage(__doc__, SCRIPT))
        return 0
    paths = sorted(p for p in glob.glob("S*.fit"))
    if not paths:
        print(f"{program_name(SCRIPT)}: no S*.fit file here; run it in an experiment folder after "
              f"evolving replications (-n N)", file=sys.stderr)
        return 2
    values = np.array([bestgfit(p) for p in paths])
    print(f"Average Generalization: {values.mean():.2f} +-{values.std():.2f} ({len(paths)} S*.fit files)")
    out = os.path.basename(os.getcwd()) + ".st"
    with open(out, "w") as f:
        f.writelines(f"{v:f}\n" for v in values)
    return 0


def run() -> None:
    """The command line (bin/plotave.py, evorobotpy-plotave, python -m evorobotpy.plotave):
    exits with main's status."""
    run_script(main, program_name(SCRIPT), catch=(OSError, ValueError, IndexError))


if __name__ == "__main__":
    run()
