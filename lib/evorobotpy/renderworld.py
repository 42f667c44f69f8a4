"""Draws the world of an Er task so that it explains itself: the arena scaled to fill the
frame below the bars, each infrared sensor's ray drawn to where it meets a wall, the
cylinder or the other robot and shaded by its activation, the objects and robots named
(robot, cylinder and its reward zone; predator and prey), rows of bars for the
observation, hidden and action values (a zero line, a +-1 scale, a label per row and one
group per robot), a scale bar in millimetres (metres for ErDpole), and the trial, step and
fitness.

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
  5 ray       sensor x, y, end of the sensor's range x, y, r, g, b, activation in [0, 1]
  6 scale     pixels per mm, 1 to label in metres (0: millimetres)
Shapes (1-4) are mapped into the world area of the frame as one block, keeping their
proportions; `Canvas.draw_objects` draws records at their own coordinates. A ray is drawn
from the sensor to the first line, disk or other robot it meets within its range, found
from the records themselves. The records do not say what an object is: a `Legend` (one
per task, in LEGENDS, chosen by the `world` argument) names them.

Usage: `update(objs, info, ob, ac, nact, trial=, step=, fitness=)` after each step (the
window opens on the first call when a display exists). Headless, record instead:
`configure(window=False, record="episode.gif", world="ErDiscrim")` before the episode,
`close()` after it to write the file; `save_png(last_frame(), "frame.png")` keeps one frame.
"""
from __future__ import annotations

import importlib.util
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from evorobotpy import display

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

Colour = tuple[int, int, int]                  # RGB, 0-255
Box = tuple[float, float, float, float]        # xmin, ymin, xmax, ymax
Record = np.ndarray                            # a drawing record of the Er tasks (10 doubles)

WIDTH, HEIGHT = 610, 510
RECORD_SIZE = 10
BAR_SCALE = 15.0            # px per unit of value; bars are clipped to +-1 to keep rows apart
BARS_X = 100.0              # the bars start right of their labels and scale
BARS_RIGHT = WIDTH - 10.0
BARS_WIDTH = BARS_RIGHT - BARS_X
GROUP_GAP = 16.0            # px between the bar groups of different robots
LABEL_X = 4.0
TITLE_BASELINE = 494.0      # the text line: trial, step, fitness
ROWS_TOP = 484.0            # the top of the first row of bars
ROW_GAP = 12.0              # px between rows (and between the last row and the world)
GROUP_LABEL_HEIGHT = 12.0   # room above a row for its groups' names
WORLD_BOTTOM = 28.0         # the world area ends above the scale bar
MARGIN = 10.0               # left and right of the world area
SCALE_BAR_POS = (10.0, 10.0)                    # left end, y of the scale bar
SCALE_BAR_TARGET = 120.0    # px: the bar takes the round length closest below this
FONT_SIZE = 11
WORD_GAP = 4.0              # px per space between words (the default font's space is 2 px)
LINE_WIDTH = 1.5
RAY_IDLE = (225, 225, 225)  # a ray's colour at activation 0; its record colour at 1
RAY_EPSILON = 1e-9          # a ray leaving its own robot's body does not meet it again

WHITE = (255, 255, 255)
RED = (255, 0, 0)
BLUE = (0, 0, 255)
GREY = (128, 128, 128)
DARK_GREY = (80, 80, 80)
BLACK = (0, 0, 0)
ZONE_FILL = (224, 243, 224)
ZONE_EDGE = (90, 170, 90)


@dataclass(frozen=True)
class Legend:
    """What the records of one task's world are. robots: the names of the robot records, in
    order (also the bar groups: one per robot); disks: the names of the disk records, in
    order (None: unnamed); zone: (disk index, radius in mm, name) of a disk around which
    the task rewards the robot's centre, drawn under everything."""
    robots: tuple = ()
    disks: tuple = ()
    zone: tuple = None


LEGENDS = {
    # ErDiscrim rewards a step that ends with the robot's centre within 100 mm of the
    # cylinder's centre (lib/robot-env/erdiscrim.h, kNearDistance)
    "ErDiscrim": Legend(robots=("robot",), disks=("cylinder",), zone=(0, 100.0, "reward zone")),
    "ErPredprey": Legend(robots=("predator", "prey")),
    "ErDpole": Legend(),
}


def legend_of(world: str | Legend | None) -> Legend:
    """The Legend of a task name (an es.py environment name or a Gymnasium id such as
    ErDiscrim-v0), or an empty one."""
    if isinstance(world, Legend):
        return world
    name = (world or "").split("-v")[0]
    return LEGENDS.get(name, Legend())


def display_available() -> bool:
    """True when a window can be opened."""
    return display.available()


def record_colour(rec: Record) -> Colour:
    return tuple(int(round(255 * min(1.0, max(0.0, float(c))))) for c in rec[5:8])


def bar_width(count: int, groups: int = 1) -> float:
    """The width of each of `count` bars split in `groups` groups across the bar area."""
    room = BARS_WIDTH - (groups - 1) * GROUP_GAP
    return float(np.clip(room / count, 1.0, 20.0)) if count else 0.0


def ray_colour(rec: Record) -> Colour:
    """A ray's colour: from RAY_IDLE (nothing sensed) to the record's colour (activation 1)."""
    activation = min(1.0, max(0.0, float(rec[8])))
    full = record_colour(rec)
    return tuple(int(round(i + activation * (f - i))) for i, f in zip(RAY_IDLE, full, strict=True))


def round_length(limit: float) -> float:
    """The largest 1, 2 or 5 times a power of ten not above `limit` (> 0)."""
    power = 10.0 ** np.floor(np.log10(limit))
    return max(m * power for m in (1.0, 2.0, 5.0) if m * power <= limit)


def scale_label(mm: float, in_metres: bool) -> str:
    return f"{mm / 1000:g} m" if in_metres else f"{mm:g} mm"


def shapes_bounds(records: Sequence[Record]) -> Box | None:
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


# --- where a ray meets the world -------------------------------------------------------

def _segment_hit(sx, sy, dx, dy, x1, y1, x2, y2):
    """The fraction t of the ray (s + t d) at which it crosses the segment, or None."""
    ex, ey = x2 - x1, y2 - y1
    denom = dx * ey - dy * ex
    if denom == 0.0:        # parallel
        return None
    t = ((x1 - sx) * ey - (y1 - sy) * ex) / denom
    u = ((x1 - sx) * dy - (y1 - sy) * dx) / denom
    return t if 0.0 <= u <= 1.0 else None


def _circle_hit(sx, sy, dx, dy, cx, cy, radius):
    """The first fraction t > 0 at which the ray enters the circle, or None."""
    fx, fy = sx - cx, sy - cy
    a = dx * dx + dy * dy
    b = 2.0 * (fx * dx + fy * dy)
    c = fx * fx + fy * fy - radius * radius
    disc = b * b - 4.0 * a * c
    if a == 0.0 or disc < 0.0:
        return None
    root = np.sqrt(disc)
    for t in ((-b - root) / (2.0 * a), (-b + root) / (2.0 * a)):
        if t > RAY_EPSILON:
            return t
    return None


def ray_end(ray: Record, records: Sequence[Record]) -> tuple[float, float, bool]:
    """(x, y, met) where the ray record meets the first line, disk or robot (other than the
    one it leaves) of `records` within its range; else the end of the range, met False."""
    sx, sy, ex, ey = (float(v) for v in ray[1:5])
    dx, dy = ex - sx, ey - sy
    nearest = 1.0
    for rec in records:
        kind, t = int(rec[0]), None
        if kind == 2:
            t = _segment_hit(sx, sy, dx, dy, *rec[1:5])
        elif kind in (1, 3):
            t = _circle_hit(sx, sy, dx, dy, rec[1], rec[2], rec[3])
        elif kind == 4:
            corners = ((rec[1], rec[2]), (rec[3], rec[2]), (rec[3], rec[4]), (rec[1], rec[4]))
            sides = zip(corners, corners[1:] + corners[:1], strict=True)
            hits = [_segment_hit(sx, sy, dx, dy, *a, *b) for a, b in sides]
            hits = [h for h in hits if h is not None and h > RAY_EPSILON]
            t = min(hits) if hits else None
        if t is not None and RAY_EPSILON < t < nearest:
            nearest = t
    return sx + nearest * dx, sy + nearest * dy, nearest < 1.0


def _boxes_meet(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _box_meets_circle(box, cx, cy, radius):
    nearest_x, nearest_y = min(max(cx, box[0]), box[2]), min(max(cy, box[1]), box[3])
    return (nearest_x - cx) ** 2 + (nearest_y - cy) ** 2 < radius ** 2


def _box_meets_segment(box, x1, y1, x2, y2):
    """Whether the segment crosses the box (Liang-Barsky clipping)."""
    t0, t1, dx, dy = 0.0, 1.0, x2 - x1, y2 - y1
    for p, q in ((-dx, x1 - box[0]), (dx, box[2] - x1), (-dy, y1 - box[1]), (dy, box[3] - y1)):
        if p == 0:
            if q < 0:
                return False
        elif p < 0:
            t0 = max(t0, q / p)
        else:
            t1 = min(t1, q / p)
    return t0 <= t1


class View:
    """Maps record coordinates into the world area: one zoom for x and y, centred."""

    def __init__(self, bounds: Box, box: Box) -> None:
        xmin, ymin, xmax, ymax = bounds
        width, height = max(xmax - xmin, 1e-9), max(ymax - ymin, 1e-9)
        self.zoom = min((box[2] - box[0]) / width, (box[3] - box[1]) / height)
        self.dx = (box[0] + box[2]) / 2 - self.zoom * (xmin + xmax) / 2
        self.dy = (box[1] + box[3]) / 2 - self.zoom * (ymin + ymax) / 2

    def point(self, x: float, y: float) -> tuple[float, float]:
        return self.zoom * x + self.dx, self.zoom * y + self.dy

    def record(self, rec: Record) -> Record:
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


def world_records(objs: ArrayLike | None) -> list[Record]:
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


# --- the layout of the bars ------------------------------------------------------------

@dataclass
class BarRow:
    """One row of bars: its label, colour, zero line (y) and groups, each (name, values,
    x of its first bar, x after its last bar)."""
    label: str
    colour: tuple
    zero: float
    groups: list


def bar_rows(ob: ArrayLike | None, hidden: ArrayLike | None, ac: ArrayLike | None,
             names: Sequence[str]) -> list[BarRow]:
    """The rows of the groups given (observation, hidden, action), top down, each split
    into one group per robot when `names` has several and the values divide evenly."""
    given = [(label, values, colour) for label, values, colour in
             (("observation", ob, RED), ("hidden", hidden, GREY), ("action", ac, BLUE)) if values is not None]
    given = [(label, np.asarray(values, dtype=np.float64).reshape(-1), colour) for label, values, colour in given]
    named = len(names) > 1 and all(values.size % len(names) == 0 for _, values, _ in given)
    rows, top = [], ROWS_TOP
    for label, values, colour in given:
        parts = np.split(values, len(names)) if named else [values]
        labels = names if named else [None]
        if named:
            top -= GROUP_LABEL_HEIGHT
        zero = top - BAR_SCALE
        width = bar_width(values.size, len(parts))
        groups, x = [], BARS_X
        for name, part in zip(labels, parts, strict=True):
            groups.append((name, part, x, x + width * part.size))
            x += width * part.size + GROUP_GAP
        rows.append(BarRow(label, colour, zero, groups))
        top = zero - BAR_SCALE - ROW_GAP
    return rows


def world_box(rows: Sequence[BarRow]) -> Box:
    """xmin, ymin, xmax, ymax of the world area: below the last row of bars, above the
    scale bar."""
    top = (rows[-1].zero - BAR_SCALE - ROW_GAP) if rows else ROWS_TOP
    return (MARGIN, WORLD_BOTTOM, WIDTH - MARGIN, top)


class Canvas:
    """An RGB image with y pointing up (row 0 of `frame` is the top line, as in image files).
    A pixel is painted when its centre lies inside the shape."""

    def __init__(self, width: int = WIDTH, height: int = HEIGHT) -> None:
        self.width, self.height = width, height
        self.frame = np.empty((height, width, 3), np.uint8)
        self._font = None
        self.view = None         # how the last scene was mapped into the frame
        self.box = None          # the world area of the last scene
        self.rows = []           # the bar rows of the last scene
        self.scale_bar = None    # (millimetres, pixels) of the last scale bar
        self.rays = []           # (x, y, met) of each ray's drawn end, in frame coordinates
        self.labels = []         # (name, (x0, y0, x1, y1)) of each name written in the world
        self.zone = None         # (x, y, radius) of the reward zone drawn, in frame coordinates
        self.clear()

    def clear(self, colour: Colour = WHITE) -> None:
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

    def fill_rect(self, x1: float, y1: float, x2: float, y2: float, colour: Colour) -> None:
        xmin, xmax, ymin, ymax = min(x1, x2), max(x1, x2), min(y1, y2), max(y1, y2)
        box = self._box(xmin, xmax, ymin, ymax)
        if box:
            xs, ys = box[2], box[3]
            mask = (xs >= xmin) & (xs <= xmax) & (ys >= ymin) & (ys <= ymax)
            self._paint(box, mask, colour)

    def fill_disk(self, cx: float, cy: float, radius: float, colour: Colour) -> None:
        box = self._box(cx - radius, cx + radius, cy - radius, cy + radius)
        if box:
            xs, ys = box[2], box[3]
            self._paint(box, (xs - cx) ** 2 + (ys - cy) ** 2 <= radius ** 2, colour)

    def ring(self, cx: float, cy: float, radius: float, colour: Colour, width: float = LINE_WIDTH) -> None:
        half = width / 2
        box = self._box(cx - radius - half, cx + radius + half, cy - radius - half, cy + radius + half)
        if box:
            xs, ys = box[2], box[3]
            dist = np.sqrt((xs - cx) ** 2 + (ys - cy) ** 2)
            self._paint(box, np.abs(dist - radius) <= half, colour)

    def line(self, x1: float, y1: float, x2: float, y2: float, colour: Colour, width: float = LINE_WIDTH) -> None:
        half = width / 2
        box = self._box(min(x1, x2) - half, max(x1, x2) + half, min(y1, y2) - half, max(y1, y2) + half)
        if box:
            xs, ys = box[2], box[3]
            dx, dy = x2 - x1, y2 - y1
            length2 = dx * dx + dy * dy
            t = 0.0 if length2 == 0 else np.clip(((xs - x1) * dx + (ys - y1) * dy) / length2, 0, 1)
            dist2 = (xs - (x1 + t * dx)) ** 2 + (ys - (y1 + t * dy)) ** 2
            self._paint(box, dist2 <= half * half, colour)

    # --- text ------------------------------------------------------------------------
    def font(self) -> Any:
        """The font of every text, or None without Pillow."""
        if self._font is None and importlib.util.find_spec("PIL") is not None:
            from PIL import ImageFont
            try:
                self._font = ImageFont.load_default(size=FONT_SIZE)
            except TypeError:                  # Pillow < 10.1: the bitmap font, one size
                self._font = ImageFont.load_default()
        return self._font

    def text_width(self, string: str) -> float:
        """The width in px that `text` gives `string` (0 without Pillow)."""
        font = self.font()
        if font is None or not string:
            return 0.0
        words = str(string).split(" ")
        return sum(font.getlength(w) for w in words) + WORD_GAP * (len(words) - 1)

    def text(self, x: float, y: float, string: str, colour: Colour = BLACK, halo: bool = False) -> None:
        """Text whose baseline starts at (x, y), each space WORD_GAP wide; with `halo`, a white
        outline keeps it readable over lines. Skipped if Pillow is missing."""
        font = self.font()
        if not string or font is None:
            return
        from PIL import Image, ImageDraw
        # draw on a strip around the baseline only: converting the whole frame is slow
        top = max(0, int(self.height - y) - 16)
        bottom = min(self.height, int(self.height - y) + 6)
        if top >= bottom:
            return
        strip = Image.fromarray(self.frame[top:bottom])
        draw = ImageDraw.Draw(strip)
        stroke = {"stroke_width": 2, "stroke_fill": WHITE} if halo else {}
        cursor = x
        for word in str(string).split(" "):
            if word:
                baseline = (cursor, self.height - y - top)
                try:
                    draw.text(baseline, word, fill=colour, font=font, anchor="ls", **stroke)
                except (ValueError, TypeError):  # bitmap fonts know no anchors: place the top-left
                    draw.text((baseline[0], baseline[1] - 10), word, fill=colour, font=font)
                cursor += font.getlength(word)
            cursor += WORD_GAP
        self.frame[top:bottom] = np.asarray(strip)

    def place_labels(self, objects: Sequence[tuple[float, float, float, str]],
                     lines: Sequence[tuple[float, float, float, float]] = ()) -> None:
        """Writes each (x, y, radius, name) beside its round object: on the first side (right,
        left, above, below) where it stays in the frame, off the `lines` (x1, y1, x2, y2: the
        walls) and clear of the other objects and of the labels already placed."""
        taken = []              # boxes (x0, y0, x1, y1) of labels placed so far
        self.labels = []
        for i, (x, y, radius, name) in enumerate(objects):
            width, height = self.text_width(name), 9.0
            sides = ((x + radius + 4, y - 4), (x - radius - 4 - width, y - 4),
                     (x - width / 2, y + radius + 4), (x - width / 2, y - radius - 4 - height))
            chosen = sides[0]
            for left, base in sides:
                box = (left, base - 2, left + width, base + height)
                inside = box[0] >= 2 and box[2] <= self.width - 2 and box[1] >= 0 and box[3] <= self.height
                clear = not any(_boxes_meet(box, other) for other in taken) and not any(
                    _box_meets_circle(box, ox, oy, oradius)
                    for j, (ox, oy, oradius, _) in enumerate(objects) if j != i) and not any(
                    _box_meets_segment(box, *line) for line in lines)
                if inside and clear:
                    chosen = (left, base)
                    break
            taken.append((chosen[0], chosen[1] - 2, chosen[0] + width, chosen[1] + height))
            self.labels.append((name, taken[-1]))
            self.text(chosen[0], chosen[1], name, DARK_GREY, halo=True)

    # --- the scene -----------------------------------------------------------------
    def draw_objects(self, records: Sequence[Record]) -> None:
        """Draws the records at their own coordinates: rays first, under the shapes, each to
        where it meets a shape (ends kept in `self.rays`)."""
        self.rays = []
        for rec in records:
            if int(rec[0]) == 5:
                x, y, met = ray_end(rec, records)
                self.rays.append((x, y, met))
                self.line(rec[1], rec[2], x, y, ray_colour(rec), width=2.0)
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

    def draw_world(self, records: Sequence[Record], box: Box | None = None, legend: Legend = Legend()) -> None:
        """Draws the records scaled to fill the world area `box`, with the legend's reward
        zone under them and its names beside them; remembers the mapping in `self.view`
        (None when there are no shapes) and draws the scale bar."""
        self.box = box or world_box([])
        self.labels, self.rays = [], []
        bounds = shapes_bounds(records)
        self.view = View(bounds, self.box) if bounds else None
        self.scale_bar = None
        if self.view is None:
            return
        placed = [self.view.record(rec) for rec in records]
        scales = [rec for rec in placed if int(rec[0]) == 6 and rec[1] > 0]
        robots = [rec for rec in placed if int(rec[0]) == 1]
        disks = [rec for rec in placed if int(rec[0]) == 3]
        zone = self.zone = None
        if legend.zone and scales and legend.zone[0] < len(disks):
            index, mm, name = legend.zone
            zone = (disks[index][1], disks[index][2], mm * scales[0][1], name)
            self.zone = zone[:3]
            self.fill_disk(zone[0], zone[1], zone[2], ZONE_FILL)
            self.ring(zone[0], zone[1], zone[2], ZONE_EDGE, width=1.0)
        self.draw_objects(placed)
        named = [*zip(robots, legend.robots, strict=False), *zip(disks, legend.disks, strict=False)]
        self.place_labels([(rec[1], rec[2], rec[3], name) for rec, name in named if name],
                          [rec[1:5] for rec in placed if int(rec[0]) == 2])
        if zone:
            x, y, radius, name = zone
            left, base = x - self.text_width(name) / 2, y + radius + 3
            self.text(left, base, name, ZONE_EDGE, halo=True)
            self.labels.append((name, (left, base - 2, left + self.text_width(name), base + 9)))
        if scales:
            self.draw_scale_bar(scales[0][1], bool(scales[0][2]))

    def draw_scale_bar(self, pixels_per_mm: float, in_metres: bool) -> None:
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

    def draw_bar_row(self, row: BarRow) -> None:
        """One row: its label, a +-1 scale left of the bars, and per group a zero line, the
        bars (clipped to +-1) and the group's name above them."""
        zero = row.zero
        self.text(LABEL_X, zero - 4, row.label)
        axis = BARS_X - 6
        self.line(axis, zero - BAR_SCALE, axis, zero + BAR_SCALE, DARK_GREY, width=1.0)
        for value, text in ((1, "1"), (0, "0"), (-1, "-1")):
            y = zero + value * BAR_SCALE
            self.line(axis - 3, y, axis, y, DARK_GREY, width=1.0)
            if value:
                self.text(axis - 5 - self.text_width(text), y - 4, text, DARK_GREY)
        for name, values, x0, x1 in row.groups:
            self.line(x0, zero, x1, zero, GREY, width=1.0)      # the zero line
            width = (x1 - x0) / values.size if values.size else 0.0
            gap = 1.0 if width >= 3 else 0.0
            for k, value in enumerate(values):
                x = x0 + k * width
                height = BAR_SCALE * float(np.clip(value, -1.0, 1.0))
                self.fill_rect(x, zero, x + width - gap, zero + height, row.colour)
            if name:
                self.text(x0, zero + BAR_SCALE + 3, name, DARK_GREY)

    def draw_scene(self, objs: ArrayLike | None = None, info: str = "", ob: ArrayLike | None = None,
                   ac: ArrayLike | None = None, nact: ArrayLike | None = None, trial: int | None = None,
                   step: int | None = None, fitness: float | None = None,
                   world: str | Legend | None = None) -> np.ndarray:
        """Clears and draws the world, the bars and the text line; returns a copy of the
        frame (HEIGHT x WIDTH x 3 uint8). nact: the network's (hidden) activations; world:
        the task's name (its Legend names the robots and objects and splits the bars per
        robot)."""
        legend = legend_of(world)
        self.clear()
        self.rows = bar_rows(ob, nact, ac, legend.robots)
        self.draw_world(world_records(objs), world_box(self.rows), legend)
        for row in self.rows:
            self.draw_bar_row(row)
        self.text(LABEL_X, TITLE_BASELINE, info_line(info, trial, step, fitness))
        return self.frame.copy()


def info_line(info: str, trial: int | None = None, step: int | None = None, fitness: float | None = None) -> str:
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

def save_png(frame: np.ndarray, path: str) -> None:
    """Writes one frame (H x W x 3 uint8) as a PNG."""
    import imageio.v3 as iio
    iio.imwrite(path, np.asarray(frame, dtype=np.uint8), extension=".png")


class FrameRecorder:
    """Collects frames and writes an animated GIF (Pillow) or an MP4 (imageio-ffmpeg).
    `every` keeps one frame in `every`; the clip plays at `fps`."""

    def __init__(self, path: str, fps: int = 25, every: int = 1) -> None:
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

    def append(self, frame: np.ndarray) -> None:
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

    def close(self) -> None:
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

    def __init__(self, width: int = WIDTH, height: int = HEIGHT, caption: str = "evorobotpy") -> None:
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

    def show(self, frame: np.ndarray) -> None:
        if self.closed:
            return
        self._draw(frame)
        self.window.flip()

    def read_pixels(self, frame: np.ndarray) -> np.ndarray:
        """Draws `frame` and reads the window's back buffer (H x W x 3, top row first)."""
        pyglet = self._pyglet
        self._draw(frame)
        buffer = pyglet.image.get_buffer_manager().get_color_buffer().get_image_data()
        data = np.frombuffer(buffer.get_data("RGB", buffer.width * 3), np.uint8)
        return data.reshape(buffer.height, buffer.width, 3)[::-1]

    def close(self) -> None:
        if not self.closed:
            self.window.close()
            self.closed = True


class Renderer:
    """Draws each update on a canvas, then shows it in a window and/or records it.
    window: True, False, or None = open one (lazily) when a display exists; world: the
    task's name, for its Legend."""

    def __init__(self, window: bool | None = None, recorder: Any = None, world: str | Legend | None = None) -> None:
        self.want_window = display_available() if window is None else bool(window)
        self.window = None
        self.recorder = recorder
        self.world = world
        self.canvas = Canvas()
        self.last_frame = None

    def update(self, objs: ArrayLike | None, info: str, ob: ArrayLike | None, ac: ArrayLike | None,
               nact: ArrayLike | None, trial: int | None = None, step: int | None = None,
               fitness: float | None = None) -> np.ndarray:
        self.last_frame = self.canvas.draw_scene(objs, info, ob, ac, nact, trial, step, fitness,
                                                 world=self.world)
        if self.want_window:
            if self.window is None:
                self.window = Window()
            self.window.show(self.last_frame)
        if self.recorder is not None:
            self.recorder.append(self.last_frame)
        return self.last_frame

    def close(self) -> None:
        if self.recorder is not None:
            self.recorder.close()
            self.recorder = None
        if self.window is not None:
            self.window.close()
            self.window = None


_renderer = None


def configure(window: bool | None = None, record: str | None = None, fps: int = 25, every: int = 1,
              world: str | Legend | None = None) -> Renderer:
    """Sets up the module-level renderer used by `update` (replacing any previous one).
    record: path of a .gif or .mp4 to write the frames to, or None; world: the task's name."""
    global _renderer
    if _renderer is not None:
        _renderer.close()
    recorder = FrameRecorder(record, fps=fps, every=every) if record else None
    _renderer = Renderer(window=window, recorder=recorder, world=world)
    return _renderer


def update(objs: ArrayLike | None, info: str, ob: ArrayLike | None, ac: ArrayLike | None,
           nact: ArrayLike | None, trial: int | None = None, step: int | None = None,
           fitness: float | None = None) -> np.ndarray:
    """Draws one frame (the reference entry point used in test mode)."""
    if _renderer is None:
        configure()
    return _renderer.update(objs, info, ob, ac, nact, trial, step, fitness)


def last_frame() -> np.ndarray | None:
    return None if _renderer is None else _renderer.last_frame


def close() -> None:
    """Finishes a recording and closes the window."""
    global _renderer
    if _renderer is not None:
        _renderer.close()
        _renderer = None
