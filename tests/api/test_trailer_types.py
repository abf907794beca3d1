import pytest
from sqlalchemy import func, select

from app.models import AuditEvent, TrailerType

from .helpers import (
    CIMIC_62FT,
    HOUCON_30FT,
    HOUCON_40FT,
    assert_error,
    assessment_body,
    trailer_body,
)

SEEDED = {
    # name: (length, width, deck, track, pivot height, pivot from rear, rC_y, rC_z, tare t, set t, SWL t, axle deg)
    "Houcon RR-GC-30ft/140t": (9.1, 3.0, 0.80, 1.10, 0.35, 1.5, 9.0, 0.0, 10, 1.0, 140, 11),
    "Houcon RR-GC-40ft/120t": (12.2, 2.6, 0.80, 1.10, 0.35, 1.5, 11.0, 0.0, 9, 1.0, 120, 11),
    "CIMIC Rolltrailer 62'/90T": (18.9, 2.6, 0.80, 1.20, 0.35, 2.0, 13.5, 0.0, 10, 1.0, 90, 11),
    "CIMIC Rolltrailer 72'/80T": (21.9, 2.6, 0.80, 1.20, 0.35, 2.0, 15.0, 0.0, 11, 1.0, 80, 11),
    "ROKO ROLLTRAILER 40 f SWL 100 t": (12.2, 2.6, 0.80, 1.10, 0.35, 1.5, 11.0, 0.0, 8, 1.0, 100, 11),
}


def test_the_seeded_catalogue_has_the_five_design_types_with_their_figures(client, booking):
    response = client.get("/api/v1/trailer-types", headers=booking)
    assert response.status_code == 200
    listed = {t["name"]: t for t in response.json()}
    assert set(listed) == set(SEEDED)
    for name, figures in SEEDED.items():
        t = listed[name]
        (length, width, deck, track, pivot_h, pivot_rear, rc_y, rc_z, tare_t, set_t, swl_t, axle) = figures
        assert (t["platform_length_m"], t["platform_width_m"], t["deck_height_m"]) == (length, width, deck)
        assert (t["pivot_track_m"], t["pivot_height_m"], t["pivot_from_rear_m"]) == (track, pivot_h, pivot_rear)
        assert (t["coupling_ahead_of_pivots_m"], t["coupling_height_above_pivots_m"]) == (rc_y, rc_z)
        assert t["tare_mass_kg"] == tare_t * 1000
        assert t["running_gear_set_mass_kg"] == set_t * 1000
        assert t["swl_kg"] == swl_t * 1000
        assert t["axle_oscillation_limit_deg"] == axle
        assert t["tyre_stiffness_n_per_m"] == 1.0e7
        assert t["tyre_damping_ns_per_m"] == 1.5e5
        assert t["data_source"] == "representative — verify against the manufacturer's drawing"
        assert t["version"] == 1 and t["is_current"] is True
        assert isinstance(t["id"], int)


def test_get_one_and_unknown_id(client, booking):
    response = client.get(f"/api/v1/trailer-types/{HOUCON_40FT}", headers=booking)
    assert response.status_code == 200
    assert response.json()["name"] == "Houcon RR-GC-40ft/120t"
    assert_error(client.get("/api/v1/trailer-types/9999", headers=booking), 404, "not_found")
    assert_error(client.get("/api/v1/trailer-types/abc", headers=booking), 422, field="path.trailer_type_id")


def test_admin_adds_a_type_and_the_change_is_audited(client, admin, booking, db_session):
    response = client.post("/api/v1/trailer-types", json=trailer_body(), headers=admin)
    assert response.status_code == 201, response.text
    created = response.json()
    assert created["version"] == 1 and created["is_current"]
    assert created["type_key"] == "test-rolltrailer-40-ft"
    assert created["created_by"] == "api-key:catalogue-admin"
    assert response.headers["Location"] == f"/api/v1/trailer-types/{created['id']}"
    assert created["name"] in [t["name"] for t in client.get("/api/v1/trailer-types", headers=booking).json()]
    event = db_session.scalars(select(AuditEvent).where(AuditEvent.action == "trailer_type.created")).one()
    assert event.actor == "api-key:catalogue-admin"
    assert event.entity_id == str(created["id"])


@pytest.mark.parametrize(
    "changes,field",
    [
        ({"deck_height_m": 0.3}, "deck_height_m"),  # deck below the pivots
        ({"pivot_track_m": 3.0}, "pivot_track_m"),  # wider than the platform
        ({"tare_mass_kg": -1.0}, "tare_mass_kg"),
        ({"swl_kg": "heavy"}, "swl_kg"),
        ({"name": ""}, "name"),
        ({"data_source": ""}, "data_source"),
        ({"colour": "blue"}, "colour"),
    ],
)
def test_invalid_trailer_types_are_422_naming_the_field(client, admin, db_session, changes, field):
    assert_error(client.post("/api/v1/trailer-types", json=trailer_body(**changes), headers=admin), 422, field=field)
    assert db_session.scalar(select(func.count()).select_from(TrailerType)) == 5


def test_non_finite_trailer_figures_are_refused(client, admin):
    raw = '{"name": "X", "pivot_track_m": NaN}'
    response = client.post(
        "/api/v1/trailer-types", content=raw, headers={**admin, "Content-Type": "application/json"}
    )
    assert_error(response, 422, field="pivot_track_m")


def test_a_duplicate_current_name_is_a_conflict(client, admin):
    assert_error(
        client.post("/api/v1/trailer-types", json=trailer_body(name="Houcon RR-GC-40ft/120t"), headers=admin),
        409,
        "conflict",
    )


def test_an_edit_makes_a_new_version_and_keeps_the_old_one(client, admin, booking, db_session):
    edited = trailer_body(name="Houcon RR-GC-40ft/120t", swl_kg=110000.0, data_source="drawing H-40-120 rev. C")
    response = client.put(f"/api/v1/trailer-types/{HOUCON_40FT}", json=edited, headers=admin)
    assert response.status_code == 200, response.text
    new = response.json()
    assert new["id"] != HOUCON_40FT
    assert new["version"] == 2 and new["is_current"]
    assert new["type_key"] == "houcon-rr-gc-40ft-120t"
    assert new["swl_kg"] == 110000.0

    old = client.get(f"/api/v1/trailer-types/{HOUCON_40FT}", headers=booking).json()
    assert old["version"] == 1 and old["is_current"] is False and old["swl_kg"] == 120000.0

    current = client.get("/api/v1/trailer-types", headers=booking).json()
    assert [t["id"] for t in current if t["type_key"] == "houcon-rr-gc-40ft-120t"] == [new["id"]]
    everything = client.get("/api/v1/trailer-types?include_superseded=true", headers=booking).json()
    assert len(everything) == 6

    event = db_session.scalars(select(AuditEvent).where(AuditEvent.action == "trailer_type.updated")).one()
    assert event.actor == "api-key:catalogue-admin"
    assert event.details["previous_id"] == HOUCON_40FT
    assert event.details["changes"]["swl_kg"] == [120000.0, 110000.0]


def test_only_the_current_version_can_be_edited_or_assessed(client, admin, booking):
    edited = trailer_body(name="Houcon RR-GC-40ft/120t")
    new_id = client.put(f"/api/v1/trailer-types/{HOUCON_40FT}", json=edited, headers=admin).json()["id"]
    error = assert_error(client.put(f"/api/v1/trailer-types/{HOUCON_40FT}", json=edited, headers=admin), 409)
    assert str(new_id) in error["message"]
    error = assert_error(client.post("/api/v1/assessments", json=assessment_body(HOUCON_40FT), headers=booking), 409)
    assert str(new_id) in error["message"]
    assert client.post("/api/v1/assessments", json=assessment_body(new_id), headers=booking).status_code == 201


def test_put_unknown_id_is_404_and_rename_to_an_existing_name_is_409(client, admin):
    assert_error(client.put("/api/v1/trailer-types/9999", json=trailer_body(), headers=admin), 404)
    renamed = trailer_body(name="Houcon RR-GC-30ft/140t")
    assert_error(client.put(f"/api/v1/trailer-types/{CIMIC_62FT}", json=renamed, headers=admin), 409)


def test_old_assessments_keep_their_trailer_snapshot_after_an_edit(client, admin, booking):
    before = client.post("/api/v1/assessments", json=assessment_body(HOUCON_30FT), headers=booking).json()
    snapshot = before["inputs"]["trailer_type"]
    assert snapshot["platform_width_m"] == 3.0 and snapshot["version"] == 1

    edited = trailer_body(name="Houcon RR-GC-30ft/140t", platform_length_m=9.1, platform_width_m=2.9, swl_kg=140000.0)
    assert client.put(f"/api/v1/trailer-types/{HOUCON_30FT}", json=edited, headers=admin).status_code == 200

    after = client.get(f"/api/v1/assessments/{before['id']}", headers=booking).json()
    assert after["inputs"] == before["inputs"]
    assert after["trailer_type_id"] == HOUCON_30FT
    assert after["phi2_deg"] == before["phi2_deg"]
