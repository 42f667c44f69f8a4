"""Draws the world of an Er task: the objects it writes with render(), then bars for the
observations, actions and neuron activations, and an info line.

One drawing code for every output: `Canvas.draw_scene` rasterises the scene into an RGB
NumPy array (pure NumPy, no display needed). A pyglet window, opened lazily when a display
exists, only shows those frames; `FrameRecorder` writes them to a GIF or MP4 and
`save_png` writes a single one.

Display records (float64, 10 per object, list ends at the first record with type <= 0),
coordinates in pixels with y up, colours RGB in [0, 1]:
  1 robot     x, y, radius, -, r, g, b, heading-end x, heading-end y  (ring + heading line)
  2 line      x1, y1, x2, y2, r, g, b
  3 disk      x, y, radius, -, r, g, b
  4 rectangle x1, y1, x2, y2 (opposite corners), r, g, b

Usage: `update(objs, info, ob, ac, nact)` after each step (the window opens on the first
call when a display exists). Headless, record instead: `configure(window=False,
record="episode.gif")` before the episode, `close()` after it to write the file;
`save_png(last_frame(), "frame.png")` keeps one frame.
"""
import importlib.util
import os

import numpy as np

from evorobotpy import display

WIDTH, HEIGHT = 610, 510
RECORD_SIZE = 10
BAR_SCALE = 20.0            # px per unit of value
BARS_Y = 450.0              # observations and actions
ACTIVATIONS_Y = 425.0       # neuron activations (350 when there is no world)
ACTIVATIONS_Y_NO_WORLD = 350.0
INFO_POS = (0.0, 490.0)
LINE_WIDTH = 1.5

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
    return float(np.clip(400.0 / count, 1.0, 20.0)) if count else 0.0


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

    def draw_bars(self, values_and_colours, y):
        count = len(values_and_colours)
        width = bar_width(count)
        gap = 1.0 if width >= 3 else 0.0
        for k, (value, colour) in enumerate(values_and_colours):
            x = k * width
            self.fill_rect(x, y, x + width - gap, y + BAR_SCALE * float(value), colour)

    def draw_scene(self, objs=None, info="", ob=None, ac=None, nact=None):
        """Clears and draws the world, the bars and the info line; returns a copy of the frame
        (HEIGHT x WIDTH x 3 uint8)."""
        self.clear()
        records = world_records(objs)
        self.draw_objects(records)
        ob = [] if ob is None else np.asarray(ob, dtype=np.float64).reshape(-1)
        ac = [] if ac is None else np.asarray(ac, dtype=np.float64).reshape(-1)
        self.draw_bars([(v, RED) for v in ob] + [(v, BLUE) for v in ac], BARS_Y)
        if nact is not None:
            acts = np.asarray(nact, dtype=np.float64).reshape(-1)
            self.draw_bars([(v, GREY) for v in acts],
                           ACTIVATIONS_Y if records else ACTIVATIONS_Y_NO_WORLD)
        self.text(INFO_POS[0], INFO_POS[1], info)
        return self.frame.copy()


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

    def update(self, objs, info, ob, ac, nact):
        self.last_frame = self.canvas.draw_scene(objs, info, ob, ac, nact)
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


def update(objs, info, ob, ac, nact):
    """Draws one frame (the reference entry point used in test mode)."""
    if _renderer is None:
        configure()
    return _renderer.update(objs, info, ob, ac, nact)


def last_frame():
    return None if _renderer is None else _renderer.last_frame


def close():
    """Finishes a recording and closes the window."""
    global _renderer
    if _renderer is not None:
        _renderer.close()
        _renderer = None
