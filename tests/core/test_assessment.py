import dataclasses
import json

import pytest

from rollover_core.assessment import Criteria, assess, dump_verdict, load_verdict, tilt_curve
from rollover_core.bump import bump_response
from rollover_core.errors import InputError
from rollover_core.unit import Cargo, assemble_unit

from .test_unit import HOUCON_40

CARGO = Cargo(mass_kg=40000.0, length_m=8.0, width_m=2.4, height_m=2.5, cg_lateral_offset_m=0.0,
              cg_from_rear_m=5.5, cg_height_above_deck_m=1.0)


def test_low_cargo_is_safe_with_the_reason_in_words():
    result = assess(HOUCON_40, CARGO)
    assert result.category == "safe"
    assert result.rule == "within_margins"
    assert "5.0° are left" not in result.reason and "(required 5.0°)" in result.reason
    # In roll from rest: what it rolls, where it would tip, what is left.
    assert f"rolls {result.phi2_deg - result.phi0_deg:.1f}° from rest" in result.reason
    assert f"it would tip at {90.0 - result.phi0_deg:.1f}°" in result.reason
    assert f"{result.tilt_margin_deg:.1f}° are left" in result.reason
    assert result.roll_from_rest_deg == pytest.approx(result.phi2_deg - result.phi0_deg)
    assert result.roll_to_tip_deg - result.roll_from_rest_deg == pytest.approx(result.tilt_margin_deg)
    assert result.tilt_margin_deg >= 5.0
    assert result.tilt_margin_deg == pytest.approx(90.0 - result.phi2_deg)
    assert result.bump_margin_m == pytest.approx(result.critical_bump_height_m - 0.05)
    assert result.model == "3d-analytic" and result.formulation == "impulse"


def test_high_cargo_is_critical():
    cargo = dataclasses.replace(CARGO, mass_kg=60000.0, height_m=3.5, cg_height_above_deck_m=1.6)
    result = assess(HOUCON_40, cargo)
    assert result.category == "critical"
    assert result.rule == "tilt_margin_below_safety_margin"
    assert 0.0 < result.tilt_margin_deg < 5.0
    assert "less than the required 5.0°" in result.reason
    # A smaller required margin makes the same cargo safe.
    assert assess(HOUCON_40, cargo, Criteria(safety_margin_deg=result.tilt_margin_deg - 0.1)).category == "safe"


def test_rollover_at_the_design_bump_is_unsafe():
    cargo = dataclasses.replace(CARGO, mass_kg=60000.0, height_m=4.0, cg_height_above_deck_m=2.5)
    result = assess(HOUCON_40, cargo)
    assert result.category == "unsafe"
    assert result.rule == "rollover_at_design_bump"
    assert result.rollover and result.phi2_deg == 90.0
    assert result.bump_margin_m < 0.0
    assert "rolls over" in result.reason


def test_over_swl_is_unsafe_whatever_the_tilt():
    result = assess(HOUCON_40, dataclasses.replace(CARGO, mass_kg=130000.0))
    assert result.category == "unsafe"
    assert result.rule == "over_swl"
    assert "130.0 t" in result.reason and "120.0 t" in result.reason


def test_cg_outside_the_support_triangle_is_unstable_at_rest():
    cargo = dataclasses.replace(CARGO, width_m=1.0, cg_lateral_offset_m=0.75, mass_kg=100000.0)
    result = assess(HOUCON_40, cargo)
    assert result.category == "unsafe"
    assert result.rule == "unstable_at_rest"
    assert not result.statics.stable_at_rest
    assert result.critical_bump_height_m == 0.0


def test_offset_cargo_is_worse_on_its_own_side():
    cargo = dataclasses.replace(CARGO, cg_lateral_offset_m=0.1)
    result = assess(HOUCON_40, cargo)
    assert result.worse_side == "right"
    assert result.sides.right.phi2_deg > result.sides.left.phi2_deg
    left = assess(HOUCON_40, dataclasses.replace(cargo, cg_lateral_offset_m=-0.1))
    assert left.worse_side == "left"
    assert left.phi2_deg == pytest.approx(result.phi2_deg, abs=1e-9)


def test_sides_match_the_bump_model():
    result = assess(HOUCON_40, CARGO, Criteria(design_bump_height_m=0.03, formulation="thesis"))
    unit = assemble_unit(HOUCON_40, CARGO)
    assert result.sides.right.phi2_deg == pytest.approx(bump_response(unit, 0.03, "thesis").phi2_deg, abs=1e-9)
    assert result.sides.left.phi2_deg == pytest.approx(bump_response(unit.mirrored(), 0.03, "thesis").phi2_deg,
                                                          abs=1e-9)


def test_statics_in_the_assessment():
    result = assess(HOUCON_40, CARGO)
    statics = result.statics
    total_weight = (HOUCON_40.tare_mass_kg + CARGO.mass_kg) * 9.81
    assert statics.normal_force_a_n + statics.normal_force_b_n + statics.normal_force_c_n == pytest.approx(total_weight)
    assert statics.tyre_compression_b_m == pytest.approx(statics.normal_force_b_n / 1e7)
    assert 0.0 < statics.static_rollover_threshold_g < 1.0
    assert statics.static_tilt_angle_left_deg == pytest.approx(statics.static_tilt_angle_right_deg)


def test_the_verdict_dumps_to_json_and_loads_back_equal():
    result = assess(HOUCON_40, CARGO)
    data = json.loads(json.dumps(dump_verdict(result), allow_nan=False))
    assert data["sides"]["left"]["side"] == "left"
    assert data["statics"]["stable_at_rest"] is True
    assert data["category"] == "safe" and data["rule"] == "within_margins"
    assert load_verdict(data) == result


def test_the_verdict_is_frozen_and_typed_without_mappings():
    import typing

    from rollover_core.assessment import types

    result = assess(HOUCON_40, CARGO)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.category = "unsafe"
    seen = set()

    def walk(kind):
        if kind in seen or not dataclasses.is_dataclass(kind):
            return
        seen.add(kind)
        hints = typing.get_type_hints(kind, vars(types))
        for name, hint in hints.items():
            text = repr(hint)
            assert "dict" not in text and "Any" not in text and "list" not in text, (kind.__name__, name, text)
            for part in typing.get_args(hint) or (hint,):
                for inner in typing.get_args(part) or (part,):
                    walk(inner)

    walk(types.Verdict)
    assert types.Pictures in seen and types.Geometry in seen and types.Box in seen and len(seen) > 20


@pytest.mark.parametrize("kwargs, field", [
    ({"safety_margin_deg": -1.0}, "safety_margin_deg"),
    ({"safety_margin_deg": 90.0}, "safety_margin_deg"),
    ({"design_bump_height_m": -0.01}, "design_bump_height_m"),
    ({"design_bump_height_m": 2.0}, "design_bump_height_m"),
    ({"design_bump_height_m": float("nan")}, "design_bump_height_m"),
    ({"formulation": "guess"}, "formulation"),
])
def test_assessment_settings_are_validated(kwargs, field):
    with pytest.raises(InputError) as error:
        assess(HOUCON_40, CARGO, Criteria(**kwargs))
    assert error.value.field == field


def test_tilt_curve_rises_to_rollover_at_the_critical_height():
    result = assess(HOUCON_40, CARGO)
    critical = result.critical_bump_height_m
    curve = tilt_curve(HOUCON_40, CARGO, [0.0, 0.05, critical * 0.999, critical * 1.001])
    assert curve.phi2_right_deg[0] == pytest.approx(result.phi0_deg)
    assert curve.phi2_right_deg[1] == pytest.approx(result.phi2_deg)
    assert 89.0 < curve.phi2_right_deg[2] < 90.0
    assert curve.phi2_right_deg[3] == 90.0
    with pytest.raises(InputError):
        tilt_curve(HOUCON_40, CARGO, [-0.1])


def test_cargo_limit_highest_cg_that_survives_the_design_bump():
    from rollover_core.assessment import cargo_limit

    tall = dataclasses.replace(CARGO, height_m=4.0)
    highest = cargo_limit(HOUCON_40, tall, "cg_height_above_deck_m", 0.2, 4.0)
    assert 1.0 < highest < 4.0
    assert not assess(HOUCON_40, dataclasses.replace(tall, cg_height_above_deck_m=highest - 1e-4)).rollover
    assert assess(HOUCON_40, dataclasses.replace(tall, cg_height_above_deck_m=highest + 1e-4)).rollover
    assert cargo_limit(HOUCON_40, tall, "cg_height_above_deck_m", 0.2, 0.5) is None


def test_cargo_limit_refuses_unknown_fields_and_invalid_ends():
    from rollover_core.assessment import cargo_limit

    with pytest.raises(InputError) as error:
        cargo_limit(HOUCON_40, CARGO, "colour", 0.0, 1.0)
    assert error.value.field == "field"
    with pytest.raises(InputError) as error:
        cargo_limit(HOUCON_40, CARGO, "cg_height_above_deck_m", 0.5, 9.0)
    assert error.value.field == "cg_height_above_deck_m"
