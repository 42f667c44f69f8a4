"""Draws the world of an Er task so that it explains itself: the arena scaled to fill the
frame, each infrared sensor's ray shaded by its activation, labelled bars for the
observation, hidden and action values, a scale bar in millimetres (metres for ErDpole), and
the trial, step and fitness.

One drawing code for every output: `Canvas.draw_scene` rasterises the scene into an RGB
NumPy array (pure NumPy, no display needed). A pyglet window, opened lazily when a display
exists, only shows those frames; `FrameRecorder` writes them to a GIF or MP4 and
`save_png` writes a single one.

Display records (float64, 10 per object, list ends at the first record with type <= 0),
coordinates in pixels with y up, colours RGB in [0, 1] (lib/common/records.h):
  1 robot     x, y, radius, -, r, g, b, heading-end x, heading-end y  (ring + heading line)
  2 line      x1, y1, x2, y2, r, g, b
  3 disk      x, y, radius, -, r, g, b
  4 rectangle x1, y1, x2, y2 (opposite corners), r, g, b
  5 ray       sensor x, y, ray-end x, y, r, g, b, activation in [0, 1]
  6 scale     pixels per mm, 1 to label in metres (0: millimetres)
Shapes (1-4) are mapped into the world area of the frame as one block, keeping their
proportions; `Canvas.draw_objects` draws records at their own coordinates.

Usage: `update(objs, info, ob, ac, nact, trial=, step=, fitness=)` after each step (the
window opens on the first call when a display exists). Headless, record instead:
`configure(window=False, record="episode.gif")` before the episode, `close()` after it to
write the file; `save_png(last_frame(), "frame.png")` keeps one frame.
"""
import importlib.util
import os

import numpy as np

from evorobotpy import display

WIDTH, HEIGHT = 610, 510
RECORD_SIZE = 10
BAR_SCALE = 15.0            # px per unit of value; bars are clipped to +-1 to keep rows apart
BARS_X = 90.0               # the bars start right of their labels
BARS_WIDTH = WIDTH - BARS_X - 10
BAR_ROWS = (("observation", 450.0), ("hidden", 415.0), ("action", 380.0))  # label, baseline
LABEL_X = 4.0
WORLD_BOX = (10.0, 30.0, WIDTH - 10.0, 360.0)   # xmin, ymin, xmax, ymax of the world area
SCALE_BAR_POS = (10.0, 10.0)                    # left end, y of the scale bar
SCALE_BAR_TARGET = 120.0    # px: the bar takes the round length closest below this
INFO_POS = (4.0, 492.0)
LINE_WIDTH = 1.5
RAY_IDLE = (225, 225, 225)  # a ray's colour at activation 0; its record colour at 1

WHITE = (255, 255, 255)
RED = (255, 0, 0)
BLUE = (0, 0, 255)
GREY = (128, 128, 128)
BLACK = (0, 0, 0)


def display_available():
    """True when a window can be opened."""
    return display.available()


def record_colour(rec):
    return tuple(int(round(255 * min(1.0, max(0.0, float(c))))) for c in rec[5:8])


def bar_width(count):
    return float(np.clip(BARS_WIDTH / count, 1.0, 20.0)) if count else 0.0


def ray_colour(rec):
    """A ray's colour: from RAY_IDLE (nothing sensed) to the record's colour (activation 1)."""
    activation = min(1.0, max(0.0, float(rec[8])))
    full = record_colour(rec)
    return tuple(int(round(i + activation * (f - i))) for i, f in zip(RAY_IDLE, full, strict=True))


def round_length(limit):
    """The largest 1, 2 or 5 times a power of ten not above `limit` (> 0)."""
    power = 10.0 ** np.floor(np.log10(limit))
    return max(m * power for m in (1.0, 2.0, 5.0) if m * power <= limit)


def scale_label(mm, in_metres):
    return f"{mm / 1000:g} m" if in_metres else f"{mm:g} mm"


def shapes_bounds(records):
    """xmin, ymin, xmax, ymax of the shape records (types 1-4), or None."""
    xs, ys = [], []
    for rec in records:
        kind = int(rec[0])
        if kind in (1, 3):
            xs += [rec[1] - rec[3], rec[1] + rec[3]]
            ys += [rec[2] - rec[3], rec[2] + rec[3]]
        elif kind in (2, 4):
            xs += [rec[1], rec[3]]
            ys += [rec[2], rec[4]]
    if not xs:
        return None
    return min(xs), min(ys), max(xs), max(ys)


class View:
    """Maps record coordinates into the world area: one zoom for x and y, centred."""

    def __init__(self, bounds, box=WORLD_BOX):
        xmin, ymin, xmax, ymax = bounds
        width, height = max(xmax - xmin, 1e-9), max(ymax - ymin, 1e-9)
        self.zoom = min((box[2] - box[0]) / width, (box[3] - box[1]) / height)
        self.dx = (box[0] + box[2]) / 2 - self.zoom * (xmin + xmax) / 2
        self.dy = (box[1] + box[3]) / 2 - self.zoom * (ymin + ymax) / 2

    def point(self, x, y):
        return self.zoom * x + self.dx, self.zoom * y + self.dy

    def record(self, rec):
        """The record in frame coordinates (radii zoomed, activations and flags kept)."""
        out = np.array(rec, dtype=np.float64)
        kind = int(rec[0])
        if kind == 6:       # a scale, not a place
            out[1] = self.zoom * rec[1]
            return out
        out[1], out[2] = self.point(rec[1], rec[2])
        if kind in (1, 3):
            out[3] = self.zoom * rec[3]
        if kind in (2, 4, 5):
            out[3], out[4] = self.point(rec[3], rec[4])
        if kind == 1:
            out[8], out[9] = self.point(rec[8], rec[9])
        return out


def world_records(objs):
    """The drawing records of `objs` (10 doubles each) up to the end record."""
    if objs is None:
        return []
    flat = np.asarray(objs, dtype=np.float64).reshape(-1)
    records = []
    for start in range(0, flat.size - RECORD_SIZE + 1, RECORD_SIZE):
        rec = flat[start:start + RECORD_SIZE]
        if rec[0] <= 0:
            break
        records.append(rec)
    return records


class Canvas:
    """An RGB image with y pointing up (row 0 of `frame` is the top line, as in image files).
    A pixel is painted when its centre lies inside the shape."""

    def __init__(self, width=WIDTH, height=HEIGHT):
        self.width, self.height = width, height
        self.frame = np.empty((height, width, 3), np.uint8)
        self._font = None
        self.view = None         # how the last scene was mapped into the frame
        self.scale_bar = None    # (millimetres, pixels) of the last scale bar
        self.clear()

    def clear(self, colour=WHITE):
        self.frame[:] = colour

    def _box(self, xmin, xmax, ymin, ymax):
        """Pixel index ranges whose centres may fall in [xmin, xmax] x [ymin, ymax], and the
        centre coordinates (y up) of those pixels; None if outside the image."""
        c0 = max(0, int(np.floor(xmin - 0.5)))
        c1 = min(self.width, int(np.ceil(xmax + 0.5)))
        y0 = max(0, int(np.floor(ymin - 0.5)))
        y1 = min(self.height, int(np.ceil(ymax + 0.5)))
        if c0 >= c1 or y0 >= y1:
            return None
        xs = np.arange(c0, c1) + 0.5
        ys = np.arange(y0, y1) + 0.5
        # image rows for y-up pixel rows y0..y1-1
        rows = slice(self.height - y1, self.height - y0)
        return rows, slice(c0, c1), xs[None, :], ys[::-1, None]

    def _paint(self, box, mask, colour):
        rows, cols = box[0], box[1]
        self.frame[rows, cols][mask] = colour

    def fill_rect(self, x1, y1, x2, y2, colour):
        xmin, xmax, ymin, ymax = min(x1, x2), max(x1, x2), min(y1, y2), max(y1, y2)
        box = self._box(xmin, xmax, ymin, ymax)
        if box:
            xs, ys = box[2], box[3]
            mask = (xs >= xmin) & (xs <= xmax) & (ys >= ymin) & (ys <= ymax)
            self._paint(box, mask, colour)

    def fill_disk(self, cx, cy, radius, colour):
        box = self._box(cx - radius, cx + radius, cy - radius, cy + radius)
        if box:
            xs, ys = box[2], box[3]
            self._paint(box, (xs - cx) ** 2 + (ys - cy) ** 2 <= radius ** 2, colour)

    def ring(self, cx, cy, radius, colour, width=LINE_WIDTH):
        half = width / 2
        box = self._box(cx - radius - half, cx + radius + half, cy - radius - half, cy + radius + half)
        if box:
            xs, ys = box[2], box[3]
            dist = np.sqrt((xs - cx) ** 2 + (ys - cy) ** 2)
            self._paint(box, np.abs(dist - radius) <= half, colour)

    def line(self, x1, y1, x2, y2, colour, width=LINE_WIDTH):
        half = width / 2
        box = self._box(min(x1, x2) - half, max(x1, x2) + half, min(y1, y2) - half, max(y1, y2) + half)
        if box:
            xs, ys = box[2], box[3]
            dx, dy = x2 - x1, y2 - y1
            length2 = dx * dx + dy * dy
            t = 0.0 if length2 == 0 else np.clip(((xs - x1) * dx + (ys - y1) * dy) / length2, 0, 1)
            dist2 = (xs - (x1 + t * dx)) ** 2 + (ys - (y1 + t * dy)) ** 2
            self._paint(box, dist2 <= half * half, colour)

    def text(self, x, y, string, colour=BLACK):
        """Text whose baseline starts at (x, y); skipped if Pillow is missing."""
        if not string or importlib.util.find_spec("PIL") is None:
            return
        from PIL import Image, ImageDraw, ImageFont
        if self._font is None:
            self._font = ImageFont.load_default()
        # draw on a strip around the baseline only: converting the whole frame is slow
        top = max(0, int(self.height - y) - 16)
        bottom = min(self.height, int(self.height - y) + 6)
        if top >= bottom:
            return
        strip = Image.fromarray(self.frame[top:bottom])
        draw = ImageDraw.Draw(strip)
        baseline = (x, self.height - y - top)
        try:
            draw.text(baseline, str(string), fill=colour, font=self._font, anchor="ls")
        except (ValueError, TypeError):  # bitmap fonts know no anchors: place the top-left
            draw.text((baseline[0], baseline[1] - 10), str(string), fill=colour, font=self._font)
        self.frame[top:bottom] = np.asarray(strip)

    # --- the scene -----------------------------------------------------------------
    def draw_objects(self, records):
        """Draws the records at their own coordinates: rays first, under the shapes."""
        for rec in records:
            if int(rec[0]) == 5:
                self.line(rec[1], rec[2], rec[3], rec[4], ray_colour(rec), width=2.0)
        for rec in records:
            kind, colour = int(rec[0]), record_colour(rec)
            if kind == 1:
                self.ring(rec[1], rec[2], rec[3], colour)
                self.line(rec[1], rec[2], rec[8], rec[9], colour)
            elif kind == 2:
                self.line(rec[1], rec[2], rec[3], rec[4], colour)
            elif kind == 3:
                self.fill_disk(rec[1], rec[2], rec[3], colour)
            elif kind == 4:
                self.fill_rect(rec[1], rec[2], rec[3], rec[4], colour)

    def draw_world(self, records):
        """Draws the records scaled to fill the world area; remembers the mapping in
        `self.view` (None when there are no shapes) and draws the scale bar."""
        bounds = shapes_bounds(records)
        self.view = View(bounds) if bounds else None
        self.scale_bar = None
        if self.view is None:
            return
        placed = [self.view.record(rec) for rec in records]
        self.draw_objects(placed)
        for rec in placed:
            if int(rec[0]) == 6 and rec[1] > 0:
                self.draw_scale_bar(rec[1], bool(rec[2]))

    def draw_scale_bar(self, pixels_per_mm, in_metres):
        """A black bar of a round length, with its length as text; kept in `self.scale_bar`
        as (millimetres, pixels)."""
        mm = round_length(SCALE_BAR_TARGET / pixels_per_mm)
        length = mm * pixels_per_mm
        x, y = SCALE_BAR_POS
        self.fill_rect(x, y, x + length, y + 3, BLACK)
        self.fill_rect(x, y, x + 1, y + 8, BLACK)
        self.fill_rect(x + length - 1, y, x + length, y + 8, BLACK)
        self.text(x + length + 8, y, scale_label(mm, in_metres))
        self.scale_bar = (mm, length)

    def draw_bars(self, values_and_colours, y, x0=BARS_X):
        count = len(values_and_colours)
        width = bar_width(count)
        gap = 1.0 if width >= 3 else 0.0
        for k, (value, colour) in enumerate(values_and_colours):
            x = x0 + k * width
            height = BAR_SCALE * float(np.clip(value, -1.0, 1.0))
            self.fill_rect(x, y, x + width - gap, y + height, colour)

    def draw_bar_rows(self, ob, hidden, ac):
        """One labelled row of bars per group given: observation, hidden, action."""
        for (label, y), values, colour in zip(BAR_ROWS, (ob, hidden, ac), (RED, GREY, BLUE), strict=True):
            if values is None:
                continue
            values = np.asarray(values, dtype=np.float64).reshape(-1)
            self.line(BARS_X, y, WIDTH - 10, y, GREY, width=1.0)   # the zero line
            self.draw_bars([(v, colour) for v in values], y)
            self.text(LABEL_X, y - 4, label)

    def draw_scene(self, objs=None, info="", ob=None, ac=None, nact=None, trial=None, step=None,
                   fitness=None):
        """Clears and draws the world, the bars and the text line; returns a copy of the
        frame (HEIGHT x WIDTH x 3 uint8). nact: the network's (hidden) activations."""
        self.clear()
        self.draw_world(world_records(objs))
        self.draw_bar_rows(ob, nact, ac)
        self.text(INFO_POS[0], INFO_POS[1], info_line(info, trial, step, fitness))
        return self.frame.copy()


def info_line(info, trial=None, step=None, fitness=None):
    """The text line: trial, step and fitness when given, then the caller's info."""
    parts = []
    if trial is not None:
        parts.append(f"trial {trial}")
    if step is not None:
        parts.append(f"step {step}")
    if fitness is not None:
        parts.append(f"fitness {fitness:.2f}")
    if info:
        parts.append(str(info))
    return "   ".join(parts)


# --- outputs ---------------------------------------------------------------------------

def save_png(frame, path):
    """Writes one frame (H x W x 3 uint8) as a PNG."""
    import imageio.v3 as iio
    iio.imwrite(path, np.asarray(frame, dtype=np.uint8), extension=".png")


class FrameRecorder:
    """Collects frames and writes an animated GIF (Pillow) or an MP4 (imageio-ffmpeg).
    `every` keeps one frame in `every`; the clip plays at `fps`."""

    def __init__(self, path, fps=25, every=1):
        self.path, self.fps, self.every = path, fps, max(1, int(every))
        self.kind = os.path.splitext(path)[1].lower()
        self.count = 0
        self._gif_frames = []
        self._writer = None
        if self.kind == ".mp4":
            if importlib.util.find_spec("imageio_ffmpeg") is None:
                raise RuntimeError("writing MP4 needs the imageio-ffmpeg package "
                                   "(pip install imageio-ffmpeg); or record to a .gif")
            import imageio.v2 as iio2
            self._writer = iio2.get_writer(path, fps=fps, codec="libx264", macro_block_size=2)
        elif self.kind != ".gif":
            raise ValueError(f"FrameRecorder: unsupported file type {self.kind!r}; use .gif or .mp4")

    def append(self, frame):
        self.count += 1
        if (self.count - 1) % self.every:
            return
        if self._writer is not None:
            self._writer.append_data(np.asarray(frame, dtype=np.uint8))
        else:
            from PIL import Image
            # palette images take a third of the memory of RGB ones; scenes have few colours
            self._gif_frames.append(Image.fromarray(np.asarray(frame, dtype=np.uint8))
                                    .convert("P", palette=Image.ADAPTIVE, colors=64))

    def close(self):
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        elif self._gif_frames:
            first, rest = self._gif_frames[0], self._gif_frames[1:]
            first.save(self.path, save_all=True, append_images=rest, loop=0,
                       duration=int(round(1000 / self.fps)))
            self._gif_frames = []


class Window:
    """A pyglet window showing canvas frames (opened on creation; needs a display)."""

    def __init__(self, width=WIDTH, height=HEIGHT, caption="evorobotpy"):
        import pyglet
        self._pyglet = pyglet
        self.window = pyglet.window.Window(width, height, caption=caption)
        self.closed = False

        @self.window.event
        def on_close():
            self.closed = True

    def _draw(self, frame):
        pyglet = self._pyglet
        height, width = frame.shape[:2]
        self.window.switch_to()
        self.window.dispatch_events()
        self.window.clear()
        # negative pitch: our rows run from the top down
        image = pyglet.image.ImageData(width, height, "RGB", np.ascontiguousarray(frame).tobytes(),
                                       pitch=-width * 3)
        image.blit(0, 0)

    def show(self, frame):
        if self.closed:
            return
        self._draw(frame)
        self.window.flip()

    def read_pixels(self, frame):
        """Draws `frame` and reads the window's back buffer (H x W x 3, top row first)."""
        pyglet = self._pyglet
        self._draw(frame)
        buffer = pyglet.image.get_buffer_manager().get_color_buffer().get_image_data()
        data = np.frombuffer(buffer.get_data("RGB", buffer.width * 3), np.uint8)
        return data.reshape(buffer.height, buffer.width, 3)[::-1]

    def close(self):
        if not self.closed:
            self.window.close()
            self.closed = True


class Renderer:
    """Draws each update on a canvas, then shows it in a window and/or records it.
    window: True, False, or None = open one (lazily) when a display exists."""

    def __init__(self, window=None, recorder=None):
        self.want_window = display_available() if window is None else bool(window)
        self.window = None
        self.recorder = recorder
        self.canvas = Canvas()
        self.last_frame = None

    def update(self, objs, info, ob, ac, nact, trial=None, step=None, fitness=None):
        self.last_frame = self.canvas.draw_scene(objs, info, ob, ac, nact, trial, step, fitness)
        if self.want_window:
            if self.window is None:
                self.window = Window()
            self.window.show(self.last_frame)
        if self.recorder is not None:
            self.recorder.append(self.last_frame)
        return self.last_frame

    def close(self):
        if self.recorder is not None:
            self.recorder.close()
            self.recorder = None
        if self.window is not None:
            self.window.close()
            self.window = None


_renderer = None


def configure(window=None, record=None, fps=25, every=1):
    """Sets up the module-level renderer used by `update` (replacing any previous one).
    record: path of a .gif or .mp4 to write the frames to, or None."""
    global _renderer
    if _renderer is not None:
        _renderer.close()
    recorder = FrameRecorder(record, fps=fps, every=every) if record else None
    _renderer = Renderer(window=window, recorder=recorder)
    return _renderer


def update(objs, info, ob, ac, nact, trial=None, step=None, fitness=None):
    """Draws one frame (the reference entry point used in test mode)."""
    if _renderer is None:
        configure()
    return _renderer.update(objs, info, ob, ac, nact, trial, step, fitness)


def last_frame():
    return None if _renderer is None else _renderer.last_frame


def close():
    """Finishes a recording and closes the window."""
    global _renderer
    if _renderer is not None:
        _renderer.close()
        _renderer = None
