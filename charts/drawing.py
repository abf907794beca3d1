"""From a matplotlib figure to one self-contained inline ``<svg>`` the pages can embed.

matplotlib's SVG carries a ``<style>`` element, ``style`` attributes and ids such as
``figure_1`` that every chart repeats. A page's content security policy blocks inline
styles without its nonce, and two charts on one page must not share ids, so ``render``
turns every style into presentation attributes, drops the ids nothing refers to, and
prefixes the rest with a name of the chart's own.
"""

from __future__ import annotations

import hashlib
import io
import re
import threading
import xml.etree.ElementTree as ET
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from charts import style
from charts.style import Size

SVG_NS = "http://www.w3.org/2000/svg"
XLINK_HREF = "{http://www.w3.org/1999/xlink}href"

ROLE_PREFIX = "role--"
"""gids starting with this name what an element shows; they become its class."""

# matplotlib keeps style settings and its font cache in process-wide state: one chart at a
# time, whichever thread of the server asks.
_LOCK = threading.RLock()

# CSS properties matplotlib writes that SVG also accepts as presentation attributes.
_PRESENTATION = {
    "fill", "fill-opacity", "fill-rule", "stroke", "stroke-width", "stroke-opacity",
    "stroke-linecap", "stroke-linejoin", "stroke-miterlimit", "stroke-dasharray",
    "stroke-dashoffset", "opacity", "font-family", "font-size", "font-style", "font-weight",
    "font-variant", "text-anchor", "dominant-baseline", "clip-path", "visibility", "display",
}
_REFERENCE = re.compile(r"url\(#([^)]+)\)")


@contextmanager
def new_figure(size: Size) -> Iterator:
    """A matplotlib Figure in the charts' style, laid out so that no text is cut.

    Draw and ``render`` inside the ``with`` block: the style applies while it is open."""
    import matplotlib
    from matplotlib.figure import Figure

    with _LOCK, matplotlib.rc_context(style.RC):
        yield Figure(figsize=(size.width_in, size.height_in), layout="constrained")


def mark(artist, role: str):
    """Name what an artist shows; it becomes the class of its SVG group."""
    artist.set_gid(ROLE_PREFIX + role)
    return artist


def movable(text, *places):
    """Let a label move to the first of ``places`` where it covers no curve, line or marker
    and no other label, inside its axes (see :func:`keep_labels_clear`). A place is
    ``(x, y, ha, va)``: offset points for an annotation, the text's own coordinates for
    a text. The first place is the preferred one, and the one kept when none is clear."""
    text.chart_places = places
    return text


AROUND_A_POINT = tuple((dx, dy, "left" if dx > 0 else "right", "baseline")
                       for dy in (6, -14, 18, -26, 30, -38, -50, -62) for dx in (-8, 8))
"""Places for a label beside a marked point, in offset points, nearest first."""
BESIDE_THE_FOOT = tuple((dx, dy, "left" if dx > 0 else "right", "baseline")
                        for dy in (4, 16, 28, 40) for dx in (4, -4))
"""Places for a label at the foot of a vertical line, in offset points."""


def _place(text, place) -> None:
    x, y, ha, va = place
    if hasattr(text, "xyann"):
        text.xyann = (x, y)
    else:
        text.set_position((x, y))
    text.set_horizontalalignment(ha)
    text.set_verticalalignment(va)


def _line_points(axes):
    """Every line's points in display coordinates, each segment filled in at 2 px or
    closer, and each marker as the square it fills, so that a label box can be tested
    against the lines as drawn."""
    import numpy as np

    points = []
    for line in axes.get_lines():
        if not line.get_visible():
            continue
        xy = line.get_transform().transform(np.asarray(line.get_xydata(), dtype=float))
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if len(xy) == 0:
            continue
        points.append(xy)
        if line.get_marker() not in (None, "None", "none", "", " "):
            reach = line.get_markersize() / 2.0 * axes.figure.dpi / 72.0
            points += [xy + (dx * reach, dy * reach) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]
        if line.get_linestyle() in ("None", "none", "", " "):
            continue
        for (x0, y0), (x1, y1) in zip(xy[:-1], xy[1:]):
            steps = int(max(abs(x1 - x0), abs(y1 - y0)) / 2.0) + 1
            t = np.linspace(0.0, 1.0, steps + 1)[:, None]
            points.append((1 - t) * (x0, y0) + t * (x1, y1))
    return np.concatenate(points) if points else np.empty((0, 2))


def _hits(box, points, pad: float = 2.0) -> bool:
    if len(points) == 0:
        return False
    inside = ((points[:, 0] >= box.x0 - pad) & (points[:, 0] <= box.x1 + pad)
              & (points[:, 1] >= box.y0 - pad) & (points[:, 1] <= box.y1 + pad))
    return bool(inside.any())


CHARACTER_EM = 0.6
"""A label is taken as at least 0.6 em a character and 0.1 em wide (DejaVu Sans averages
0.5), so that it also clears its neighbours where the text is drawn wider than measured
here (another font, a browser's or WeasyPrint's own)."""


def _generous_box(text, renderer):
    """The text's box as drawn, widened from its anchor to the generous estimate."""
    from matplotlib.transforms import Bbox

    box = text.get_window_extent(renderer)
    em = text.get_fontsize() * text.figure.dpi / 72.0
    width = (CHARACTER_EM * len(text.get_text().split("\n")[0]) + 0.1) * em
    if text.get_rotation() % 180 != 0:
        return box
    # A little taller too, for a browser's line box.
    box = Bbox.from_extents(box.x0, box.y0 - 0.1 * em, box.x1, box.y1 + 0.1 * em)
    if width <= box.width:
        return box
    ha = text.get_horizontalalignment()
    left = box.x0 if ha == "left" else box.x1 - width if ha == "right" else (box.x0 + box.x1 - width) / 2.0
    return Bbox.from_extents(min(box.x0, left), box.y0, max(box.x1, left + width), box.y1)


def _text_boxes(axes, renderer, texts):
    return [_generous_box(text, renderer) for text in texts if text.get_visible() and text.get_text()]


def _renderer(figure):
    """A renderer that measures text as the figure will draw it (the layout done first)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not hasattr(figure.canvas, "get_renderer"):
        FigureCanvasAgg(figure)
    figure.draw_without_rendering()
    return figure.canvas.get_renderer()


def keep_labels_clear(figure) -> None:
    """Move each movable label (:func:`movable`) to its first place that covers no line and
    no label placed before it; the layout is done first, so that places are final."""
    renderer = _renderer(figure)
    for axes in figure.axes:
        points = _line_points(axes)
        frame = axes.get_window_extent(renderer)
        texts = list(axes.texts)
        placed = _text_boxes(axes, renderer, [t for t in texts if not hasattr(t, "chart_places")])
        for text in (t for t in texts if hasattr(t, "chart_places")):
            for place in _places_nearest_first(text):
                _place(text, place)
                box = _generous_box(text, renderer)
                if (not _hits(box, points) and not any(box.overlaps(other) for other in placed)
                        and frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1):
                    break
            else:
                _place(text, text.chart_places[0])
            placed.append(_generous_box(text, renderer))


def _places_nearest_first(text):
    """A label's own places, then each of them slid sideways, nearest first: where a line
    or the frame closes both sides of a point, the label moves along to where there is room
    (offset points for an annotation, axes fractions for a text at the axes' edge)."""
    yield from text.chart_places
    steps = [12.0 * i for i in range(1, 41)] if hasattr(text, "xyann") else [0.04 * i for i in range(1, 25)]
    for step in steps:
        for x, y, ha, va in text.chart_places:
            yield (x + step, y, ha, va)
            yield (x - step, y, ha, va)


def label_collisions(figure) -> list[str]:
    """The labels of a drawn figure that cover a line or another label (for the tests)."""
    renderer = _renderer(figure)
    problems = []
    for axes in figure.axes:
        points = _line_points(axes)
        texts = [t for t in axes.texts if t.get_visible() and t.get_text()]
        boxes = _text_boxes(axes, renderer, texts)
        for index, (text, box) in enumerate(zip(texts, boxes)):
            if _hits(box, points, pad=0.0):
                problems.append(f"{text.get_text()!r} covers a line")
            problems += [f"{text.get_text()!r} covers {other.get_text()!r}"
                         for other, other_box in zip(texts[index + 1:], boxes[index + 1:]) if box.overlaps(other_box)]
    return problems


def render(figure, title: str, description: str, css_class: str = "picture chart") -> str:
    """The figure as an inline SVG string with ``<title>`` and ``<desc>``."""
    keep_labels_clear(figure)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="svg", metadata={"Date": None, "Creator": None, "Format": None,
                                                   "Type": None})
    raw = buffer.getvalue()
    root = ET.fromstring(raw)
    _inline_styles(root)
    _rename_ids(root, "chart-" + hashlib.sha1(raw).hexdigest()[:10])
    root.attrib.pop("version", None)
    # Sized in CSS pixels like the hand-drawn pictures: 1 pt of the figure is 4/3 px.
    for name in ("width", "height"):
        root.set(name, _points_to_pixels(root.get(name)))
    root.set("role", "img")
    root.set("class", css_class)
    root.set("preserveAspectRatio", "xMidYMid meet")
    title_element = ET.Element(f"{{{SVG_NS}}}title")
    title_element.text = title
    desc_element = ET.Element(f"{{{SVG_NS}}}desc")
    desc_element.text = description
    root.insert(0, desc_element)
    root.insert(0, title_element)
    # Plain names and an explicit xmlns, so that no prefix registered in ElementTree by
    # another library in the process (WeasyPrint's SVG reader has its own) can creep in.
    for element in root.iter():
        element.tag = element.tag.rsplit("}", 1)[-1]
    root.set("xmlns", SVG_NS)
    return ET.tostring(root, encoding="unicode")


def _points_to_pixels(length: str) -> str:
    if not length.endswith("pt"):
        raise ValueError(f"matplotlib's SVG length {length!r} is not in points")
    return f"{float(length[:-2]) * 4.0 / 3.0:.1f}".rstrip("0").rstrip(".")


def write(svg: str, path: str | Path) -> None:
    """A chart as a standalone SVG file."""
    Path(path).write_text('<?xml version="1.0" encoding="utf-8"?>\n' + svg + "\n", encoding="utf-8")


def _style_pairs(text: str) -> list[tuple[str, str]]:
    pairs = []
    for declaration in text.split(";"):
        name, sep, value = declaration.partition(":")
        if sep:
            pairs.append((name.strip(), value.strip()))
    return pairs


def _inline_styles(root: ET.Element) -> None:
    for parent in list(root.iter()):
        for child in list(parent):
            tag = child.tag.rsplit("}", 1)[-1]
            if tag == "metadata":
                parent.remove(child)
            elif tag == "style":
                # matplotlib's only rule is '*{stroke-linejoin: round; stroke-linecap: butt}':
                # inherited attributes on the root do the same.
                for name, value in _style_pairs((child.text or "").split("{", 1)[-1].rstrip("} \n")):
                    if name in _PRESENTATION:
                        root.set(name, value)
                parent.remove(child)
    for element in root.iter():
        text = element.attrib.pop("style", None)
        if not text:
            continue
        for name, value in _style_pairs(text):
            if name in _PRESENTATION:
                element.set(name, value)


def _rename_ids(root: ET.Element, prefix: str) -> None:
    referenced = set()
    for element in root.iter():
        href = element.attrib.pop(XLINK_HREF, None)
        if href is not None:
            element.set("href", href)
        href = element.get("href")
        if href and href.startswith("#"):
            referenced.add(href[1:])
        for value in element.attrib.values():
            referenced.update(_REFERENCE.findall(value))
    for element in root.iter():
        gid = element.attrib.pop("id", None)
        if gid is None:
            continue
        if gid.startswith(ROLE_PREFIX):
            classes = (element.get("class", "") + " " + gid[len(ROLE_PREFIX):]).strip()
            element.set("class", classes)
        elif gid in referenced:
            element.set("id", f"{prefix}-{gid}")
    for element in root.iter():
        href = element.get("href")
        if href and href.startswith("#"):
            element.set("href", f"#{prefix}-{href[1:]}")
        for name, value in element.attrib.items():
            if "url(#" in value:
                element.set(name, _REFERENCE.sub(lambda m: f"url(#{prefix}-{m.group(1)})", value))
