"""Where a drawn SVG's labels and curves lie, read back from the SVG alone.

A label's box is estimated from its font size and its number of characters, on the
generous side (0.6 em a character and 0.1 em more, where DejaVu Sans averages 0.5; 0.8 em
above the baseline and 0.25 em below), so that
a label the check passes also clears its neighbours as a browser or WeasyPrint draws it.
A plotted curve is any line, polyline, arc path or stroked polygon of a hand-drawn
picture, and any path or marker of a chart whose group names what it shows (``mark``).
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass

SVG = "{http://www.w3.org/2000/svg}"

CHARACTER_EM = 0.6
EXTRA_EM = 0.1
ASCENT_EM = 0.8
DESCENT_EM = 0.25
STEP_PX = 1.0
"""Curves are tested at points this close together [SVG units]."""

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


@dataclass(frozen=True)
class Box:
    left: float
    top: float
    right: float
    bottom: float

    def overlaps(self, other: Box) -> bool:
        return (self.left < other.right and other.left < self.right
                and self.top < other.bottom and other.top < self.bottom)

    def holds(self, x: float, y: float, pad: float = 0.0) -> bool:
        return self.left - pad <= x <= self.right + pad and self.top - pad <= y <= self.bottom + pad


@dataclass(frozen=True)
class Label:
    words: str
    box: Box


def _size(element: ET.Element) -> float:
    return float(str(element.get("font-size")).removesuffix("px"))


def _rotation(element: ET.Element) -> float:
    """The text's rotation [°, counter-clockwise on the page]."""
    found = re.search(rf"rotate\(({_NUMBER})", element.get("transform") or "")
    return -float(found.group(1)) if found else 0.0


def _position(element: ET.Element) -> tuple[float, float]:
    if element.get("x") is not None:
        return float(element.get("x")), float(element.get("y"))
    found = re.search(rf"translate\(({_NUMBER})[ ,]+({_NUMBER})\)", element.get("transform") or "")
    return float(found.group(1)), float(found.group(2))


def labels(svg: str) -> list[Label]:
    """Every text of the picture with the box it takes."""
    found = []
    for element in ET.fromstring(svg).iter(f"{SVG}text"):
        words = "".join(element.itertext())
        if not words.strip():
            continue
        size = _size(element)
        x, y = _position(element)
        width = (CHARACTER_EM * len(words) + EXTRA_EM) * size
        anchor = element.get("text-anchor") or "start"
        start = {"start": 0.0, "middle": -width / 2.0, "end": -width}[anchor]
        along = (start, start + width)
        across = (-ASCENT_EM * size, DESCENT_EM * size)
        angle = _rotation(element)
        if abs(angle) < 1e-6:
            box = Box(x + along[0], y + across[0], x + along[1], y + across[1])
        elif abs(abs(angle) - 90.0) < 1e-6:
            # Turned a quarter: the text runs up (90°) or down (-90°) the page from (x, y).
            sign = 1.0 if angle > 0 else -1.0
            ys = sorted((y - sign * along[0], y - sign * along[1]))
            xs = sorted((x + sign * across[0], x + sign * across[1]))
            box = Box(xs[0], ys[0], xs[1], ys[1])
        else:
            raise AssertionError(f"a label turned by {angle}°: {words!r}")
        found.append(Label(words, box))
    return found


def _parents(root: ET.Element) -> dict[ET.Element, ET.Element]:
    return {child: parent for parent in root.iter() for child in parent}


def _classes(element: ET.Element) -> set[str]:
    return set((element.get("class") or "").split())


def _clip_boxes(root: ET.Element) -> dict[str, Box]:
    boxes = {}
    for clip in root.iter(f"{SVG}clipPath"):
        rect = clip.find(f"{SVG}rect")
        if rect is not None:
            x, y = float(rect.get("x")), float(rect.get("y"))
            boxes[clip.get("id")] = Box(x, y, x + float(rect.get("width")), y + float(rect.get("height")))
    return boxes


def _filled_in(points: list[tuple[float, float]], closed: bool = False) -> list[tuple[float, float]]:
    if closed and points:
        points = points + [points[0]]
    dense = list(points[:1])
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        steps = max(1, int(math.hypot(x1 - x0, y1 - y0) / STEP_PX) + 1)
        dense += [(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps) for i in range(1, steps + 1)]
    return dense


def _arc_points(start, end, radius, large, sweep) -> list[tuple[float, float]]:
    """An SVG circular arc's points (the endpoint parametrisation of the SVG spec)."""
    (x1, y1), (x2, y2) = start, end
    mx, my = (x1 - x2) / 2.0, (y1 - y2) / 2.0
    half = math.hypot(mx, my)
    if half == 0.0:
        return [start]
    radius = max(radius, half)
    factor = math.sqrt(max(radius * radius - half * half, 0.0)) / half
    if large == sweep:
        factor = -factor
    cx, cy = (x1 + x2) / 2.0 + factor * my, (y1 + y2) / 2.0 - factor * mx
    a1, a2 = math.atan2(y1 - cy, x1 - cx), math.atan2(y2 - cy, x2 - cx)
    turn = a2 - a1
    if sweep and turn < 0:
        turn += 2 * math.pi
    if not sweep and turn > 0:
        turn -= 2 * math.pi
    steps = max(2, int(abs(turn) * radius / STEP_PX) + 1)
    return [(cx + radius * math.cos(a1 + turn * i / steps), cy + radius * math.sin(a1 + turn * i / steps))
            for i in range(steps + 1)]


def _path_points(d: str) -> list[tuple[float, float]]:
    """The points of a path of M, L, A and z commands (absolute), the way matplotlib and the
    hand-drawn pictures write them; Bézier pieces by their end and control points."""
    points: list[tuple[float, float]] = []
    segment: list[tuple[float, float]] = []
    tokens = re.findall(rf"[MLACZz]|{_NUMBER}", d)
    index, command = 0, "M"
    while index < len(tokens):
        token = tokens[index]
        if token in "MLACZz":
            command = token
            index += 1
            if command in "Zz":
                points += _filled_in(segment, closed=True)
                segment = []
            continue
        if command == "A":
            radius, _, _, large, sweep, x, y = (float(v) for v in tokens[index:index + 7])
            index += 7
            segment += _arc_points(segment[-1], (x, y), radius, int(large), int(sweep))[1:]
            continue
        count = 6 if command == "C" else 2
        values = [float(v) for v in tokens[index:index + count]]
        index += count
        if command == "M":
            points += _filled_in(segment)
            segment = [(values[0], values[1])]
            command = "L"
        else:
            segment += [(values[i], values[i + 1]) for i in range(0, len(values), 2)]
    return points + _filled_in(segment)


def _pairs(text: str) -> list[tuple[float, float]]:
    values = [float(v) for v in re.findall(_NUMBER, text)]
    return list(zip(values[::2], values[1::2]))


def curves(svg: str) -> list[tuple[str, list[tuple[float, float]]]]:
    """Every plotted curve, line and marker of the picture as (its name, its points inside
    its clip); the name is its group's class, or its own, or its tag."""
    root = ET.fromstring(svg)
    parents = _parents(root)
    clips = _clip_boxes(root)
    markers = {element.get("id"): max((max(abs(x), abs(y)) for x, y in _pairs(element.get("d"))), default=0.0)
               for element in root.iter(f"{SVG}path") if element.get("id")}
    chart = "chart" in _classes(root)

    def ancestry(element):
        while element is not None:
            yield element
            element = parents.get(element)

    def marked(element) -> bool:
        return any(_classes(e) for e in ancestry(element) if e is not root)

    def clip_of(element) -> Box | None:
        for e in ancestry(element):
            found = re.search(r"url\(#([^)]+)\)", e.get("clip-path") or "")
            if found:
                return clips.get(found.group(1))
        return None

    def name_of(element) -> str:
        for e in ancestry(element):
            if e is not root and _classes(e):
                return " ".join(sorted(_classes(e)))
        return element.tag.removeprefix(SVG)

    found = []
    for element in root.iter():
        tag = element.tag.removeprefix(SVG)
        if any(e.tag == f"{SVG}defs" for e in ancestry(element)):
            continue
        if chart and not marked(element):
            continue
        drawn: list[tuple[float, float]] = []
        if tag == "line":
            drawn = _filled_in([(float(element.get("x1")), float(element.get("y1"))),
                                (float(element.get("x2")), float(element.get("y2")))])
        elif tag == "polyline":
            drawn = _filled_in(_pairs(element.get("points")))
        elif tag == "polygon" and element.get("stroke") not in (None, "none"):
            drawn = _filled_in(_pairs(element.get("points")), closed=True)
        elif tag == "path" and (chart or element.get("fill") == "none"):
            drawn = _path_points(element.get("d"))
        elif tag == "use":
            reach = markers.get((element.get("href") or "").removeprefix("#"), 0.0)
            x, y = float(element.get("x")), float(element.get("y"))
            drawn = [(x + dx * reach, y + dy * reach) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]
        clip = clip_of(element)
        inside = [p for p in drawn if clip is None or clip.holds(*p)]
        if inside:
            found.append((name_of(element), inside))
    return found


def picture_box(svg: str) -> Box:
    left, top, width, height = (float(v) for v in ET.fromstring(svg).get("viewBox").split())
    return Box(left, top, left + width, top + height)


def label_problems(svg: str, pad: float = 0.5) -> list[str]:
    """The labels that cover another label or a curve, or run off the picture."""
    found = labels(svg)
    drawn = curves(svg)
    frame = picture_box(svg)
    problems = []
    for index, label in enumerate(found):
        box = label.box
        if not (frame.left <= box.left and box.right <= frame.right and frame.top <= box.top
                and box.bottom <= frame.bottom):
            problems.append(f"{label.words!r} runs off the picture")
        problems += [f"{label.words!r} covers {name}" for name, points in drawn
                     if any(box.holds(x, y, pad) for x, y in points)]
        problems += [f"{label.words!r} covers {other.words!r}" for other in found[index + 1:]
                     if box.overlaps(other.box)]
    return problems
