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


def drawn_at_own_coordinates(objs):
    canvas = rw.Canvas()
    canvas.draw_objects(rw.world_records(objs))
    return canvas.frame


def ink(region):
    """True where a pixel is not the white background."""
    return (region != 255).any(axis=2)


def test_canvas_size_and_background():
    frame = rw.Canvas().draw_scene()
    assert frame.shape == (510, 610, 3) and frame.dtype == np.uint8
    assert np.all(frame == 255)


def test_world_objects_at_hand_computed_pixels():
    f = drawn_at_own_coordinates(known_objects())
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


def test_the_world_fills_the_world_area():
    canvas = rw.Canvas()
    f = canvas.draw_scene(known_objects())
    # shapes span x 20..510, y 20..310: zoom min(590 / 490, 330 / 290), centred in WORLD_BOX
    zoom = min(590 / 490, 330 / 290)
    assert canvas.view.zoom == pytest.approx(zoom)
    xmin, ymin, xmax, ymax = rw.WORLD_BOX
    rows, cols = np.nonzero(ink(f[H - int(ymax):H - int(ymin), int(xmin):int(xmax)]))
    assert rows.max() - rows.min() + 1 >= 0.98 * (ymax - ymin)      # height is the binding side
    assert cols.max() - cols.min() + 1 >= 0.98 * 490 * zoom
    # the blue disk's centre lands where the mapping puts it
    x, y = canvas.view.point(500, 300)
    assert px(f, int(x), int(y)) == BLUE


def test_bars_at_hand_computed_pixels():
    f = known_frame()
    # 2 observation bars of width clip(510 / 2, 1, 20) = 20 from x = 90, baseline 450,
    # 15 px per unit
    assert px(f, 100, 460) == RED and px(f, 100, 464) == RED and px(f, 100, 466) == WHITE
    assert px(f, 109, 460) == WHITE                      # the gap between bars
    assert px(f, 120, 445) == RED and px(f, 120, 441) == WHITE
    assert px(f, 300, 449) == GREY                       # the zero line
    # the action 0.25 at baseline 380: 3.75 px high
    assert px(f, 100, 382) == BLUE and px(f, 100, 385) == WHITE
    # 4 hidden bars of 0.5 at baseline 415: 7.5 px high
    assert px(f, 100, 420) == GREY and px(f, 160, 420) == GREY and px(f, 100, 424) == WHITE
    assert px(f, 200, 420) == WHITE
    # values beyond +-1 are drawn at +-1 so rows do not overlap
    g = rw.Canvas().draw_scene(None, "", [5.0], None, None)
    assert px(g, 100, 464) == RED and px(g, 100, 466) == WHITE


def test_each_bar_row_is_labelled():
    f = known_frame()
    for _, y in rw.BAR_ROWS:
        label = f[H - int(y) - 12:H - int(y) + 6, 0:int(rw.BARS_X) - 4]
        assert ink(label).sum() > 20
    # a group not given has neither bars nor label
    g = rw.Canvas().draw_scene(None, "", [0.5], None, None)
    _, hidden_y = rw.BAR_ROWS[1]
    assert not ink(g[H - int(hidden_y) - 12:H - int(hidden_y) + 6]).any()


def test_info_line_holds_trial_step_and_fitness():
    assert rw.info_line("go", trial=2, step=17, fitness=3.14159) == \
        "trial 2   step 17   fitness 3.14   go"
    assert rw.info_line("") == ""
    f = rw.Canvas().draw_scene(known_objects(), trial=1, step=5, fitness=12.0)
    strip = f[H - 500:H - 485, 0:200]
    assert (strip.sum(axis=2) < 200).any()               # dark text pixels
    plain = rw.Canvas().draw_scene(known_objects())
    top_line = np.s_[H - 505:H - 480]                      # the text changes nothing else
    assert np.array_equal(np.delete(f, top_line, axis=0), np.delete(plain, top_line, axis=0))
    assert not np.array_equal(f, plain)


def test_ray_is_shaded_by_its_activation():
    assert rw.ray_colour(record(5, 0, 0, 0, 0, 1, 0, 0, 0.0)) == rw.RAY_IDLE
    assert rw.ray_colour(record(5, 0, 0, 0, 0, 1, 0, 0, 1.0)) == RED
    assert rw.ray_colour(record(5, 0, 0, 0, 0, 1, 0, 0, 7.0)) == RED          # clipped
    f = drawn_at_own_coordinates(np.array(record(5, 10, 100, 200, 100, 1, 0, 0, 0.5)))
    assert px(f, 100, 100) == (240, 112, 112) and px(f, 220, 100) == WHITE


def test_round_scale_lengths():
    assert [rw.round_length(v) for v in (1.0, 1.9, 4.99, 7.0, 120.0, 0.03)] == \
        [1.0, 1.0, 2.0, 5.0, 100.0, 0.02]
    assert rw.scale_label(100, False) == "100 mm" and rw.scale_label(500, True) == "0.5 m"


def upright_dpole_records():
    """The records of ErDpole at rest in the middle of its track."""
    import ErDpole
    task = ErDpole.PyErProblem()
    for reg, arr in ((task.copyObs, np.zeros(3, np.float32)), (task.copyAct, np.zeros(1, np.float32)),
                     (task.copyDone, np.zeros(1, np.int32))):
        reg(arr)
    dobj = np.zeros(1000)
    task.copyDobj(dobj)
    task.set_state([0, 0, 0, 0, 0, 0])
    task.render()
    return dobj


def test_dpole_scene():
    dobj = upright_dpole_records()
    f = drawn_at_own_coordinates(dobj)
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
    assert tuple(back[1][H - 1 - 455, 100][:3]) == RED    # the 0.5 observation bar
    canvas = rw.Canvas()
    canvas.draw_scene(known_objects())
    x, y = canvas.view.point(500, 300)                     # the blue disk's centre
    assert tuple(back[0][H - 1 - int(y), int(x)][:3]) == BLUE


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
    assert tuple(pixels[H - 1 - 460, 100]) == (255, 0, 0)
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


def test_a_ray_is_darker_when_a_wall_is_close():
    task, (_, _, _, dobj) = discrim_task()
    task.ir_noise = 0.0
    xmin, ymin, xmax, ymax = arena_walls(dobj)
    cy = (ymin + ymax) / 2
    task.set_cylinder(xmax - 60, ymax - 60)                        # out of the way

    def front_ray_brightness(gap):
        task.set_pose(xmin + 27.5 + gap, cy, np.pi)                # facing the left wall
        task.render()
        canvas = rw.Canvas()
        frame = canvas.draw_scene(dobj)
        front = min(records_of(dobj, 5), key=lambda rec: rec[3])   # reaching farthest left
        tip = canvas.view.point(front[1] + 0.8 * (front[3] - front[1]),
                                front[2] + 0.8 * (front[4] - front[2]))
        near = frame[H - 1 - int(tip[1]) - 1:H - int(tip[1]) + 1, int(tip[0]) - 1:int(tip[0]) + 2]
        return front[8], int(near.astype(int).sum(axis=2).min())

    close_activation, close_ink = front_ray_brightness(5.0)
    far_activation, far_ink = front_ray_brightness(300.0)
    assert close_activation > 0.5 and far_activation == 0.0
    assert close_ink < far_ink and far_ink == sum(rw.RAY_IDLE)


def test_discrim_frame_fills_and_its_scale_bar_measures_millimetres():
    task, (_, _, _, dobj) = discrim_task()
    task.render()
    canvas = rw.Canvas()
    frame = canvas.draw_scene(dobj)
    xmin, ymin, xmax, ymax = arena_walls(dobj)                     # mm (1 px per mm)
    wall_colour = rw.record_colour(records_of(dobj, 2)[0])
    rows, cols = np.nonzero(np.all(frame == wall_colour, axis=2))
    box = rw.WORLD_BOX
    assert rows.max() - rows.min() + 1 >= 0.95 * (box[3] - box[1])  # the arena spans the height
    frame_px_per_mm = (cols.max() - cols.min()) / (xmax - xmin)
    mm, _ = canvas.scale_bar
    x0, y0 = rw.SCALE_BAR_POS
    bar_row = frame[H - 1 - int(y0 + 1), :]
    black = np.nonzero(np.all(bar_row == 0, axis=1))[0]
    run = black[black < x0 + 200]
    measured = run.max() - run.min() + 1
    assert measured == pytest.approx(mm * frame_px_per_mm, abs=2.0)
    label = frame[H - int(y0) - 12:H - int(y0) + 2, int(run.max()) + 4:int(run.max()) + 60]
    assert ink(label).sum() > 20                                   # "100 mm"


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


def test_policy_hidden_activations_leave_out_inputs_and_outputs():
    from evorobotpy import config, problems
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    policy = problems.make_policy(config.load(os.path.join(root, "xdiscrim", "ErDiscrim.ini")))
    nhiddens = policy.net.nneurons() - policy.ninputs - policy.noutputs
    assert nhiddens == 10                                      # [POLICY] nhiddens
    policy.nact[:] = np.arange(policy.nact.size)
    assert np.array_equal(policy.hidden_activations(),
                          np.arange(policy.ninputs, policy.ninputs + nhiddens))


def test_dpole_writes_its_scale_in_metres():
    dobj = upright_dpole_records()
    scale = records_of(dobj, 6)                    # 50 px per metre, labelled in metres
    assert len(scale) == 1 and scale[0][1] == pytest.approx(0.05) and scale[0][2] == 1
