"""The spread of ϕ2 under the declared CG's tolerances: a histogram of the Monte Carlo samples."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from charts import style
from charts.bands import TOP_DEG, tilt_bands
from charts.drawing import mark, movable, new_figure, render
from charts.style import SCREEN, Size, label_axes


@dataclass(frozen=True)
class Phi2Spread:
    """Sampled ϕ2 at the design drop, binned: ``edges_deg`` (one more than ``counts``) [°];
    the declared cargo's and the worst corner's ϕ2 [°], the probabilities [-]."""

    edges_deg: Sequence[float]
    counts: Sequence[int]
    safety_margin_deg: float
    nominal_phi2_deg: float
    worst_phi2_deg: float
    p_rollover: float
    p_below_margin: float
    samples: int


def _description(spread: Phi2Spread) -> str:
    return (f"Histogram of phi2 at the design drop over {spread.samples} samples of the centre of gravity "
            f"and mass within their tolerances, in {len(spread.counts)} bins from {spread.edges_deg[0]:.1f} to "
            f"{spread.edges_deg[-1]:.1f} degrees; a rollover counts as 90 degrees. The declared cargo tilts to "
            f"{spread.nominal_phi2_deg:.1f} degrees, the worst corner of the tolerances to "
            f"{spread.worst_phi2_deg:.1f}. The required margin ends at {90.0 - spread.safety_margin_deg:g} degrees. "
            f"Probability of rollover {spread.p_rollover:.1%}, of a margin below the required one "
            f"{spread.p_below_margin:.1%}.")


def _marks(spread: Phi2Spread) -> list[tuple[str, float, str]]:
    """The words above the bars: the bands at their edges, the declared and the worst ϕ2."""
    threshold = 90.0 - spread.safety_margin_deg
    return [("critical", threshold, style.CRITICAL_WORDS), ("rollover", 90.0, style.ALARM),
            (f"declared {spread.nominal_phi2_deg:.1f}°", spread.nominal_phi2_deg, style.INK),
            (f"worst corner {spread.worst_phi2_deg:.1f}°", min(spread.worst_phi2_deg, TOP_DEG), style.ALARM)]


def phi2_histogram_chart(spread: Phi2Spread, size: Size = SCREEN) -> str:
    """The histogram as inline SVG, with the bands, the required margin, the declared and
    the worst ϕ2 marked."""
    edges = [float(e) for e in spread.edges_deg]
    threshold = 90.0 - spread.safety_margin_deg
    left = min(edges[0], threshold, spread.worst_phi2_deg) - 1.0
    right = max(min(edges[-1], 90.0), spread.worst_phi2_deg, threshold) + 1.5
    if spread.worst_phi2_deg >= 90.0:
        # Room right of the rollover line for its word, which would cross the required
        # margin's line on its left when the two are close.
        right = TOP_DEG
    right = min(right, TOP_DEG)
    with new_figure(size) as figure:
        axes = figure.add_subplot()
        axes.set_xlim(left, right)
        tilt_bands(axes, left, spread.safety_margin_deg, tilt_on_x=True, named=False)
        widths = [high - low for low, high in zip(edges, edges[1:])]
        bars = axes.bar(edges[:-1], list(spread.counts), width=widths, align="edge", color=style.CURVE,
                        edgecolor="white", linewidth=0.5, zorder=2)
        for rectangle in bars.patches:
            mark(rectangle, "histogram-bar")
        mark(axes.axvline(threshold, color=style.CRITICAL_WORDS, linewidth=1.4), "required-margin")
        mark(axes.axvline(spread.nominal_phi2_deg, color=style.INK, linewidth=1.0, linestyle=(0, (4, 3))),
             "declared")
        mark(axes.axvline(min(spread.worst_phi2_deg, TOP_DEG), color=style.ALARM, linewidth=1.2,
                          linestyle=(0, (1.5, 2))), "worst-corner")
        top = max(spread.counts) if spread.counts else 1
        # The bars fill the lower two thirds; the words stand above them, clear of the lines.
        axes.set_ylim(0, top * 1.5)
        # A band's word only where its edge is on the axis.
        for words, at, colour in (mark_ for mark_ in _marks(spread) if left <= mark_[1] <= right):
            movable(axes.annotate(words, (at, 1.0), xycoords=("data", "axes fraction"), xytext=(-4, -3),
                                  textcoords="offset points", ha="right", va="top", color=colour,
                                  fontsize=style.SMALLEST_TEXT_PT),
                    *[(dx, dy, ha, "top") for dy in (-3, -15, -27, -39) for dx, ha in ((-4, "right"), (4, "left"))])
        axes.set_title(f"P(rollover) {spread.p_rollover:.1%} · P(margin < {spread.safety_margin_deg:g}°) "
                       f"{spread.p_below_margin:.1%} · {spread.samples} samples", loc="left",
                       fontsize=style.SMALLEST_TEXT_PT, color=style.MUTED)
        label_axes(axes, x=("tilt after the design drop ϕ2", "°"), y=("samples", "-"))
        return render(figure, "Tilt after the design drop under the CG tolerances", _description(spread))
