"""The safe, critical and unsafe bands of a tilt axis, the same on every chart that has one."""

from __future__ import annotations

from charts import style

TOP_DEG = 95.0
"""A tilt axis ends a little above 90°, where the unit rolls over [°]."""


def tilt_bands(axes, bottom_deg: float, safety_margin_deg: float, *, tilt_on_x: bool = False,
               named: bool = True) -> None:
    """Shade the tilt axis from ``bottom_deg`` to :data:`TOP_DEG`: safe below 90° less the
    margin, critical up to 90°, rollover above; each band named in words at its edge
    unless ``named`` is False (the chart names them itself)."""
    threshold = 90.0 - safety_margin_deg
    span = axes.axvspan if tilt_on_x else axes.axhspan
    for low, high, colour in ((bottom_deg, threshold, style.SAFE_BAND),
                              (threshold, 90.0, style.CRITICAL_BAND),
                              (90.0, TOP_DEG, style.UNSAFE_BAND)):
        if high > low:
            span(low, high, color=colour, linewidth=0, zorder=0)
    if not named:
        return
    words = (("rollover", 90.0, style.ALARM),
             (f"critical (margin < {safety_margin_deg:g}°)", threshold, style.CRITICAL_WORDS),
             ("safe", bottom_deg, style.SAFE_WORDS))
    if tilt_on_x:
        transform = axes.get_xaxis_transform()
        for text, at, colour in words:
            if at >= bottom_deg:
                axes.text(at + 0.2, 0.98, text, transform=transform, ha="left", va="top", rotation=90,
                          color=colour, fontsize=style.SMALLEST_TEXT_PT)
    else:
        from charts.drawing import movable

        transform = axes.get_yaxis_transform()
        top = {90.0: TOP_DEG, threshold: 90.0}
        for text, at, colour in words:
            if at >= bottom_deg:
                above = at + (0.4 if at == bottom_deg else 0.3)
                below = top.get(at, threshold) - 0.3
                # Named at the band's edge, on the right; elsewhere in the band where a curve is there.
                movable(axes.text(0.99, above, text, transform=transform, ha="right", va="bottom", color=colour,
                                  fontsize=style.SMALLEST_TEXT_PT),
                        (0.99, above, "right", "bottom"), (0.01, above, "left", "bottom"),
                        (0.99, below, "right", "top"), (0.01, below, "left", "top"),
                        (0.5, above, "center", "bottom"), (0.5, below, "center", "top"))


def tilt_bottom(values, safety_margin_deg: float) -> float:
    """A round lower end for a tilt axis below every value and the critical band [°]."""
    import math

    lowest = min([float(v) for v in values] + [90.0 - safety_margin_deg])
    return 5.0 * math.floor((lowest - 3.0) / 5.0)
