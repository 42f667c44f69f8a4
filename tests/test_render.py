"""evorobotpy.renderworld: the offscreen canvas against hand-computed pixels, the file outputs, and the
pyglet window under Xvfb (reading its pixels back)."""
import importlib.util
import os
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from evorobotpy import renderworld as rw

H = rw.HEIGHT
WHITE, RED, GREEN, BLUE, GREY = (255, 255, 255), (255, 0, 0), (0, 255, 0), (0, 0, 255), (128, 128, 128)


def px(frame, x, y):
    """Colour of the pixel whose lower-left corner is (x, y) in y-up coordinates."""
    return tuple(int(c) for c in frame[H - 1 - y, x])


def record(kind, a=0, b=0, c=0, d=0, r=0, g=0, bl=0, hx=0, hy=0):
    return [kind, a, b, c, d, r, g, bl, hx, hy]


def known_objects():
    recs = [
        record(1, 100, 200, 20, 0, 1, 0, 0, 120, 200),     # red robot, heading +x
        record(2, 300, 100, 400, 100, 0, 1, 0),            # green horizontal line
        record(3, 500, 300, 10, 0, 0, 0, 1),               # blue disk
        record(4, 60, 40, 20, 20, 0.5, 0.5, 0.5),          # grey rectangle, corners swapped
        record(0),                                          # end of list
        record(3, 300, 300, 50, 0, 0, 0, 0),               # after the end: must not be drawn
    ]
    return np.array(recs, dtype=np.float64).reshape(-1)


def known_frame(info=""):
    return rw.Canvas().draw_scene(known_objects(), info, ob=[1.0, -0.5], ac=[0.25],
                                  nact=[0.5, 0.5, 0.5, 0.5])


def test_canvas_size_and_background():
    frame = rw.Canvas().draw_scene()
    assert frame.shape == (510, 610, 3) and frame.dtype == np.uint8
    assert np.all(frame == 255)


def test_world_objects_at_hand_computed_pixels():
    f = known_frame()
    # robot ring: radius 20 around (100, 200); inside stays white
    assert px(f, 100, 219) == RED            # top of the ring (centre 100.5, 219.5)
    assert px(f, 80, 200) == RED             # left of the ring
    assert px(f, 90, 190) == WHITE           # inside, away from the heading line
    assert px(f, 110, 200) == RED            # heading line towards (120, 200)
    assert px(f, 110, 205) == WHITE
    # line at y = 100 from x = 300 to 400, 1.5 px wide: rows 99 and 100
    assert px(f, 350, 100) == GREEN and px(f, 350, 99) == GREEN
    assert px(f, 350, 102) == WHITE and px(f, 405, 100) == WHITE
    # disk radius 10 at (500, 300)
    assert px(f, 500, 300) == BLUE and px(f, 507, 300) == BLUE
    assert px(f, 511, 300) == WHITE
    # rectangle [20, 60] x [20, 40], colour 0.5 -> 128
    assert px(f, 40, 30) == GREY and px(f, 20, 20) == GREY
    assert px(f, 65, 30) == WHITE and px(f, 40, 45) == WHITE
    # nothing after the end record
    assert px(f, 300, 300) == WHITE


def test_bars_at_hand_computed_pixels():
    f = known_frame()
    # 3 observation/action bars: width clip(400/3, 1, 20) = 20, 1 px gap, base y = 450
    assert px(f, 10, 460) == RED and px(f, 10, 469) == RED and px(f, 10, 471) == WHITE
    assert px(f, 19, 460) == WHITE                       # the gap between bars
    assert px(f, 30, 445) == RED and px(f, 30, 455) == WHITE and px(f, 30, 439) == WHITE
    assert px(f, 50, 452) == BLUE and px(f, 50, 456) == WHITE
    # 4 activation bars of 0.5 at y = 425 (world present): 10 px high, 20 px wide
    assert px(f, 10, 430) == GREY and px(f, 70, 434) == GREY and px(f, 90, 430) == WHITE
    assert px(f, 10, 436) == WHITE
    # no world objects: activations drop to y = 350
    g = rw.Canvas().draw_scene(None, "", None, None, [1.0])
    assert px(g, 10, 360) == GREY and px(g, 10, 435) == WHITE


def test_info_text_is_drawn_near_the_top():
    f = known_frame("Trial 1 Fit 12.0")
    strip = f[H - 500:H - 485, 0:150]
    assert (strip.sum(axis=2) < 200).any()               # dark text pixels
    plain = known_frame()
    assert np.array_equal(np.delete(f, np.s_[H - 505:H - 480], axis=0),
                          np.delete(plain, np.s_[H - 505:H - 480], axis=0))


def test_dpole_scene():
    import ErDpole
    task = ErDpole.PyErProblem()
    for reg, arr in ((task.copyObs, np.zeros(3, np.float32)), (task.copyAct, np.zeros(1, np.float32)),
                     (task.copyDone, np.zeros(1, np.int32))):
        reg(arr)
    dobj = np.zeros(1000)
    task.copyDobj(dobj)
    task.set_state([0, 0, 0, 0, 0, 0])
    task.render()
    f = rw.Canvas().draw_scene(dobj, "", None, None, None)
    # cart body centred at x = 200 px, spanning y 103..113; colour (0.2, 0.3, 0.8)
    assert px(f, 200, 108) == (51, 76, 204)
    # upright long pole (red) above the cart up to y = 113 + 50
    assert px(f, 200, 150) == (204, 26, 26)
    # the track ends at 200 +- 2.4 * 50 px
    assert px(f, 150, 100) == (128, 128, 128) and px(f, 330, 100) == WHITE


def test_png_and_gif_round_trip(tmp_path):
    import imageio.v3 as iio
    frames = [known_frame(), rw.Canvas().draw_scene(None, "", [0.5], None, None), known_frame()]
    png = tmp_path / "frame.png"
    rw.save_png(frames[0], str(png))
    assert np.array_equal(iio.imread(png)[..., :3], frames[0])
    gif = tmp_path / "episode.gif"
    rec = rw.FrameRecorder(str(gif), fps=25)
    for fr in frames:
        rec.append(fr)
    rec.close()
    back = iio.imread(gif, index=None)
    assert back.shape[0] == 3
    assert tuple(back[1][H - 1 - 455, 10][:3]) == RED     # the 0.5 observation bar
    assert tuple(back[0][H - 1 - 300, 500][:3]) == BLUE


def test_recorder_keeps_every_kth_frame(tmp_path):
    import imageio.v3 as iio
    gif = tmp_path / "skip.gif"
    rec = rw.FrameRecorder(str(gif), every=2)
    for k in range(5):
        rec.append(rw.Canvas().draw_scene(None, "", [k / 10], None, None))
    rec.close()
    assert iio.imread(gif, index=None).shape[0] == 3


def test_mp4_needs_imageio_ffmpeg(tmp_path):
    path = str(tmp_path / "episode.mp4")
    if importlib.util.find_spec("imageio_ffmpeg") is None:
        with pytest.raises(RuntimeError, match="imageio-ffmpeg"):
            rw.FrameRecorder(path)
    else:
        rec = rw.FrameRecorder(path)
        rec.append(known_frame())
        rec.close()
        assert os.path.getsize(path) > 0
    with pytest.raises(ValueError, match="gif or .mp4"):
        rw.FrameRecorder(str(tmp_path / "x.avi"))


def test_renderer_without_window_records(tmp_path):
    gif = tmp_path / "r.gif"
    renderer = rw.configure(window=False, record=str(gif))
    frame = rw.update(known_objects(), "", [1.0, -0.5], [0.25], [0.5] * 4)
    assert np.array_equal(frame, known_frame()) and renderer.window is None
    rw.close()
    assert gif.exists()


# --- the pyglet window under Xvfb --------------------------------------------------

WINDOW_SCRIPT = textwrap.dedent("""
    import numpy as np
    from evorobotpy import renderworld as rw
    from test_render import known_frame, known_objects   # run in tests/
    renderer = rw.Renderer(window=True)
    renderer.update(known_objects(), "", [1.0, -0.5], [0.25], [0.5] * 4)
    pixels = renderer.window.read_pixels(renderer.last_frame)
    assert pixels.shape == (510, 610, 3), pixels.shape
    H = 510
    assert tuple(pixels[H - 1 - 300, 500]) == (0, 0, 255), pixels[H - 1 - 300, 500]
    assert tuple(pixels[H - 1 - 219, 100]) == (255, 0, 0)
    assert tuple(pixels[H - 1 - 460, 10]) == (255, 0, 0)
    assert np.array_equal(pixels, known_frame()), int((pixels != known_frame()).sum())
    renderer.close()
    print("window-ok")
""")


@pytest.fixture
def xvfb_display():
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt-get install -y xvfb)")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "640x540x24",
                             "-nolisten", "tcp"], pass_fds=(write_fd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    try:
        with os.fdopen(read_fd) as pipe:
            number = pipe.readline().strip()       # Xvfb writes it once it accepts clients
        if not number:
            pytest.skip("Xvfb did not start")
        yield ":" + number
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def test_window_shows_the_canvas_under_xvfb(xvfb_display):
    env = dict(os.environ, DISPLAY=xvfb_display)
    env.pop("WAYLAND_DISPLAY", None)
    tests_dir = os.path.dirname(os.path.abspath(__file__))
    proc = subprocess.run([sys.executable, "-c", WINDOW_SCRIPT], cwd=tests_dir, env=env,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "window-ok" in proc.stdout


# --- what the robot tasks write: rays, scale, and buffers sized as before ---------------

def discrim_task(dobj_doubles=1000):
    import ErDiscrim
    task = ErDiscrim.PyErProblem()
    buffers = (np.zeros(8, np.float32), np.zeros(2, np.float32), np.zeros(1, np.int32),
               np.zeros(dobj_doubles))
    task.copyObs(buffers[0]), task.copyAct(buffers[1]), task.copyDone(buffers[2])
    task.copyDobj(buffers[3])
    task.seed(1)
    task.reset()
    task.render()
    return task, buffers


def records_of(dobj, kind):
    return [rec for rec in rw.world_records(dobj) if int(rec[0]) == kind]


def arena_walls(dobj):
    walls = np.array(records_of(dobj, 2))[:, 1:5]
    return walls[:, [0, 2]].min(), walls[:, [1, 3]].min(), walls[:, [0, 2]].max(), walls[:, [1, 3]].max()


def test_discrim_writes_eight_rays_with_the_noise_free_readings():
    task, (obs, _, _, dobj) = discrim_task()
    task.ir_noise = 0.0
    xmin, ymin, xmax, ymax = arena_walls(dobj)
    task.set_pose(xmin + 40, (ymin + ymax) / 2, np.pi)            # facing the left wall
    task.step()                                                    # obs: the readings there
    task.render()
    rays = records_of(dobj, 5)
    assert len(rays) == 8 and len(records_of(dobj, 6)) == 1
    x, y, _ = task.pose()
    assert np.allclose(sorted(rec[8] for rec in rays), sorted(obs), atol=1e-6)
    for rec in rays:       # from the body (radius 27.5 mm at 1 px/mm) outwards
        assert np.hypot(rec[1] - x, rec[2] - y) == pytest.approx(27.5)
        assert np.hypot(rec[3] - x, rec[4] - y) > 27.5


def test_predprey_writes_the_rays_of_both_robots():
    import ErPredprey
    task = ErPredprey.PyErProblem(100)
    obs, act, done = np.zeros(48, np.float32), np.zeros(4, np.float32), np.zeros(1, np.int32)
    dobj = np.zeros(1000)
    task.copyObs(obs), task.copyAct(act), task.copyDone(done), task.copyDobj(dobj)
    task.reset()
    task.render()
    rays = records_of(dobj, 5)
    assert len(rays) == 16 and len(records_of(dobj, 6)) == 1
    assert np.allclose([rec[8] for rec in rays[:8]], obs[:8], atol=1e-6)
    assert np.allclose([rec[8] for rec in rays[8:]], obs[24:32], atol=1e-6)


def test_buffers_sized_for_the_shapes_get_the_shapes_alone():
    full_task, (_, _, _, full) = discrim_task()
    full_task.render()
    shapes = [rec for rec in rw.world_records(full) if rec[0] <= 4]
    small_task, (_, _, _, small) = discrim_task(10 * (len(shapes) + 1))
    small_task.render()
    assert np.array_equal(np.array(rw.world_records(small)), np.array(shapes))
    assert small[-10] == 0                                          # and the end record


def test_rendering_changes_no_episode():
    def episode(render):
        task, (obs, act, _, _) = discrim_task()
        seen = []
        for k in range(30):
            act[:] = (np.sin(k), np.cos(k))
            if render:
                task.render()
            seen.append((task.step(), *obs, *task.pose()))
        return np.array(seen)
    assert np.array_equal(episode(True), episode(False))


def test_dpole_writes_its_scale_in_metres():
    import ErDpole
    task = ErDpole.PyErProblem()
    for reg, arr in ((task.copyObs, np.zeros(3, np.float32)), (task.copyAct, np.zeros(1, np.float32)),
                     (task.copyDone, np.zeros(1, np.int32))):
        reg(arr)
    dobj = np.zeros(1000)
    task.copyDobj(dobj)
    task.set_state([0, 0, 0, 0, 0, 0])
    task.render()
    scale = records_of(dobj, 6)                    # 50 px per metre, labelled in metres
    assert len(scale) == 1 and scale[0][1] == pytest.approx(0.05) and scale[0][2] == 1
