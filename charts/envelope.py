"""The envelope of an assessment: ϕ2 at the design drop against heel, and against towing
speed on the site's turn, with the category bands and the site's values marked."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from charts import style
from charts.bands import TOP_DEG, tilt_bands, tilt_bottom
from charts.drawing import BESIDE_THE_FOOT, mark, movable, new_figure, render
from charts.style import SCREEN, Size, label_axes


@dataclass(frozen=True)
class Scan:
    """ϕ2 [°] on the worse side against one condition, the others held at the site's values.

    ``quantity``/``unit`` name the axis; ``site_value`` is the site's own value and
    ``limit`` the envelope's (None where it is not drawn), both in ``unit``; ``limit_words``
    the limit line's label before its value ("safe up to")."""

    quantity: str
    unit: str
    values: Sequence[float]
    phi2_deg: Sequence[float]
    site_value: float
    limit: float | None = None
    limit_bounded_by_range: bool = False
    limit_words: str = "safe up to"


@dataclass(frozen=True)
class Envelope:
    """What the envelope picture shows: one scan against heel, and one against towing
    speed on the turn when the site has one."""

    heel: Scan
    safety_margin_deg: float
    design_drop_height_m: float
    speed: Scan | None = None
    turn_words: str = ""
    """'on a 15 m turn', for the speed panel's axis."""
    worst_case_words: str = ""
    """When the worst case within the CG tolerances decided, how it differs from the declared
    cargo: the scans are that case's."""
    envelope_words: str = ""
    """The envelope in the verdict's own words, which never contradict its category."""


def _description(envelope: Envelope) -> str:
    parts = [f"Tilt after the {envelope.design_drop_height_m:.3f} m design drop phi2 on the worse side "
             f"against {envelope.heel.quantity} from 0 to {envelope.heel.values[-1]:g} {envelope.heel.unit}"]
    if envelope.speed is not None:
        parts.append(f" and against towing speed {envelope.turn_words} from 0 to "
                     f"{envelope.speed.values[-1]:g} {envelope.speed.unit}")
    parts.append(", the other conditions held at the site's values. ")
    if envelope.worst_case_words:
        parts.append(f"The scans are those of the worst case within the CG tolerances, {envelope.worst_case_words}. ")
    for scan in (envelope.heel, envelope.speed):
        if scan is None:
            continue
        parts.append(f"The site's {scan.quantity} is {scan.site_value:g} {scan.unit}. ")
    if envelope.envelope_words:
        parts.append(f"The envelope: {envelope.envelope_words.rstrip('.')}. ")
    parts.append(f"Bands: safe, critical below a {envelope.safety_margin_deg:g} degree margin, rollover at 90 degrees.")
    return "".join(parts)


def _panel(axes, scan: Scan, bottom: float, safety_margin_deg: float, role: str, x_words: str) -> None:
    values = [float(v) for v in scan.values]
    axes.set_xlim(values[0], values[-1])
    axes.set_ylim(bottom, TOP_DEG)
    tilt_bands(axes, bottom, safety_margin_deg)
    mark(axes.plot(values, [min(float(p), TOP_DEG) for p in scan.phi2_deg], color=style.CURVE,
                   linewidth=2.0, zorder=3)[0], f"curve-{role}")
    mark(axes.axvline(scan.site_value, color=style.INK, linewidth=1.0, linestyle=(0, (4, 3))), f"site-{role}")
    movable(axes.annotate(f"site {scan.site_value:g} {scan.unit}", (scan.site_value, bottom), xytext=(4, 4),
                          textcoords="offset points", fontsize=style.SMALLEST_TEXT_PT), *BESIDE_THE_FOOT)
    if scan.limit is not None and not scan.limit_bounded_by_range:
        mark(axes.axvline(scan.limit, color=style.ALARM, linewidth=1.2), f"limit-{role}")
        # Beside the line, on the side with room for the words.
        left_half = scan.limit < (values[0] + values[-1]) / 2.0
        side = 1 if left_half else -1
        movable(axes.annotate(f"{scan.limit_words} {scan.limit:.1f} {scan.unit}", (scan.limit, TOP_DEG),
                              xytext=(4 * side, -14), textcoords="offset points",
                              ha="left" if left_half else "right", color=style.ALARM, fontsize=style.SMALLEST_TEXT_PT),
                *[(4 * s, dy, "left" if s > 0 else "right", "baseline") for dy in (-14, -26, -38, -50)
                  for s in (side, -side)])
    label_axes(axes, x=(x_words, scan.unit), y=("ϕ2", "°"))


def envelope_chart(envelope: Envelope, size: Size = SCREEN) -> str:
    """The envelope as inline SVG: one panel per scan, side by side."""
    scans = [envelope.heel] + ([envelope.speed] if envelope.speed is not None else [])
    bottom = tilt_bottom([p for scan in scans for p in scan.phi2_deg], envelope.safety_margin_deg)
    with new_figure(size) as figure:
        panels = figure.subplots(1, len(scans), sharey=True, squeeze=False)[0]
        _panel(panels[0], envelope.heel, bottom, envelope.safety_margin_deg, "heel", "heel toward the worse side")
        if envelope.speed is not None:
            _panel(panels[1], envelope.speed, bottom, envelope.safety_margin_deg, "speed",
                   f"towing speed {envelope.turn_words}")
            panels[1].set_ylabel("")
        if envelope.worst_case_words:
            panels[0].set_title("Worst case within the CG tolerances", loc="left", fontsize=style.SMALLEST_TEXT_PT,
                                color=style.MUTED)
        return render(figure, "Tilt after the design drop against the operating conditions", _description(envelope))
