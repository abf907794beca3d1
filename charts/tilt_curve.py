"""The tilt curve of an assessment: ϕ2 against the drop height, for a drop under either side."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from charts import style
from charts.bands import TOP_DEG, tilt_bands, tilt_bottom
from charts.drawing import AROUND_A_POINT, mark, movable, new_figure, render
from charts.style import PRINT, SCREEN, Size, label_axes

__all__ = ["PRINT", "SCREEN", "TiltCurve", "tilt_curve_chart"]


@dataclass(frozen=True)
class TiltCurve:
    """What the tilt curve shows, in the units of the assessment.

    ``drop_heights_m`` [m] with ``phi2_worse_deg`` and ``phi2_other_deg`` [°] for the drop
    under the worse and the other side; optionally the multibody simulation's ϕ2 on its own
    coarser grid; and the assessment's design drop, its ϕ2, the critical drop height
    (None when no drop up to 1 m tips the unit) and the safety margin.
    """

    drop_heights_m: Sequence[float]
    phi2_worse_deg: Sequence[float]
    phi2_other_deg: Sequence[float]
    worse_side: str
    design_drop_height_m: float
    phi2_deg: float
    rollover: bool
    critical_drop_height_m: float | None
    safety_margin_deg: float
    simulation_drop_heights_m: Sequence[float] | None = None
    simulation_phi2_deg: Sequence[float] | None = None
    sides_alike: bool = False
    """Both sides give the same ϕ2 (a symmetric unit): ``worse_side`` is then the one drawn."""
    level_phi2_worse_deg: Sequence[float] | None = None
    level_phi2_other_deg: Sequence[float] | None = None
    """ϕ2 on level, still ground on the same drop heights [°], when the curves above are
    under operating conditions; drawn fainter beside them."""
    conditions_words: str = ""
    """The conditions the curves are under, as a planner says them ("with 1.0° heel ...")."""
    worst_case_words: str = ""
    """When the worst case within the CG tolerances decided, how it differs from the declared
    cargo ("with the CG up to 0.20 m higher than declared"): the curves are that case's."""

    @property
    def has_level(self) -> bool:
        return self.level_phi2_worse_deg is not None

    @property
    def worse_words(self) -> str:
        return "both alike" if self.sides_alike else "worse"

    @property
    def other_side(self) -> str:
        return "left" if self.worse_side == "right" else "right"

    @property
    def has_simulation(self) -> bool:
        return self.simulation_phi2_deg is not None




def _clipped(values: Sequence[float]) -> list[float]:
    return [min(float(value), TOP_DEG) for value in values]


def _description(curve: TiltCurve) -> str:
    end = curve.drop_heights_m[-1]
    parts = [
        f"Tilt after the drop phi2 against the drop height from 0 to {end:.3f} m, for a drop of "
        f"the ground under the {curve.worse_side} side ({'both sides alike' if curve.sides_alike else 'the worse one'}) and under the "
        f"{curve.other_side} side.",
        f"At the design drop of {curve.design_drop_height_m:.3f} m "
        + ("the unit rolls over." if curve.rollover else f"phi2 is {curve.phi2_deg:.1f} degrees."),
        f"The unit rolls over from a drop of {curve.critical_drop_height_m:.3f} m."
        if curve.critical_drop_height_m is not None
        else "It does not roll over for any drop up to 1 m.",
    ]
    if curve.has_level:
        parts.insert(1, f"The curves are {curve.conditions_words}; fainter curves show level, still ground.")
    if curve.worst_case_words:
        parts.insert(1, f"The curves are those of the worst case within the CG tolerances, "
                        f"{curve.worst_case_words}.")
    if curve.has_simulation:
        parts.append("A second curve shows the multibody simulation for the drop under the worse side.")
    return " ".join(parts)


def tilt_curve_chart(curve: TiltCurve, size: Size = SCREEN) -> str:
    """The tilt curve as inline SVG: category bands, both sides, design drop, critical point."""
    heights = [float(d) for d in curve.drop_heights_m]
    values = (list(curve.phi2_worse_deg) + list(curve.phi2_other_deg) + list(curve.simulation_phi2_deg or [])
              + list(curve.level_phi2_worse_deg or []) + list(curve.level_phi2_other_deg or []))
    bottom = tilt_bottom(values, curve.safety_margin_deg)
    with new_figure(size) as figure:
        from matplotlib.ticker import MaxNLocator

        axes = figure.add_subplot()
        axes.set_xlim(0.0, heights[-1])
        axes.set_ylim(bottom, TOP_DEG)
        axes.yaxis.set_major_locator(MaxNLocator(nbins=7, steps=[1, 2, 5, 10], integer=True))
        tilt_bands(axes, bottom, curve.safety_margin_deg)

        mark(axes.plot(heights, _clipped(curve.phi2_worse_deg), color=style.CURVE, linewidth=2.2, zorder=3,
                       label=f"drop under the {curve.worse_side} side ({curve.worse_words})")[0], "curve-worse-side")
        mark(axes.plot(heights, _clipped(curve.phi2_other_deg), color=style.OTHER_CURVE,
                       linestyle=(0, (6, 4)), linewidth=1.5,
                       label=f"drop under the {curve.other_side} side")[0], "curve-other-side")
        if curve.has_level:
            mark(axes.plot(heights, _clipped(curve.level_phi2_worse_deg), color=style.CURVE, alpha=0.35,
                           linewidth=1.4, label=f"{curve.worse_side} side, level and still")[0], "curve-level-worse-side")
            mark(axes.plot(heights, _clipped(curve.level_phi2_other_deg), color=style.OTHER_CURVE, alpha=0.45,
                           linestyle=(0, (6, 4)), linewidth=1.1,
                           label=f"{curve.other_side} side, level and still")[0], "curve-level-other-side")
        if curve.has_simulation:
            mark(axes.plot(list(curve.simulation_drop_heights_m), _clipped(curve.simulation_phi2_deg),
                           color=style.SIMULATION, linestyle=(0, (1.5, 2.5)), linewidth=1.8, marker="o",
                           markersize=3.2, label="multibody simulation, worse side")[0],
                 "curve-simulation")

        design = curve.design_drop_height_m
        axes.axvline(design, color=style.INK, linewidth=1.0, linestyle=(0, (4, 3)))
        design_phi = min(curve.phi2_deg, TOP_DEG)
        mark(axes.plot([design], [design_phi], "o", color=style.CURVE, markeredgecolor="white",
                       markersize=7)[0], "design-point")
        movable(axes.annotate(
            f"design drop {design:.3f} m: " + ("rolls over" if curve.rollover else f"ϕ2 {curve.phi2_deg:.1f}°"),
            (design, design_phi), xytext=(6, -14), textcoords="offset points", fontsize=style.TEXT_PT,
        ), (6, -14, "left", "baseline"), (6, -26, "left", "baseline"), (6, 8, "left", "baseline"),
            (-6, -14, "right", "baseline"), (-6, 8, "right", "baseline"), (6, -40, "left", "baseline"),
            (-6, -26, "right", "baseline"), (6, 20, "left", "baseline"), *AROUND_A_POINT)
        critical = curve.critical_drop_height_m
        if critical is not None and critical <= heights[-1]:
            mark(axes.plot([critical], [90.0], "D", color=style.ALARM, markeredgecolor="white",
                           markersize=7)[0], "critical-point")
            movable(axes.annotate(f"critical {critical:.3f} m", (critical, 90.0), xytext=(-6, 6),
                                  textcoords="offset points", ha="right", color=style.ALARM,
                                  fontsize=style.TEXT_PT, fontweight="bold"),
                    (-6, 6, "right", "baseline"), (-8, -14, "right", "baseline"), (8, -14, "left", "baseline"),
                    (-8, -26, "right", "baseline"), (8, -26, "left", "baseline"), (8, 6, "left", "baseline"),
                    *AROUND_A_POINT)

        label_axes(axes, x=("drop height d", "m"), y=("tilt after the drop ϕ2", "°"))
        # Below the plot, so that it never covers a curve and the layout keeps it whole.
        figure.legend(loc="outside lower center", ncols=2)
        # One line each, so that neither runs out of a phone-sized chart.
        heading = "\n".join(words[:1].upper() + words[1:] for words in (
            curve.conditions_words if curve.has_level else "",
            "worst case within the CG tolerances" if curve.worst_case_words else "") if words)
        if heading:
            axes.set_title(heading, loc="left", fontsize=style.SMALLEST_TEXT_PT, color=style.MUTED)
        return render(figure, "Tilt after the drop against the drop height", _description(curve))
