"""evorobotpy: evolve robot controllers with evolutionary strategies.

The modules, each with one job:

    config       the .ini file read into one validated Config
    problems     environment name -> a Policy (network + environment) that runs episodes
    policy       the policies of Gymnasium, PyBullet and Er problems
    evaluation   jobs, results and the serial / process evaluators
    evaluators   make_evaluator: serial, processes or Ray
    salimans, sss, cmaes, coevo2   the algorithms; evoalgo the loop they share
    replay, coevo2_replay          test mode (es.py -t)
    seeding, files, errors         random streams, atomic files, one-line user errors
    renderworld, display, plotting drawing the robot worlds, plots
    cli, rl, plotstat, plotave, plotrl   the command lines of bin/

The compiled modules keep their own top-level names: net, ErDpole, ErDiscrim, ErPredprey.
Importing this package loads nothing else (no numpy), so the command line can set its
thread limits first.
"""
__version__ = "2.0.0"
