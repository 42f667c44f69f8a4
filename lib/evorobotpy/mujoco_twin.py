"""Loading evomujoco, the compiled twins of the MuJoCo locomotors, or saying in one line
why it cannot be loaded.

evomujoco is linked against the libmujoco of the mujoco wheel it was built with
(pyproject.toml pins the build requirement and the mujoco extra to one version). The
installed mujoco package's library is loaded first, into the global namespace, so the
module's reference to it resolves to that file wherever the module lives (an editable
install keeps it in the checkout, far from site-packages/mujoco).
"""
from __future__ import annotations

import ctypes
import glob
import os
from types import ModuleType

from evorobotpy.errors import UsageError

INSTALL = 'pip install -e ".[mujoco]"'


def require_mujoco(name: str) -> ModuleType:
    """The mujoco package, or UsageError: task `name` needs it whatever the engine."""
    try:
        import mujoco
    except ImportError:
        raise UsageError(f"{name} needs MuJoCo, which is not installed: {INSTALL}") from None
    return mujoco


def version_text(number: int) -> str:
    """MuJoCo's version number as text (4002000 -> 4.2.0)."""
    return f"{number // 1000000}.{number // 1000 % 1000}.{number % 1000}"


def load(name: str) -> ModuleType:
    """The evomujoco module, ready to use; UsageError with one line if it cannot be."""
    mujoco = require_mujoco(name)
    fallback = "or set [TASK] engine = gymnasium to run in Gymnasium's environment"
    folder = os.path.dirname(mujoco.__file__)
    libraries = glob.glob(os.path.join(folder, "libmujoco.so.*")) + glob.glob(os.path.join(folder, "libmujoco*.dylib"))
    for library in libraries:
        ctypes.CDLL(library, mode=ctypes.RTLD_GLOBAL)
    try:
        import evomujoco as module
    except ImportError as err:
        if "evomujoco" in str(err) and "No module" in str(err):
            raise UsageError(f"{name}: the compiled twins (evomujoco) were not built with this evorobotpy; "
                             f"reinstall it with {INSTALL}, {fallback}") from None
        raise UsageError(f"{name}: the compiled twins (evomujoco) do not load with MuJoCo "
                         f"{mujoco.__version__} ({err}); reinstall evorobotpy with {INSTALL}, {fallback}") from None
    if module.library_version() != module.BUILT_FOR:
        raise UsageError(f"{name}: the compiled twins were built for MuJoCo {version_text(module.BUILT_FOR)} "
                         f"but MuJoCo {version_text(module.library_version())} is installed: "
                         f"pip install mujoco=={version_text(module.BUILT_FOR)}, {fallback}")
    return module
