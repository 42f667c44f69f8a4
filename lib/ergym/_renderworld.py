"""Finds bin/renderWorld.py, the toolkit's drawing code, without installing bin/.

The drivers in bin/ are run from the checkout and are not an installed package, so the
environments load renderWorld from its place next to this package's folder
(lib/ergym -> ../../bin). A renderWorld that is already imported (es.py puts bin/ on
sys.path) is reused, so there is only ever one copy of the module.
"""
import importlib.util
import os
import sys

RENDERWORLD_PATH = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir,
                                "bin", "renderWorld.py")


def load_renderworld():
    """The renderWorld module (imported once, then cached in sys.modules)."""
    module = sys.modules.get("renderWorld")
    if module is not None:
        return module
    path = os.path.normpath(RENDERWORLD_PATH)
    if not os.path.isfile(path):
        raise ImportError(f"ergym renders with bin/renderWorld.py of the evorobotpy checkout, "
                          f"expected at {path}; install evorobotpy in editable mode "
                          f"(pip install -e .) from the checkout")
    spec = importlib.util.spec_from_file_location("renderWorld", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["renderWorld"] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules["renderWorld"]
        raise
    return module
