"""The charts of the operating conditions, the CG tolerances and the route: what they draw,
read back from the SVG."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import pytest

from charts import (
    PRINT,
    SCREEN,
    Envelope,
    Phi2Spread,
    Scan,
    SpeedSweep,
    TiltCurve,
    TiltRun,
    envelope_chart,
    phi2_histogram_chart,
    speed_sweep_chart,
    tilt_curve_chart,
    tilt_run_chart,
)

SVG = "{http://www.w3.org/2000/svg}"
NUMBER = re.compile(r"-?\d+(?:\.\d+)?")

ENVELOPE = Envelope(
    heel=Scan("heel", "°", [0.0, 2.5, 5.0, 7.5, 10.0], [80.0, 83.0, 86.0, 90.0, 90.0], site_value=1.0, limit=2.3),
    speed=Scan("towing speed", "km/h", [0.0, 10.0, 20.0, 30.0], [81.0, 84.0, 90.0, 90.0], site_value=5.0,
               limit=9.0),
    safety_margin_deg=5.0, design_drop_height_m=0.05, turn_words="on a 15 m turn",
)
SPREAD = Phi2Spread(edges_deg=[80.0, 81.0, 82.0, 83.0, 84.0], counts=[10, 40, 30, 0], safety_margin_deg=5.0,
                    nominal_phi2_deg=81.6, worst_phi2_deg=84.5, p_rollover=0.0, p_below_margin=0.03, samples=80)
SWEEP = SpeedSweep(speeds_kmh=[1.0, 2.0, 3.0, 4.0, 5.0], phi_max_deg=[80.0, 82.0, 85.0, 90.0, 90.0],
                   site_speed_kmh=2.0, critical_speed_kmh=4.0, safety_margin_deg=5.0, route_words="two drops")
RUN = TiltRun(time_s=[0.0, 0.5, 1.0, 1.5, 2.0], phi_deg=[78.0, 80.0, 84.1, 81.0, 79.0], speed_kmh=5.0,
              phi_max_deg=84.1, t_peak_s=1.0, rollover=False, safety_margin_deg=5.0)


def _root(svg: str) -> ET.Element:
    root = ET.fromstring(svg)
    assert root.get("role") == "img" and root.find(f"{SVG}title").text and root.find(f"{SVG}desc").text
    assert "<style" not in svg and "<script" not in svg
    assert all(element.get("style") is None for element in root.iter())
    return root


def _path_points(root: ET.Element, role: str) -> list[tuple[float, float]]:
    [group] = [e for e in root.iter() if role in (e.get("class") or "").split()]
    path = group if group.tag == f"{SVG}path" else group.find(f"{SVG}path")
    values = [float(v) for v in NUMBER.findall(path.get("d"))]
    return list(zip(values[0::2], values[1::2]))


def _x_of(root, curve_role: str, scan_values) -> callable:
    """Data x to picture x, from the first and last points of a curve drawn at scan_values."""
    points = _path_points(root, curve_role)
    (x0, _), (x1, _) = points[0], points[-1]
    return lambda value: x0 + (value - scan_values[0]) * (x1 - x0) / (scan_values[-1] - scan_values[0])


def _words(root) -> str:
    return " ".join("".join(t.itertext()) for t in root.iter(f"{SVG}text"))


@pytest.mark.parametrize("size", [SCREEN, PRINT])
def test_the_envelope_marks_the_sites_values_and_limits_on_both_scans(size):
    root = _root(envelope_chart(ENVELOPE, size))
    for role, scan in (("heel", ENVELOPE.heel), ("speed", ENVELOPE.speed)):
        x_of = _x_of(root, f"curve-{role}", scan.values)
        assert len(_path_points(root, f"curve-{role}")) == len(scan.values)
        assert _path_points(root, f"site-{role}")[0][0] == pytest.approx(x_of(scan.site_value), abs=0.01)
        assert _path_points(root, f"limit-{role}")[0][0] == pytest.approx(x_of(scan.limit), abs=0.01)
    words = _words(root)
    assert "site 1 °" in words and "site 5 km/h" in words and "safe up to 9.0 km/h" in words
    assert "rollover" in words and "critical (margin < 5°)" in words
    assert "towing speed on a 15 m turn [km/h]" in words


def test_the_envelope_without_a_turn_has_the_heel_panel_alone_and_no_limit_at_the_range_end():
    alone = Envelope(heel=Scan("heel", "°", [0.0, 10.0], [80.0, 84.0], site_value=0.0, limit=10.0,
                               limit_bounded_by_range=True), safety_margin_deg=5.0, design_drop_height_m=0.05)
    root = _root(envelope_chart(alone))
    classes = {c for e in root.iter() for c in (e.get("class") or "").split()}
    assert "curve-heel" in classes and "curve-speed" not in classes and "limit-heel" not in classes


def test_the_histogram_draws_one_bar_per_bin_with_heights_in_proportion():
    root = _root(phi2_histogram_chart(SPREAD))
    bars = [e for e in root.iter() if "histogram-bar" in (e.get("class") or "").split()]
    assert len(bars) == len(SPREAD.counts)
    heights = []
    for bar in bars:
        ys = [float(v) for v in NUMBER.findall(bar.find(f"{SVG}path").get("d"))][1::2]
        heights.append(max(ys) - min(ys))
    assert heights[1] / heights[0] == pytest.approx(4.0, rel=1e-3)
    assert heights[2] / heights[0] == pytest.approx(3.0, rel=1e-3)
    assert heights[3] == pytest.approx(0.0, abs=1e-6)
    # The required margin's line stands at 90° − 5° = 85°, one bin width past the last edge.
    bar_xs = [[float(v) for v in NUMBER.findall(bar.find(f"{SVG}path").get("d"))][0::2] for bar in bars]
    width = max(bar_xs[0]) - min(bar_xs[0])
    assert _path_points(root, "required-margin")[0][0] == pytest.approx(max(bar_xs[-1]) + width, abs=0.01)
    words = _words(root)
    assert "declared 81.6°" in words and "worst corner 84.5°" in words and "80 samples" in words


def test_the_speed_sweep_marks_the_sites_speed_and_the_critical_speed():
    root = _root(speed_sweep_chart(SWEEP))
    x_of = _x_of(root, "curve-speed", SWEEP.speeds_kmh)
    assert _path_points(root, "site-speed")[0][0] == pytest.approx(x_of(2.0), abs=0.01)
    [marker] = [e for e in root.iter() if "critical-speed" in (e.get("class") or "").split()]
    use = marker.find(f".//{SVG}use")
    assert float(use.get("x")) == pytest.approx(x_of(4.0), abs=0.01)
    assert "rolls over from 4 km/h" in _words(root)


def test_the_speed_sweep_without_a_critical_speed_says_so():
    calm = SpeedSweep([1.0, 20.0], [80.0, 83.0], 5.0, None, 5.0)
    root = _root(speed_sweep_chart(calm))
    assert not [e for e in root.iter() if "critical-speed" in (e.get("class") or "").split()]
    assert "no speed up to 20 km/h rolls it over" in root.find(f"{SVG}desc").text


def test_the_tilt_run_draws_every_point_and_its_peak():
    root = _root(tilt_run_chart(RUN))
    assert len(_path_points(root, "curve-tilt")) == len(RUN.time_s)
    assert "peak 84.1° at 1.00 s" in _words(root)


def test_the_tilt_curve_draws_the_level_curves_beside_the_conditions():
    curve = TiltCurve(drop_heights_m=[0.0, 0.05, 0.1], phi2_worse_deg=[80.0, 85.0, 90.0],
                      phi2_other_deg=[79.0, 83.0, 88.0], worse_side="right", design_drop_height_m=0.05,
                      phi2_deg=85.0, rollover=False, critical_drop_height_m=0.09, safety_margin_deg=5.0,
                      level_phi2_worse_deg=[78.0, 82.0, 87.0], level_phi2_other_deg=[77.0, 81.0, 86.0],
                      conditions_words="with 1.0° heel")
    root = _root(tilt_curve_chart(curve))
    worse = _path_points(root, "curve-worse-side")
    level = _path_points(root, "curve-level-worse-side")
    assert len(level) == 3 and all(lv[1] > w[1] for lv, w in zip(level, worse))  # lower ϕ2: lower on the page
    assert "With 1.0° heel" in _words(root)
    assert "fainter curves show level, still ground" in root.find(f"{SVG}desc").text
