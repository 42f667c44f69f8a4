#!/usr/bin/env python3
"""Look at the robot models that PyBullet ships.

    showrobot.py                    list the MJCF (.xml) and URDF (.urdf) files of pybullet_data
    showrobot.py --all              ... including the ~1000 random objects in random_urdfs/
    showrobot.py MODEL [G0]         show MODEL: a file name from the list (hopper.xml,
                                    mjcf/ant.xml, r2d2.urdf, ...) or a path to your own file
    options for MODEL:
      --png                         render a picture even where a display exists
      --out FILE                    save the picture there (implies --png; default: MODEL's name + .png)
      G0                            start the GUI with gravity 0 (the slider can change it)

With a display (DISPLAY set, or not on Linux) the model opens in the PyBullet GUI on a
plane, with a slider for gravity and one per revolute or prismatic joint: the joints
follow the sliders under position control. Without a display the model is drawn with
PyBullet's software renderer and saved as a PNG picture.
"""
import argparse
import math
import os
import struct
import sys
import time
import zlib
from pathlib import Path

import numpy as np
import pybullet
import pybullet_data

DATA = Path(pybullet_data.getDataPath())
MOVABLE_JOINTS = (pybullet.JOINT_REVOLUTE, pybullet.JOINT_PRISMATIC)
SLIDER_RANGE = 4.0
MOTOR_FORCE = 1200.0
PICTURE_SIZE = (640, 480)


# --- finding models -----------------------------------------------------------------

def shipped_models(include_random=False):
    """Paths (relative to pybullet_data) of the shipped MJCF and URDF files, sorted."""
    mjcf = sorted(str(p.relative_to(DATA)) for p in (DATA / "mjcf").glob("*.xml"))
    urdf = sorted(str(p.relative_to(DATA)) for p in DATA.rglob("*.urdf")
                  if include_random or p.relative_to(DATA).parts[0] != "random_urdfs")
    return mjcf, urdf


def print_model_list(include_random):
    mjcf, urdf = shipped_models(include_random)
    print(f"Robot description files shipped with pybullet ({DATA}):")
    print(f"\nMJCF ({len(mjcf)}):")
    for name in mjcf:
        print("  " + name)
    print(f"\nURDF ({len(urdf)}):")
    for name in urdf:
        print("  " + name)
    if not include_random:
        hidden = sum(1 for _ in (DATA / "random_urdfs").rglob("*.urdf"))
        print(f"\n(and {hidden} random objects in random_urdfs/: --all lists them)")


def resolve_model(name):
    """A model file from a path, a path inside pybullet_data, or a bare shipped file name."""
    given = Path(name)
    for candidate in (given, DATA / given, DATA / "mjcf" / given):
        if candidate.is_file():
            return candidate.resolve()
    matches = sorted(DATA.rglob(given.name)) if given.name == name else []
    if len(matches) == 1:
        return matches[0]
    if len(matches) > 1:
        listed = ", ".join(str(m.relative_to(DATA)) for m in matches[:10])
        raise SystemExit(f"showrobot: {name!r} is ambiguous: {listed}")
    raise SystemExit(f"showrobot: no model file {name!r}; run showrobot.py without arguments for the list")


# --- loading --------------------------------------------------------------------------

def load_scene(client, model):
    """Plane plus model; returns the ids of the model's bodies."""
    pybullet.setAdditionalSearchPath(str(DATA), physicsClientId=client)
    pybullet.loadURDF("plane.urdf", physicsClientId=client)
    suffix = model.suffix.lower()
    if suffix == ".xml":
        bodies = list(pybullet.loadMJCF(str(model), flags=pybullet.URDF_GOOGLEY_UNDEFINED_COLORS,
                                        physicsClientId=client))
    elif suffix == ".urdf":
        bodies = [pybullet.loadURDF(str(model), [0, 0, 0.05], useFixedBase=False, physicsClientId=client)]
    elif suffix == ".sdf":
        bodies = list(pybullet.loadSDF(str(model), physicsClientId=client))
    else:
        raise SystemExit(f"showrobot: {model.name}: expected a .xml (MJCF), .urdf or .sdf file")
    for body in bodies:  # no damping, so the joints move exactly as commanded
        for link in range(-1, pybullet.getNumJoints(body, physicsClientId=client)):
            pybullet.changeDynamics(body, link, linearDamping=0.0, angularDamping=0.0,
                                    physicsClientId=client)
    return bodies


def movable_joints(client, bodies):
    """(body, joint index, joint name) of every revolute or prismatic joint."""
    joints = []
    for body in bodies:
        for j in range(pybullet.getNumJoints(body, physicsClientId=client)):
            info = pybullet.getJointInfo(body, j, physicsClientId=client)
            if info[2] in MOVABLE_JOINTS:
                joints.append((body, j, info[1].decode()))
    return joints


# --- picture (no display) -------------------------------------------------------------

def scene_bounds(client, bodies):
    lows, highs = [], []
    for body in bodies:
        for link in range(-1, pybullet.getNumJoints(body, physicsClientId=client)):
            low, high = pybullet.getAABB(body, link, physicsClientId=client)
            if all(math.isfinite(v) and abs(v) < 50 for v in low + high):  # skip floors
                lows.append(low)
                highs.append(high)
    if not lows:
        return (-0.5, -0.5, 0.0), (0.5, 0.5, 1.0)
    low = tuple(min(p[i] for p in lows) for i in range(3))
    high = tuple(max(p[i] for p in highs) for i in range(3))
    return low, high


def render_picture(client, bodies):
    """Height x width x 3 bytes of the scene seen from the front and slightly above."""
    low, high = scene_bounds(client, bodies)
    centre = [(a + b) / 2 for a, b in zip(low, high, strict=True)]
    extent = max(b - a for a, b in zip(low, high, strict=True))
    width, height = PICTURE_SIZE
    view = pybullet.computeViewMatrixFromYawPitchRoll(centre, 1.2 * extent + 0.5, 30.0, -20.0, 0.0, 2,
                                                      physicsClientId=client)
    projection = pybullet.computeProjectionMatrixFOV(60.0, width / height, 0.02, 100.0,
                                                     physicsClientId=client)
    _, _, rgba, _, _ = pybullet.getCameraImage(width, height, view, projection,
                                               renderer=pybullet.ER_TINY_RENDERER, physicsClientId=client)
    rgb = np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]
    return np.ascontiguousarray(rgb)


def write_png(path, rgb):
    """Minimal PNG writer for a height x width x 3 uint8 array (no filtering)."""
    height, width, _ = rgb.shape
    rgb = rgb.tobytes()
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    row = 3 * width
    raw = b"".join(b"\x00" + rgb[y * row:(y + 1) * row] for y in range(height))
    png = (b"\x89PNG\r\n\x1a\n"
           + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 6))
           + chunk(b"IEND", b""))
    Path(path).write_bytes(png)


def save_picture(model, out):
    client = pybullet.connect(pybullet.DIRECT)
    try:
        bodies = load_scene(client, model)
        rgb = render_picture(client, bodies)
    finally:
        pybullet.disconnect(client)
    write_png(out, rgb)
    print(f"showrobot: saved {out} ({rgb.shape[1]}x{rgb.shape[0]}), a picture of {model.name}")


# --- GUI ------------------------------------------------------------------------------

def run_gui(model, gravity):
    client = pybullet.connect(pybullet.GUI)
    bodies = load_scene(client, model)
    gravity_slider = pybullet.addUserDebugParameter("gravity", -10.0, 10.0, gravity, physicsClientId=client)
    sliders = []
    for body, joint, name in movable_joints(client, bodies):
        start = pybullet.getJointState(body, joint, physicsClientId=client)[0]
        start = min(max(start, -SLIDER_RANGE), SLIDER_RANGE)
        sliders.append((body, joint, pybullet.addUserDebugParameter(name, -SLIDER_RANGE, SLIDER_RANGE, start,
                                                                    physicsClientId=client)))
    pybullet.setRealTimeSimulation(1, physicsClientId=client)
    print(f"showrobot: {model.name} with {len(sliders)} joint sliders; close the window or press Ctrl-C to quit")
    try:
        while pybullet.isConnected(client):
            pybullet.setGravity(0, 0, pybullet.readUserDebugParameter(gravity_slider, physicsClientId=client),
                                physicsClientId=client)
            for body, joint, slider in sliders:
                target = pybullet.readUserDebugParameter(slider, physicsClientId=client)
                pybullet.setJointMotorControl2(body, joint, pybullet.POSITION_CONTROL, targetPosition=target,
                                               force=MOTOR_FORCE, physicsClientId=client)
            time.sleep(0.01)
    except (KeyboardInterrupt, pybullet.error):
        pass
    finally:
        if pybullet.isConnected(client):
            pybullet.disconnect(client)


# --- command line ---------------------------------------------------------------------

def display_available():
    if sys.platform.startswith(("linux", "freebsd")):
        return bool(os.environ.get("DISPLAY"))
    return True


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("model", nargs="?", help="model file (see the list printed without arguments)")
    parser.add_argument("g0", nargs="?", choices=["G0"], help="GUI starts with gravity 0")
    parser.add_argument("--all", action="store_true", help="list the random objects too")
    parser.add_argument("--png", action="store_true", help="save a picture even where a display exists")
    parser.add_argument("--out", help="picture file (default: <model name>.png)")
    args = parser.parse_args(argv)

    if args.model is None:
        print_model_list(args.all)
        return 0
    model = resolve_model(args.model)
    if args.png or args.out or not display_available():
        save_picture(model, args.out or f"{model.stem}.png")
    else:
        run_gui(model, gravity=0.0 if args.g0 else -9.8)
    return 0


if __name__ == "__main__":
    sys.exit(main())
