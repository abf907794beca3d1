"""The one style of every data chart: colours, text sizes, figure sizes, axis labels.

Text sizes are in points at the figure's own size. The figures are about as wide as where
they are shown (the result column of a page, the 182 mm text column of the A4 report), so
the smallest text, 8.5 pt here, prints at 8 pt or more. This module imports no matplotlib,
so the hand-drawn pictures can share its colours without loading it.
"""

from __future__ import annotations

from dataclasses import dataclass

# Colours are always paired with words, line styles or markers, so nothing depends on colour.
INK = "#1f2933"
MUTED = "#52606d"
GRID = "#d5dbe1"
CURVE = "#0b4f9c"
OTHER_CURVE = "#7b93b0"
SIMULATION = "#7c2d9c"
ALARM = "#c81e1e"
SAFE_BAND = "#e3f9e5"
CRITICAL_BAND = "#fff3c4"
UNSAFE_BAND = "#ffe3e3"
SAFE_WORDS = "#207227"
CRITICAL_WORDS = "#8d6e00"
SERIES = (CURVE, ALARM, SIMULATION, "#2f855a", OTHER_CURVE, "#b7791f")
FONT_FAMILY = "DejaVu Sans"

SMALLEST_TEXT_PT = 8.5
"""The smallest text of any chart [pt]: tick labels, legends, notes."""
TEXT_PT = 9.0
"""Axis labels and annotations [pt]."""
TITLE_PT = 10.0

RC = {
    "font.family": FONT_FAMILY,
    "font.size": TEXT_PT,
    "axes.titlesize": TITLE_PT,
    "axes.labelsize": TEXT_PT,
    "xtick.labelsize": SMALLEST_TEXT_PT,
    "ytick.labelsize": SMALLEST_TEXT_PT,
    "legend.fontsize": SMALLEST_TEXT_PT,
    "figure.titlesize": TITLE_PT,
    "text.color": INK,
    "axes.labelcolor": INK,
    "axes.edgecolor": INK,
    "axes.linewidth": 0.9,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.grid": True,
    "axes.axisbelow": True,
    "axes.prop_cycle": f"cycler('color', {list(SERIES)!r})",
    "grid.color": GRID,
    "grid.linewidth": 0.6,
    "xtick.color": INK,
    "ytick.color": INK,
    "lines.linewidth": 1.8,
    "legend.frameon": False,
    "mathtext.default": "regular",
    # Text stays text: searchable, readable by screen readers, sized by the page's font.
    "svg.fonttype": "none",
    # The same chart gives the same SVG, run after run.
    "svg.hashsalt": "rollover-charts",
}


@dataclass(frozen=True)
class Size:
    """A chart's figure size [in]."""

    width_in: float
    height_in: float


SCREEN = Size(7.0, 3.9)
"""On a page: the result column is about 650 px (6.8 in) wide on a 1366 px screen."""
PRINT = Size(7.0, 3.2)
"""On the A4 report, whose text column is 182 mm (7.17 in) wide."""


def axis_label(quantity: str, unit: str) -> str:
    """'drop height d [m]': every axis names its unit."""
    if not unit:
        raise ValueError(f"the axis {quantity!r} needs a unit ('-' for a ratio)")
    return f"{quantity} [{unit}]"


def label_axes(axes, x: tuple[str, str], y: tuple[str, str]) -> None:
    """Label both axes as (quantity, unit) pairs."""
    axes.set_xlabel(axis_label(*x))
    axes.set_ylabel(axis_label(*y))
