"""The assessment under operating conditions, CG tolerances and a route (docs/model.md)."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rollover_core.assessment import ENVELOPE_RANGES, ENVELOPE_RESOLUTION, Criteria, Site, assess, dump_verdict
from rollover_core.assessment.envelope import tilt_envelope
from rollover_core.assessment.types import Bound, EnvelopeLimit
from rollover_core.conditions import LEVEL, Conditions
from rollover_core.errors import InputError
from rollover_core.simulation import LevelChange, Route
from rollover_core.uncertainty import Tolerances
from rollover_core.unit import Cargo, assemble_unit

from .test_unit import HOUCON_40

# The README's 60 t generator on the Houcon 40 ft: CG 5 m from the rear, 1.5 m above the deck.
GENERATOR = Cargo(mass_kg=60_000.0, length_m=6.0, width_m=2.5, height_m=3.0, cg_lateral_offset_m=0.0,
                  cg_from_rear_m=5.0, cg_height_above_deck_m=1.5)


def heel(degrees):
    return Conditions(heel_rad=math.radians(degrees))


def test_level_conditions_change_nothing():
    level = assess(HOUCON_40, GENERATOR)
    same = assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=LEVEL))
    assert dump_verdict(same) == dump_verdict(level)
    assert level.conditions.lateral_accel_g == 0.0 and level.conditions.wind_area_m2 == 18.0
    assert level.uncertainty is None and level.nominal is None and level.towing is None


@pytest.mark.parametrize("degrees, height", [(0, 0.064), (1, 0.054), (2, 0.045), (3, 0.037)])
def test_about_a_centimetre_less_per_degree_of_heel(degrees, height):
    # docs/model.md: critical 6.4 cm level, about 1 cm less per degree toward the bump side.
    result = assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=heel(degrees)))
    assert result.critical_bump_height_m == pytest.approx(height, abs=0.0015)


def test_two_degrees_of_heel_roll_it_over_at_the_design_bump_and_the_reason_says_so():
    result = assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=heel(2.0)))
    assert result.category == "unsafe" and result.rule == "rollover_at_design_bump"
    assert result.reason.startswith("With 2.0° heel: the unit rolls over")


def test_a_ten_kmh_turn_on_fifteen_metres_takes_it_to_about_three_point_seven_centimetres():
    result = assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=Conditions(turn_radius_m=15.0, towing_speed_m_per_s=10 / 3.6)))
    assert result.critical_bump_height_m == pytest.approx(0.037, abs=0.001)
    assert result.conditions.lateral_accel_g == pytest.approx((10 / 3.6) ** 2 / 15.0 / 9.81, rel=1e-3)
    assert "a 15 m turn at 10 km/h" in result.reason


def test_heel_toward_each_side_is_assessed_so_an_offset_cargo_is_worse_on_its_own_side():
    offset = Cargo(**{**vars(GENERATOR), "width_m": 2.3, "cg_lateral_offset_m": 0.1})
    result = assess(HOUCON_40, offset, Criteria(), Site(conditions=heel(0.5)))
    assert result.worse_side == "right"
    assert result.sides.right.phi2_deg > result.sides.left.phi2_deg
    # The same heel pushes the mirror image's worse side just as hard.
    mirrored = assess(HOUCON_40, Cargo(**{**vars(offset), "cg_lateral_offset_m": -0.1}), Criteria(), Site(conditions=heel(0.5)))
    assert mirrored.worse_side == "left"
    assert mirrored.sides.left.phi2_deg == pytest.approx(result.sides.right.phi2_deg, abs=1e-9)


def test_heel_loads_the_low_side_and_the_unit_must_stand_either_way():
    level = assess(HOUCON_40, GENERATOR)
    heeled = assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=heel(3.0)))
    assert heeled.load_checks.running_gear_b.load_kg > level.load_checks.running_gear_b.load_kg
    assert heeled.load_checks.running_gear_a.load_kg == pytest.approx(heeled.load_checks.running_gear_b.load_kg)
    assert heeled.statics.remaining_rollover_threshold_g < level.statics.remaining_rollover_threshold_g
    assert heeled.statics.remaining_rollover_threshold_g == pytest.approx(
        level.statics.remaining_rollover_threshold_g - math.tan(math.radians(3.0)), abs=0.01)


def test_the_envelope_brackets_the_limits_it_reports():
    result = assess(HOUCON_40, GENERATOR)
    limits = result.envelope
    heel_limit = limits.max_heel_deg
    assert heel_limit.bounded_by == "safe_limit" and 0.0 < heel_limit.value < 1.0
    assert assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=heel(heel_limit.value))).category == "safe"
    assert assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=heel(heel_limit.value + 0.02))).category != "safe"
    # Straight ahead the towing speed turns nothing: the whole range.
    assert limits.max_towing_speed_kmh == EnvelopeLimit(ENVELOPE_RANGES["max_towing_speed_kmh"], Bound.RANGE)
    wind = limits.max_wind_speed_ms
    assert 5.0 < wind.value < 40.0
    assert assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=Conditions(wind_speed_m_per_s=wind.value))).category == "safe"
    assert assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=Conditions(wind_speed_m_per_s=wind.value + 0.2))).category != "safe"
    words = result.envelope_words
    assert words.startswith("stays safe up to 0.") and "30+ km/h straight ahead" in words


def keeps_the_tilt_criterion(cargo, conditions, d, margin_deg):
    """What the tilt envelope keeps, from the assessment's own two sides and statics."""
    result = assess(HOUCON_40, cargo, Criteria(design_bump_height_m=d, safety_margin_deg=margin_deg), Site(conditions=conditions))
    sides = tuple(result.sides)
    return (result.statics.stable_at_rest and not any(side.rollover for side in sides)
            and min(90.0 - side.phi2_deg for side in sides) >= margin_deg)


SEARCHED = {"max_heel_deg": lambda value: {"heel_rad": math.radians(value)},
            "max_towing_speed_kmh": lambda value: {"towing_speed_m_per_s": value / 3.6},
            "max_wind_speed_ms": lambda value: {"wind_speed_m_per_s": value}}


@settings(max_examples=60, deadline=None)
@given(mass_kg=st.floats(20_000.0, 60_000.0), cg_height_m=st.floats(1.0, 1.8), offset_m=st.floats(-0.05, 0.05),
       heel_deg=st.floats(0.0, 2.0), slope_deg=st.floats(-7.0, 7.0), radius_m=st.sampled_from([None, 15.0, 40.0]),
       speed_kmh=st.floats(0.0, 10.0), wind_ms=st.floats(0.0, 20.0), d=st.sampled_from([0.03, 0.05]),
       margin_deg=st.sampled_from([0.0, 5.0]))
def test_each_tilt_envelope_limit_keeps_the_tilt_criterion_and_a_little_more_does_not(mass_kg, cg_height_m, offset_m, heel_deg, slope_deg,
                                                              radius_m, speed_kmh, wind_ms, d, margin_deg):
    cargo = Cargo(**{**vars(GENERATOR), "mass_kg": mass_kg, "cg_height_above_deck_m": cg_height_m,
                     "cg_lateral_offset_m": offset_m})
    conditions = Conditions(heel_rad=math.radians(heel_deg), slope_rad=math.radians(slope_deg), turn_radius_m=radius_m,
                            towing_speed_m_per_s=speed_kmh / 3.6, wind_speed_m_per_s=wind_ms)
    limits = tilt_envelope(HOUCON_40, cargo, assemble_unit(HOUCON_40, cargo), conditions, d, margin_deg)
    for name in ENVELOPE_RANGES:
        limit = getattr(limits, name)
        end = ENVELOPE_RANGES[name]
        if radius_m is None and name == "max_towing_speed_kmh":
            assert limit.value in (0.0, end)
            continue
        at = conditions.replaced(**SEARCHED[name](limit.value))
        if limit.bounded_by == "range":
            assert limit.value == end and keeps_the_tilt_criterion(cargo, at, d, margin_deg)
        elif limit.value == 0.0:
            assert not keeps_the_tilt_criterion(cargo, at, d, margin_deg)
        else:
            assert keeps_the_tilt_criterion(cargo, at, d, margin_deg), name
            beyond = limit.value + 2.0 * ENVELOPE_RESOLUTION * end
            if beyond <= end:
                assert not keeps_the_tilt_criterion(cargo, conditions.replaced(**SEARCHED[name](beyond)), d,
                                                    margin_deg), name


def test_the_envelope_of_the_speed_on_a_turn():
    turn = Conditions(turn_radius_m=15.0, towing_speed_m_per_s=5 / 3.6)
    result = assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=turn))
    # Critical at 5 km/h on the turn: the envelope is where it stays critical, not unsafe.
    assert result.category == "critical"
    limit = result.envelope.max_towing_speed_kmh
    assert limit.bounded_by == "safe_limit" and 5.0 < limit.value < 10.0
    at_limit = turn.replaced(towing_speed_m_per_s=limit.value / 3.6)
    assert assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=at_limit)).category == "critical"
    faster = turn.replaced(towing_speed_m_per_s=(limit.value + 0.3) / 3.6)
    assert assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=faster)).category == "unsafe"
    slower = turn.replaced(towing_speed_m_per_s=1.0 / 3.6)
    assert assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=slower)).category == "safe"


def test_the_worst_case_within_the_tolerances_decides_and_the_nominal_stays():
    # docs/model.md / the issue: 5 cm of lateral offset takes the generator (CG 4.5 m from the
    # rear) from 6.8 to 5.4 cm of critical bump height.
    declared = Cargo(**{**vars(GENERATOR), "cg_from_rear_m": 4.5})
    exact = assess(HOUCON_40, declared)
    assert exact.critical_bump_height_m == pytest.approx(0.068, abs=0.001)
    result = assess(HOUCON_40, declared, Criteria(samples=2000), Site(tolerances=Tolerances(cg_lateral_m=0.05)))
    assert result.critical_bump_height_m == pytest.approx(0.054, abs=0.001)
    assert result.nominal.category == exact.category
    assert result.nominal.critical_bump_height_m == pytest.approx(exact.critical_bump_height_m)
    assert result.category == "critical" and result.reason.startswith("With the CG up to 0.05 m further")
    assert result.uncertainty.worst_offsets.cg_lateral_m in (0.05, -0.05)
    assert 0.0 < result.uncertainty.p_below_margin < 1.0 and result.uncertainty.samples == 2000


def test_cg_height_tolerance_spans_the_issues_range():
    declared = Cargo(**{**vars(GENERATOR), "cg_from_rear_m": 4.5})
    low = assess(HOUCON_40, Cargo(**{**vars(declared), "cg_height_above_deck_m": 1.3}))
    high = assess(HOUCON_40, Cargo(**{**vars(declared), "cg_height_above_deck_m": 1.7}))
    # ±0.2 m in CG height spans 6.1 to 7.7 cm.
    assert high.critical_bump_height_m == pytest.approx(0.061, abs=0.001)
    assert low.critical_bump_height_m == pytest.approx(0.077, abs=0.001)
    ranged = assess(HOUCON_40, declared, Criteria(samples=1000), Site(tolerances=Tolerances(cg_height_m=0.2)))
    assert ranged.critical_bump_height_m == pytest.approx(high.critical_bump_height_m, abs=1e-6)


def test_zero_tolerances_are_the_declared_assessment():
    result = assess(HOUCON_40, GENERATOR, Criteria(), Site(tolerances=Tolerances()))
    assert result.uncertainty is None and result.nominal is None


def test_a_route_is_towed_at_the_sites_speed():
    route = Route((LevelChange(0.0, -0.03, "right"), LevelChange(1.8, -0.02, "right")))
    result = assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=Conditions(towing_speed_m_per_s=5 / 3.6), route=route))
    towing = result.towing
    assert towing.speed_kmh == pytest.approx(5.0)
    assert 80.0 < towing.phi_max_deg < 90.0 and towing.rollover is False
    assert towing.roll_period_s == pytest.approx(1.58, abs=0.01)
    assert len(towing.phi_max_by_speed_deg) == len(towing.speeds_kmh) == 20
    assert len(towing.time_s) == len(towing.phi_deg) <= 401
    assert towing.route[1] == LevelChange(position_m=1.8, height_change_m=-0.02, side="right")


def test_rollover_on_the_route_is_unsafe_and_names_the_route():
    route = Route(tuple(LevelChange(x, dz, "right") for x, dz in ((0.0, -0.045), (0.5, -0.045))))
    result = assess(HOUCON_40, GENERATOR, Criteria(), Site(conditions=Conditions(towing_speed_m_per_s=10 / 3.6), route=route))
    assert result.towing.rollover is True
    assert result.category == "unsafe" and result.rule == "rollover_on_route"
    assert "4.5 cm drop at 0 m under the right side, then a 4.5 cm drop at 0.5 m" in result.reason


def test_route_profiles_make_steps_and_climbed_rises():
    route = Route((LevelChange(0.0, -0.03, "right"), LevelChange(1.8, 0.05, "both")))
    profile_a, profile_b = route.profiles()
    assert profile_b.distances_m[:3] == (0.0, 0.0, 1.8)
    assert profile_b.heights_m[:2] == (0.0, -0.03)
    # The rise is climbed over √(2 R h) = 0.2 m.
    assert profile_b.distances_m[-1] == pytest.approx(2.0) and profile_b.heights_m[-1] == pytest.approx(0.02)
    assert profile_a.heights_m[-1] == pytest.approx(0.05)
    with pytest.raises(InputError) as error:
        LevelChange(1.0, 0.0, "right")
    assert error.value.field == "height_change_m"
    with pytest.raises(InputError) as error:
        Route((LevelChange(2.0, -0.01, "left"), LevelChange(1.0, -0.01, "left")))
    assert error.value.field == "route"
