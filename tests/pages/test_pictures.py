"""The inline SVG pictures: well-formed, escaped, and drawn from the model's numbers."""

from __future__ import annotations

import dataclasses
import math
import re
import xml.etree.ElementTree as ET

import pytest
from rollover_core.assessment import Criteria, Detail, Site, SimulatedCurve, Side, assess, dump_verdict, load_verdict
from rollover_core.unit import Cargo, TrailerType

from app import pictures

SVG = "{http://www.w3.org/2000/svg}"

HOUCON_40FT = TrailerType(
    name="Houcon RR-GC-40ft/120t", pivot_track_m=1.1, pivot_height_m=0.35, pivot_from_rear_m=1.5,
    coupling_ahead_of_pivots_m=11.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
    platform_length_m=12.2, platform_width_m=2.6, tare_mass_kg=9000.0, running_gear_set_mass_kg=1000.0,
    swl_kg=120000.0, axle_oscillation_limit_deg=11.0,
)


def cargo(**changes) -> Cargo:
    values = dict(mass_kg=40000.0, length_m=6.0, width_m=2.4, height_m=3.2, cg_lateral_offset_m=0.0,
                  cg_from_rear_m=4.0, cg_height_above_deck_m=1.2)
    values.update(changes)
    return Cargo(**values)


CASES = {
    "safe": cargo(),
    "critical": cargo(cg_height_above_deck_m=2.0),
    "unsafe_rollover": cargo(cg_height_above_deck_m=2.0, cg_lateral_offset_m=0.1),
    "left_worse": cargo(cg_lateral_offset_m=-0.1),
    "over_swl": cargo(mass_kg=130000.0),
}


def _parse(svg: str) -> ET.Element:
    root = ET.fromstring(svg)
    assert root.tag == f"{SVG}svg"
    assert root.find(f"{SVG}title").text
    assert root.find(f"{SVG}desc").text
    return root


def _with_class(root: ET.Element, name: str) -> list[ET.Element]:
    return [e for e in root.iter() if name in (e.get("class") or "").split()]


def _circle_centre(root: ET.Element, name: str) -> tuple[float, float]:
    [group] = _with_class(root, name)
    circle = group if group.tag == f"{SVG}circle" else group.find(f"{SVG}circle")
    return float(circle.get("cx")), float(circle.get("cy"))


@pytest.mark.parametrize("name", CASES)
def test_all_pictures_are_well_formed_svg_for_every_kind_of_result(name):
    result = assess(HOUCON_40FT, CASES[name])
    drawn = pictures.assessment_pictures(_stored(result))
    assert set(drawn) == {"rear_view", "plan_view", "tilt_curve"}
    for svg in drawn.values():
        root = _parse(svg)
        for element in root.iter():
            for attribute in ("x", "y", "x1", "y1", "x2", "y2", "cx", "cy", "r", "width", "height"):
                if element.get(attribute) is not None:
                    assert math.isfinite(float(element.get(attribute))), (element.tag, attribute)
            for pair in (element.get("points") or "").split():
                assert all(math.isfinite(float(v)) for v in pair.split(","))
        _assert_self_contained(root, svg)


def _assert_self_contained(root: ET.Element, svg: str) -> None:
    """No script, no inline style the pages' CSP would block, references only within the picture."""
    assert "<script" not in svg and "<style" not in svg
    assert all(element.get("style") is None for element in root.iter())
    ids = {element.get("id") for element in root.iter() if element.get("id")}
    for element in root.iter():
        for name, value in element.attrib.items():
            if name.endswith("href"):
                assert value.startswith("#") and value[1:] in ids, (name, value)
            for target in re.findall(r"url\(([^)]*)\)", value):
                assert target.startswith("#") and target[1:] in ids, (name, value)


def _vertices(root: ET.Element, role: str) -> int:
    """Points of the polyline or path drawn for a curve."""
    [group] = _with_class(root, role)
    shape = group if group.tag != f"{SVG}g" else next(group.iter(f"{SVG}path"))
    return len(re.findall(r"[ML]", shape.get("d")))


def test_the_cases_cover_each_category():
    categories = {name: assess(HOUCON_40FT, c).category for name, c in CASES.items()}
    assert categories["safe"] == "safe"
    assert categories["critical"] == "critical"
    assert categories["unsafe_rollover"] == "unsafe"
    assert assess(HOUCON_40FT, CASES["unsafe_rollover"]).rollover
    assert assess(HOUCON_40FT, CASES["left_worse"]).worse_side == "left"


@pytest.mark.parametrize("name, side", [("unsafe_rollover", "right"), ("left_worse", "left"), ("critical", "either")])
def test_rear_view_turns_the_unit_about_the_bump_side_pivot_by_phi2_minus_phi0(name, side):
    load = CASES[name]
    result = assess(HOUCON_40FT, load)
    assert result.worse_side == side
    # Both sides alike: the drop under B, the thesis' case, is drawn.
    side = "right" if side == "either" else side
    root = _parse(pictures.rear_view_svg(_stored(result)))
    pivot_label = "pivot-B" if side == "right" else "pivot-A"
    pivot = _circle_centre(root, pivot_label)
    other = _circle_centre(root, "pivot-A" if side == "right" else "pivot-B")
    tilted_g = _circle_centre(root, "cg-tilted")
    rest_g = _circle_centre(root, "cg-at-rest")
    # The pose is also lowered by the bump, so compare directions from the pivot rather
    # than positions: G turned by ϕ2 − ϕ0 towards the bump side (picture y points down).
    def direction(point, origin):
        return math.degrees(math.atan2(origin[1] - point[1], point[0] - origin[0]))

    scale_rest_pivot = (pivot[0], pivot[1] - result.design_bump_height_m * _scale(root, pivot, other, HOUCON_40FT))
    turned = direction(tilted_g, pivot) - direction(rest_g, scale_rest_pivot)
    expected = -(result.phi2_deg - result.phi0_deg) if side == "right" else result.phi2_deg - result.phi0_deg
    assert turned == pytest.approx(expected, abs=0.3)
    # The bump-side wheel is lower: the ground dropped under it.
    assert pivot[1] > other[1]
    assert _with_class(root, "ninety-degree-line")


def _scale(root, pivot, other, trailer) -> float:
    """Pixels per metre, from the drawn pivot track."""
    return math.dist(pivot, other) / trailer.pivot_track_m


def test_rollover_puts_g_on_the_ninety_degree_line_in_the_picture():
    load = CASES["unsafe_rollover"]
    result = assess(HOUCON_40FT, load)
    root = _parse(pictures.rear_view_svg(_stored(result)))
    [line] = _with_class(root, "ninety-degree-line")
    g = _circle_centre(root, "cg-tilted")
    pivot = _circle_centre(root, "pivot-B")
    assert float(line.get("x1")) == pytest.approx(float(line.get("x2")))
    assert float(line.get("x1")) == pytest.approx(pivot[0])
    # ϕ2 = 90° in the model; the 2-D picture puts G within a few pixels of the line.
    assert abs(g[0] - pivot[0]) < 0.08 * abs(g[1] - pivot[1])


def test_plan_view_marks_the_worse_tipping_line_and_the_cg_projection():
    for name, worse in (("unsafe_rollover", "right"), ("left_worse", "left")):
        load = CASES[name]
        result = assess(HOUCON_40FT, load)
        root = _parse(pictures.plan_view_svg(_stored(result)))
        lines = _with_class(root, "tipping-line")
        assert len(lines) == 2
        [worse_line] = _with_class(root, "worse")
        # A is drawn at the top (smaller y) because the front points right.
        start_y = float(worse_line.get("y1"))
        other_y = next(float(line.get("y1")) for line in lines if line is not worse_line)
        assert (start_y > other_y) == (worse == "right")
        g = _circle_centre(root, "cg-projection")
        end = (float(worse_line.get("x2")), float(worse_line.get("y2")))
        assert g[0] < end[0]  # G lies behind the coupling
        assert worse_line.get("stroke") == pictures.AXIS


def test_tilt_curve_runs_past_the_critical_height_and_marks_it():
    load = CASES["unsafe_rollover"]
    result = assess(HOUCON_40FT, load)
    heights = result.pictures.tilt_curve.bump_height_m
    assert heights[0] == 0.0
    assert heights[-1] > result.critical_bump_height_m
    root = _parse(pictures.tilt_curve_svg(_stored(result)))
    assert _with_class(root, "critical-point")
    assert _with_class(root, "design-point")
    assert _vertices(root, "curve-worse-side") == len(heights)
    assert _vertices(root, "curve-other-side") == len(heights)
    assert not _with_class(root, "curve-simulation")
    text = " ".join(t.text or "" for t in root.iter(f"{SVG}text"))
    assert f"critical {result.critical_bump_height_m:.3f} m" in text
    assert "rolls over" in text


def test_tilt_curve_without_a_critical_height_has_no_critical_mark():
    # A wide pivot track and a low, light load: no bump up to 1 m tips it.
    wide = dataclasses.replace(HOUCON_40FT, pivot_track_m=2.4)
    load = cargo(mass_kg=2000.0, height_m=0.5, cg_height_above_deck_m=0.2)
    result = assess(wide, load)
    assert result.critical_bump_height_m is None
    heights = result.pictures.tilt_curve.bump_height_m
    assert heights[-1] >= 4 * result.design_bump_height_m
    root = _parse(pictures.tilt_curve_svg(_stored(result)))
    assert not _with_class(root, "critical-point")
    assert "does not roll over" in root.find(f"{SVG}desc").text


def test_a_simulation_curve_is_drawn_when_given():
    load = CASES["critical"]
    result = assess(HOUCON_40FT, load)
    curve = result.pictures.tilt_curve
    simulated = SimulatedCurve(side=Side.RIGHT, bump_height_m=curve.bump_height_m,
                               phi2_deg=tuple(p + 1.0 for p in curve.phi2_right_deg),
                               rollover=tuple(False for _ in curve.bump_height_m))
    with_simulation = dataclasses.replace(result, pictures=dataclasses.replace(result.pictures, simulated_curve=simulated))
    root = _parse(pictures.tilt_curve_svg(_stored(with_simulation)))
    assert _with_class(root, "curve-simulation")
    assert "multibody simulation" in " ".join(t.text or "" for t in root.iter(f"{SVG}text"))


def test_assessment_pictures_draw_the_simulation_on_the_worse_side():
    load = CASES["critical"]
    drawn = pictures.assessment_pictures(_stored(assess(HOUCON_40FT, load, Criteria(), Site(), Detail.SIMULATED)))
    assert 'class="curve-simulation"' in drawn["tilt_curve"]
    plain = pictures.assessment_pictures(_stored(assess(HOUCON_40FT, load)))
    assert 'class="curve-simulation"' not in plain["tilt_curve"]


def test_text_in_pictures_is_escaped():
    svg = pictures._Svg(100, 50, title="<b>title</b>", description="a & b")
    svg.text((1, 2), "<script>alert(1)</script>")
    svg.add("rect", x="1", y="2", width="3", height="4", fill='red" onload="alert(1)')
    rendered = svg.render()
    root = ET.fromstring(rendered)
    assert "<script>" not in rendered
    assert root.find(f"{SVG}title").text == "<b>title</b>"
    assert [t.text for t in root.iter(f"{SVG}text")] == ["<script>alert(1)</script>"]
    rect = root.find(f"{SVG}rect")
    assert rect.get("fill") == 'red" onload="alert(1)'
    assert rect.get("onload") is None


def test_non_finite_coordinates_are_refused():
    with pytest.raises(ValueError):
        pictures._fmt(float("nan"))


def test_a_rollover_is_drawn_as_rolling_over_not_as_a_zero_margin():
    load = CASES["unsafe_rollover"]
    result = assess(HOUCON_40FT, load)
    texts = " ".join(t.text or "" for t in _parse(pictures.rear_view_svg(_stored(result))).iter(f"{SVG}text"))
    assert "rolls over" in texts and "tilt margin" not in texts


# --- Operating conditions, CG tolerances and the route ---------------------------------

from rollover_core.conditions import Conditions  # noqa: E402
from rollover_core.simulation import Route  # noqa: E402
from rollover_core.simulation.towing import LevelChange  # noqa: E402
from rollover_core.uncertainty import Tolerances  # noqa: E402


RAMP = Conditions(heel_rad=math.radians(2.0), slope_rad=math.radians(7.0), turn_radius_m=15.0,
                  towing_speed_m_per_s=5.0 / 3.6, wind_speed_m_per_s=15.0)
ROUTE = Route((LevelChange(0.0, -0.03, "right"), LevelChange(1.8, -0.02, "right")))


def _stored(result):
    """A verdict as the database gives it back and the views load it."""
    import json

    return load_verdict(json.loads(json.dumps(dump_verdict(result))))


def _ground_angle_deg(root, drop_on_right: bool = True) -> float:
    """The angle of the ground line's undropped part; picture y points down, so a positive
    angle is its right end lower [°]."""
    [ground] = _with_class(root, "ground-line")
    points = [tuple(map(float, p.split(","))) for p in ground.get("points").split()]
    (x0, y0), (x1, y1) = points[:2] if drop_on_right else points[2:]
    return math.degrees(math.atan2(y1 - y0, x1 - x0))


@pytest.mark.parametrize("offset, side_sign", [(0.05, 1.0), (-0.05, -1.0)])
def test_the_rear_view_stands_on_the_heeled_ground_toward_the_worse_side(offset, side_sign):
    loaded = cargo(cg_lateral_offset_m=offset)
    result = assess(HOUCON_40FT, loaded, Criteria(), Site(conditions=RAMP))
    assert result.worse_side == ("right" if side_sign > 0 else "left")
    root = _parse(pictures.rear_view_svg(_stored(result)))
    # Heeled toward the drop side: that side lower, by the heel.
    assert _ground_angle_deg(root, side_sign > 0) == pytest.approx(side_sign * 2.0, abs=1e-2)
    caption = "".join(_with_class(root, "conditions-caption")[0].itertext())
    assert "2.0° heel" in caption and "15 m turn at 5 km/h" in caption and "15 m/s wind" in caption


def test_the_effective_vertical_leans_by_the_turn_and_the_wind_not_by_the_heel():
    loaded = cargo(cg_lateral_offset_m=0.05)
    result = assess(HOUCON_40FT, loaded, Criteria(), Site(conditions=RAMP))
    root = _parse(pictures.rear_view_svg(_stored(result)))
    [line] = _with_class(root, "effective-vertical")
    x1, y1, x2, y2 = (float(line.get(k)) for k in ("x1", "y1", "x2", "y2"))
    lean = math.degrees(math.atan2(x2 - x1, y2 - y1))  # from the picture's vertical, toward B positive
    conditions = result.conditions
    # Drawn on the heeled ground, true gravity is the picture's vertical: ê leans by the
    # lateral accelerations alone (the slope only shortens its projection).
    expected = math.degrees(math.atan2(conditions.lateral_accel_g + conditions.wind_accel_g,
                                       math.cos(math.radians(7.0))))
    assert lean == pytest.approx(expected, abs=0.05)
    [ninety] = _with_class(root, "ninety-degree-line")
    x1, y1, x2, y2 = (float(ninety.get(k)) for k in ("x1", "y1", "x2", "y2"))
    assert math.degrees(math.atan2(x2 - x1, y1 - y2)) == pytest.approx(-expected, abs=0.05)


def test_a_level_assessment_draws_no_conditions():
    result = assess(HOUCON_40FT, CASES["safe"])
    root = _parse(pictures.rear_view_svg(_stored(result)))
    assert not _with_class(root, "effective-vertical") and not _with_class(root, "conditions-caption")
    assert _ground_angle_deg(root) == pytest.approx(0.0, abs=1e-9)
    assert set(pictures.assessment_pictures(_stored(result))) == {"rear_view", "plan_view", "tilt_curve"}


def test_a_verdict_without_its_pictures_data_is_not_drawn():
    with pytest.raises(ValueError, match="pictures' data"):
        pictures.assessment_pictures(assess(HOUCON_40FT, CASES["safe"], Criteria(), Site(), Detail.VERDICT))


def test_every_picture_of_an_assessment_with_conditions_tolerances_and_a_route():
    loaded = cargo(cg_lateral_offset_m=0.05)
    result = assess(HOUCON_40FT, loaded, Criteria(samples=2000), Site(conditions=RAMP, tolerances=Tolerances(0.2, 0.05, 0.25, 0.03), route=ROUTE))
    drawn = pictures.assessment_pictures(_stored(result))
    assert set(drawn) == {"rear_view", "plan_view", "tilt_curve", "envelope", "phi2_histogram",
                          "towing_speeds", "towing_run"}
    for svg in drawn.values():
        _assert_self_contained(_parse(svg), svg)
    tilt = _parse(drawn["tilt_curve"])
    assert _with_class(tilt, "curve-level-worse-side") and _with_class(tilt, "curve-worse-side")
    envelope = _parse(drawn["envelope"])
    assert _with_class(envelope, "site-heel") and _with_class(envelope, "site-speed")
    histogram = _parse(drawn["phi2_histogram"])
    assert len(_with_class(histogram, "histogram-bar")) == len(result.uncertainty.phi2_histogram.counts)
    assert _with_class(_parse(drawn["towing_speeds"]), "site-speed")
    assert "cm drop at 1.8 m under the right side" in _parse(drawn["towing_speeds"]).find(f"{SVG}desc").text


def test_without_a_turn_the_envelope_has_no_speed_panel():
    result = assess(HOUCON_40FT, CASES["safe"], Criteria(), Site(conditions=Conditions(heel_rad=math.radians(1.0))))
    envelope = _parse(pictures.assessment_pictures(_stored(result))["envelope"])
    assert _with_class(envelope, "curve-heel") and not _with_class(envelope, "curve-speed")


def test_when_the_worst_case_decides_the_curves_are_the_worst_cases():
    loaded = cargo(cg_lateral_offset_m=0.05)
    result = assess(HOUCON_40FT, loaded, Criteria(samples=500), Site(conditions=RAMP, tolerances=Tolerances(0.2, 0.05, 0.25, 0.03)))
    assert result.nominal is not None
    drawn = pictures.assessment_pictures(_stored(result))
    for name in ("tilt_curve", "envelope"):
        root = _parse(drawn[name])
        description = root.find(f"{SVG}desc").text
        assert "worst case within the CG tolerances, with the CG up to 0.20 m higher" in description, name
        assert "worst case within the cg tolerances" in "".join(root.itertext()).lower(), name
    declared = _stored(assess(HOUCON_40FT, loaded, Criteria(), Site(conditions=RAMP)))
    plain = pictures.assessment_pictures(declared)
    assert "worst case" not in _parse(plain["tilt_curve"]).find(f"{SVG}desc").text
    # The critical point is the worst case's, not the declared cargo's.
    worst, declared_height = result.critical_bump_height_m, result.nominal.critical_bump_height_m
    assert f"{worst:.3f}" != f"{declared_height:.3f}"
    assert f"rolls over from a drop of {worst:.3f} m" in _parse(drawn["tilt_curve"]).find(f"{SVG}desc").text


@pytest.mark.parametrize("name", CASES)
def test_the_g_label_of_the_plan_view_sits_on_no_tipping_line(name):
    root = _parse(pictures.plan_view_svg(_stored(assess(HOUCON_40FT, CASES[name]))))
    [label] = [t for t in root.iter(f"{SVG}text") if t.text == "G"]
    box = pictures._label_box((float(label.get("x")), float(label.get("y"))), "G", 13)
    lines = [((float(line.get("x1")), float(line.get("y1"))), (float(line.get("x2")), float(line.get("y2"))))
             for line in _with_class(root, "tipping-line")]
    assert len(lines) == 2 and not pictures._crosses(box, lines)
