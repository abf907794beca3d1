"""Several cargo items on one trailer (issue 26): combined by the parallel-axis theorem,
overhang and ground contact by item."""

import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rollover_core.assessment import Criteria, assess
from rollover_core.errors import InputError
from rollover_core.items import CargoItem, combine_items
from rollover_core.unit import Cargo, assemble_unit, cargo_overhang, check_cargo_fits
from tests.core.test_overhang_and_loads import HOUCON_40

# Yacht on its cradle: the cradle stands on the deck, the keel 0.4 m above the deck.
CRADLE = CargoItem("cradle", mass_kg=2000.0, length_m=8.0, width_m=2.4, height_m=0.6, centre_from_rear_m=6.1,
                   centre_lateral_offset_m=0.0)
YACHT = CargoItem("yacht", mass_kg=18000.0, length_m=11.0, width_m=4.2, height_m=4.0, centre_from_rear_m=6.1,
                  centre_lateral_offset_m=0.0, base_above_deck_m=0.4, cg_height_above_base_m=1.6)


def _close(a, b, tol=1e-9):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


@settings(max_examples=60, deadline=None)
@given(mass=st.floats(2000.0, 100_000.0), length=st.floats(1.0, 10.0), width=st.floats(0.5, 2.6),
       height=st.floats(0.5, 4.0), cg_fraction=st.floats(0.1, 0.9), along=st.floats(5.0, 7.0),
       lateral=st.floats(-0.2, 0.2), split_along=st.booleans())
def test_two_equal_halves_side_by_side_assess_as_the_box_they_fill(mass, length, width, height, cg_fraction, along,
                                                                   lateral, split_along):
    cg_height = cg_fraction * height
    box = Cargo(mass_kg=mass, length_m=length, width_m=width, height_m=height, cg_lateral_offset_m=lateral,
                cg_from_rear_m=along, cg_height_above_deck_m=cg_height)
    if split_along:
        halves = [CargoItem(f"half {i}", mass / 2.0, length / 2.0, width, height, along + s * length / 4.0, lateral,
                            cg_height_above_base_m=cg_height) for i, s in enumerate((-1.0, 1.0))]
    else:
        halves = [CargoItem(f"half {i}", mass / 2.0, length, width / 2.0, height, along, lateral + s * width / 4.0,
                            cg_height_above_base_m=cg_height) for i, s in enumerate((-1.0, 1.0))]
    items = Cargo.of_items(halves)
    one, two = assemble_unit(HOUCON_40, box), assemble_unit(HOUCON_40, items)
    assert _close(one.mass_G_kg, two.mass_G_kg)
    for a, b in zip(one.r_G_m, two.r_G_m):
        assert _close(a, b)
    for row_a, row_b in zip(one.inertia_G_kgm2, two.inertia_G_kgm2):
        for a, b in zip(row_a, row_b):
            assert abs(a - b) <= 1e-9 * max(1.0, abs(one.inertia_G_kgm2[0][0]))
    first, second = assess(HOUCON_40, box), assess(HOUCON_40, items)
    assert first.category == second.category and first.rule == second.rule
    assert _close(first.phi2_deg, second.phi2_deg)
    if first.critical_bump_height_m is None:
        assert second.critical_bump_height_m is None
    else:
        assert abs(first.critical_bump_height_m - second.critical_bump_height_m) <= 2e-9
    for edge in ("left_m", "right_m", "rear_m", "front_m"):
        assert _close(getattr(first.overhang, edge), getattr(second.overhang, edge))
    for one_side, other_side in zip(first.ground_contact, second.ground_contact):
        assert one_side.touches == other_side.touches


def test_moving_an_item_moves_the_cg_as_the_hand_formula_says():
    heavy = CargoItem("machine", 30_000.0, 4.0, 2.4, 2.5, 4.0, 0.0)
    light = CargoItem("loose parts", 5_000.0, 2.0, 1.2, 1.0, 9.0, 0.5)
    before = combine_items([heavy, light])
    moved = combine_items([heavy, dataclasses.replace(light, centre_from_rear_m=10.5, centre_lateral_offset_m=-0.3,
                                                      base_above_deck_m=0.2)])
    # Δr = m_item Δr_item / m.
    assert moved.cg_from_rear_m - before.cg_from_rear_m == pytest.approx(5_000.0 * 1.5 / 35_000.0, abs=1e-12)
    assert moved.cg_lateral_offset_m - before.cg_lateral_offset_m == pytest.approx(5_000.0 * -0.8 / 35_000.0,
                                                                                    abs=1e-12)
    assert moved.cg_height_above_deck_m - before.cg_height_above_deck_m == pytest.approx(5_000.0 * 0.2 / 35_000.0,
                                                                                          abs=1e-12)
    assert before.cg_from_rear_m == pytest.approx((30_000.0 * 4.0 + 5_000.0 * 9.0) / 35_000.0, abs=1e-12)
    assert before.cg_height_above_deck_m == pytest.approx((30_000.0 * 1.25 + 5_000.0 * 0.5) / 35_000.0, abs=1e-12)


def test_the_combined_inertia_is_the_hand_parallel_axis_sum():
    a = CargoItem("a", 1000.0, 2.0, 1.0, 1.0, 3.0, -0.5, inertia_roll_kgm2=100.0, inertia_pitch_kgm2=200.0,
                  inertia_yaw_kgm2=250.0)
    b = CargoItem("b", 3000.0, 2.0, 1.0, 1.0, 5.0, 0.5)
    combined = combine_items([a, b])
    # Offsets from the combined CG (lateral, along, up): a (−0.75, −1.5, 0), b (0.25, 0.5, 0).
    box_b = (3000.0 / 12.0 * (4.0 + 1.0), 3000.0 / 12.0 * (1.0 + 1.0), 3000.0 / 12.0 * (1.0 + 4.0))
    i = combined.inertia_kgm2
    assert i[0][0] == pytest.approx(200.0 + 1000.0 * 1.5 ** 2 + box_b[0] + 3000.0 * 0.5 ** 2)
    assert i[1][1] == pytest.approx(100.0 + 1000.0 * 0.75 ** 2 + box_b[1] + 3000.0 * 0.25 ** 2)
    assert i[2][2] == pytest.approx(250.0 + 1000.0 * (0.75 ** 2 + 1.5 ** 2) + box_b[2] + 3000.0 * (0.25 ** 2 + 0.5 ** 2))
    assert i[0][1] == pytest.approx(-(1000.0 * 0.75 * 1.5 + 3000.0 * 0.25 * 0.5))
    assert i[0][2] == 0.0 and i[1][2] == 0.0


def test_the_yacht_on_its_cradle_is_assessed_with_the_hull_overhanging_and_the_cradle_not():
    cargo = Cargo.of_items([CRADLE, YACHT])
    assert cargo.mass_kg == 20_000.0
    assert cargo.cg_height_above_deck_m == pytest.approx((2000.0 * 0.3 + 18_000.0 * 2.0) / 20_000.0)
    result = assess(HOUCON_40, cargo)
    assert result.category in ("safe", "critical", "unsafe")
    assert result.overhang.left_m == pytest.approx(0.8) and result.overhang.right_m == pytest.approx(0.8)
    cradle_only = cargo_overhang(HOUCON_40, Cargo.of_items([CRADLE]))
    assert not cradle_only.any
    # The hull is named as what overhangs; the cradle, within the deck, is not.
    assert "Item 2 (yacht) overhangs the deck by 0.80 m on the left, 0.80 m on the right." in result.findings
    assert not any("overhangs" in finding and "item 2" not in finding.lower() for finding in result.findings)
    one_box = Cargo(mass_kg=20_000.0, length_m=11.0, width_m=4.2, height_m=4.4, cg_lateral_offset_m=0.0,
                    cg_from_rear_m=6.1, cg_height_above_deck_m=cargo.cg_height_above_deck_m)
    # A single enclosing box would put the hull's edge on the deck: less clearance at rest.
    boxed = assess(HOUCON_40, one_box)
    assert result.ground_contact.right.clearance_at_rest_m > boxed.ground_contact.right.clearance_at_rest_m


def test_an_item_beyond_the_overhang_limit_is_named():
    wide = dataclasses.replace(YACHT, centre_lateral_offset_m=0.3)
    with pytest.raises(InputError) as caught:
        check_cargo_fits(HOUCON_40, Cargo.of_items([CRADLE, wide]))
    assert caught.value.field == "items[1].centre_lateral_offset_m"
    with pytest.raises(InputError) as caught:
        CargoItem("bad", 1000.0, 1.0, 1.0, 1.0, 3.0, 0.0, cg_height_above_base_m=1.5)
    assert caught.value.field == "cg_height_above_base_m"


def test_a_cargo_of_items_takes_no_whole_cargo_inertia():
    with pytest.raises(InputError) as caught:
        dataclasses.replace(Cargo.of_items([CRADLE]), inertia_kgm2=(1.0, 1.0, 1.0))
    assert caught.value.field == "inertia_kgm2"


def test_the_yachts_hull_touching_the_ground_is_named_and_one_box_is_said_as_before():
    """On a low deck the hull that stands out beyond it reaches the ground after the drop:
    the words name the item whose edge it is, and a one-box cargo reads as it always has."""
    low_deck = dataclasses.replace(HOUCON_40, deck_height_m=0.25, pivot_height_m=0.2)
    hull = dataclasses.replace(YACHT, base_above_deck_m=0.0, height_m=1.0, cg_height_above_base_m=0.3, width_m=4.6)
    cradle = dataclasses.replace(CRADLE, height_m=0.3)
    result = assess(low_deck, Cargo.of_items([cradle, hull]), Criteria(design_bump_height_m=0.1))
    assert (result.category, result.rule) == ("critical", "ground_contact")
    assert [contact.item for contact in result.ground_contact] == [1, 1]
    assert result.reason.startswith(
        "With the ground dropping under the left (pivot A) running gear, the lower left edge of item 2 (yacht) "
        "touches the ground at a tilt of ")
    assert "the cargo's" not in result.reason and "cradle" not in result.reason
    assert result.findings[0] == "Item 2 (yacht) overhangs the deck by 1.00 m on the left, 1.00 m on the right."
    assert result.findings[1].startswith("With the ground dropping under the left (pivot A) running gear, the lower "
                                         "left edge of item 2 (yacht) touches the ground")
    combined = Cargo.of_items([cradle, hull])
    one_box = Cargo(mass_kg=combined.mass_kg, length_m=11.0, width_m=4.6, height_m=1.0, cg_lateral_offset_m=0.0,
                    cg_from_rear_m=6.1, cg_height_above_deck_m=combined.cg_height_above_deck_m)
    boxed = assess(low_deck, one_box, Criteria(design_bump_height_m=0.1))
    assert boxed.rule == "ground_contact"
    assert "the cargo's lower left edge touches the ground" in boxed.reason and "item" not in boxed.reason
    assert boxed.findings[0] == "The cargo overhangs the deck by 1.00 m on the left, 1.00 m on the right."


def test_an_item_without_a_description_is_named_by_its_number():
    from rollover_core.assessment.types import Contact, ContactBody, Side
    from rollover_core.assessment.words import contact_words

    contact = Contact(side=Side.RIGHT, touches=True, body=ContactBody.CARGO, touch_tilt_deg=5.0,
                      clearance_at_rest_m=None, clearance_before_bump_m=0.3, item=0)
    assert "the lower right edge of item 1 touches" in contact_words(contact, (" ",))
    assert "the cargo's lower right edge touches" in contact_words(contact)
