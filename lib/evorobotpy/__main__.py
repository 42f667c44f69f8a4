"""python -m evorobotpy: the same command line as bin/es.py."""
from evorobotpy.cli import run

run()
