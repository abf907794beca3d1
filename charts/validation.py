"""The validation's time series: ϕ(t) of one drop from MuJoCo and from the project's
simulation, on one chart, so that an engineer sees the two engines follow each other."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from charts import style
from charts.drawing import mark, new_figure, render
from charts.style import SCREEN, Size, label_axes


@dataclass(frozen=True)
class EngineRuns:
    """ϕ(t) [°] against time [s] of one drop from both engines, and the case in words."""

    mujoco_time_s: Sequence[float]
    mujoco_phi_deg: Sequence[float]
    simulation_time_s: Sequence[float]
    simulation_phi_deg: Sequence[float]
    case_words: str
    engine_words: str = "MuJoCo"


def engine_runs_chart(runs: EngineRuns, size: Size = SCREEN) -> str:
    """Both engines' tilt about B–C against time as inline SVG."""
    with new_figure(size) as figure:
        axes = figure.add_subplot()
        mark(axes.plot(list(runs.mujoco_time_s), list(runs.mujoco_phi_deg), color=style.CURVE, linewidth=2.6,
                       label=runs.engine_words)[0], "curve-mujoco")
        mark(axes.plot(list(runs.simulation_time_s), list(runs.simulation_phi_deg), color=style.SIMULATION,
                       linewidth=1.2, linestyle=(0, (4, 2)), label="project simulation")[0], "curve-simulation")
        axes.set_xlim(0.0, max(runs.mujoco_time_s[-1], runs.simulation_time_s[-1]))
        axes.legend(loc="lower right")
        label_axes(axes, x=("time", "s"), y=("tilt ϕ about B–C", "°"))
        peak_mujoco, peak_simulation = max(runs.mujoco_phi_deg), max(runs.simulation_phi_deg)
        description = (f"Tilt about B–C against time after the ground under B drops, {runs.case_words}: "
                       f"{runs.engine_words} (solid) peaks at {peak_mujoco:.3f} degrees, the project's simulation "
                       f"(dashed) at {peak_simulation:.3f} degrees.")
        return render(figure, f"ϕ(t) in both engines, {runs.case_words}", description)
