"""The one chart module: matplotlib figures as inline SVG the pages' CSP allows, in one style."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import pytest

from charts import drawing, style
from charts.sweep import NOTE_CHARACTERS, Series, Sweep, sweep_chart
from charts.tilt_curve import PRINT, SCREEN, TiltCurve, tilt_curve_chart

SVG = "{http://www.w3.org/2000/svg}"

CURVE = TiltCurve(
    drop_heights_m=[0.0, 0.02, 0.04, 0.06, 0.08, 0.10],
    phi2_worse_deg=[77.7, 79.5, 81.6, 84.3, 87.6, 90.0],
    phi2_other_deg=[77.7, 79.0, 80.6, 82.5, 84.9, 88.0],
    worse_side="right",
    design_drop_height_m=0.05,
    phi2_deg=84.3,
    rollover=False,
    critical_drop_height_m=0.064,
    safety_margin_deg=5.0,
    simulation_drop_heights_m=[0.0, 0.05, 0.10],
    simulation_phi2_deg=[77.7, 84.0, 89.2],
)

SWEEP = Sweep(variable=("drop height d", "m"), values=[0.0, 0.06, 0.12],
              series=[Series("ϕ1", [71.4, 74.5, 77.6], "dashed"), Series("ϕ2", [71.4, 77.7, 90.0]),
                      Series("ϕ2 simulation", [71.4, 77.5, 90.0], "points")],
              title="Tilt against the drop height d",
              note=", ".join(f"variable_{i} = {i}.5" for i in range(14)))


def texts(svg: str) -> list[ET.Element]:
    return list(ET.fromstring(svg).iter(f"{SVG}text"))


def words(svg: str) -> str:
    return " ".join("".join(t.itertext()) for t in texts(svg))


@pytest.mark.parametrize("size", [SCREEN, PRINT])
def test_the_tilt_curve_is_csp_safe_accessible_svg(size):
    svg = tilt_curve_chart(CURVE, size)
    root = ET.fromstring(svg)
    assert root.get("role") == "img"
    assert root.find(f"{SVG}title").text == "Tilt after the drop against the drop height"
    assert "rolls over from a drop of 0.064 m" in root.find(f"{SVG}desc").text
    assert "<style" not in svg and "<script" not in svg and "<metadata" not in svg
    assert all(element.get("style") is None for element in root.iter())
    # Width in CSS px, 4/3 of the figure's points, so the figure's point sizes hold at full size.
    assert float(root.get("width")) == pytest.approx(size.width_in * 96, abs=0.1)
    assert root.get("viewBox") == f"0 0 {size.width_in * 72:g} {size.height_in * 72:g}"


def test_the_tilt_curve_keeps_its_content():
    svg = tilt_curve_chart(CURVE)
    root = ET.fromstring(svg)
    classes = {c for e in root.iter() for c in (e.get("class") or "").split()}
    assert {"curve-worse-side", "curve-other-side", "curve-simulation", "design-point", "critical-point"} <= classes
    text = words(svg)
    for expected in ("drop height d [m]", "tilt after the drop ϕ2 [°]", "rollover", "critical (margin < 5°)",
                     "safe", "design drop 0.050 m: ϕ2 84.3°", "critical 0.064 m",
                     "drop under the right side (worse)", "drop under the left side",
                     "multibody simulation, worse side"):
        assert expected in text


def test_without_simulation_or_critical_height_neither_is_drawn():
    plain = TiltCurve(**{**CURVE.__dict__, "simulation_drop_heights_m": None, "simulation_phi2_deg": None,
                         "critical_drop_height_m": None})
    svg = tilt_curve_chart(plain)
    assert 'class="curve-simulation"' not in svg and 'class="critical-point"' not in svg
    assert "does not roll over for any drop up to 1 m" in svg


def test_no_text_is_smaller_than_the_style_allows():
    for svg in (tilt_curve_chart(CURVE, PRINT), sweep_chart(SWEEP)):
        sizes = [float(t.get("font-size").removesuffix("px")) for t in texts(svg)]
        assert sizes and min(sizes) >= style.SMALLEST_TEXT_PT


def test_two_charts_on_one_page_share_no_id_and_refer_only_to_their_own():
    ids = []
    for svg in (tilt_curve_chart(CURVE), sweep_chart(SWEEP)):
        root = ET.fromstring(svg)
        own = {e.get("id") for e in root.iter() if e.get("id")}
        ids.append(own)
        for element in root.iter():
            for name, value in element.attrib.items():
                targets = re.findall(r"url\(#([^)]*)\)", value) + ([value[1:]] if name == "href" else [])
                assert all(target in own for target in targets), (name, value)
    assert ids[0] and not ids[0] & ids[1]


def test_the_same_chart_gives_the_same_svg():
    assert tilt_curve_chart(CURVE) == tilt_curve_chart(CURVE)


def test_the_sweep_wraps_its_note_and_labels_both_axes_with_units():
    svg = sweep_chart(SWEEP)
    text = words(svg)
    assert "drop height d [m]" in text and "tilt angle [°]" in text and "90°: rollover" in text
    assert "variable_13 = 13.5" in text
    # The fixed values wrap onto lines short enough for the figure instead of running off it.
    lines = ["".join(t.itertext()) for t in texts(svg) if "variable_" in "".join(t.itertext())]
    assert len(lines) >= 2 and all(len(line) <= NOTE_CHARACTERS for line in lines)


def test_an_axis_without_a_unit_is_refused():
    with pytest.raises(ValueError):
        style.axis_label("tilt angle", "")


def test_matplotlib_styles_become_attributes():
    with drawing.new_figure(style.Size(3, 2)) as figure:
        axes = figure.add_subplot()
        drawing.mark(axes.plot([0, 1], [0, 1], linestyle="--")[0], "my-line")
        style.label_axes(axes, ("time t", "s"), ("speed v", "m/s"))
        svg = drawing.render(figure, "A line", "One dashed line.")
    root = ET.fromstring(svg)
    [line] = [e for e in root.iter() if e.get("class") == "my-line"]
    path = next(line.iter(f"{SVG}path"))
    assert path.get("stroke-dasharray") and path.get("stroke") == style.SERIES[0]
    assert root.get("stroke-linejoin") == "round"
    assert "time t [s]" in words(svg)


def test_a_namespace_prefix_registered_elsewhere_does_not_change_the_svg():
    # WeasyPrint, drawing a PDF report in the same server, registers one: the pages' charts
    # then came out as <svg:svg>, which HTML does not draw.
    before = tilt_curve_chart(CURVE)
    registered = dict(ET._namespace_map)
    ET.register_namespace("svg", "http://www.w3.org/2000/svg")
    try:
        assert tilt_curve_chart(CURVE) == before
        assert before.startswith("<svg ")
    finally:
        ET._namespace_map.clear()
        ET._namespace_map.update(registered)


def _drawn_figure(monkeypatch, module, chart, *args):
    """The matplotlib figure a chart function renders, as it was rendered."""
    captured = []
    real = module.render

    def capturing(figure, *rest, **options):
        svg = real(figure, *rest, **options)
        captured.append(figure)
        return svg

    monkeypatch.setattr(module, "render", capturing)
    chart(*args)
    return captured[0]


@pytest.mark.parametrize("size", [SCREEN, PRINT])
@pytest.mark.parametrize("case", ["sample", "report", "rollover"])
def test_the_tilt_curves_labels_sit_on_no_curve_and_on_no_other_label(monkeypatch, size, case):
    import dataclasses

    from charts import tilt_curve as module

    curve = CURVE
    if case == "report":
        # The approved generator of the README's report: the design label used to sit on the curve.
        heights = [0.0915 * 1.3 * i / 120 for i in range(121)]
        rise = [73.3 + 5.5 * (d / 0.05) ** 1.6 for d in heights]
        curve = dataclasses.replace(CURVE, drop_heights_m=heights, phi2_worse_deg=[min(p, 90.0) for p in rise],
                                    phi2_other_deg=[min(p, 90.0) for p in rise], sides_alike=True,
                                    phi2_deg=78.8, critical_drop_height_m=0.0915,
                                    simulation_drop_heights_m=heights[::8],
                                    simulation_phi2_deg=[min(p + 0.4, 90.0) for p in rise[::8]])
    elif case == "rollover":
        curve = dataclasses.replace(CURVE, phi2_deg=95.0, rollover=True, critical_drop_height_m=0.04)
    figure = _drawn_figure(monkeypatch, module, tilt_curve_chart, curve, size)
    assert drawing.label_collisions(figure) == []
