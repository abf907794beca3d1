"""The verdict to JSON and back (rollover_core.assessment.types: dump_verdict, load_verdict)."""

import dataclasses
import json
import math

import pytest

from rollover_core.assessment import Criteria, Detail, Site, assess, dump_verdict, load_verdict
from rollover_core.assessment.types import Verdict, verdict_json_schema
from rollover_core.conditions import Conditions
from rollover_core.simulation import LevelChange, Route
from rollover_core.uncertainty import Tolerances

from .test_envelope import OVER_THE_PIVOTS
from .test_overhang_and_loads import BOAT, FLAT, GENERATOR, HOUCON_30, HOUCON_40, LOW_DECK

RAMP = Conditions(heel_rad=math.radians(1.0), slope_rad=math.radians(7.0), turn_radius_m=15.0,
                  towing_speed_m_per_s=5.0 / 3.6, wind_speed_m_per_s=15.0)
ROUTE = Route((LevelChange(0.0, -0.03, "right"), LevelChange(1.8, 0.02, "both")))

# The reference setups of the tests: every rule, every optional part, every detail.
CASES = {
    "generator, level": (HOUCON_40, GENERATOR, Criteria(), Site(), Detail.PICTURES),
    "boat, critical": (HOUCON_40, BOAT, Criteria(), Site(), Detail.PICTURES),
    "flat, ground contact": (LOW_DECK, FLAT, Criteria(design_bump_height_m=0.11), Site(), Detail.PICTURES),
    "135 t, overloaded": (HOUCON_30, OVER_THE_PIVOTS, Criteria(), Site(), Detail.VERDICT),
    "ramp, tolerances": (HOUCON_40, GENERATOR, Criteria(samples=500, formulation="exact"),
                         Site(conditions=RAMP, tolerances=Tolerances(0.2, 0.05, 0.25, 0.03)), Detail.PICTURES),
    "route, simulated": (HOUCON_40, GENERATOR, Criteria(safety_margin_deg=3.0),
                         Site(conditions=Conditions(towing_speed_m_per_s=5.0 / 3.6), route=ROUTE), Detail.SIMULATED),
}


@pytest.mark.parametrize("name", CASES)
def test_a_verdict_goes_to_json_and_back_unchanged(name):
    trailer, cargo, criteria, site, detail = CASES[name]
    verdict = assess(trailer, cargo, criteria, site, detail)
    text = json.dumps(dump_verdict(verdict), allow_nan=False)
    again = load_verdict(json.loads(text))
    assert again == verdict
    assert isinstance(again.sides.left.phi2_deg, float) and isinstance(again.findings, tuple)
    assert json.dumps(dump_verdict(again), allow_nan=False) == text


def test_every_optional_part_is_in_some_case():
    verdicts = [assess(*case) for case in CASES.values()]
    for part in ("uncertainty", "nominal", "towing", "pictures"):
        assert any(getattr(v, part) is not None for v in verdicts), part
    assert any(v.pictures is not None and v.pictures.simulated_curve is not None for v in verdicts)
    assert {v.category for v in verdicts} == {"safe", "critical", "unsafe"}


def test_no_nan_or_infinity_reaches_the_json():
    verdict = assess(HOUCON_40, GENERATOR, detail=Detail.VERDICT)
    broken = dataclasses.replace(verdict, sides=dataclasses.replace(
        verdict.sides, left=dataclasses.replace(verdict.sides.left, phi2_deg=math.nan)))
    with pytest.raises(ValueError, match="sides.left.phi2_deg"):
        dump_verdict(broken)


def test_what_is_not_a_verdict_is_refused():
    data = dump_verdict(assess(HOUCON_40, GENERATOR, detail=Detail.VERDICT))
    with pytest.raises(Exception) as error:
        load_verdict({**data, "category": "fine"})
    assert "category" in str(error.value)


def test_the_json_schema_names_the_enums_and_the_parts():
    schema = verdict_json_schema()
    definitions = schema["$defs"]
    assert {"Category", "Rule", "WorseSide", "Formulation", "SideResult", "Pictures", "Box"} <= set(definitions)
    assert definitions["Category"]["enum"] == ["safe", "critical", "unsafe"]
    assert set(schema["required"]) >= {field.name for field in dataclasses.fields(Verdict)
                                       if field.default is dataclasses.MISSING}
