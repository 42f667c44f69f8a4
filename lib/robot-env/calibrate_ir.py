#!/usr/bin/env python3
"""Fit the geometric infrared model to the infrared tables measured on real robots.

Usage (from the repository root):
    python3 lib/robot-env/calibrate_ir.py [DATA_DIR] [--write]

DATA_DIR defaults to ../shared/data/ir-samples (next to the repository). The tables
are only read here, never shipped nor read by the simulator: the fit condenses them
into a handful of constants. With --write the constants go to
lib/robot-env/ir_constants.h (the simulator's only source of IR numbers); without it
the script just prints the fit and its errors. The model is documented in
doc/infrared.md; `model_table` below and ir_model.cpp compute the same thing.
"""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_DATA = os.path.join(os.path.dirname(REPO), "shared", "data", "ir-samples")

ROBOT_RADIUS = {"khepera": 27.5, "marxbot": 85.0}
# Radius of the object the table was measured with (assumption, see doc/infrared.md).
OBJECT_RADIUS = {"wall": 0.0, "cylinder": {"khepera": 12.5, "marxbot": 85.0}, "scylinder": 12.5}
# Which table calibrates which (robot, object class); Khepera's cylinder table serves both.
TABLES = {
    "khepera": {"wall": "khepera-wall", "cylinder": "khepera-cylinder", "scylinder": "khepera-cylinder"},
    "marxbot": {"wall": "marxbot-wall", "cylinder": "marxbot-cylinder", "scylinder": "marxbot-scylinder"},
}
CLASSES = ("wall", "cylinder", "scylinder")
# Per-class parameters: peak gain, range, distance exponents p, q, aperture, angle exponents m, n,
# sensor mount radius as a fraction of the body radius.
PARAM_NAMES = ("gain", "range", "dist_p", "dist_q", "aperture", "angle_m", "angle_n", "mount")
LOWER = (0.3, 5.0, 0.3, 0.3, np.radians(10), 0.5, 0.3, 0.0)
UPPER = (10.0, 400.0, 30.0, 6.0, np.radians(179), 40.0, 12.0, 1.0)
START = (1.0, 100.0, 2.0, 1.0, np.radians(80), 2.0, 1.5, 0.5)


def load_table(path):
    """(ndist, nangles, nsensors) array plus initdist and interval, from a .sample file."""
    with open(path) as f:
        toks = f.read().split()
    ns, na, nd = int(toks[0]), int(toks[1]), int(toks[2])
    initdist, interval = float(toks[3]), float(toks[4])
    table = np.zeros((nd, na, ns))
    i = 5
    for d in range(nd):
        if toks[i] != "TURN" or int(toks[i + 1]) != d:
            raise ValueError(f"{path}: expected 'TURN {d}' at token {i}")
        i += 2
        table[d] = np.array(toks[i:i + na * ns], float).reshape(na, ns)
        i += na * ns
    return table, initdist, interval


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def model_response(params, phis, sens, radius, objclass, obj_radius, gap, bearing):
    """Activations, shape gap.shape + (nsensors,), for an object at body gap `gap` and bearing
    `bearing` (rad, relative to the heading). `sens` scales each sensor's range (individual
    sensitivity). Mirrors ir_model.cpp."""
    gain, rng, p, q, aperture, m, n, mount = params
    rs = mount * radius                       # sensor's distance from the centre
    gap = np.asarray(gap, float)[..., None]
    beta = np.asarray(bearing, float)[..., None]
    phis = np.asarray(phis)
    if objclass == "wall":
        # wall line at distance radius+gap along the bearing; sensor sees it along its normal
        off = wrap(phis - beta)
        seen = gap + rs * (1.0 - np.cos(off))
    else:
        dc = radius + gap + obj_radius        # centre distance
        vx = dc * np.cos(beta) - rs * np.cos(phis)
        vy = dc * np.sin(beta) - rs * np.sin(phis)
        seen = np.hypot(vx, vy) - obj_radius - (radius - rs)
        off = wrap(np.arctan2(vy, vx) - phis)
    x = np.clip(seen / (rng * np.asarray(sens)), 0.0, 1.0)
    dist_term = (1.0 - x ** q) ** p
    y = np.clip(np.abs(off) / aperture, 0.0, 1.0)
    angle_term = (1.0 - y ** m) ** n
    return np.minimum(1.0, gain * dist_term * angle_term)


def model_table(params, phis, sens, robot, objclass, shape, initdist, interval):
    nd, na, _ = shape
    gap = initdist + interval * np.arange(nd)[:, None] * np.ones((1, na))
    bearing = np.radians(2.0 * np.arange(na))[None, :] * np.ones((nd, 1))
    r_obj = OBJECT_RADIUS[objclass]
    if isinstance(r_obj, dict):
        r_obj = r_obj[robot]
    return model_response(params, phis, sens, ROBOT_RADIUS[robot], objclass, r_obj, gap, bearing)


def initial_phis(tables):
    """Sensor directions from the circular centroid of the responses."""
    t = sum(tab for tab, _, _ in tables)
    ang = np.radians(2.0 * np.arange(t.shape[1]))
    w = t.sum(axis=0)                          # (nangles, nsensors)
    return np.angle((w * np.exp(1j * ang)[:, None]).sum(axis=0))


def fit_robot(robot, data_dir):
    """Least squares over all of a robot's tables: shared sensor angles, per-class constants."""
    from scipy.optimize import least_squares  # only the fit needs SciPy, not the tests
    names = sorted(set(TABLES[robot].values()))
    loaded = {nm: load_table(os.path.join(data_dir, nm + ".sample")) for nm in names}
    classes = [c for c in CLASSES if not (robot == "khepera" and c == "scylinder")]
    phis0 = initial_phis(loaded.values())
    # sensor angles, sensor sensitivities (the first is fixed at 1: the class range absorbs it)
    x0 = list(phis0) + [1.0] * 7 + [v for _ in classes for v in START]
    lo = [-np.inf] * 8 + [0.3] * 7 + [v for _ in classes for v in LOWER]
    hi = [np.inf] * 8 + [3.0] * 7 + [v for _ in classes for v in UPPER]
    b = 15  # first class parameter
    k = len(PARAM_NAMES)

    def residuals(x):
        phis, sens = x[:8], np.concatenate(([1.0], x[8:15]))
        res = []
        for i, c in enumerate(classes):
            tab, i0, iv = loaded[TABLES[robot][c]]
            res.append((model_table(x[b + i * k:b + (i + 1) * k], phis, sens, robot, c, tab.shape, i0, iv)
                        - tab).ravel())
        return np.concatenate(res)

    sol = least_squares(residuals, x0, bounds=(lo, hi), x_scale="jac", max_nfev=4000)
    phis = wrap(sol.x[:8])
    sens = np.concatenate(([1.0], sol.x[8:15]))
    params = {c: sol.x[b + i * k:b + (i + 1) * k] for i, c in enumerate(classes)}
    if robot == "khepera":
        params["scylinder"] = params["cylinder"]
    errors = {}
    for c in CLASSES:
        tab, i0, iv = loaded[TABLES[robot][c]]
        diff = model_table(params[c], phis, sens, robot, c, tab.shape, i0, iv) - tab
        errors[c] = (float(np.sqrt(np.mean(diff ** 2))), float(np.abs(diff).max()))
    wall, initdist, interval = loaded[TABLES[robot]["wall"]]
    rows = (initdist, interval, wall.shape[0])   # the cylinder tables have the same rows
    return phis, sens, params, errors, rows


def header_text(fits):
    lines = [
        "// Infrared model constants, fitted by lib/robot-env/calibrate_ir.py to the tables measured",
        "// on real robots (see doc/infrared.md). Generated file: re-run the script, do not edit.",
        "#pragma once",
        "",
        "namespace evo {",
        "",
        "struct IrClassConstants {",
        "    double gain, range, dist_p, dist_q, aperture, angle_m, angle_n, mount;",
        "};",
        "",
        "// The measured tables' rows: row d holds the readings at a gap of initdist + d * interval mm.",
        "struct IrTableRows {",
        "    double initdist, interval;",
        "    int ndist;",
        "};",
        "",
        "struct IrRobotConstants {",
        "    double sensor_angle[8];          // rad, counter-clockwise from the heading",
        "    double sensitivity[8];           // factor on each sensor's range",
        "    IrClassConstants object[3];      // wall, cylinder, small cylinder",
        "    IrTableRows rows;                // of the wall and cylinder tables",
        "};",
        "",
    ]
    for robot in ("khepera", "marxbot"):
        phis, sens, params, errors, rows = fits[robot]
        lines.append(f"// fit error (RMS / max abs) per table:")
        for c in CLASSES:
            lines.append(f"//   {robot}-{c}: {errors[c][0]:.4f} / {errors[c][1]:.4f}")
        lines.append(f"inline constexpr IrRobotConstants kIr_{robot} = {{")
        lines.append("    {" + ", ".join(f"{v:.9g}" for v in phis) + "},")
        lines.append("    {" + ", ".join(f"{v:.9g}" for v in sens) + "},")
        lines.append("    {")
        for c in CLASSES:
            lines.append("        {" + ", ".join(f"{v:.9g}" for v in params[c]) + "},  // " + c)
        lines.append("    },")
        lines.append(f"    {{{rows[0]:.9g}, {rows[1]:.9g}, {rows[2]:d}}},")
        lines.append("};")
        lines.append("")
    lines.append("}  // namespace evo")
    return "\n".join(lines) + "\n"


def main(argv):
    write = "--write" in argv
    args = [a for a in argv if not a.startswith("--")]
    data_dir = args[0] if args else DEFAULT_DATA
    if not os.path.isdir(data_dir):
        sys.exit(f"no infrared tables in {data_dir}")
    fits = {}
    for robot in ("khepera", "marxbot"):
        phis, sens, params, errors, rows = fit_robot(robot, data_dir)
        fits[robot] = (phis, sens, params, errors, rows)
        print(f"{robot}: sensor angles (deg) " + " ".join(f"{np.degrees(v):.1f}" for v in phis))
        print(f"  sensitivities " + " ".join(f"{v:.3f}" for v in sens))
        for c in CLASSES:
            pr = params[c]
            print(f"  {c:9s} " + " ".join(f"{nm}={v:.4g}" for nm, v in zip(PARAM_NAMES, pr, strict=True))
                  + f"  (aperture {np.degrees(pr[4]):.1f} deg)  RMS {errors[c][0]:.4f} max {errors[c][1]:.4f}")
    if write:
        with open(os.path.join(HERE, "ir_constants.h"), "w") as f:
            f.write(header_text(fits))
        print("wrote", os.path.join(HERE, "ir_constants.h"))


if __name__ == "__main__":
    main(sys.argv[1:])
