"""Issue 22, item 7: no chart label sits on a curve or on another label, read back from the
drawn SVG of every picture the detail page and the report show, for verdicts of every
kind: the generator, the 4 m boat, a high-CG machine, a cargo of items, and a site with
operating conditions, CG tolerances and a route."""

from __future__ import annotations

import functools
import json
import math

import pytest
from rollover_core.assessment import Criteria, Detail, Site, assess, dump_verdict, load_verdict
from rollover_core.conditions import Conditions
from rollover_core.items import CargoItem
from rollover_core.simulation import LevelChange, Route
from rollover_core.uncertainty import Tolerances
from rollover_core.unit import Cargo

from app.pictures import assessment_pictures
from tests.core.test_overhang_and_loads import BOAT, GENERATOR, HOUCON_30, HOUCON_40

from .svg_geometry import label_problems, labels

HIGH_CG = Cargo(mass_kg=40000.0, length_m=6.0, width_m=2.4, height_m=3.2, cg_lateral_offset_m=0.1,
                cg_from_rear_m=4.0, cg_height_above_deck_m=2.0)
YACHT_ON_ITS_CRADLE = Cargo.of_items([
    CargoItem("cradle", 2000.0, 8.0, 2.4, 0.6, 6.1, 0.0),
    CargoItem("yacht", 18000.0, 11.0, 4.2, 4.0, 6.1, 0.0, base_above_deck_m=0.4, cg_height_above_base_m=1.6),
    CargoItem("tender", 3000.0, 3.0, 1.5, 1.2, 2.0, 0.6),
])
OVER_THE_PIVOTS = Cargo(mass_kg=135_000.0, length_m=4.0, width_m=2.5, height_m=2.0, cg_lateral_offset_m=0.0,
                        cg_from_rear_m=1.5, cg_height_above_deck_m=1.0)
STERN_RAMP = Site(
    conditions=Conditions(heel_rad=math.radians(1.0), turn_radius_m=15.0, towing_speed_m_per_s=5 / 3.6,
                          wind_speed_m_per_s=10.0),
    tolerances=Tolerances(cg_height_m=0.2, cg_lateral_m=0.05, cg_along_m=0.25, mass_fraction=0.03),
    route=Route((LevelChange(0.0, -0.03, "right"), LevelChange(1.8, -0.02, "right"))))
QUAY_WITH_TOLERANCES = Site(conditions=Conditions(heel_rad=math.radians(0.5), turn_radius_m=30.0,
                                                  towing_speed_m_per_s=5 / 3.6),
                            tolerances=Tolerances(cg_height_m=0.1, cg_lateral_m=0.02),
                            route=Route((LevelChange(0.0, -0.02, "left"),)))

CASES = {
    "generator": (HOUCON_40, GENERATOR, Site()),
    "boat": (HOUCON_40, BOAT, Site()),
    "high CG": (HOUCON_40, HIGH_CG, Site()),
    "items": (HOUCON_40, YACHT_ON_ITS_CRADLE, Site()),
    "generator at the quay": (HOUCON_40, GENERATOR, QUAY_WITH_TOLERANCES),
    "generator on the stern ramp": (HOUCON_40, GENERATOR, STERN_RAMP),
    "high CG on the stern ramp": (HOUCON_40, HIGH_CG, STERN_RAMP),
    "overload on the stern ramp": (HOUCON_30, OVER_THE_PIVOTS, STERN_RAMP),
}
PICTURES = ("rear_view", "plan_view", "tilt_curve", "envelope", "phi2_histogram", "towing_speeds", "towing_run")


@functools.cache
def drawn(case: str, for_print: bool) -> dict[str, str]:
    trailer, cargo, site = CASES[case]
    verdict = assess(trailer, cargo, Criteria(), site, Detail.SIMULATED)
    # As the views draw it: from the verdict as stored.
    return assessment_pictures(load_verdict(json.loads(json.dumps(dump_verdict(verdict)))), for_print=for_print)


def test_the_cases_draw_every_picture_and_every_category():
    names = {name for case in CASES for name in drawn(case, False)}
    assert names == set(PICTURES)
    assert {assess(CASES[case][0], CASES[case][1], Criteria(), CASES[case][2], Detail.VERDICT).category
            for case in CASES} == {"safe", "critical", "unsafe"}


KNOWN: dict = {}


@pytest.mark.parametrize("for_print", [False, True], ids=["screen", "print"])
@pytest.mark.parametrize("case", CASES)
def test_no_label_covers_a_curve_or_another_label_or_runs_off(case, for_print):
    problems = {}
    for name, svg in drawn(case, for_print).items():
        assert labels(svg), name
        found = label_problems(svg)
        if found and ((case, name) in KNOWN or (case, name, for_print) in KNOWN):
            continue
        if found:
            problems[name] = found
    assert problems == {}


def test_the_check_finds_a_label_on_a_curve_and_two_labels_on_each_other():
    svg = ('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 100" class="picture">'
           '<polyline points="0,50 200,50" fill="none" stroke="#000"/>'
           '<text x="10" y="54" font-size="12">on the line</text>'
           '<text x="120" y="20" font-size="12">one</text><text x="130" y="22" font-size="12">two</text>'
           '<text x="190" y="90" font-size="12">off the edge</text></svg>')
    assert label_problems(svg) == ["'on the line' covers polyline", "'one' covers 'two'",
                                   "'off the edge' runs off the picture"]
