"""Request bodies and checks shared by the API tests."""

from __future__ import annotations

import copy

# Trailer ids as seeded by migration 0002 (in table order of docs/design.md).
HOUCON_30FT = 1
HOUCON_40FT = 2
CIMIC_62FT = 3
CIMIC_72FT = 4
ROKO_40FT = 5
# Site profile ids as seeded by migration 0006.
LEVEL_QUAY = 1
STERN_RAMP = 2

# A generator on the Houcon 40 ft trailer: safe with the default margins.
GENERATOR = {
    "description": "Diesel generator set",
    "booking_ref": "BK-1001",
    "mass_kg": 60000.0,
    "length_m": 6.0,
    "width_m": 2.5,
    "height_m": 3.0,
    "cg_lateral_offset_m": 0.0,
    "cg_from_rear_m": 5.0,
    "cg_height_above_deck_m": 1.5,
}


def cargo(**changes) -> dict:
    body = copy.deepcopy(GENERATOR)
    body.update(changes)
    return body


def assessment_body(trailer_type_id: int = HOUCON_40FT, **cargo_changes) -> dict:
    return {"trailer_type_id": trailer_type_id, "cargo": cargo(**cargo_changes)}


def trailer_body(**changes) -> dict:
    body = {
        "name": "Test rolltrailer 40 ft",
        "pivot_track_m": 1.1,
        "pivot_height_m": 0.35,
        "pivot_from_rear_m": 1.5,
        "coupling_ahead_of_pivots_m": 11.0,
        "coupling_height_above_pivots_m": 0.0,
        "deck_height_m": 0.8,
        "platform_length_m": 12.2,
        "platform_width_m": 2.6,
        "tare_mass_kg": 9000.0,
        "running_gear_set_mass_kg": 1000.0,
        "swl_kg": 120000.0,
        "axle_oscillation_limit_deg": 11.0,
        "tyre_stiffness_n_per_m": 1.0e7,
        "tyre_damping_ns_per_m": 1.5e5,
        "data_source": "drawing TR-40-001 rev. B",
    }
    body.update(changes)
    return body


def assert_error(response, status: int, code: str | None = None, field: str | None = None) -> dict:
    """Check the one error shape and return its body."""
    assert response.status_code == status, response.text
    body = response.json()
    assert set(body) == {"error"}, body
    error = body["error"]
    assert set(error) == {"status", "code", "message", "fields"}, error
    assert error["status"] == status
    assert isinstance(error["message"], str) and error["message"]
    if code is not None:
        assert error["code"] == code, error
    if field is not None:
        fields = [item["field"] for item in error["fields"]]
        assert field in fields, error
        assert all(item["reason"] for item in error["fields"])
    return error
