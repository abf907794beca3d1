"""Inline SVG pictures of an assessment, drawn from the model's own numbers.

Every coordinate comes from rollover_core: the rigid unit of ``assemble_unit`` (model frame:
origin at pivot A, x to the right, y forward, z up from the pivot height), the angles of
``assess`` and the curve of ``tilt_curve``. Nothing here computes physics; it only scales,
rotates for display, and labels. Text is escaped, so trailer names and the like cannot
inject markup. No external assets: each picture is one self-contained <svg> string.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from html import escape
from typing import Iterable, Sequence

from rollover_core.assessment import tilt_curve
from rollover_core.simulation import tilt_curve as simulated_tilt_curve

# Colours are paired with words and line styles everywhere, so nothing depends on colour.
INK = "#1f2933"
MUTED = "#7b8794"
GHOST = "#b8c2cc"
DECK = "#52606d"
DECK_FILL = "#cbd2d9"
CARGO_FILL = "#f7c948"
CARGO_EDGE = "#8d6e00"
WHEEL = "#323f4b"
AXIS = "#c81e1e"
SAFE_BAND = "#e3f9e5"
CRITICAL_BAND = "#fff3c4"
UNSAFE_BAND = "#ffe3e3"
CURVE = "#0b4f9c"
OTHER_SIDE = "#7b93b0"
SIMULATION = "#7c2d9c"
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
    return "right" if result.worse_side == "either" else result.worse_side


def _worse_words(result) -> str:
    if result.worse_side == "either":
        return "both sides are alike"
    return f"the {result.worse_side} side is the worse one"


def _points(points: Iterable[tuple[float, float]]) -> str:
    return " ".join(f"{_fmt(x)},{_fmt(y)}" for x, y in points)


class _Svg:
    """Collects SVG elements; attribute values and text are escaped on the way in."""

    def __init__(self, width: float, height: float, title: str, description: str):
        self.width = width
        self.height = height
        self.title = title
        self.description = description
        self.parts: list[str] = []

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
        self.add(
            "line",
            x1=_fmt(p[0]), y1=_fmt(p[1]), x2=_fmt(q[0]), y2=_fmt(q[1]),
            stroke=stroke, stroke_width=width, stroke_dasharray=dash, **extra,
        )

    def polygon(self, points, fill, stroke=INK, width=1.5, dash=None, opacity=None) -> None:
        self.add(
            "polygon", points=_points(points), fill=fill, stroke=stroke,
            stroke_width=width, stroke_dasharray=dash, fill_opacity=opacity,
            stroke_linejoin="round",
        )

    def polyline(self, points, stroke, width=2.0, dash=None, role=None) -> None:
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

    def render(self) -> str:
        head = (
            f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_fmt(self.width)} '
            f'{_fmt(self.height)}" width="{_fmt(self.width)}" height="{_fmt(self.height)}" '
            f'role="img" class="picture" preserveAspectRatio="xMidYMid meet">'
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


def _cargo_box_lateral(trailer, cargo) -> tuple[float, float]:
    """Lateral extent of the cargo box in the model frame [m].

    The box is placed centred on its centre of gravity, as the core assumes for a box.
    """
    centre = trailer.pivot_track_m / 2.0 + cargo.cg_lateral_offset_m
    return centre - cargo.width_m / 2.0, centre + cargo.width_m / 2.0


def _cargo_box_longitudinal(trailer, cargo) -> tuple[float, float]:
    """Longitudinal extent of the cargo box, y ahead of the pivot line [m]."""
    centre = cargo.cg_from_rear_m - trailer.pivot_from_rear_m
    return centre - cargo.length_m / 2.0, centre + cargo.length_m / 2.0


def _margin_arc(svg: _Svg, pivot, g, margin_deg: float) -> None:
    """The arc between the line pivot→G and the 90° line, labelled with the tilt margin."""
    if margin_deg < 0.5:
        return
    distance = math.dist(pivot, g)
    radius = 0.45 * distance
    # Picture y points down; angles here are the usual counter-clockwise ones.
    towards_g = math.atan2(pivot[1] - g[1], g[0] - pivot[0])
    vertical = math.pi / 2
    start, end = sorted((towards_g, vertical))

    def point(angle, r=radius):
        return (pivot[0] + r * math.cos(angle), pivot[1] - r * math.sin(angle))

    first, last = point(start), point(end)
    svg.raw(
        f'<path class="margin-arc" d="M{_fmt(first[0])},{_fmt(first[1])} A{_fmt(radius)},{_fmt(radius)} '
        f'0 0,0 {_fmt(last[0])},{_fmt(last[1])}" fill="none" stroke="{AXIS}" stroke-width="1.5"/>'
    )
    middle = (start + end) / 2
    label = point(middle, radius + 8)
    svg.text(label, f"{margin_deg:.1f}°", size=11, fill=AXIS,
             anchor="end" if math.cos(middle) < 0 else "start")


def rear_view_svg(trailer, cargo, unit, result, width: int = 560, height: int = 360) -> str:
    """Rear view (looking forward): pivots A and B, deck, cargo box, G, the pose at ϕ2.

    The rest pose is drawn dashed. The tilted pose turns the drawing about the pivot on the
    bump side by ϕ2 − ϕ0 and lowers it by the bump height, so that the wheel on that side
    stands on the dropped ground. The vertical line through that pivot is the 90° line:
    the unit rolls over when G reaches it.
    """
    w = unit.pivot_track_m
    ground = -trailer.pivot_height_m
    deck_top = trailer.deck_height_m - trailer.pivot_height_m
    wheel_radius = trailer.pivot_height_m
    half_width = trailer.platform_width_m / 2.0
    centreline = w / 2.0
    # The model's platform is a slab from pivot height up to the deck surface.
    deck_bottom = 0.0
    cargo_left, cargo_right = _cargo_box_lateral(trailer, cargo)
    cargo_top = deck_top + cargo.height_m
    g = (unit.r_G_m[0], unit.r_G_m[2])
    bump = result.design_bump_height_m
    bump_on_right = _drawn_side(result) == "right"
    pivot = (w, 0.0) if bump_on_right else (0.0, 0.0)
    tilt = math.radians(result.phi2_deg - result.phi0_deg)
    # Towards the bump side: clockwise (negative) when the ground drops under B.
    angle = -tilt if bump_on_right else tilt

    def pose(point):
        x, z = _rotate_about(point, pivot, angle)
        return (x, z - bump)

    deck = [(centreline - half_width, deck_bottom), (centreline + half_width, deck_bottom),
            (centreline + half_width, deck_top), (centreline - half_width, deck_top)]
    cargo_box = [(cargo_left, deck_top), (cargo_right, deck_top),
                 (cargo_right, cargo_top), (cargo_left, cargo_top)]
    tilted_g = pose(g)
    tilted_pivot = pose(pivot)

    all_points = deck + cargo_box + [g, (0.0, ground), (w, ground)]
    tilted_points = [pose(p) for p in all_points]
    u_values = [p[0] for p in all_points + tilted_points]
    v_values = [p[1] for p in all_points + tilted_points] + [ground - bump - 0.25]
    v_top = max(v_values) + 0.35
    bounds = (min(u_values) - 0.5, max(u_values) + 0.5, min(v_values), v_top)
    frame = _fit(bounds, width, height - 44, 16)

    svg = _Svg(
        width, height,
        title="Rear view of the unit",
        description=(
            f"Rear view looking forward. Pivots A and B, {w:.2f} m apart; the cargo box on the "
            f"deck; the centre of gravity G. Dashed: at rest. Solid: tilted to "
            f"phi2 = {result.phi2_deg:.1f} degrees after a {bump:.3f} m bump on the "
            f"{_drawn_side(result)} side."
        ),
    )
    # Ground: level, then dropped by the bump height on the bump side of the centreline.
    left_edge, right_edge = bounds[0], bounds[1]
    if bump_on_right:
        ground_line = [(left_edge, ground), (centreline, ground),
                       (centreline, ground - bump), (right_edge, ground - bump)]
    else:
        ground_line = [(left_edge, ground - bump), (centreline, ground - bump),
                       (centreline, ground), (right_edge, ground)]
    svg.polygon(
        [frame(*p) for p in ground_line] + [frame(right_edge, bounds[2]), frame(left_edge, bounds[2])],
        fill="#e4e7eb", stroke="none", width=0,
    )
    svg.polyline([frame(*p) for p in ground_line], stroke=INK, width=2)

    # Rest pose, dashed.
    for shape in (deck, cargo_box):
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
    svg.polygon([frame(*pose(p)) for p in cargo_box], fill=CARGO_FILL, stroke=CARGO_EDGE,
                width=1.5, opacity=0.9)

    # The 90° line through the tipping axis, and the line from it to G.
    top = frame(tilted_pivot[0], v_top - 0.1)
    svg.line(frame(*tilted_pivot), top, stroke=AXIS, width=1.5, dash="7 4", class_="ninety-degree-line")
    svg.text((top[0] + (-6 if bump_on_right else 6), top[1] + 12), "90° line: rollover",
             size=11, anchor="end" if bump_on_right else "start", fill=AXIS)
    svg.line(frame(*tilted_pivot), frame(*tilted_g), stroke=INK, width=1, dash="2 3")
    _margin_arc(svg, frame(*tilted_pivot), frame(*tilted_g), 90.0 - result.phi2_deg)
    svg.add("circle", cx=_fmt(frame(*g)[0]), cy=_fmt(frame(*g)[1]), r="3", fill=GHOST,
            class_="cg-at-rest")
    svg.cg_symbol(frame(*tilted_g), role="cg-tilted")
    svg.text((frame(*tilted_g)[0] + 10, frame(*tilted_g)[1] - 8), "G", size=13, weight="bold")

    # Pivot labels on the tilted pose.
    for label, px in (("A", 0.0), ("B", w)):
        centre = frame(*pose((px, 0.0)))
        svg.text((centre[0], centre[1] + wheel_radius * frame.scale + 14), label, size=13,
                 anchor="middle", weight="bold")

    svg.text((12, height - 24), f"ϕ0 {result.phi0_deg:.1f}° at rest · ϕ2 {result.phi2_deg:.1f}° after "
             f"a {bump * 1000:.0f} mm bump under {'B' if bump_on_right else 'A'}", size=12)
    svg.text((12, height - 8), "rolls over: G passes over the tipping axis" if result.rollover
             else f"tilt margin 90° − ϕ2 = {90.0 - result.phi2_deg:.1f}°", size=12)
    svg.text((width - 12, 18), "dashed: at rest", size=11, anchor="end", fill=MUTED)
    return svg.render()


def plan_view_svg(trailer, cargo, unit, result, width: int = 720, height: int = 260) -> str:
    """Plan view from above, front to the right: triangle A-B-C, G's projection, tipping lines.

    A (left) is at the top because the trailer's left side is up when its front points
    right. The unit tips over the line A–C or B–C; the bump side's line is drawn in red.
    """
    w = unit.pivot_track_m
    c = (unit.r_C_m[0], unit.r_C_m[1])
    g = (unit.r_G_m[0], unit.r_G_m[1])
    rear = -trailer.pivot_from_rear_m
    front = trailer.platform_length_m - trailer.pivot_from_rear_m
    half_width = trailer.platform_width_m / 2.0
    centreline = w / 2.0
    cargo_rear, cargo_front = _cargo_box_longitudinal(trailer, cargo)
    cargo_left, cargo_right = _cargo_box_lateral(trailer, cargo)

    # Picture axes: horizontal = y (forward), vertical = x (lateral, A at the top).
    y_min = min(rear, 0.0) - 0.6
    y_max = max(front, c[1]) + 0.8
    x_min = min(centreline - half_width, cargo_left) - 0.5
    x_max = max(centreline + half_width, cargo_right) + 0.5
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
    deck = [at(centreline - half_width, rear), at(centreline - half_width, front),
            at(centreline + half_width, front), at(centreline + half_width, rear)]
    svg.polygon(deck, fill="#f5f7fa", stroke=DECK, width=1.5)
    cargo_box = [at(cargo_left, cargo_rear), at(cargo_left, cargo_front),
                 at(cargo_right, cargo_front), at(cargo_right, cargo_rear)]
    svg.polygon(cargo_box, fill=CARGO_FILL, stroke=CARGO_EDGE, width=1.2, opacity=0.55)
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
        svg.text((at(*point)[0] - (0 if label == "C" else 10), at(*point)[1] + offset), label,
                 size=13, anchor="end" if label != "C" else "middle", weight="bold")
    svg.cg_symbol(at(*g), radius=6, role="cg-projection")
    svg.text((at(*g)[0] + 9, at(*g)[1] - 8), "G", size=13, weight="bold")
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


def _nice_step(span: float, target_ticks: int) -> float:
    raw = span / max(target_ticks, 1)
    magnitude = 10 ** math.floor(math.log10(raw))
    for factor in (1, 2, 2.5, 5, 10):
        if raw <= factor * magnitude:
            return factor * magnitude
    return 10 * magnitude


def curve_bump_heights(result, samples: int = 121) -> list[float]:
    """Bump heights from 0 to past the critical height (or well past the design bump) [m]."""
    design = result.design_bump_height_m
    critical = result.critical_bump_height_m
    if critical is not None:
        upper = max(1.3 * critical, 1.5 * design)
    else:
        upper = max(4.0 * design, 0.2)
    upper = min(upper, 1.0)
    return [upper * i / (samples - 1) for i in range(samples)]


def tilt_curve_svg(
    curve: dict,
    result,
    simulation_curve: dict | None = None,
    width: int = 720,
    height: int = 330,
) -> str:
    """ϕ2 against bump height for both sides, with the design bump and the critical point.

    ``curve`` is what ``rollover_core.assessment.tilt_curve`` returns. ``simulation_curve``
    ({"bump_height_m": [...], "phi2_deg": [...]}) adds the multibody simulation's curve.
    Background bands show the categories: below 90° − safety margin is safe, above it
    critical, 90° is rollover.
    """
    heights = list(curve["bump_height_m"])
    worse_key = f"phi2_{_drawn_side(result)}_deg"
    other_key = "phi2_left_deg" if _drawn_side(result) == "right" else "phi2_right_deg"
    worse = list(curve[worse_key])
    other = list(curve[other_key])
    series_values = worse + other
    if simulation_curve is not None:
        series_values += list(simulation_curve["phi2_deg"])
    threshold = 90.0 - result.safety_margin_deg
    phi_floor = min(series_values + [threshold]) - 3.0
    phi_step = _nice_step(95.0 - phi_floor, 6)
    phi_min = phi_step * math.floor(phi_floor / phi_step)
    phi_max = 95.0
    d_max = heights[-1]

    left, right, top, bottom = 62, width - 18, 16, height - 60
    sx = (right - left) / d_max
    sy = (bottom - top) / (phi_max - phi_min)

    def at(d, phi):
        return (left + sx * d, bottom - sy * (min(max(phi, phi_min), phi_max) - phi_min))

    svg = _Svg(
        width, height,
        title="Tilt after the bump against bump height",
        description=(
            f"phi2 against bump height from 0 to {d_max:.3f} m for the bump under each side. "
            f"Design bump {result.design_bump_height_m:.3f} m gives phi2 = "
            f"{result.phi2_deg:.1f} degrees. "
            + (
                f"The unit rolls over from a bump of {result.critical_bump_height_m:.3f} m."
                if result.critical_bump_height_m is not None
                else "It does not roll over for any bump up to 1 m."
            )
        ),
    )
    # Category bands, each named in words at the right edge.
    svg.add("rect", x=_fmt(left), y=_fmt(at(0, 90)[1]), width=_fmt(right - left),
            height=_fmt(at(0, threshold)[1] - at(0, 90)[1]), fill=CRITICAL_BAND)
    svg.add("rect", x=_fmt(left), y=_fmt(top), width=_fmt(right - left),
            height=_fmt(at(0, 90)[1] - top), fill=UNSAFE_BAND)
    svg.add("rect", x=_fmt(left), y=_fmt(at(0, threshold)[1]), width=_fmt(right - left),
            height=_fmt(bottom - at(0, threshold)[1]), fill=SAFE_BAND)
    svg.text((right - 6, at(0, 90)[1] - 4), "rollover", size=11, anchor="end", fill=AXIS)
    svg.text((right - 6, at(0, threshold)[1] - 4),
             f"critical (margin < {result.safety_margin_deg:g}°)", size=11, anchor="end",
             fill="#8d6e00")
    svg.text((right - 6, bottom - 6), "safe", size=11, anchor="end", fill="#207227")

    # Grid and axes.
    phi = phi_min
    while phi <= phi_max + 1e-9:
        y = at(0, phi)[1]
        svg.line((left, y), (right, y), stroke="#d5dbe1", width=0.8)
        svg.text((left - 6, y + 4), f"{phi:g}°", size=11, anchor="end", fill=MUTED)
        phi += phi_step
    d_step = _nice_step(d_max, 8)
    tick = 0.0
    while tick <= d_max + 1e-12:
        x = at(tick, phi_min)[0]
        svg.line((x, bottom), (x, bottom + 4), stroke=INK, width=1)
        svg.text((x, bottom + 17), f"{tick:.3f}".rstrip("0").rstrip(".") if tick else "0",
                 size=11, anchor="middle", fill=MUTED)
        tick += d_step
    svg.line((left, bottom), (right, bottom), stroke=INK, width=1.2)
    svg.line((left, top), (left, bottom), stroke=INK, width=1.2)
    svg.text(((left + right) / 2, bottom + 34), "bump height d [m]", size=12, anchor="middle")
    svg.raw(
        f'<text x="16" y="{_fmt((top + bottom) / 2)}" font-size="12" text-anchor="middle" '
        f'fill="{INK}" {FONT} transform="rotate(-90 16 {_fmt((top + bottom) / 2)})">'
        "tilt after the bump ϕ2 [°]</text>"
    )

    svg.polyline([at(d, p) for d, p in zip(heights, other)], stroke=OTHER_SIDE, width=1.6,
                 dash="6 4", role="curve-other-side")
    svg.polyline([at(d, p) for d, p in zip(heights, worse)], stroke=CURVE, width=2.4,
                 role="curve-worse-side")
    if simulation_curve is not None:
        svg.polyline(
            [at(d, p) for d, p in zip(simulation_curve["bump_height_m"], simulation_curve["phi2_deg"])],
            stroke=SIMULATION, width=2.0, dash="2 3", role="curve-simulation",
        )

    design = result.design_bump_height_m
    svg.line(at(design, phi_min), at(design, phi_max), stroke=INK, width=1.2, dash="4 3")
    design_point = at(design, result.phi2_deg)
    svg.add("circle", cx=_fmt(design_point[0]), cy=_fmt(design_point[1]), r="5", fill=CURVE,
            stroke="#ffffff", stroke_width="1.5", class_="design-point")
    svg.text((design_point[0] + 8, design_point[1] + 16),
             f"design bump {design:.3f} m: "
             + ("rolls over" if result.rollover else f"ϕ2 {result.phi2_deg:.1f}°"), size=11)
    critical = result.critical_bump_height_m
    if critical is not None and critical <= d_max:
        point = at(critical, 90.0)
        svg.add("rect", x=_fmt(point[0] - 5), y=_fmt(point[1] - 5), width="10", height="10",
                fill=AXIS, stroke="#ffffff", stroke_width="1.5", class_="critical-point",
                transform=f"rotate(45 {_fmt(point[0])} {_fmt(point[1])})")
        svg.text((point[0] - 8, point[1] - 8), f"critical {critical:.3f} m", size=11,
                 anchor="end", fill=AXIS, weight="bold")

    # Legend, below the axis label so it never covers the curve.
    legend_y = height - 8
    drawn = _drawn_side(result)
    if result.worse_side == "either":
        entries = [(CURVE, None, "bump under either side (both alike)")]
    else:
        entries = [(CURVE, None, f"bump under the {drawn} side (worse)"),
                   (OTHER_SIDE, "6 4", f"bump under the {'left' if drawn == 'right' else 'right'} side")]
    if simulation_curve is not None:
        entries.append((SIMULATION, "2 3", "multibody simulation"))
    x = left
    for colour, dash, words in entries:
        svg.line((x, legend_y - 4), (x + 26, legend_y - 4), stroke=colour, width=2.4, dash=dash)
        svg.text((x + 32, legend_y), words, size=11)
        x += 40 + 6.4 * len(words)
    return svg.render()


# Every simulated point is a run of a few milliseconds, so the simulation gets a coarser
# grid than the analytic curve.
SIMULATION_SAMPLES = 16


SCREEN_SIZES = {"rear_view": (560, 360), "plan_view": (720, 260), "tilt_curve": (720, 330)}
# Smaller canvases for print: the same text sizes then read larger on a narrow A4 column.
PRINT_SIZES = {"rear_view": (430, 330), "plan_view": (560, 240), "tilt_curve": (640, 290)}


def assessment_pictures(trailer, cargo, result, formulation: str = "exact",
                        simulate: bool = False, sizes: dict | None = None) -> dict[str, str]:
    """All three pictures of one assessment, keyed rear_view, plan_view, tilt_curve.

    ``trailer`` and ``cargo`` are rollover_core's TrailerType and Cargo; ``result`` is the
    Assessment that ``assess`` returned for them (or its stored dict as attributes).
    ``simulate`` adds the multibody simulation's curve, a few milliseconds per point, so
    it is for the saved assessment rather than the live form. ``sizes`` maps each picture to its canvas (width, height) in pixels.
    """
    sizes = {**SCREEN_SIZES, **(sizes or {})}
    from rollover_core.unit import assemble_unit

    unit = assemble_unit(trailer, cargo)
    heights = curve_bump_heights(result)
    curve = tilt_curve(trailer, cargo, heights, formulation=formulation)
    simulated = None
    if simulate:
        coarse = curve_bump_heights(result, samples=SIMULATION_SAMPLES)
        simulated = simulated_tilt_curve(trailer, cargo, coarse, side=_drawn_side(result))
    return {
        "rear_view": rear_view_svg(trailer, cargo, unit, result, *sizes["rear_view"]),
        "plan_view": plan_view_svg(trailer, cargo, unit, result, *sizes["plan_view"]),
        "tilt_curve": tilt_curve_svg(curve, result, simulated, *sizes["tilt_curve"]),
    }


__all__: Sequence[str] = (
    "assessment_pictures",
    "curve_bump_heights",
    "plan_view_svg",
    "PRINT_SIZES",
    "SCREEN_SIZES",
    "rear_view_svg",
    "tilt_curve_svg",
)
