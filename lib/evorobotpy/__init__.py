"""evorobotpy: evolve robot controllers with evolutionary strategies.

The modules, each with one job:

    config       the .ini file read into one validated Config
    problems     environment name -> a Policy (network + environment) that runs episodes
    policy       the policies of Gymnasium, PyBullet and Er problems
    evaluation   jobs, results and the serial / process evaluators
    evaluators   make_evaluator: serial, processes or Ray
    optimizer    the ask/tell interface of the optimizers; runner the loop around them
    salimans, sss, cmaes           the optimizers; openai_es the OpenAI-ES update
    coevo2       co-evolution of predators and prey, with its own loop
    algorithms   algorithm name (or module:Class) -> the run es.py starts
    runs         what both loops share: checkpoint reading, progress lines
    replay, coevo2_replay          test mode (es.py -t)
    seeding, files, errors         random streams, atomic files, one-line user errors
    renderworld, display, plotting drawing the robot worlds, plots
    api          evolve(): a whole run from Python, without an .ini file (doc/api.md)
    cli, rl, plotstat, plotave, plotrl, testnet   the command lines (bin/ and the
                 installed commands evorobotpy, evorobotpy-plotstat, ...)
    invocation   how a command line names itself in its help and error lines

The compiled modules keep their own top-level names: net, ErDpole, ErDiscrim, ErPredprey.
Importing this package loads nothing else (no numpy), so the command line can set its
thread limits first.
"""
__version__ = "2.0.0"
