"""The envelope obeys every rule that decides the category, and its words never contradict it
(issue "One verdict", item 3)."""

import math

import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from rollover_core.assessment import ENVELOPE_RANGES, ENVELOPE_RESOLUTION, Criteria, Detail, Site, assess
from rollover_core.assessment.envelope import SEARCHED
from rollover_core.assessment.types import Bound, Category, Envelope, EnvelopeLimit
from rollover_core.assessment.words import envelope_words
from rollover_core.conditions import LEVEL, Conditions
from rollover_core.errors import InputError
from rollover_core.uncertainty import Tolerances
from rollover_core.unit import Cargo, TrailerType

from .test_overhang_and_loads import BOAT, GENERATOR, HOUCON_30, HOUCON_40

# The 135 t cargo standing over the pivot line of the Houcon 30 ft: each running-gear
# set carries 71.1 t of its 55 t capacity.
OVER_THE_PIVOTS = Cargo(mass_kg=135_000.0, length_m=4.0, width_m=2.5, height_m=2.0, cg_lateral_offset_m=0.0,
                        cg_from_rear_m=HOUCON_30.pivot_from_rear_m, cg_height_above_deck_m=1.0)


def test_an_overloaded_running_gear_is_unsafe_and_its_envelope_says_why():
    result = assess(HOUCON_30, OVER_THE_PIVOTS)
    assert result.category == "unsafe" and result.rule == "running_gear_over_capacity"
    assert result.envelope_words.startswith("unsafe already on level ground: the left (A) running-gear set "
                                            "carries 71.1 t, 16.1 t more than its capacity of 55.0 t.")
    assert "stays safe" not in result.envelope_words
    # Nothing makes it worse than unsafe: every value is its range's end.
    assert all(getattr(result.envelope, name) == EnvelopeLimit(end, Bound.RANGE)
               for name, end in ENVELOPE_RANGES.items())


def test_the_wide_boat_is_critical_on_the_level_quay_and_its_envelope_says_so():
    result = assess(HOUCON_40, BOAT)
    assert result.category == "critical"
    words = result.envelope_words
    assert words.startswith("critical already on level ground (3.4° are left after the drop, 5.0° required); "
                            "stays critical, not unsafe, up to ")
    assert "not safe even" not in words.lower()
    heel = result.envelope.max_heel_deg.value
    assert assess(HOUCON_40, BOAT, Criteria(), Site(conditions=Conditions(heel_rad=math.radians(heel)))
                  ).category == "critical"
    assert assess(HOUCON_40, BOAT, Criteria(), Site(conditions=Conditions(heel_rad=math.radians(heel + 0.05)))
                  ).category == "unsafe"


def test_at_one_degree_of_heel_no_envelope_value_reads_zero():
    result = assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=Conditions(heel_rad=math.radians(1.0))))
    assert result.category == "critical"
    words = result.envelope_words
    assert words.startswith("critical at the site's conditions (") and "stays critical, not unsafe, up to" in words
    assert " 0 km/h" not in words and " 0 m/s" not in words
    assert result.envelope.max_towing_speed_kmh == EnvelopeLimit(30.0, Bound.RANGE)
    assert result.envelope.max_heel_deg.value > 1.0


def test_a_zero_value_reads_not_at_any():
    zero = EnvelopeLimit(0.0, Bound.SAFE_LIMIT)
    words = envelope_words(Envelope(zero, EnvelopeLimit(30.0, Bound.RANGE), zero), LEVEL, Category.SAFE, "", True)
    assert words == "stays safe up to 30+ km/h straight ahead; not at any heel / wind"
    assert " 0" not in words


def test_the_load_capacity_bounds_the_heel():
    # Heel loads the low side's running gear: past its capacity the unit is unsafe, long
    # before it would tip.
    heavy = Cargo(mass_kg=100_000.0, length_m=4.0, width_m=2.8, height_m=1.2, cg_lateral_offset_m=0.0,
                  cg_from_rear_m=HOUCON_30.pivot_from_rear_m + 1.0, cg_height_above_deck_m=0.4)
    result = assess(HOUCON_30, heavy)
    assert result.category == "safe" and result.tilt_margin_deg > 25.0
    heel = result.envelope.max_heel_deg
    assert heel.bounded_by == Bound.SAFE_LIMIT and 4.0 < heel.value < 6.0
    beyond = assess(HOUCON_30, heavy, Criteria(),
                    Site(conditions=Conditions(heel_rad=math.radians(heel.value + 2 * ENVELOPE_RESOLUTION * 10.0))))
    assert beyond.rule == "running_gear_over_capacity"


# --- The property: on random trailers, cargo and sites ------------------------------------


@st.composite
def setups(draw):
    track = draw(st.floats(0.9, 1.4))
    width = draw(st.floats(max(track, 2.4), 3.2))
    length = draw(st.floats(9.0, 19.0))
    pivot_from_rear = draw(st.floats(1.0, 2.5))
    capacity = draw(st.sampled_from([None, 40_000.0, 55_000.0]))
    trailer = TrailerType(
        name="random", pivot_track_m=track, pivot_height_m=0.35, pivot_from_rear_m=pivot_from_rear,
        coupling_ahead_of_pivots_m=length - pivot_from_rear - 0.5, coupling_height_above_pivots_m=0.0,
        deck_height_m=draw(st.floats(0.6, 1.0)), platform_length_m=length, platform_width_m=width,
        tare_mass_kg=10_000.0, running_gear_set_mass_kg=1_000.0, swl_kg=120_000.0, axle_oscillation_limit_deg=11.0,
        side_overhang_limit_m=draw(st.sampled_from([0.0, 1.0])), rear_overhang_limit_m=1.0,
        front_overhang_limit_m=0.5, running_gear_set_capacity_kg=capacity,
        coupling_capacity_kg=None if capacity is None else 60_000.0)
    cargo_length = draw(st.floats(2.0, min(8.0, length)))
    cargo_width = draw(st.floats(1.5, width + 2.0 * trailer.side_overhang_limit_m))
    height = draw(st.floats(1.0, 4.5))
    room = max(0.0, (width + 2.0 * trailer.side_overhang_limit_m - cargo_width) / 2.0)
    cargo = Cargo(mass_kg=draw(st.floats(5_000.0, 80_000.0)), length_m=cargo_length, width_m=cargo_width,
                  height_m=height, cg_lateral_offset_m=draw(st.floats(-min(room, 0.2), min(room, 0.2))),
                  cg_from_rear_m=draw(st.floats(cargo_length / 2.0, length - cargo_length / 2.0)),
                  cg_height_above_deck_m=draw(st.floats(0.2, 0.7)) * height)
    conditions = Conditions(
        heel_rad=math.radians(draw(st.floats(0.0, 3.0))), slope_rad=math.radians(draw(st.floats(-7.0, 7.0))),
        turn_radius_m=draw(st.sampled_from([None, 15.0, 40.0])), towing_speed_m_per_s=draw(st.floats(0.0, 10.0)) / 3.6,
        wind_speed_m_per_s=draw(st.floats(0.0, 20.0)))
    tolerances = draw(st.sampled_from([Tolerances(), Tolerances(), Tolerances(), Tolerances(0.1, 0.05, 0.2, 0.03)]))
    criteria = Criteria(design_bump_height_m=draw(st.sampled_from([0.03, 0.05, 0.08])),
                        safety_margin_deg=draw(st.sampled_from([0.0, 5.0, 10.0, 15.0])), samples=64)
    return trailer, cargo, criteria, Site(conditions=conditions, tolerances=tolerances)


def category_of(trailer, cargo, criteria, site) -> Category:
    return assess(trailer, cargo, criteria, site, Detail.VERDICT).category


@pytest.mark.thorough
@settings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(setup=setups())
def test_every_envelope_value_keeps_the_category_and_a_little_more_does_not(setup):
    trailer, cargo, criteria, site = setup
    try:
        result = assess(trailer, cargo, criteria, site, Detail.VERDICT)
    except InputError:
        assume(False)
    category = result.category
    event(f"{category.value}, {'with' if site.tolerances.any else 'without'} tolerances")
    for name, end in ENVELOPE_RANGES.items():
        limit = getattr(result.envelope, name)
        at = Site(conditions=SEARCHED[name](site.conditions, limit.value), tolerances=site.tolerances)
        if limit.bounded_by == Bound.RANGE:
            assert limit.value == end
            # Nothing is worse than unsafe, and at the range's end the wind on a light unit
            # may be past what the model takes (more than 1 g): no probe there.
            if category != Category.UNSAFE:
                assert category_of(trailer, cargo, criteria, at).rank <= category.rank, name
            continue
        here = category_of(trailer, cargo, criteria, at)
        beyond = limit.value + 2.0 * ENVELOPE_RESOLUTION * end
        if limit.value == 0.0 and here.rank > category.rank:
            # Worse than the site already without this condition: "not at any …".
            continue
        assert here.rank <= category.rank, (name, limit, here)
        if beyond <= end:
            above = Site(conditions=SEARCHED[name](site.conditions, beyond), tolerances=site.tolerances)
            assert category_of(trailer, cargo, criteria, above).rank > category.rank, (name, limit)
    words = result.envelope_words
    assert words.startswith({"safe": "stays safe", "critical": "critical", "unsafe": "unsafe"}[category])
