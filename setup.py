"""Builds the C++ core of evorobotpy: the network library `net` and the Er robot tasks.

`pip install -e .` is the whole build: Cython translates each .pyx, the C++ compiler
builds it with the library sources it wraps, and the modules land where Python finds
them from any folder (`import net`).
"""
import os
import sysconfig

import numpy
from Cython.Build import cythonize
from setuptools import Extension, setup

# -O3 lets gcc vectorise the network loops; -ffp-contract=off keeps every
# multiply-add rounded as written, so results do not depend on FMA support.
# -flto inlines across the C++ files of a module (a task's step into the robot's move
# and sensors) and -fvisibility=hidden makes the calls inside a module direct: together
# 4% on an ErDiscrim step, the same numbers to the bit.
CXX_FLAGS = ["-std=c++17", "-O3", "-ffp-contract=off", "-Wall", "-Wno-unused-function",
             "-flto", "-fvisibility=hidden"]
# GCC spreads the link-time step over the cores with =auto, which clang does not accept
_CXX = os.environ.get("CXX") or sysconfig.get_config_var("CXX") or ""
LINK_FLAGS = ["-O3", "-flto" if "clang" in _CXX else "-flto=auto"]
EVONET = ["lib/evonet/evonet.cpp"]
INCLUDES = [numpy.get_include(), "lib/evonet", "lib/common"]


def cpp_module(name, pyx, sources):
    """A Cython module compiled together with the C++ files it wraps."""
    return Extension(name, [pyx] + sources, language="c++",
                     include_dirs=INCLUDES + sorted({s.rsplit("/", 1)[0] for s in sources}),
                     extra_compile_args=CXX_FLAGS, extra_link_args=LINK_FLAGS,
                     define_macros=[("NPY_NO_DEPRECATED_API", "NPY_1_7_API_VERSION")])


ROBOT_ENV = ["lib/robot-env/" + f for f in ("world.cpp", "robot.cpp", "ir_model.cpp", "sensors.cpp")]

EXTENSIONS = [
    cpp_module("net", "lib/evonet/net.pyx", EVONET),
    cpp_module("ErDpole", "lib/erdpole/ErDpole.pyx", EVONET + ["lib/erdpole/dpole.cpp"]),
    cpp_module("ErDiscrim", "lib/robot-env/ErDiscrim.pyx", EVONET + ROBOT_ENV + ["lib/robot-env/erdiscrim.cpp"]),
    cpp_module("ErPredprey", "lib/robot-env/ErPredprey.pyx", EVONET + ROBOT_ENV + ["lib/robot-env/erpredprey.cpp"]),
]

setup(
    ext_modules=cythonize(EXTENSIONS, build_dir="build/cython",
                          include_path=["lib/evonet", "lib/common"],
                          compiler_directives={"language_level": 3, "boundscheck": False,
                                               "wraparound": False}),
)
