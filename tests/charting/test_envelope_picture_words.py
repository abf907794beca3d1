"""Issue 22, item 3, in the envelope picture: its label and its description never say more
than the verdict's category allows."""

from __future__ import annotations

import re

from rollover_core.assessment import Criteria, Detail, Site, assess, dump_verdict, load_verdict
from rollover_core.conditions import Conditions

from app.pictures import assessment_pictures
from tests.core.test_overhang_and_loads import BOAT, GENERATOR, HOUCON_40

from .test_chart_labels import CASES, drawn

CALM_QUAY = Site(conditions=Conditions(turn_radius_m=30.0, towing_speed_m_per_s=1.0, wind_speed_m_per_s=2.0))


def _described(svg: str) -> str:
    return " ".join(re.findall(r"<desc[^>]*>(.*?)</desc>", svg, flags=re.S))


def test_an_unsafe_verdict_draws_no_limit_and_its_description_says_unsafe():
    trailer, cargo, site = CASES["generator on the stern ramp"]
    assert assess(trailer, cargo, Criteria(), site, Detail.VERDICT).category == "unsafe"
    svg = drawn("generator on the stern ramp", False)["envelope"]
    assert "safe up to" not in svg and "stays safe" not in svg
    assert "The envelope: unsafe at the site" in _described(svg) or "The envelope: unsafe already" in _described(svg)


def _envelope_of(trailer, cargo, site):
    verdict = assess(trailer, cargo, Criteria(), site, Detail.SIMULATED)
    return verdict, assessment_pictures(load_verdict(dump_verdict(verdict)))["envelope"]


def test_a_critical_verdict_marks_its_limit_as_not_unsafe():
    verdict, svg = _envelope_of(HOUCON_40, BOAT, CALM_QUAY)
    assert verdict.category == "critical"
    assert "stays safe" not in svg and "The envelope: critical" in _described(svg)
    assert ">not unsafe up to 0.3 °<" in svg and ">safe up to" not in svg


def test_a_safe_verdict_describes_its_envelope_in_the_verdicts_words():
    verdict, svg = _envelope_of(HOUCON_40, GENERATOR, CALM_QUAY)
    assert verdict.category == "safe"
    assert verdict.envelope_words.startswith("stays safe up to")
    assert verdict.envelope_words.rstrip(".") in _described(svg) and ">safe up to 0.1 °<" in svg
