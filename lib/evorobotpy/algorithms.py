"""From an algorithm's name (`[ADAPT] algo` or -a) to the run that es.py starts.

The toolkit's algorithms are listed by name. Anything of the form `module:Class` is a
user's optimizer (evorobotpy.optimizer's interface): `module` is imported as Python
imports it (an installed package, or a module in the current folder under
`python -m evorobotpy`), or else read from `module.py` (dots as folders) beside the
.ini file. Every such optimizer runs in the same runner as the toolkit's own.
"""
import importlib
import importlib.util
import os
import sys

from evorobotpy.errors import UsageError
from evorobotpy.optimizer import missing_members
from evorobotpy.runner import Runner

BUILT_IN = {           # name -> (module of this package, class)
    "Salimans": ("salimans", "Salimans"),
    "SSS": ("sss", "SSS"),
    "ssshc": ("sss", "HillClimber"),
    "CMAES": ("cmaes", "CMAES"),
    "coevo2": ("coevo2", "Coevo2"),
}
RUNNERS = {"coevo2"}   # algorithms that are their own runner, not an ask/tell optimizer
# algorithms whose -t/-T commands are not replay.run's: name -> module with a run(config, args)
TEST_MODES = {"coevo2": "coevo2_replay"}


def resolve(name: str, label: str, ini_path: str) -> type:
    """The class named `name`; UsageError with one line if it cannot be had. `label` says
    where the name was given (-a or [ADAPT] algo)."""
    if ":" not in name:
        if name not in BUILT_IN:
            raise UsageError(f"unknown algorithm {name!r}; choose one of {', '.join(BUILT_IN)}")
        module, cls = BUILT_IN[name]
        return getattr(importlib.import_module(f"evorobotpy.{module}"), cls)
    module_name, _, class_name = name.partition(":")
    if not module_name or not class_name:
        raise UsageError(f"{label} = {name}: expected module:Class, e.g. myoptimizers:OnePlusOne")
    module = _import(module_name, label, name, ini_path)
    cls = getattr(module, class_name, None)
    if cls is None:
        raise UsageError(f"{label} = {name}: {module_name} has no {class_name}")
    missing = missing_members(cls)
    if missing:
        raise UsageError(f"{label} = {name}: not an optimizer (evorobotpy.optimizer.Optimizer): "
                         f"it lacks {', '.join(missing)}")
    return cls


def _import(module_name, label, name, ini_path):
    beside_ini = os.path.join(os.path.dirname(os.path.abspath(ini_path)), *module_name.split(".")) + ".py"
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as err:
        if err.name is None or not module_name.startswith(err.name) or not os.path.isfile(beside_ini):
            raise UsageError(f"{label} = {name}: cannot import {module_name} ({err})") from None
    except Exception as err:     # the user's module failed while importing: say how, in one line
        raise UsageError(f"{label} = {name}: importing {module_name} failed "
                         f"({type(err).__name__}: {err})") from None
    spec = importlib.util.spec_from_file_location(module_name, beside_ini)
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    try:
        spec.loader.exec_module(module)
    except Exception as err:
        del sys.modules[module_name]
        raise UsageError(f"{label} = {name}: importing {beside_ini} failed "
                         f"({type(err).__name__}: {err})") from None
    return module


def test_mode(name: str) -> str:
    """The module whose run(config, args) replays for this algorithm (es.py -t / -T)."""
    return f"evorobotpy.{TEST_MODES.get(name, 'replay')}"


def make_run(name: str, cls: type, policy, config, seed: int, outdir: str, evaluator):  # -> Runner or Coevo2
    """The object whose run() evolves one replication."""
    if name in RUNNERS:
        return cls(policy, config, seed, outdir, evaluator)
    return Runner(cls, policy, config, seed, outdir, evaluator)
