"""Towing over the site's route: the largest tilt against towing speed, and the tilt
against time at the site's speed, both from the multibody simulation."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from charts import style
from charts.bands import TOP_DEG, tilt_bands, tilt_bottom
from charts.drawing import AROUND_A_POINT, BESIDE_THE_FOOT, mark, movable, new_figure, render
from charts.style import SCREEN, Size, label_axes


@dataclass(frozen=True)
class SpeedSweep:
    """The largest tilt over the route [°] (90 on rollover) at each towing speed [km/h],
    the site's speed and the critical speed (None when no speed of the grid rolls it over)."""

    speeds_kmh: Sequence[float]
    phi_max_deg: Sequence[float]
    site_speed_kmh: float
    critical_speed_kmh: float | None
    safety_margin_deg: float
    route_words: str = ""


@dataclass(frozen=True)
class TiltRun:
    """The simulated tilt [°] against time [s] at the site's speed [km/h]; its peak."""

    time_s: Sequence[float]
    phi_deg: Sequence[float]
    speed_kmh: float
    phi_max_deg: float
    t_peak_s: float
    rollover: bool
    safety_margin_deg: float


def speed_sweep_chart(sweep: SpeedSweep, size: Size = SCREEN) -> str:
    """The largest tilt against towing speed as inline SVG, bands and both speeds marked."""
    speeds = [float(v) for v in sweep.speeds_kmh]
    phi = [min(float(v), TOP_DEG) for v in sweep.phi_max_deg]
    bottom = tilt_bottom(phi, sweep.safety_margin_deg)
    with new_figure(size) as figure:
        axes = figure.add_subplot()
        axes.set_xlim(0.0, speeds[-1])
        axes.set_ylim(bottom, TOP_DEG)
        tilt_bands(axes, bottom, sweep.safety_margin_deg)
        mark(axes.plot(speeds, phi, color=style.SIMULATION, marker="o", markersize=3.2, linewidth=1.8,
                       zorder=3)[0], "curve-speed")
        mark(axes.axvline(sweep.site_speed_kmh, color=style.INK, linewidth=1.0, linestyle=(0, (4, 3))),
             "site-speed")
        movable(axes.annotate(f"site {sweep.site_speed_kmh:g} km/h", (sweep.site_speed_kmh, bottom), xytext=(4, 4),
                              textcoords="offset points", fontsize=style.SMALLEST_TEXT_PT), *BESIDE_THE_FOOT)
        if sweep.critical_speed_kmh is not None:
            mark(axes.plot([sweep.critical_speed_kmh], [90.0], "D", color=style.ALARM, markeredgecolor="white",
                           markersize=7, zorder=4)[0], "critical-speed")
            movable(axes.annotate(f"rolls over from {sweep.critical_speed_kmh:g} km/h", (sweep.critical_speed_kmh, 90.0),
                                  xytext=(-6, 6), textcoords="offset points", ha="right", color=style.ALARM,
                                  fontsize=style.TEXT_PT, fontweight="bold"), *AROUND_A_POINT)
        label_axes(axes, x=("towing speed", "km/h"), y=("largest tilt over the route", "°"))
        critical = ("no speed up to "f"{speeds[-1]:g} km/h rolls it over" if sweep.critical_speed_kmh is None
                    else f"it rolls over from {sweep.critical_speed_kmh:g} km/h")
        description = (f"Largest tilt of the multibody simulation towed over the site's route"
                       f"{' (' + sweep.route_words + ')' if sweep.route_words else ''} against towing speed from "
                       f"{speeds[0]:g} to {speeds[-1]:g} km/h; 90 degrees is rollover. The site's speed is "
                       f"{sweep.site_speed_kmh:g} km/h; {critical}.")
        return render(figure, "Largest tilt over the route against towing speed", description)


def tilt_run_chart(run: TiltRun, size: Size = SCREEN) -> str:
    """The simulated tilt against time as inline SVG, with the peak marked."""
    time = [float(t) for t in run.time_s]
    phi = [min(float(v), TOP_DEG) for v in run.phi_deg]
    bottom = tilt_bottom(phi, run.safety_margin_deg)
    with new_figure(size) as figure:
        axes = figure.add_subplot()
        axes.set_xlim(time[0], time[-1])
        axes.set_ylim(bottom, TOP_DEG)
        tilt_bands(axes, bottom, run.safety_margin_deg)
        mark(axes.plot(time, phi, color=style.SIMULATION, linewidth=1.6, zorder=3)[0], "curve-tilt")
        peak = min(run.phi_max_deg, TOP_DEG)
        mark(axes.plot([run.t_peak_s], [peak], "o", color=style.ALARM if run.rollover else style.CURVE,
                       markeredgecolor="white", markersize=7, zorder=4)[0], "peak")
        movable(axes.annotate("rolls over" if run.rollover else f"peak {run.phi_max_deg:.1f}° at {run.t_peak_s:.2f} s",
                              (run.t_peak_s, peak), xytext=(6, -14), textcoords="offset points", fontsize=style.TEXT_PT),
                (6, -14, "left", "baseline"), *AROUND_A_POINT)
        label_axes(axes, x=("time", "s"), y=("tilt ϕ", "°"))
        description = (f"Tilt of the multibody simulation against time, towed over the site's route at "
                       f"{run.speed_kmh:g} km/h, from {time[0]:g} to {time[-1]:.1f} s. "
                       + ("The unit rolls over." if run.rollover
                          else f"The largest tilt is {run.phi_max_deg:.1f} degrees at {run.t_peak_s:.2f} s."))
        return render(figure, "Tilt against time over the route", description)
