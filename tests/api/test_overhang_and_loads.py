"""Overhanging cargo, ground clearance, load checks and the honest wording, through the
API on both databases."""

from __future__ import annotations

import pytest
from sqlalchemy import func, select

from app.models import Assessment, Cargo

from .helpers import CIMIC_72FT, HOUCON_30FT, HOUCON_40FT, assert_error, cargo, trailer_body

# The boat: 4 m wide on the 2.6 m deck of the Houcon 40 ft, 12 m long, 20 t,
# CG 2 m above the deck.
BOAT = cargo(description="Motor yacht on its cradle", booking_ref="BK-BOAT", mass_kg=20000.0, length_m=12.0,
             width_m=4.0, height_m=5.0, cg_from_rear_m=6.1, cg_height_above_deck_m=2.0)


def test_the_boat_overhanging_a_26_m_deck_is_assessed_with_all_its_checks(client, booking):
    response = client.post("/api/v1/assessments", json={"trailer_type_id": HOUCON_40FT, "cargo": BOAT},
                           headers=booking)
    assert response.status_code == 201, response.text
    body = response.json()
    assert body["overhang"] == pytest.approx({"left_m": 0.7, "right_m": 0.7, "rear_m": 0.0, "front_m": 0.0})
    assert "The cargo overhangs the deck by 0.70 m on the left, 0.70 m on the right." in body["findings"]
    for side in ("left", "right"):
        contact = body["ground_contact"][side]
        assert contact["side"] == side and contact["touches"] is False
        assert contact["clearance_before_bump_m"] == pytest.approx(0.35)
        assert 0.0 < contact["clearance_at_rest_m"] < 0.35
    checks = body["load_checks"]
    assert set(checks) == {"running_gear_a", "running_gear_b", "coupling"}
    assert checks["running_gear_a"]["capacity_kg"] == 45000.0 and checks["coupling"]["capacity_kg"] == 60000.0
    assert all(check["excess_kg"] == 0.0 for check in checks.values())
    assert checks["running_gear_a"]["load_kg"] == pytest.approx(body["normal_force_a_n"] / 9.81)
    assert body["worse_side"] == "either" and "under either running gear" in body["reason"]
    # The compliant threshold comes first and is below the rigid one.
    keys = list(body)
    assert keys.index("static_rollover_threshold_g") < keys.index("static_rollover_threshold_rigid_g")
    assert body["static_rollover_threshold_g"] < body["static_rollover_threshold_rigid_g"]
    stored = client.get(f"/api/v1/assessments/{body['id']}", headers=booking).json()
    assert stored["ground_contact"] == body["ground_contact"] and stored["load_checks"] == body["load_checks"]


def test_135_t_over_the_pivot_line_of_the_houcon_30ft_overloads_its_running_gear(client, booking, db_session):
    heavy = cargo(mass_kg=135000.0, length_m=3.0, width_m=3.0, height_m=2.0, cg_from_rear_m=1.5,
                  cg_height_above_deck_m=1.0)
    body = client.post("/api/v1/assessments", json={"trailer_type_id": HOUCON_30FT, "cargo": heavy},
                       headers=booking).json()
    assert body["category"] == "unsafe" and body["rule"] == "running_gear_over_capacity"
    load_t = body["load_checks"]["running_gear_a"]["load_kg"] / 1000.0
    assert (f"The left (A) running-gear set carries {load_t:.1f} t, {load_t - 55.0:.1f} t more than its "
            "capacity of 55.0 t.") in body["reason"]
    assert db_session.scalar(select(Assessment.rule).where(Assessment.id == body["id"])) == "running_gear_over_capacity"


@pytest.mark.parametrize("changes, field, words", [
    ({"width_m": 4.8}, "cargo.width_m", "side overhang limit of 1 m"),
    ({"cg_lateral_offset_m": 0.5}, "cargo.cg_lateral_offset_m", "right side of the deck by 1.20 m"),
    ({"length_m": 13.0, "cg_from_rear_m": 6.5}, "cargo.cg_from_rear_m", "front end of the deck by 0.80 m"),
    ({"length_m": 14.0}, "cargo.length_m", "end overhang limits of 1 m rear and 0.5 m front"),
])
def test_overhang_beyond_the_limits_is_422_and_stores_nothing(client, booking, db_session, changes, field, words):
    response = client.post("/api/v1/assessments", json={"trailer_type_id": HOUCON_40FT, "cargo": {**BOAT, **changes}},
                           headers=booking)
    error = assert_error(response, 422, "validation_error", field)
    assert words in error["fields"][0]["reason"]
    assert db_session.scalar(select(func.count()).select_from(Assessment)) == 0
    assert db_session.scalar(select(func.count()).select_from(Cargo)) == 0


def test_a_rollover_is_stored_without_a_tilt_margin(client, booking, db_session):
    body = client.post("/api/v1/assessments", json={"trailer_type_id": HOUCON_40FT, "cargo": cargo(),
                                                    "design_bump_height_m": 0.08}, headers=booking).json()
    assert body["rollover"] is True and body["tilt_margin_deg"] is None
    assert "rolls over" in body["reason"]
    assert db_session.scalar(select(Assessment.tilt_margin_deg).where(Assessment.id == body["id"])) is None
    listed = client.get("/api/v1/assessments?category=unsafe", headers=booking).json()["items"]
    assert listed[0]["tilt_margin_deg"] is None
    options = client.post("/api/v1/evaluate/trailer-options",
                          json={"cargo": cargo(), "design_bump_height_m": 0.08}, headers=booking).json()["options"]
    assert any(o["tilt_margin_deg"] is None and o["category"] == "unsafe" for o in options)


def test_an_offset_cg_is_a_finding(client, booking):
    body = client.post("/api/v1/evaluate", json={"trailer_type_id": HOUCON_40FT,
                                                 "cargo": cargo(cg_lateral_offset_m=0.1)}, headers=booking).json()
    assert body["worse_side"] == "right"
    assert "CG 0.10 m right of the centreline." in body["findings"]


def test_seeded_types_state_their_limits_as_representative(client, booking):
    types = {t["id"]: t for t in client.get("/api/v1/trailer-types", headers=booking).json()}
    houcon_30 = types[HOUCON_30FT]
    assert (houcon_30["running_gear_set_capacity_kg"], houcon_30["coupling_capacity_kg"]) == (55000.0, 60000.0)
    assert (houcon_30["side_overhang_limit_m"], houcon_30["rear_overhang_limit_m"],
            houcon_30["front_overhang_limit_m"]) == (1.0, 1.0, 0.5)
    assert types[CIMIC_72FT]["running_gear_set_capacity_kg"] == 25000.0
    assert all(t["limits_data_source"].startswith("representative") for t in types.values())


def test_an_admin_sets_the_limits_and_assessments_follow_them(client, admin, booking):
    created = client.post("/api/v1/trailer-types", json=trailer_body(
        side_overhang_limit_m=0.3, running_gear_set_capacity_kg=20000.0, coupling_capacity_kg=30000.0,
        limits_data_source="load diagram TR-40-LD"), headers=admin)
    assert created.status_code == 201, created.text
    trailer = created.json()
    assert trailer["running_gear_set_capacity_kg"] == 20000.0 and trailer["limits_data_source"] == "load diagram TR-40-LD"
    body = client.post("/api/v1/evaluate", json={"trailer_type_id": trailer["id"], "cargo": cargo()},
                       headers=booking).json()
    assert body["rule"] == "running_gear_over_capacity"
    assert "3.5 t more than its capacity of 20.0 t" in body["reason"]
    too_wide = client.post("/api/v1/evaluate", json={"trailer_type_id": trailer["id"], "cargo": cargo(width_m=3.4)},
                           headers=booking)
    assert_error(too_wide, 422, "validation_error", "cargo.width_m")
    # Without stated capacities nothing is checked, and the answer says so with null.
    plain = client.post("/api/v1/trailer-types", json=trailer_body(name="Plain 40 ft"), headers=admin).json()
    assert plain["running_gear_set_capacity_kg"] is None and plain["limits_data_source"].startswith("not stated")
    checks = client.post("/api/v1/evaluate", json={"trailer_type_id": plain["id"], "cargo": cargo()},
                         headers=booking).json()["load_checks"]
    assert checks["coupling"]["capacity_kg"] is None and checks["coupling"]["utilisation"] is None


@pytest.mark.parametrize("changes, field", [
    ({"side_overhang_limit_m": -0.1}, "side_overhang_limit_m"),
    ({"rear_overhang_limit_m": 11.0}, "rear_overhang_limit_m"),
    ({"running_gear_set_capacity_kg": 0.0}, "running_gear_set_capacity_kg"),
    ({"coupling_capacity_kg": "lots"}, "coupling_capacity_kg"),
    ({"limits_data_source": ""}, "limits_data_source"),
])
def test_bad_trailer_limits_are_422_naming_the_field(client, admin, changes, field):
    assert_error(client.post("/api/v1/trailer-types", json=trailer_body(**changes), headers=admin),
                 422, "validation_error", field)
