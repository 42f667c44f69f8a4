"""The infrared model against the tables measured on real robots (when they are present).

The tables are not part of the project: they live next to it, in
../shared/data/ir-samples. This test only checks the fitted model's error against them.
"""
import math
import os

import numpy as np
import pytest

from ErDiscrim import ir_response

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CANDIDATES = [os.path.join(os.path.dirname(REPO), "shared", "data", "ir-samples"),
              "/work/shared/data/ir-samples"]
DATA = next((d for d in CANDIDATES if os.path.isdir(d)), None)

# RMS errors documented in doc/infrared.md (rounded up in the last digit).
DOCUMENTED_RMS = {
    ("khepera", "wall", "khepera-wall"): 0.0318,
    ("khepera", "cylinder", "khepera-cylinder"): 0.0237,
    ("marxbot", "wall", "marxbot-wall"): 0.0141,
    ("marxbot", "cylinder", "marxbot-cylinder"): 0.0068,
    ("marxbot", "scylinder", "marxbot-scylinder"): 0.0079,
}
CYLINDER_RADIUS = {("khepera", "cylinder"): 12.5, ("marxbot", "cylinder"): 85.0,
                   ("marxbot", "scylinder"): 12.5}


def load(path):
    with open(path) as f:
        toks = f.read().split()
    ns, na, nd = (int(t) for t in toks[:3])
    initdist, interval = float(toks[3]), float(toks[4])
    table = np.zeros((nd, na, ns))
    i = 5
    for d in range(nd):
        assert toks[i] == "TURN"
        i += 2
        table[d] = np.array(toks[i:i + na * ns], float).reshape(na, ns)
        i += na * ns
    return table, initdist, interval


@pytest.mark.skipif(DATA is None, reason="measured IR tables not found (../shared/data/ir-samples "
                                         "next to the repository): nothing to compare with")
@pytest.mark.parametrize("key", sorted(DOCUMENTED_RMS))
def test_model_error_stays_below_the_documented_value(key):
    model, cls, name = key
    table, initdist, interval = load(os.path.join(DATA, name + ".sample"))
    nd, na, _ = table.shape
    radius = CYLINDER_RADIUS.get((model, cls), 0.0)
    pred = np.empty_like(table)
    for d in range(nd):
        for a in range(na):
            pred[d, a] = np.minimum(ir_response(model, cls, initdist + d * interval,
                                                math.radians(2 * a), radius), 1.0)
    rms = math.sqrt(np.mean((pred - table) ** 2))
    assert rms <= DOCUMENTED_RMS[key]
