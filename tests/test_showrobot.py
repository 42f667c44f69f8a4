"""pybullet/showrobot/showrobot.py: model list, pictures without a display, GUI on one."""
import os
import shutil
import signal
import struct
import subprocess
import sys
import time
import zlib
from pathlib import Path

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "pybullet" / "showrobot" / "showrobot.py"


def showrobot(*args, cwd):
    """Run the script with no display."""
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=120,
                          cwd=cwd, env=env)


def read_png(path):
    """Decode the 8-bit RGB, unfiltered PNG files that showrobot writes."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    chunks, pos = {}, 8
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        crc = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
        assert zlib.crc32(kind + body) & 0xFFFFFFFF == crc
        chunks[kind] = chunks.get(kind, b"") + body
        pos += 12 + length
    width, height, depth, colour = struct.unpack(">IIBB", chunks[b"IHDR"][:10])
    assert (depth, colour) == (8, 2)
    rows = np.frombuffer(zlib.decompress(chunks[b"IDAT"]), dtype=np.uint8).reshape(height, 1 + 3 * width)
    assert not rows[:, 0].any()  # filter type 0 on every row
    return rows[:, 1:].reshape(height, width, 3)


def test_without_arguments_lists_shipped_mjcf_and_urdf_files(tmp_path):
    result = showrobot(cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    lines = [line.strip() for line in result.stdout.splitlines()]
    for model in ("mjcf/hopper.xml", "mjcf/walker2d.xml", "mjcf/half_cheetah.xml", "mjcf/ant.xml",
                  "mjcf/humanoid.xml", "mjcf/swimmer.xml", "r2d2.urdf", "plane.urdf"):
        assert model in lines
    assert not any(line.startswith("random_urdfs/") for line in lines)  # only with --all
    listed_all = showrobot("--all", cwd=tmp_path).stdout.splitlines()
    assert any(line.strip().startswith("random_urdfs/") for line in listed_all)


@pytest.mark.parametrize("model, picture", [("hopper.xml", "hopper.png"), ("r2d2.urdf", "r2d2.png")])
def test_without_a_display_a_model_is_rendered_to_png(tmp_path, model, picture):
    result = showrobot(model, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    image = read_png(tmp_path / picture)
    assert image.shape == (480, 640, 3)
    # the checkered floor is blue and white; the robot adds greys or colours of its own
    floor_like = (image[:, :, 2] > 150) & (image.min(axis=2) > 140)
    assert 2000 < (~floor_like).sum() < 0.9 * image.shape[0] * image.shape[1]


def test_out_option_names_the_picture(tmp_path):
    target = tmp_path / "pictures" / "ant-view.png"
    target.parent.mkdir()
    result = showrobot("mjcf/ant.xml", "--out", str(target), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert read_png(target).shape == (480, 640, 3)
    assert "ant-view.png" in result.stdout


def test_unknown_model_fails_with_a_clear_message(tmp_path):
    result = showrobot("no_such_robot.xml", cwd=tmp_path)
    assert result.returncode != 0
    assert "no model file 'no_such_robot.xml'" in result.stderr
    assert not list(tmp_path.iterdir())


@pytest.mark.slow  # starts a virtual X server and the PyBullet GUI
@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs xvfb-run for a virtual display")
def test_with_a_display_the_gui_opens_with_joint_sliders(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    # own process group, so that the X server and the GUI loop are stopped together
    process = subprocess.Popen(["xvfb-run", "-a", sys.executable, "-u", str(SCRIPT), "hopper.xml", "G0"],
                               cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                               text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        seen = ""
        while "joint sliders" not in seen and time.monotonic() < deadline and process.poll() is None:
            seen = process.stdout.readline()
        assert "hopper.xml with 6 joint sliders" in seen
        time.sleep(1.0)
        assert process.poll() is None  # the GUI loop keeps running until the window closes
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGTERM)
        process.wait(timeout=30)
    assert not list(tmp_path.glob("*.png"))
