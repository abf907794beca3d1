"""A sweep: tilt angles against one swept variable, as the thesis' Figures 3-1 to 3-13."""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from typing import Sequence

from charts import style
from charts.drawing import mark, new_figure, render
from charts.style import Size, label_axes

LINE_STYLES = {
    "solid": {"linestyle": "-"},
    "dashed": {"linestyle": (0, (6, 4))},
    "points": {"linestyle": (0, (1.5, 2.5)), "marker": "o", "markersize": 3.2},
}


@dataclass(frozen=True)
class Series:
    """One curve: its legend words, its values [°], and one of LINE_STYLES."""

    label: str
    values_deg: Sequence[float]
    line: str = "solid"


@dataclass(frozen=True)
class Sweep:
    """The swept variable as (quantity, unit) with its values, the curves, and the title;
    ``note`` (the values held fixed) is set small under the title, wrapped to fit."""

    variable: tuple[str, str]
    values: Sequence[float]
    series: Sequence[Series]
    title: str
    note: str = ""


SIZE = Size(7.0, 4.6)
NOTE_CHARACTERS = 100
"""The fixed values' line wraps at this many characters, so it fits the figure's width."""


def sweep_chart(sweep: Sweep, size: Size = SIZE) -> str:
    """The sweep as SVG, with the 90° rollover line."""
    with new_figure(size) as figure:
        axes = figure.add_subplot()
        x = [float(v) for v in sweep.values]
        for index, series in enumerate(sweep.series):
            colour = style.SERIES[index % len(style.SERIES)]
            mark(axes.plot(x, list(series.values_deg), color=colour, label=series.label,
                           **LINE_STYLES[series.line])[0], f"series-{index}")
        axes.axhline(90.0, color=style.INK, linewidth=0.9, linestyle=(0, (1, 2)))
        axes.annotate("90°: rollover", (1.0, 90.0), xycoords=("axes fraction", "data"),
                      xytext=(-4, 3), textcoords="offset points", ha="right",
                      fontsize=style.SMALLEST_TEXT_PT)
        label_axes(axes, x=sweep.variable, y=("tilt angle", "°"))
        axes.set_xlim(min(x), max(x))
        axes.legend(loc="best")
        title = sweep.title
        if sweep.note:
            title += "\n" + "\n".join(textwrap.wrap(sweep.note, NOTE_CHARACTERS))
        axes.set_title(title, loc="left", fontsize=style.SMALLEST_TEXT_PT)
        description = f"{sweep.title}. " + "; ".join(s.label for s in sweep.series) + (
            f". Fixed: {sweep.note}." if sweep.note else "."
        )
        return render(figure, sweep.title, description)
