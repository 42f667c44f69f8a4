"""The compiled infrared model (tabulated curves) agrees with the formula of the fitting
script, evaluated in NumPy from the constants in ir_constants.h."""
import importlib.util
import math
import os
import re
from pathlib import Path

import numpy as np
import pytest

from ErDiscrim import ir_response

HERE = os.path.dirname(os.path.abspath(__file__))
ENV_DIR = os.path.join(os.path.dirname(HERE), "lib", "robot-env")


def load_calibration_module():
    spec = importlib.util.spec_from_file_location("calibrate_ir",
                                                  os.path.join(ENV_DIR, "calibrate_ir.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def header_constants():
    text = Path(os.path.join(ENV_DIR, "ir_constants.h")).read_text()
    out = {}
    for robot in ("khepera", "marxbot"):
        body = text.split(f"kIr_{robot} = {{", 1)[1].split("};", 1)[0]
        rows = [[float(v) for v in row.split(",") if v.strip()]
                for row in re.findall(r"\{([-0-9.eE+, ]+)\}", body)]
        out[robot] = (rows[0], rows[1], dict(zip(("wall", "cylinder", "scylinder"), rows[2:5], strict=True)))
    return out


@pytest.mark.parametrize("robot,radius", [("khepera", 27.5), ("marxbot", 85.0)])
@pytest.mark.parametrize("cls", ["wall", "cylinder", "scylinder"])
def test_compiled_model_matches_the_formula(robot, radius, cls):
    cal = load_calibration_module()
    phis, sens, params = header_constants()[robot]
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(400):
        gap = rng.uniform(0.0, 120.0)
        bearing = rng.uniform(-math.pi, 3 * math.pi)
        r_obj = 0.0 if cls == "wall" else rng.uniform(5.0, 90.0)
        ref = cal.model_response(params[cls], phis, sens, radius, cls, r_obj, gap, bearing)
        got = np.minimum(ir_response(robot, cls, gap, bearing, r_obj), 1.0)
        worst = max(worst, float(np.abs(got - ref).max()))
    assert worst < 2e-4
