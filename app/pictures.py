"""Inline SVG pictures of an assessment, drawn from the model's own numbers.

The rear view, the plan view and the drop sketch are schematics drawn by hand here; the
curves are data charts from the ``charts`` package. Every coordinate comes from the
verdict that ``rollover_core.assessment.assess`` returned and the service stored: the
geometry of ``verdict.pictures`` (model frame: origin at pivot A, x to the right, y
forward, z up from the pivot height), its angles, its curves and scans. Nothing here
computes physics or calls it; it only scales, rotates for display, and labels. Text is escaped, so trailer names and the like cannot
inject markup. No external assets: each picture is one self-contained <svg> string.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from html import escape
from typing import Iterable, Sequence

from app import words
from charts import style
from rollover_core.assessment import Bound, Verdict, WorseSide, conditions_of
from rollover_core.assessment.words import conditions_words, uncertainty_words

# The charts' palette, so that schematics and charts read alike. Colours are paired with
# words and line styles everywhere, so nothing depends on colour.
INK = style.INK
AXIS = style.ALARM
MUTED = style.MUTED
GHOST = "#b8c2cc"
DECK = "#52606d"
DECK_FILL = "#cbd2d9"
CARGO_FILL = "#f7c948"
CARGO_EDGE = "#8d6e00"
WHEEL = "#323f4b"
FONT = "font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\""


def _fmt(value: float) -> str:
    """SVG coordinate text: short, and never 'nan' or exponent notation."""
    if not math.isfinite(value):
        raise ValueError("a picture coordinate is not finite")
    text = f"{value:.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _drawn_side(result) -> str:
    """The side whose bump a picture shows: the worse one, the right (the thesis' case) when
    both sides are alike."""
    return "right" if result.worse_side == WorseSide.EITHER else str(result.worse_side)


def _worse_words(result) -> str:
    if result.worse_side == "either":
        return "both sides are alike"
    return f"the {result.worse_side} side is the worse one"


def _points(points: Iterable[tuple[float, float]]) -> str:
    return " ".join(f"{_fmt(x)},{_fmt(y)}" for x, y in points)


class _Svg:
    """Collects SVG elements; attribute values and text are escaped on the way in."""

    def __init__(self, width: float, height: float, title: str, description: str,
                 css_class: str = "picture"):
        self.css_class = css_class
        self.width = width
        self.height = height
        self.title = title
        self.description = description
        self.parts: list[str] = []
        # What is drawn so far, so that labels placed last keep clear of it.
        self.segments: list[tuple[tuple[float, float], tuple[float, float]]] = []
        self.boxes: list[tuple[float, float, float, float]] = []
        self._pending: list[tuple[list, str, dict]] = []

    def add(self, tag: str, text: str | None = None, **attributes) -> None:
        rendered = " ".join(
            f'{name.rstrip("_").replace("_", "-")}="{escape(str(value), quote=True)}"'
            for name, value in attributes.items()
            if value is not None
        )
        if text is None:
            self.parts.append(f"<{tag} {rendered}/>")
        else:
            self.parts.append(f"<{tag} {rendered}>{escape(text)}</{tag}>")

    def raw(self, markup: str) -> None:
        """Markup built by this module from numbers and fixed words only."""
        self.parts.append(markup)

    def line(self, p, q, stroke=INK, width=1.5, dash=None, **extra) -> None:
        # ``class_`` and other extras pass through add(), which escapes them.
        self.segments.append((p, q))
        self.add(
            "line",
            x1=_fmt(p[0]), y1=_fmt(p[1]), x2=_fmt(q[0]), y2=_fmt(q[1]),
            stroke=stroke, stroke_width=width, stroke_dasharray=dash, **extra,
        )

    def polygon(self, points, fill, stroke=INK, width=1.5, dash=None, opacity=None) -> None:
        points = list(points)
        if stroke != "none":
            self.segments += list(zip(points, points[1:] + points[:1]))
        self.add(
            "polygon", points=_points(points), fill=fill, stroke=stroke,
            stroke_width=width, stroke_dasharray=dash, fill_opacity=opacity,
            stroke_linejoin="round",
        )

    def polyline(self, points, stroke, width=2.0, dash=None, role=None) -> None:
        points = list(points)
        self.segments += list(zip(points, points[1:]))
        self.add(
            "polyline", points=_points(points), fill="none", stroke=stroke,
            stroke_width=width, stroke_dasharray=dash, stroke_linejoin="round", class_=role,
        )

    def circle(self, centre, radius, fill, stroke=INK, width=1.5, dash=None) -> None:
        self.add(
            "circle", cx=_fmt(centre[0]), cy=_fmt(centre[1]), r=_fmt(radius),
            fill=fill, stroke=stroke, stroke_width=width, stroke_dasharray=dash,
        )

    def text(self, position, words, size=12, anchor="start", fill=INK, weight=None) -> None:
        self.boxes.append(_label_box(position, words, size, anchor))
        self.parts.append(
            f'<text x="{_fmt(position[0])}" y="{_fmt(position[1])}" font-size="{size}" '
            f'text-anchor="{anchor}" fill="{fill}" {FONT}'
            + (f' font-weight="{weight}"' if weight else "")
            + f">{escape(words)}</text>"
        )

    def cg_symbol(self, centre, radius=7.0, role="cg") -> None:
        """The usual centre-of-gravity mark: a circle with two filled quarters.

        The group's class names what it marks, so the drawing can be checked by machine."""
        x, y = centre
        r = radius
        self.raw(f'<g class="{escape(role, quote=True)}">')
        self.circle(centre, r, fill="#ffffff", stroke=INK, width=1.5)
        self.raw(
            f'<path d="M{_fmt(x)},{_fmt(y)} L{_fmt(x + r)},{_fmt(y)} '
            f'A{_fmt(r)},{_fmt(r)} 0 0,0 {_fmt(x)},{_fmt(y - r)} Z '
            f'M{_fmt(x)},{_fmt(y)} L{_fmt(x - r)},{_fmt(y)} '
            f'A{_fmt(r)},{_fmt(r)} 0 0,0 {_fmt(x)},{_fmt(y + r)} Z" fill="{INK}"/></g>'
        )

    def label(self, places, words, size=12, fill=INK, weight=None) -> None:
        """A text at the first of ``places`` ((x, y) or (x, y, anchor)) where it crosses no
        line, outline or arc and covers no other text, inside the picture; placed when the
        picture is rendered, so that it keeps clear of everything drawn before and after."""
        self._pending.append((list(places), words, {"size": size, "fill": fill, "weight": weight}))

    def _clear(self, box) -> bool:
        left, top, right, bottom = box
        return (0 <= left and right <= self.width and 0 <= top and bottom <= self.height
                and not _crosses(box, self.segments) and not any(_overlap(box, other) for other in self.boxes))

    def _place_labels(self) -> None:
        for places, words, style_ in self._pending:
            chosen = places[0]
            for place in places:
                anchor = place[2] if len(place) > 2 else "start"
                if self._clear(_label_box(place[:2], words, style_["size"], anchor)):
                    chosen = place
                    break
            self.text(chosen[:2], words, anchor=chosen[2] if len(chosen) > 2 else "start", **style_)
        self._pending = []

    def render(self) -> str:
        self._place_labels()
        head = (
            f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_fmt(self.width)} '
            f'{_fmt(self.height)}" width="{_fmt(self.width)}" height="{_fmt(self.height)}" '
            f'role="img" class="{escape(self.css_class, quote=True)}" preserveAspectRatio="xMidYMid meet">'
            f"<title>{escape(self.title)}</title><desc>{escape(self.description)}</desc>"
        )
        return head + "".join(self.parts) + "</svg>"


@dataclass(frozen=True)
class _Frame:
    """Maps model metres onto picture pixels, z (or the second axis) pointing up."""

    scale: float
    x0: float
    y0: float
    flip_vertical: bool = True

    def __call__(self, u: float, v: float) -> tuple[float, float]:
        if self.flip_vertical:
            return (self.x0 + self.scale * u, self.y0 - self.scale * v)
        return (self.x0 + self.scale * u, self.y0 + self.scale * v)


@dataclass(frozen=True)
class _TurnedFrame:
    """A frame that first turns the model about ``centre`` by ``angle_rad`` (the heel, so
    that the heeled ground is drawn heeled), then maps it onto the picture."""

    base: _Frame
    centre: tuple[float, float]
    angle_rad: float

    @property
    def scale(self) -> float:
        return self.base.scale

    def __call__(self, u: float, v: float) -> tuple[float, float]:
        return self.base(*_rotate_about((u, v), self.centre, self.angle_rad))


def _fit(bounds: tuple[float, float, float, float], width, height, pad, flip_vertical=True):
    """The frame that fits the model-space box (u_min, u_max, v_min, v_max) into the picture."""
    u_min, u_max, v_min, v_max = bounds
    scale = min((width - 2 * pad) / (u_max - u_min), (height - 2 * pad) / (v_max - v_min))
    used_w = scale * (u_max - u_min)
    used_h = scale * (v_max - v_min)
    x0 = (width - used_w) / 2 - scale * u_min
    if flip_vertical:
        y0 = (height - used_h) / 2 + scale * v_max
    else:
        y0 = (height - used_h) / 2 - scale * v_min
    return _Frame(scale, x0, y0, flip_vertical)


def _rotate_about(point, centre, angle_rad):
    """Rotate a 2-D point about a centre, counter-clockwise for a positive angle."""
    dx, dy = point[0] - centre[0], point[1] - centre[1]
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return (centre[0] + c * dx - s * dy, centre[1] + s * dx + c * dy)


def _label_box(position, words: str, size: float, anchor: str = "start") -> tuple[float, float, float, float]:
    """The box a label takes, generously (0.62 em a character and 0.1 em, where DejaVu Sans
    averages 0.5; baseline at the position) [px]."""
    width = (0.62 * len(words) + 0.1) * size
    x, y = position
    left = x - width if anchor == "end" else x - width / 2 if anchor == "middle" else x
    return (left, y - size, left + width, y + 0.25 * size)


def _overlap(box, other) -> bool:
    return box[0] < other[2] and other[0] < box[2] and box[1] < other[3] and other[1] < box[3]


def _crosses(box, segments) -> bool:
    """Whether any of the segments ((x0, y0), (x1, y1)) passes through the box."""
    left, top, right, bottom = box
    for (x0, y0), (x1, y1) in segments:
        steps = int(max(abs(x1 - x0), abs(y1 - y0)) / 2.0) + 1
        for i in range(steps + 1):
            t = i / steps
            x, y = x0 + t * (x1 - x0), y0 + t * (y1 - y0)
            if left - 2 <= x <= right + 2 and top - 2 <= y <= bottom + 2:
                return True
    return False


AROUND_G = ((10, -8), (10, 16), (-20, -8), (-20, 16), (10, 5), (-20, 5), (-6, -14), (-6, 26),
            (14, -20), (14, 28), (-24, -20), (-24, 28), (18, -30), (-28, -30), (18, 38), (-28, 38))
"""Label positions around a point, nearest first [px]."""


def _margin_arc(svg: _Svg, pivot, g, margin_deg: float, vertical: float = math.pi / 2) -> None:
    """The arc between the line pivot→G and the 90° line (at ``vertical``, counter-clockwise
    from the picture's x axis [rad]), labelled with the tilt margin."""
    if margin_deg < 0.5:
        return
    distance = math.dist(pivot, g)
    radius = 0.45 * distance
    # Picture y points down; angles here are the usual counter-clockwise ones.
    towards_g = math.atan2(pivot[1] - g[1], g[0] - pivot[0])
    start, end = sorted((towards_g, vertical))

    def point(angle, r=radius):
        return (pivot[0] + r * math.cos(angle), pivot[1] - r * math.sin(angle))

    first, last = point(start), point(end)
    steps = 24
    arc = [point(start + (end - start) * i / steps) for i in range(steps + 1)]
    svg.segments += list(zip(arc, arc[1:]))
    svg.raw(
        f'<path class="margin-arc" d="M{_fmt(first[0])},{_fmt(first[1])} A{_fmt(radius)},{_fmt(radius)} '
        f'0 0,0 {_fmt(last[0])},{_fmt(last[1])}" fill="none" stroke="{AXIS}" stroke-width="1.5"/>'
    )
    places = []
    for extra in (8, 14, 22, 30, 40):
        # Inside the arc's wedge where it is wide enough, else beside it.
        for share in (0.5, 0.3, 0.7, -0.5, 1.5, -1.5, 2.5, -3.0, 4.0):
            angle = start + (end - start) * share
            places.append((*point(angle, radius + extra), "end" if math.cos(angle) < 0 else "start"))
    svg.label(places, f"{margin_deg:.1f}°", size=11, fill=AXIS)


def _standing(result: Verdict, drop_on_right: bool):
    """The operating conditions as the rear view draws them, None on level, still ground:
    the heel turning the picture [rad, counter-clockwise], the effective vertical ê in the
    rear view's plane (x toward B, z up from the ground, pushing toward the drop side) and
    the conditions in words."""
    geometry = result.pictures.geometry
    x, _, z = geometry.effective_vertical
    if geometry.heel_deg == 0.0 and x == 0.0:
        return None
    norm = math.hypot(x, z)
    toward = 1.0 if drop_on_right else -1.0
    words = conditions_words(conditions_of(result.conditions))
    return (-toward * math.radians(geometry.heel_deg), (toward * x / norm, z / norm), words[:1].upper() + words[1:])


def _caption_lines(words: str, width: float) -> list[str]:
    """A caption in at most two lines that fit the picture (about 6 px a character at 11 px)."""
    fits = int((width - 24) / 6.0)
    if len(words) <= fits:
        return [words]
    cut = max(words.rfind(", ", 0, fits), words.rfind(" and ", 0, fits))
    if cut <= 0:
        return [words]
    return [words[:cut + 1].rstrip(), words[cut + 1:].strip()]


def rear_view_svg(result: Verdict, width: int = 560, height: int = 360) -> str:
    """Rear view (looking forward): pivots A and B, deck, cargo box, G, the pose at ϕ2.

    The rest pose is drawn dashed. The tilted pose turns the drawing about the pivot on the
    drop side by ϕ2 − ϕ0 and lowers it by the drop height, so that the wheel on that side
    stands on the dropped ground. The line through that pivot along the effective vertical
    is the 90° line: the unit rolls over when G reaches it. Under operating conditions the
    ground is drawn heeled by the heel toward the drop side, the effective vertical ê
    (gravity with the turn and the wind) is drawn through G, and a caption names them.
    """
    geometry = result.pictures.geometry
    w = geometry.pivot_track_m
    ground = -geometry.pivot_height_m
    deck_top = geometry.deck_height_above_pivots_m
    wheel_radius = geometry.pivot_height_m
    platform = geometry.platform
    centreline = w / 2.0
    # The model's platform is a slab from pivot height up to the deck surface.
    deck_bottom = 0.0
    boxes = geometry.cargo
    cargo_top = max(box.z_max_m for box in boxes)
    g = (geometry.cg_m[0], geometry.cg_m[2])
    drop = result.design_bump_height_m
    drop_on_right = _drawn_side(result) == "right"
    pivot = (w, 0.0) if drop_on_right else (0.0, 0.0)
    tilt = math.radians(result.phi2_deg - result.phi0_deg)
    # Towards the drop side: clockwise (negative) when the ground drops under B.
    angle = -tilt if drop_on_right else tilt

    def pose(point):
        x, z = _rotate_about(point, pivot, angle)
        return (x, z - drop)

    deck = [(platform.x_min_m, deck_bottom), (platform.x_max_m, deck_bottom),
            (platform.x_max_m, deck_top), (platform.x_min_m, deck_top)]
    cargo_shapes = [[(box.x_min_m, box.z_min_m), (box.x_max_m, box.z_min_m), (box.x_max_m, box.z_max_m),
                     (box.x_min_m, box.z_max_m)] for box in boxes]
    tilted_g = pose(g)
    tilted_pivot = pose(pivot)

    standing = _standing(result, drop_on_right)
    heel_turn, vertical, conditions_caption = standing or (0.0, (0.0, 1.0), "")
    turn_centre = (centreline, ground)

    all_points = deck + [p for shape in cargo_shapes for p in shape] + [g, (0.0, ground), (w, ground)]
    tilted_points = [pose(p) for p in all_points]
    u_values = [p[0] for p in all_points + tilted_points]
    v_values = [p[1] for p in all_points + tilted_points] + [ground - drop - 0.25]
    v_top = max(v_values) + 0.35
    bounds = (min(u_values) - 0.5, max(u_values) + 0.5, min(v_values), v_top)
    # The 90° line runs along ê from the tipping pivot up to the top of the picture.
    ninety_length = (v_top - 0.1 - tilted_pivot[1]) / vertical[1]
    ninety_top = (tilted_pivot[0] + ninety_length * vertical[0], tilted_pivot[1] + ninety_length * vertical[1])
    corners = [(u, v) for u in bounds[:2] for v in bounds[2:]] + [ninety_top]
    turned = [_rotate_about(p, turn_centre, heel_turn) for p in corners]
    display_bounds = (min(p[0] for p in turned), max(p[0] for p in turned),
                      min(p[1] for p in turned), max(p[1] for p in turned))
    # Under operating conditions the caption and the legend of ê stand above the drawing.
    top_room = 14 * len(_caption_lines(conditions_caption, width)) + 18 if standing else 0
    base = _fit(display_bounds, width, height - 44 - top_room, 16)
    frame = _TurnedFrame(_Frame(base.scale, base.x0, base.y0 + top_room), turn_centre, heel_turn)

    svg = _Svg(
        width, height,
        title="Rear view of the unit",
        description=(
            f"Rear view looking forward. Pivots A and B, {w:.2f} m apart; the cargo box on the "
            f"deck; the centre of gravity G. Dashed: at rest. Solid: tilted to "
            f"phi2 = {result.phi2_deg:.1f} degrees after a {drop:.3f} m drop on the "
            f"{_drawn_side(result)} side."
            + (f" {conditions_caption}: the ground is drawn heeled, and the dotted line through G is the "
               f"effective vertical of gravity with the turn and the wind." if standing else "")
        ),
    )
    # Ground: level, then dropped by the drop height on the drop side of the centreline;
    # wide enough to fill the picture however the heel turns it.
    left_edge, right_edge = bounds[0] - 8.0, bounds[1] + 8.0
    if drop_on_right:
        ground_line = [(left_edge, ground), (centreline, ground),
                       (centreline, ground - drop), (right_edge, ground - drop)]
    else:
        ground_line = [(left_edge, ground - drop), (centreline, ground - drop),
                       (centreline, ground), (right_edge, ground)]
    svg.polygon(
        [frame(*p) for p in ground_line] + [frame(right_edge, bounds[2] - 2.0), frame(left_edge, bounds[2] - 2.0)],
        fill="#e4e7eb", stroke="none", width=0,
    )
    svg.polyline([frame(*p) for p in ground_line], stroke=INK, width=2, role="ground-line")

    # Rest pose, dashed.
    for shape in (deck, *cargo_shapes):
        svg.polygon([frame(*p) for p in shape], fill="none", stroke=GHOST, width=1.2, dash="5 4")
    for px in (0.0, w):
        svg.circle(frame(px, 0.0), wheel_radius * frame.scale, fill="none", stroke=GHOST,
                   width=1.2, dash="5 4")

    # Tilted pose.
    for px in (0.0, w):
        svg.circle(frame(*pose((px, 0.0))), wheel_radius * frame.scale, fill=WHEEL,
                   stroke=INK, width=1.5)
    svg.polygon([frame(*pose(p)) for p in deck], fill=DECK_FILL, stroke=DECK, width=1.5)
    for label, px in (("A", 0.0), ("B", w)):
        centre = frame(*pose((px, 0.0)))
        svg.add("circle", cx=_fmt(centre[0]), cy=_fmt(centre[1]), r="4", fill="#ffffff",
                stroke=INK, stroke_width="1.5", class_=f"pivot pivot-{label}")
    for shape in cargo_shapes:
        svg.polygon([frame(*pose(p)) for p in shape], fill=CARGO_FILL, stroke=CARGO_EDGE, width=1.5, opacity=0.9)

    # The 90° line through the tipping axis along the effective vertical, and the line from it to G.
    top = frame(*ninety_top)
    pivot_at = frame(*tilted_pivot)
    svg.line(pivot_at, top, stroke=AXIS, width=1.5, dash="7 4", class_="ninety-degree-line")
    toward, away = ("end", "start") if drop_on_right else ("start", "end")
    beside = [(top[0] + (-6 if anchor == "end" else 6), top[1] + dy, anchor)
              for dy in range(12, 160, 14) for anchor in (toward, away)]
    above = [(top[0], top[1] - 4, "middle"), (top[0] + 4, top[1] - 4, "start"), (top[0] - 4, top[1] - 4, "end")]
    svg.label(beside[:2] + above + beside[2:],
              "90° line: rollover", size=11, fill=AXIS)
    svg.line(pivot_at, frame(*tilted_g), stroke=INK, width=1, dash="2 3")
    _margin_arc(svg, pivot_at, frame(*tilted_g), 90.0 - result.phi2_deg,
                vertical=math.atan2(pivot_at[1] - top[1], top[0] - pivot_at[0]))
    if standing:
        # ê through G: the effective field pulls G along −ê.
        reach = 0.35 * (cargo_top - deck_bottom)
        upper = (tilted_g[0] + reach * vertical[0], tilted_g[1] + reach * vertical[1])
        lower = (tilted_g[0] - reach * vertical[0], tilted_g[1] - reach * vertical[1])
        svg.line(frame(*upper), frame(*lower), stroke=style.SIMULATION, width=1.5, dash="4 2",
                 class_="effective-vertical")
        # Named "ê" beside the line; the words say what it is, above the drawing.
        ends = (frame(*lower), frame(*upper))
        svg.label([(x + dx, y + dy, "start" if dx > 0 else "end") for x, y in ends for dy in (0, 14, -14, 28, -28)
                   for dx in (6, -6)], "ê", size=12, fill=style.SIMULATION, weight="bold")
    svg.add("circle", cx=_fmt(frame(*g)[0]), cy=_fmt(frame(*g)[1]), r="3", fill=GHOST,
            class_="cg-at-rest")
    svg.cg_symbol(frame(*tilted_g), role="cg-tilted")
    # Beside G, clear of the 90° line and the line from the tipping axis to G.
    g_at = frame(*tilted_g)
    svg.label([(g_at[0] + dx, g_at[1] + dy) for dx, dy in AROUND_G], "G", size=13, weight="bold")

    # Pivot labels on the tilted pose.
    for label, px in (("A", 0.0), ("B", w)):
        centre = frame(*pose((px, 0.0)))
        r = wheel_radius * frame.scale
        svg.label([(centre[0], centre[1] + r + below, "middle") for below in (14, 20, 28)]
                  + [(centre[0] - r - 6, centre[1] + 5, "end"), (centre[0] + r + 6, centre[1] + 5, "start")],
                  label, size=13, weight="bold")

    foot = 12 if width >= 480 else 11
    svg.text((12, height - 24), f"ϕ0 {result.phi0_deg:.1f}° at rest · ϕ2 {result.phi2_deg:.1f}° after "
             f"a {drop * 1000:.0f} mm drop under {'B' if drop_on_right else 'A'}", size=foot)
    svg.text((12, height - 8), "rolls over: G passes over the tipping axis" if result.rollover
             else f"tilt margin 90° − ϕ2 = {90.0 - result.phi2_deg:.1f}°", size=foot)
    svg.text((width - 12, 18 + top_room), "dashed: at rest", size=11, anchor="end", fill=MUTED)
    if standing:
        svg.text((width - 12, 32 + top_room), "ê: effective vertical", size=11, anchor="end", fill=style.SIMULATION)
    if standing:
        svg.raw('<g class="conditions-caption">')
        for row, words in enumerate(_caption_lines(conditions_caption, width)):
            svg.text((12, 16 + 14 * row), words, size=11)
        svg.raw("</g>")
    return svg.render()


def plan_view_svg(result: Verdict, width: int = 720, height: int = 260) -> str:
    """Plan view from above, front to the right: triangle A-B-C, G's projection, tipping lines.

    A (left) is at the top because the trailer's left side is up when its front points
    right. The unit tips over the line A–C or B–C; the drop side's line is drawn in red.
    """
    geometry = result.pictures.geometry
    w = geometry.pivot_track_m
    c = (geometry.coupling_m[0], geometry.coupling_m[1])
    g = (geometry.cg_m[0], geometry.cg_m[1])
    platform = geometry.platform
    rear, front = platform.y_min_m, platform.y_max_m
    centreline = w / 2.0
    boxes = geometry.cargo
    cargo_left, cargo_right = min(box.x_min_m for box in boxes), max(box.x_max_m for box in boxes)

    # Picture axes: horizontal = y (forward), vertical = x (lateral, A at the top).
    y_min = min(rear, 0.0) - 0.6
    y_max = max(front, c[1]) + 0.8
    x_min = min(platform.x_min_m, cargo_left) - 0.5
    x_max = max(platform.x_max_m, cargo_right) + 0.5
    frame = _fit((y_min, y_max, x_min, x_max), width, height - 34, 14, flip_vertical=False)

    def at(x, y):
        return frame(y, x)

    svg = _Svg(
        width, height,
        title="Plan view of the support triangle",
        description=(
            f"Plan view from above, front to the right. Support triangle A-B-C: pivots A and B "
            f"{w:.2f} m apart and the coupling C {c[1]:.2f} m ahead. G, the centre of gravity "
            f"of platform and cargo, projects {g[1]:.2f} m ahead of the pivot line. The unit "
            f"tips about line A-C or B-C; {_worse_words(result)}."
        ),
    )
    deck = [at(platform.x_min_m, rear), at(platform.x_min_m, front),
            at(platform.x_max_m, front), at(platform.x_max_m, rear)]
    svg.polygon(deck, fill="#f5f7fa", stroke=DECK, width=1.5)
    for box in boxes:
        svg.polygon([at(box.x_min_m, box.y_min_m), at(box.x_min_m, box.y_max_m), at(box.x_max_m, box.y_max_m),
                     at(box.x_max_m, box.y_min_m)],
                    fill=CARGO_FILL, stroke=CARGO_EDGE, width=1.2, opacity=0.55)
    if c[1] > front:
        svg.line(at(centreline, front), at(*c), stroke=DECK, width=4)
    triangle = [at(0.0, 0.0), at(w, 0.0), at(*c)]
    svg.polygon(triangle, fill="#d9e8fb", stroke="none", width=0, opacity=0.8)
    svg.line(at(0.0, 0.0), at(w, 0.0), stroke=INK, width=1.5)
    worse_right = _drawn_side(result) == "right"
    for pivot_x, label, is_worse in ((0.0, "A–C", not worse_right), (w, "B–C", worse_right)):
        svg.line(at(pivot_x, 0.0), at(*c), stroke=AXIS if is_worse else INK,
                 width=2.5 if is_worse else 1.5, dash=None if is_worse else "6 4",
                 class_="tipping-line" + (" worse" if is_worse else ""))
    for label, point, offset in (("A", (0.0, 0.0), -8), ("B", (w, 0.0), 16), ("C", c, -8)):
        svg.circle(at(*point), 4.5, fill="#ffffff", stroke=INK, width=1.5)
        x, y = at(*point)
        first = (x, y + offset, "middle") if label == "C" else (x - 10, y + offset, "end")
        svg.label([first] + [(x + dx, y + dy, "end" if dx < 0 else "start") for dx, dy in AROUND_G], label,
                  size=13, weight="bold")
    svg.cg_symbol(at(*g), radius=6, role="cg-projection")
    # Beside G's projection, clear of the tipping lines.
    svg.label([(at(*g)[0] + dx, at(*g)[1] + dy) for dx, dy in AROUND_G], "G", size=13, weight="bold")
    svg.text((width - 12, 16), "front →", size=11, anchor="end", fill=MUTED)
    svg.text((12, 16), "left (A)", size=11, fill=MUTED)
    svg.text((12, height - 40), "right (B)", size=11, fill=MUTED)
    # Scale bar of one metre, so the picture can be read without the tables.
    bar_start = (12, height - 14)
    svg.line(bar_start, (bar_start[0] + frame.scale, bar_start[1]), stroke=INK, width=2)
    svg.text((bar_start[0] + frame.scale + 6, bar_start[1] + 4), "1 m", size=11)
    side = "B–C (right)" if worse_right else "A–C (left)"
    svg.text(
        (width - 12, height - 10),
        f"red: tipping line {side}, the worse side · dashed: the other one",
        size=11, anchor="end",
    )
    return svg.render()


def drop_sketch_svg(width: int = 300, height: int = 130) -> str:
    """The case the model assesses, for the form's definition: seen from behind, the ground
    drops by the drop height d under one running-gear set (B) while the other (A) stays level.

    A fixed sketch, not to scale: it explains the term, not an assessment."""
    svg = _Svg(
        width, height,
        title="A drop under one running-gear set",
        description=(
            "Seen from behind: the trailer's two running-gear sets A and B stand on level ground; "
            "under B the ground steps down by the drop height d, as off a ramp's edge, so B "
            "falls by d while A stays where it is."
        ),
        css_class="picture sketch",
    )
    ground, drop = 96.0, 24.0
    svg.polygon([(0, ground), (150, ground), (150, ground + drop), (width, ground + drop),
                 (width, height), (0, height)], fill="#e4e7eb", stroke="none", width=0)
    svg.polyline([(0, ground), (150, ground), (150, ground + drop), (width, ground + drop)],
                 stroke=INK, width=2)
    # The unit just after B has dropped: turned about A towards the drop.
    a, b = (86.0, ground - 14.0), (214.0, ground + drop - 14.0)
    svg.circle(a, 14, fill=WHEEL)
    svg.circle(b, 14, fill=WHEEL)
    angle = math.atan2(b[1] - a[1], b[0] - a[0])
    deck = [(62, -15), (238, -15), (238, -29), (62, -29)]
    svg.polygon([_rotate_about((a[0] + x - 86, a[1] + y), a, angle) for x, y in deck],
                fill=DECK_FILL, stroke=DECK, width=1.5)
    for label, centre in (("A", a), ("B", b)):
        svg.text((centre[0], centre[1] + 5), label, size=12, anchor="middle", fill="#ffffff", weight="bold")
    # The dimension d between the two ground levels, beside the step.
    x = 262.0
    svg.line((x - 12, ground), (x + 12, ground), stroke=MUTED, width=1, dash="3 2")
    svg.line((x, ground + 2), (x, ground + drop - 2), stroke=AXIS, width=1.5)
    svg.polygon([(x, ground), (x - 4, ground + 6), (x + 4, ground + 6)], fill=AXIS, stroke="none", width=0)
    svg.polygon([(x, ground + drop), (x - 4, ground + drop - 6), (x + 4, ground + drop - 6)],
                fill=AXIS, stroke="none", width=0)
    svg.text((x - 8, ground + drop / 2 + 5), "d", size=14, anchor="end", fill=AXIS, weight="bold")
    svg.text((8, 18), "seen from behind", size=11, fill=MUTED)
    return svg.render()


def tilt_curve_svg(result: Verdict, size=None, conditions_caption: str = "", worst_case_words: str = "") -> str:
    """ϕ2 against drop height for both sides, with the design drop and the critical point,
    from the verdict's stored curves: under the site's conditions, fainter on level, still
    ground beside it when they differ, and the multibody simulation's when it was run.
    The chart itself is the charts package's, in the one style of all data charts.
    """
    from charts.tilt_curve import SCREEN, TiltCurve, tilt_curve_chart

    pictures = result.pictures
    curve, level_curve, simulated = pictures.tilt_curve, pictures.level_tilt_curve, pictures.simulated_curve
    drawn = _drawn_side(result)
    other_side = "left" if drawn == "right" else "right"
    return tilt_curve_chart(
        TiltCurve(
            drop_heights_m=list(curve.bump_height_m),
            phi2_worse_deg=list(getattr(curve, f"phi2_{drawn}_deg")),
            phi2_other_deg=list(getattr(curve, f"phi2_{other_side}_deg")),
            worse_side=drawn,
            sides_alike=result.worse_side == WorseSide.EITHER,
            design_drop_height_m=result.design_bump_height_m,
            phi2_deg=result.phi2_deg,
            rollover=result.rollover,
            critical_drop_height_m=result.critical_bump_height_m,
            safety_margin_deg=result.safety_margin_deg,
            simulation_drop_heights_m=None if simulated is None else list(simulated.bump_height_m),
            simulation_phi2_deg=None if simulated is None else list(simulated.phi2_deg),
            level_phi2_worse_deg=None if level_curve is None else list(getattr(level_curve, f"phi2_{drawn}_deg")),
            level_phi2_other_deg=None if level_curve is None else list(getattr(level_curve, f"phi2_{other_side}_deg")),
            conditions_words=conditions_caption,
            worst_case_words=worst_case_words,
        ),
        size or SCREEN,
    )


SCREEN_SIZES = {"rear_view": (560, 360), "plan_view": (720, 260)}
# Printed at their own size, 1 px = 0.75 pt, so that 11 px text prints at 8 pt or more.
PRINT_SIZES = {"rear_view": (400, 300), "plan_view": (560, 210)}


def envelope_svg(result: Verdict, size, worst_case_words: str = "") -> str:
    """ϕ2 at the design drop against heel, and against towing speed on the site's turn, as
    the verdict's stored scans, with the site's values and the envelope's limits marked;
    ``worst_case_words`` when the scans are the worst case's within the CG tolerances."""
    from charts.envelope import Envelope, Scan, envelope_chart

    conditions, limits, pictures = result.conditions, result.envelope, result.pictures

    # An unsafe verdict has no envelope to mark: no limit line says "up to".
    limit_words = words.ENVELOPE_LIMIT_LABELS.get(result.category)

    def scan(quantity, unit, stored, site_value, limit):
        if limit_words is None:
            return Scan(quantity, unit, list(stored.values), list(stored.phi2_deg), site_value)
        return Scan(quantity, unit, list(stored.values), list(stored.phi2_deg), site_value, limit.value,
                    limit.bounded_by == Bound.RANGE, limit_words)

    heel = scan("heel", "°", pictures.heel_scan, conditions.heel_deg, limits.max_heel_deg)
    speed = None
    if pictures.speed_scan is not None:
        speed = scan("towing speed", "km/h", pictures.speed_scan, conditions.towing_speed_kmh,
                     limits.max_towing_speed_kmh)
    return envelope_chart(Envelope(heel=heel, speed=speed, safety_margin_deg=result.safety_margin_deg,
                                   design_drop_height_m=result.design_bump_height_m,
                                   turn_words="" if speed is None else f"on a {conditions.turn_radius_m:g} m turn",
                                   worst_case_words=worst_case_words, envelope_words=result.envelope_words),
                          size)


def phi2_histogram_svg(result: Verdict, size) -> str:
    """The Monte Carlo's ϕ2 histogram of the verdict's uncertainty, bands and margin marked."""
    from charts.uncertainty import Phi2Spread, phi2_histogram_chart

    found = result.uncertainty
    nominal = result.nominal.phi2_deg if result.nominal is not None else result.phi2_deg
    return phi2_histogram_chart(Phi2Spread(
        edges_deg=list(found.phi2_histogram.edges_deg), counts=list(found.phi2_histogram.counts),
        safety_margin_deg=found.safety_margin_deg, nominal_phi2_deg=nominal,
        worst_phi2_deg=found.worst_phi2_deg, p_rollover=found.p_rollover,
        p_below_margin=found.p_below_margin, samples=found.samples), size)


def towing_svgs(result: Verdict, size) -> dict[str, str]:
    """The verdict's towing run: the largest tilt against speed, and the tilt against time
    at the site's speed when it was run."""
    from charts.towing import SpeedSweep, TiltRun, speed_sweep_chart, tilt_run_chart
    from rollover_core.simulation import Route

    towing = result.towing
    route_words = Route(towing.route).words() if towing.route else ""
    drawn = {"towing_speeds": speed_sweep_chart(SpeedSweep(
        speeds_kmh=list(towing.speeds_kmh), phi_max_deg=list(towing.phi_max_by_speed_deg),
        site_speed_kmh=towing.speed_kmh, critical_speed_kmh=towing.critical_speed_kmh,
        safety_margin_deg=result.safety_margin_deg, route_words=route_words), size)}
    if towing.time_s:
        drawn["towing_run"] = tilt_run_chart(TiltRun(
            time_s=list(towing.time_s), phi_deg=list(towing.phi_deg), speed_kmh=towing.speed_kmh,
            phi_max_deg=towing.phi_max_deg, t_peak_s=towing.t_peak_s, rollover=towing.rollover,
            safety_margin_deg=result.safety_margin_deg), size)
    return drawn


def assessment_pictures(result: Verdict, for_print: bool = False) -> dict[str, str]:
    """The pictures of one verdict, keyed rear_view, plan_view, tilt_curve, and each of
    envelope (under conditions that are not level), phi2_histogram, towing_speeds and
    towing_run when the verdict has their data. Everything comes from the verdict (its
    ``pictures`` must be there); ``for_print`` sizes the pictures for the A4 report.
    """
    from charts.tilt_curve import PRINT, SCREEN

    if result.pictures is None:
        raise ValueError("this verdict was made without its pictures' data")
    sizes = PRINT_SIZES if for_print else SCREEN_SIZES
    chart_size = PRINT if for_print else SCREEN
    pictures = result.pictures
    level = pictures.level_tilt_curve is None
    # The curves are drawn for what decided: the worst case within the CG tolerances when it did.
    worst_words = uncertainty_words(pictures.worst_case.offsets) if pictures.worst_case is not None else ""
    caption = "" if level else conditions_words(conditions_of(result.conditions))
    drawn = {
        "rear_view": rear_view_svg(result, *sizes["rear_view"]),
        "plan_view": plan_view_svg(result, *sizes["plan_view"]),
        "tilt_curve": tilt_curve_svg(result, chart_size, caption, worst_words),
    }
    # On level, still ground the envelope's words say enough; its picture is for a site's conditions.
    if pictures.heel_scan is not None:
        drawn["envelope"] = envelope_svg(result, chart_size, worst_words)
    if result.uncertainty is not None and result.uncertainty.phi2_histogram is not None:
        drawn["phi2_histogram"] = phi2_histogram_svg(result, chart_size)
    if result.towing is not None:
        drawn.update(towing_svgs(result, chart_size))
    return drawn


__all__: Sequence[str] = (
    "assessment_pictures",
    "drop_sketch_svg",
    "plan_view_svg",
    "PRINT_SIZES",
    "SCREEN_SIZES",
    "rear_view_svg",
    "tilt_curve_svg",
)
