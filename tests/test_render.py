"""evorobotpy.renderworld: the offscreen canvas against hand-computed pixels, the file outputs, and the
pyglet window under Xvfb (reading its pixels back)."""
import importlib.util
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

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
    # no bars: the world area runs from above the scale bar (y 28) to the top of the rows (484),
    # x 10..600; shapes span x 20..510, y 20..310: zoom min(590 / 490, 456 / 290), centred
    assert canvas.box == (10.0, 28.0, 600.0, 484.0)
    zoom = min(590 / 490, 456 / 290)
    assert canvas.view.zoom == pytest.approx(zoom)
    xmin, ymin, xmax, ymax = canvas.box
    rows, cols = np.nonzero(ink(f[H - int(ymax):H - int(ymin), int(xmin):int(xmax)]))
    assert cols.max() - cols.min() + 1 >= 0.98 * (xmax - xmin)      # width is the binding side
    assert rows.max() - rows.min() + 1 >= 0.98 * 290 * zoom
    # the blue disk's centre lands where the mapping puts it
    x, y = canvas.view.point(500, 300)
    assert px(f, int(x), int(y)) == BLUE


def test_bars_at_hand_computed_pixels():
    canvas = rw.Canvas()
    f = canvas.draw_scene(known_objects(), ob=[1.0, -0.5], ac=[0.25], nact=[0.5, 0.5, 0.5, 0.5])
    # rows top down from y 484, 30 px high (15 px per unit) and 12 px apart: zero lines at
    # 469 (observation), 427 (hidden), 385 (action)
    assert [row.zero for row in canvas.rows] == [469.0, 427.0, 385.0]
    # 2 observation bars of width clip(500 / 2, 1, 20) = 20 from x = 100
    assert px(f, 110, 470) == RED and px(f, 110, 483) == RED and px(f, 110, 485) == WHITE
    assert px(f, 119, 475) == WHITE                      # the gap between bars
    assert px(f, 130, 463) == RED and px(f, 130, 460) == WHITE
    assert px(f, 135, 469) == GREY                       # the zero line, under the group only
    assert px(f, 300, 469) == WHITE
    # the action 0.25: 3.75 px high
    assert px(f, 110, 386) == BLUE and px(f, 110, 389) == WHITE
    # 4 hidden bars of 0.5: 7.5 px high
    assert px(f, 110, 430) == GREY and px(f, 170, 430) == GREY and px(f, 110, 435) == WHITE
    assert px(f, 200, 430) == WHITE
    # values beyond +-1 are drawn at +-1 so rows do not overlap
    g = rw.Canvas().draw_scene(None, "", [5.0], None, None)
    assert px(g, 110, 483) == RED and px(g, 110, 485) == WHITE


def test_each_bar_row_has_a_label_and_a_scale():
    canvas = rw.Canvas()
    f = canvas.draw_scene(known_objects(), ob=[1.0, -0.5], ac=[0.25], nact=[0.5, 0.5, 0.5, 0.5])
    assert [row.label for row in canvas.rows] == ["observation", "hidden", "action"]
    axis = int(rw.BARS_X - 6)
    for row in canvas.rows:
        zero = int(row.zero)
        label = f[H - zero - 10:H - zero + 6, 0:60]
        assert ink(label).sum() > 20
        # the scale: a vertical line from -1 to +1 with ticks at -1, 0 and +1, labelled 1 and -1
        assert all(px(f, axis, y) != WHITE for y in range(zero - 14, zero + 15))
        for y in (zero - 15, zero, zero + 15):
            assert px(f, axis - 2, y) != WHITE or px(f, axis - 2, y - 1) != WHITE
        assert px(f, axis - 2, zero + 7) == WHITE
        assert ink(f[H - zero - 20:H - zero - 8, axis - 16:axis - 4]).sum() > 3        # "1"
        assert ink(f[H - zero + 8:H - zero + 20, axis - 20:axis - 4]).sum() > 3        # "-1"
    # a group not given has neither bars nor label, and the rows below move up
    g = rw.Canvas()
    g.draw_scene(None, "", [0.5], [0.1], None)
    assert [(row.label, row.zero) for row in g.rows] == [("observation", 469.0), ("action", 427.0)]


def test_bars_are_split_per_robot_with_the_robots_names():
    canvas = rw.Canvas()
    ob = np.concatenate([np.full(24, 0.5), np.full(24, -0.5)])
    f = canvas.draw_scene(None, ob=ob, ac=[1, 1, -1, -1], world="ErPredprey")
    assert [row.label for row in canvas.rows] == ["observation", "action"]
    (pred, pred_ob, x0, x1), (prey, prey_ob, y0, y1) = canvas.rows[0].groups
    assert (pred, prey) == ("predator", "prey") and np.array_equal(pred_ob, ob[:24])
    assert np.array_equal(prey_ob, ob[24:])
    width = (500 - 16) / 48
    assert (x0, x1, y0, y1) == pytest.approx((100, 100 + 24 * width, 100 + 24 * width + 16, 600))
    # each group's names above its bars; the rows make room for them (12 px each)
    zero = canvas.rows[0].zero
    assert zero == 484 - 12 - 15 and canvas.rows[1].zero == zero - 30 - 12 - 12
    for start in (x0, y0):
        assert ink(f[H - int(zero) - 29:H - int(zero) - 16, int(start):int(start) + 20]).sum() > 10
    # apart: no zero line and no bar between the groups
    gap = f[H - int(zero) - 16:H - int(zero) + 16, int(x1) + 2:int(y0) - 2]
    assert not ink(gap).any()
    assert px(f, int(x0 + 5), int(zero + 4)) == RED and px(f, int(y0 + 5), int(zero - 4)) == RED


def test_info_line_holds_trial_step_and_fitness():
    assert rw.info_line("go", trial=2, step=17, fitness=3.14159) == \
        "trial 2   step 17   fitness 3.14   go"
    assert rw.info_line("") == ""
    f = rw.Canvas().draw_scene(known_objects(), trial=1, step=5, fitness=12.0)
    strip = f[H - 505:H - 488, 0:200]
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
    assert tuple(back[1][H - 1 - 473, 110][:3]) == RED    # the 0.5 observation bar (zero at 469)
    canvas = rw.Canvas()
    assert np.array_equal(canvas.draw_scene(known_objects(), "", [1.0, -0.5], [0.25], [0.5] * 4), frames[0])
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
    assert tuple(pixels[H - 1 - 475, 110]) == (255, 0, 0)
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
        rays = records_of(dobj, 5)
        k = min(range(len(rays)), key=lambda i: rays[i][3])       # reaching farthest left
        start = canvas.view.point(rays[k][1], rays[k][2])
        end = canvas.rays[k][:2]                                   # where it is drawn to
        middle = (start[0] + end[0]) / 2, (start[1] + end[1]) / 2
        near = frame[H - 1 - int(middle[1]) - 1:H - int(middle[1]) + 1, int(middle[0]) - 1:int(middle[0]) + 2]
        return rays[k][8], int(near.astype(int).sum(axis=2).min())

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
    box = canvas.box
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


# --- rays drawn to where they meet the world ----------------------------------------------

def test_ray_end_meets_lines_disks_and_other_robots_but_not_its_own():
    ray = record(5, 10, 0, 110, 0, 1, 0, 0, 0.5)               # from (10, 0) along +x, 100 long
    wall = record(2, 60, -50, 60, 50)                           # x = 60
    assert rw.ray_end(ray, [ray, wall]) == pytest.approx((60, 0, True))
    disk = record(3, 40, 0, 5)                                  # |x - 40| <= 5: entered at 35
    assert rw.ray_end(ray, [ray, wall, disk]) == pytest.approx((35, 0, True))
    own = record(1, 0, 0, 10, 0, 1, 0, 0, 10, 0)                # the ray leaves this body at (10, 0)
    other = record(1, 90, 0, 10, 0, 0, 1, 0, 80, 0)             # entered at x = 80
    assert rw.ray_end(ray, [own, ray, other]) == pytest.approx((80, 0, True))
    beside = record(2, 0, 5, 200, 5)                            # parallel, 5 above
    short = record(2, 200, -50, 200, 50)                        # beyond the range
    assert rw.ray_end(ray, [own, ray, beside, short]) == pytest.approx((110, 0, False))
    slanted = record(5, 0, 0, 100, 100, 1, 0, 0, 0.0)           # 45 degrees up
    box = record(4, 30, 20, 90, 50)                             # y = x enters its left side at 30
    assert rw.ray_end(slanted, [slanted, box]) == pytest.approx((30, 30, True))


def aim_sensor(rays, k, robot_pose, target, distance):
    """The pose (x, y, heading) that points sensor k straight at `target` from `distance`
    (centre to target), its direction taken from the ray records of the robot at `robot_pose`."""
    ray = rays[k]
    direction = np.arctan2(ray[4] - ray[2], ray[3] - ray[1])
    offset = direction - robot_pose[2]                           # the sensor's angle on the body
    return target[0] - distance, target[1], -offset              # sensor k then faces +x


def test_a_ray_stops_at_the_wall_it_meets():
    task, (_, _, _, dobj) = discrim_task()
    task.ir_noise = 0.0
    xmin, ymin, xmax, ymax = arena_walls(dobj)
    task.set_cylinder(xmin + 60, ymin + 60)                     # out of the way
    k, cy = 2, (ymin + ymax) / 2
    x, y, heading = aim_sensor(records_of(dobj, 5), k, task.pose(), (xmax, cy), 27.5 + 10)
    task.set_pose(x, y, heading)                                # sensor k faces the right wall, 10 mm off
    task.render()
    canvas = rw.Canvas()
    frame = canvas.draw_scene(dobj, world="ErDiscrim")
    ray = records_of(dobj, 5)[k]
    start, (ex, ey, met) = canvas.view.point(ray[1], ray[2]), canvas.rays[k]
    wall_x = canvas.view.point(xmax, 0)[0]
    assert met and (ex, ey) == pytest.approx((wall_x, canvas.view.point(0, cy)[1]))   # drawn to the wall ...
    assert canvas.view.point(ray[3], ray[4])[0] > wall_x + 10     # ... not to the end of its range
    # by pixels: ray colour up to the wall, nothing of it past the wall
    colour = rw.ray_colour(ray)
    past = [px(frame, int(wall_x) + d, int(ey)) for d in range(3, 12)]
    assert all(c == WHITE for c in past)
    assert px(frame, int((start[0] + ex) / 2), int(ey)) == colour


def test_a_ray_stops_at_the_cylinder_and_at_the_other_robot():
    task, (_, _, _, dobj) = discrim_task()
    task.ir_noise = 0.0
    task.set_cylinder(200, 200)
    k = 3
    task.set_pose(*aim_sensor(records_of(dobj, 5), k, task.pose(), (200, 200), 27.5 + 20 + 12.5))
    task.render()
    canvas = rw.Canvas()
    canvas.draw_scene(dobj, world="ErDiscrim")
    # the ray along y = 200 enters the cylinder (radius 12.5) at x = 200 - 12.5
    assert canvas.rays[k][2] and canvas.rays[k][:2] == pytest.approx(canvas.view.point(200 - 12.5, 200))
    import ErPredprey
    pp = ErPredprey.PyErProblem(100)
    buffers = np.zeros(48, np.float32), np.zeros(4, np.float32), np.zeros(1, np.int32), np.zeros(1000)
    pp.copyObs(buffers[0]), pp.copyAct(buffers[1]), pp.copyDone(buffers[2]), pp.copyDobj(buffers[3])
    pp.reset()
    pp.render()
    scale = 0.12                                                # px per mm in the records
    rays = [np.concatenate([[5], rec[1:5] / scale, rec[5:]]) for rec in records_of(buffers[3], 5)]
    prey_at = (1800.0, 1500.0)
    pp.set_pose(1, *prey_at, np.pi)
    pp.set_pose(0, *aim_sensor(rays, 1, pp.pose(0), prey_at, 85 + 30 + 85))   # 30 mm apart
    pp.render()
    canvas = rw.Canvas()
    canvas.draw_scene(buffers[3], world="ErPredprey")
    # the predator's sensor 1 meets the prey's body (radius 85) at x = 1800 - 85
    assert canvas.rays[1][2]
    assert canvas.rays[1][:2] == pytest.approx(canvas.view.point((prey_at[0] - 85) * scale, prey_at[1] * scale))


# --- names in the world ---------------------------------------------------------------

def dark_pixels(frame, box):
    x0, y0, x1, y1 = box
    region = frame[H - int(np.ceil(y1)):H - int(y0), int(x0):int(np.ceil(x1))].astype(int)
    return int((region.sum(axis=2) < 450).sum())


def test_discrim_names_the_robot_the_cylinder_and_the_reward_zone():
    task, (obs, act, _, dobj) = discrim_task()
    canvas = rw.Canvas()
    frame = canvas.draw_scene(dobj, ob=obs, ac=act, world="ErDiscrim")
    assert [name for name, _ in canvas.labels] == ["robot", "cylinder", "reward zone"]
    for _, box in canvas.labels:
        assert dark_pixels(frame, box) > 15
    for (_, a), (_, b) in zip(canvas.labels, canvas.labels[1:], strict=False):
        assert not rw._boxes_meet(a, b)
    # without the world's name the same records are drawn unnamed, and with no zone
    plain = rw.Canvas()
    plain.draw_scene(dobj, ob=obs, ac=act)
    assert plain.labels == [] and plain.zone is None
    # ErDiscrim-v0 names them too
    import gymnasium as gym

    import ergym  # noqa: F401
    env = gym.make("ErDiscrim-v0", render_mode="rgb_array")
    env.reset(seed=2)
    env.render()
    assert [name for name, _ in env.unwrapped._canvas.labels] == ["robot", "cylinder", "reward zone"]


def test_the_reward_zone_drawn_is_where_the_task_rewards():
    task, (obs, act, _, dobj) = discrim_task()
    task.ir_noise = 0.0
    task.set_cylinder(200, 150)
    task.render()
    canvas = rw.Canvas()
    frame = canvas.draw_scene(dobj, world="ErDiscrim")
    x, y, radius = canvas.zone
    assert (x, y) == pytest.approx(canvas.view.point(200, 150))
    assert radius == pytest.approx(100 * canvas.view.zoom)      # 100 mm at 1 px per mm in the records
    assert px(frame, int(x + 0.7 * radius), int(y)) == rw.ZONE_FILL
    assert px(frame, int(x + radius + 3), int(y)) == WHITE
    act[:] = 0.0                                                 # the robot stays where it is put

    def reward_at(distance):
        task.set_pose(200, 150 + distance, 0.0)
        return task.step()
    assert reward_at(99.0) == 1.0 and reward_at(101.0) == 0.0


def test_predprey_names_the_predator_and_the_prey_apart():
    import ErPredprey
    task = ErPredprey.PyErProblem(100)
    buffers = np.zeros(48, np.float32), np.zeros(4, np.float32), np.zeros(1, np.int32), np.zeros(1000)
    task.copyObs(buffers[0]), task.copyAct(buffers[1]), task.copyDone(buffers[2]), task.copyDobj(buffers[3])
    task.reset()
    task.set_pose(0, 1500, 1500, 0.0)
    task.set_pose(1, 1500 + 200, 1500, np.pi)                   # close: the names must not collide
    task.render()
    canvas = rw.Canvas()
    frame = canvas.draw_scene(buffers[3], ob=buffers[0], ac=buffers[1], world="ErPredprey")
    (first, a), (second, b) = canvas.labels
    assert (first, second) == ("predator", "prey") and not rw._boxes_meet(a, b)
    robots = [canvas.view.record(rec) for rec in records_of(buffers[3], 1)]
    for box in (a, b):
        assert dark_pixels(frame, box) > 15
        assert not any(rw._box_meets_circle(box, r[1], r[2], r[3]) for r in robots)
    # the predator is the red robot, robot 0
    assert rw.record_colour(records_of(buffers[3], 1)[0]) == RED


# --- the layout: text, world area and the docs' scales ---------------------------------------

def test_words_of_the_title_are_apart():
    canvas = rw.Canvas()
    if canvas.font() is None:
        pytest.skip("Pillow is not installed")
    frame = canvas.draw_scene(None, fitness=0.0)                 # "fitness 0.00"
    strip = frame[H - 505:H - 488, :120]
    inked = np.nonzero(ink(strip).any(axis=0))[0]
    gaps = np.diff(inked) - 1
    assert gaps.max() >= 3                                       # a space, not glued glyphs
    word = canvas.text_width("fitness")
    assert inked[np.argmax(gaps)] == pytest.approx(rw.LABEL_X + word, abs=2)
    assert canvas.text_width("fitness 0.00") == word + rw.WORD_GAP + canvas.text_width("0.00")


def test_the_world_fills_the_frame_below_the_bars():
    task, (obs, act, _, dobj) = discrim_task()
    for nact in (None, np.zeros(10)):
        canvas = rw.Canvas()
        frame = canvas.draw_scene(dobj, ob=obs, ac=act, nact=nact, world="ErDiscrim")
        bars_bottom = canvas.rows[-1].zero - rw.BAR_SCALE
        assert canvas.box[3] == bars_bottom - rw.ROW_GAP and canvas.box[1] == rw.WORLD_BOTTOM
        wall = rw.record_colour(records_of(dobj, 2)[0])
        world = frame[H - int(bars_bottom):]                       # below the bars (zero lines are grey too)
        rows = np.nonzero(np.all(world == wall, axis=2))[0] + H - int(bars_bottom)
        top, bottom = H - rows.min(), H - 1 - rows.max()          # y of the arena's top and bottom walls
        assert top == pytest.approx(canvas.box[3], abs=1.5) and bottom == pytest.approx(canvas.box[1], abs=1.5)


def frame_scale(world, hidden):
    """(px per mm of the frame, the canvas) for the task `world` drawn as its Gymnasium frame
    (observation and action rows) or as es.py -t draws it (with the hidden row)."""
    import ErDiscrim
    import ErDpole
    import ErPredprey
    module = {"ErDiscrim": ErDiscrim, "ErDpole": ErDpole, "ErPredprey": ErPredprey}[world]
    task = module.PyErProblem()
    buffers = (np.zeros(task.ninputs * task.nrobots, np.float32), np.zeros(task.noutputs * task.nrobots, np.float32),
               np.zeros(1, np.int32), np.zeros(1000))
    task.copyObs(buffers[0]), task.copyAct(buffers[1]), task.copyDone(buffers[2]), task.copyDobj(buffers[3])
    task.seed(1)
    task.reset()
    task.render()
    canvas = rw.Canvas()
    canvas.draw_scene(buffers[3], ob=buffers[0], ac=buffers[1], nact=np.zeros(10 * task.nrobots) if hidden else None,
                      world=world)
    mm, pixels = canvas.scale_bar
    return pixels / mm, canvas


def test_the_docs_give_the_scales_the_frames_are_drawn_at():
    import re
    text = Path(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "doc",
                             "environments.md")).read_text()
    for world in ("ErDpole", "ErDiscrim", "ErPredprey"):
        section = text.split(f"<!-- er-task: {world} -->")[1].split("<!-- er-task")[0]
        line = re.search(r"\* rendering:(.*?)(?=\n\* )", section, re.S).group(1)
        figures = re.findall(r"([\d.]+) px per (mm|metre)", line)
        assert len(figures) in (1, 2), line        # the Gymnasium frame, then es.py -t (if it differs)
        for (value, unit), hidden in zip(figures * 2 if len(figures) == 1 else figures, (False, True), strict=True):
            scale, _ = frame_scale(world, hidden)
            per_unit = scale * (1000 if unit == "metre" else 1)
            digits = len(value.split(".")[1]) if "." in value else 0
            assert round(per_unit, digits) == float(value), (world, hidden, per_unit, value)
