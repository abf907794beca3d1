import pytest
from sqlalchemy import func, select

from app.models import AuditEvent, Cargo

from .helpers import assert_error, cargo


def test_store_and_read_a_cargo(client, booking, db_session):
    response = client.post("/api/v1/cargo", json=cargo(inertia_kgm2=[9.0e4, 5.0e4, 8.0e4]), headers=booking)
    assert response.status_code == 201, response.text
    stored = response.json()
    assert stored["mass_kg"] == 60000.0 and stored["booking_ref"] == "BK-1001"
    # The deprecated tuple is the core's (Ixx, Iyy, Izz): pitch, roll, yaw.
    assert (stored["inertia_pitch_kgm2"], stored["inertia_roll_kgm2"], stored["inertia_yaw_kgm2"]) == (9.0e4, 5.0e4, 8.0e4)
    assert stored["inertia_kgm2"] == [9.0e4, 5.0e4, 8.0e4]
    assert stored["created_by"] == "api-key:booking-system"
    assert response.headers["Location"] == f"/api/v1/cargo/{stored['id']}"
    assert client.get(f"/api/v1/cargo/{stored['id']}", headers=booking).json() == stored
    event = db_session.scalars(select(AuditEvent).where(AuditEvent.action == "cargo.created")).one()
    assert event.actor == "api-key:booking-system"


def test_find_cargo_by_booking_reference(client, booking):
    for ref in ("BK-1", "BK-2", "BK-1"):
        client.post("/api/v1/cargo", json=cargo(booking_ref=ref), headers=booking)
    client.post("/api/v1/cargo", json=cargo(booking_ref=None), headers=booking)
    found = client.get("/api/v1/cargo?booking_ref=BK-1", headers=booking).json()
    assert found["total"] == 2 and {c["booking_ref"] for c in found["items"]} == {"BK-1"}
    everything = client.get("/api/v1/cargo?limit=3", headers=booking).json()
    assert everything["total"] == 4 and len(everything["items"]) == 3
    ids = [c["id"] for c in everything["items"]]
    assert ids == sorted(ids, reverse=True)


def test_unknown_cargo_is_404(client, booking):
    assert_error(client.get("/api/v1/cargo/12345", headers=booking), 404, "not_found")


@pytest.mark.parametrize(
    "changes,field",
    [
        ({"cg_height_above_deck_m": 3.1}, "cg_height_above_deck_m"),
        ({"mass_kg": -1.0}, "mass_kg"),
        ({"mass_kg": 0.0}, "mass_kg"),
        ({"length_m": 0.0}, "length_m"),
        ({"inertia_kgm2": [1.0, -1.0, 1.0]}, "inertia_kgm2.Iyy"),
        ({"inertia_kgm2": [1.0, 1.0]}, "inertia_kgm2.Izz"),  # the third value is missing
        ({"inertia_roll_kgm2": -1.0, "inertia_pitch_kgm2": 1.0, "inertia_yaw_kgm2": 1.0}, "inertia_roll_kgm2"),
        ({"inertia_roll_kgm2": 1.0, "inertia_pitch_kgm2": 1.0}, "inertia_yaw_kgm2"),
        ({"inertia_roll_kgm2": 1.0, "inertia_pitch_kgm2": 1.0, "inertia_yaw_kgm2": 5.0}, "inertia_roll_kgm2"),
        ({"inertia_roll_kgm2": 1.0, "inertia_pitch_kgm2": 1.0, "inertia_yaw_kgm2": 1.0,
          "inertia_kgm2": [1.0, 1.0, 1.0]}, "inertia_kgm2"),
        ({"booking_ref": ""}, "booking_ref"),
        ({"booking_ref": "x" * 65}, "booking_ref"),
    ],
)
def test_impossible_cargo_is_422_and_not_stored(client, booking, db_session, changes, field):
    assert_error(client.post("/api/v1/cargo", json=cargo(**changes), headers=booking), 422, field=field)
    assert db_session.scalar(select(func.count()).select_from(Cargo)) == 0


def test_non_finite_cargo_figures_are_refused(client, booking):
    raw = (
        '{"mass_kg": 1000, "length_m": 6, "width_m": 2.5, "height_m": 3, "cg_lateral_offset_m": Infinity,'
        ' "cg_from_rear_m": 5, "cg_height_above_deck_m": 1.5}'
    )
    response = client.post("/api/v1/cargo", content=raw, headers={**booking, "Content-Type": "application/json"})
    assert_error(response, 422, field="cg_lateral_offset_m")
