import pytest
from sqlalchemy import func, select

from app.models import Assessment, AuditEvent, Cargo

from .helpers import CIMIC_62FT, CIMIC_72FT, HOUCON_30FT, HOUCON_40FT, ROKO_40FT, assert_error, assessment_body, cargo


def _stored_rows(session) -> tuple[int, int, int]:
    return (
        session.scalar(select(func.count()).select_from(Assessment)),
        session.scalar(select(func.count()).select_from(Cargo)),
        session.scalar(select(func.count()).select_from(AuditEvent).where(AuditEvent.entity.not_in(("api_key", "user")))),
    )


def test_evaluate_answers_like_an_assessment_and_stores_nothing(client, booking, db_session):
    what_if = client.post("/api/v1/evaluate", json=assessment_body(), headers=booking)
    assert what_if.status_code == 200, what_if.text
    assert _stored_rows(db_session) == (0, 0, 0)
    stored = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    answer = what_if.json()
    for field, value in answer.items():
        if field not in ("inputs", "cargo_id"):
            assert stored[field] == value, field
    assert answer["cargo_id"] is None and answer["inputs"]["cargo"]["id"] is None
    assert "id" not in answer and "status" not in answer


def test_evaluate_a_stored_cargo(client, booking):
    stored = client.post("/api/v1/cargo", json=cargo(), headers=booking).json()
    response = client.post("/api/v1/evaluate", json={"trailer_type_id": HOUCON_40FT, "cargo_id": stored["id"]}, headers=booking)
    assert response.status_code == 200
    assert response.json()["cargo_id"] == stored["id"]


@pytest.mark.parametrize(
    "body,status,field",
    [
        (assessment_body(cg_height_above_deck_m=3.5), 422, "cargo.cg_height_above_deck_m"),
        (assessment_body(length_m=14.0, cg_from_rear_m=6.6), 422, "cargo.length_m"),
        ({**assessment_body(), "safety_margin_deg": 95.0}, 422, "safety_margin_deg"),
        (assessment_body(9999), 404, None),
    ],
)
def test_evaluate_errors(client, booking, db_session, body, status, field):
    assert_error(client.post("/api/v1/evaluate", json=body, headers=booking), status, field=field)
    assert _stored_rows(db_session) == (0, 0, 0)


def test_trailer_options_lists_every_current_type_best_first(client, booking, db_session):
    response = client.post("/api/v1/evaluate/trailer-options", json={"cargo": cargo()}, headers=booking)
    assert response.status_code == 200, response.text
    body = response.json()
    options = body["options"]
    assert {o["trailer_type_id"] for o in options} == {HOUCON_30FT, HOUCON_40FT, CIMIC_62FT, CIMIC_72FT, ROKO_40FT}
    assert all(o["fits"] for o in options)
    rank = {"safe": 0, "critical": 1, "unsafe": 2}
    keys = [(rank[o["category"]], -o["tilt_margin_deg"]) for o in options]
    assert keys == sorted(keys)
    assert options[-2]["trailer_type_id"] == HOUCON_30FT and options[-2]["category"] == "critical"
    # 60 t near the rear of the long trailer is more than its running gear carries.
    assert options[-1]["trailer_type_id"] == CIMIC_72FT and options[-1]["category"] == "unsafe"
    assert options[-1]["rule"] == "running_gear_over_capacity"
    assert body["design_bump_height_m"] == 0.05 and body["safety_margin_deg"] == 5.0
    # Each option is the same answer as assessing on that trailer.
    single = client.post("/api/v1/evaluate", json=assessment_body(HOUCON_40FT), headers=booking).json()
    option = next(o for o in options if o["trailer_type_id"] == HOUCON_40FT)
    assert option["tilt_margin_deg"] == single["tilt_margin_deg"]
    assert option["reason"] == single["reason"]
    assert _stored_rows(db_session) == (0, 0, 0)


def test_a_cargo_too_long_for_some_decks_is_reported_per_trailer(client, booking):
    long_cargo = cargo(length_m=15.0, cg_from_rear_m=8.0, mass_kg=40000.0)
    options = client.post("/api/v1/evaluate/trailer-options", json={"cargo": long_cargo}, headers=booking).json()["options"]
    fitting = [o["trailer_type_id"] for o in options if o["fits"]]
    assert set(fitting) == {CIMIC_62FT, CIMIC_72FT}
    assert [o["fits"] for o in options] == [True, True, False, False, False]
    for option in options[2:]:
        assert option["category"] is None and option["tilt_margin_deg"] is None
        assert option["field"] == "cargo.length_m"
        assert "longer than the deck" in option["reason"]


def test_an_unsafe_option_ranks_below_safe_and_critical(client, booking):
    heavy = cargo(mass_kg=95000.0)  # over the SWL of the 90 t and 80 t CIMIC trailers
    options = client.post("/api/v1/evaluate/trailer-options", json={"cargo": heavy}, headers=booking).json()["options"]
    categories = [o["category"] for o in options]
    assert categories[-2:] == ["unsafe", "unsafe"]
    assert {o["trailer_type_id"] for o in options[-2:]} == {CIMIC_62FT, CIMIC_72FT}
    assert {o["rule"] for o in options[-2:]} == {"over_swl"}


def test_trailer_options_for_a_stored_cargo_and_after_a_catalogue_edit(client, booking, admin):
    from .helpers import trailer_body

    stored = client.post("/api/v1/cargo", json=cargo(), headers=booking).json()
    edited = trailer_body(name="Houcon RR-GC-40ft/120t")
    new_id = client.put(f"/api/v1/trailer-types/{HOUCON_40FT}", json=edited, headers=admin).json()["id"]
    body = client.post("/api/v1/evaluate/trailer-options", json={"cargo_id": stored["id"]}, headers=booking).json()
    ids = {o["trailer_type_id"] for o in body["options"]}
    assert new_id in ids and HOUCON_40FT not in ids and len(ids) == 5
    assert body["cargo"]["id"] == stored["id"]


@pytest.mark.parametrize(
    "body,status,field",
    [
        ({"cargo": cargo(cg_height_above_deck_m=4.0)}, 422, "cargo.cg_height_above_deck_m"),
        ({"cargo": cargo(), "cargo_id": 1}, 422, "cargo"),
        ({}, 422, "cargo"),
        ({"cargo_id": 4242}, 404, None),
        ({"cargo": cargo(), "design_bump_height_m": -0.01}, 422, "design_bump_height_m"),
    ],
)
def test_trailer_options_errors(client, booking, body, status, field):
    assert_error(client.post("/api/v1/evaluate/trailer-options", json=body, headers=booking), status, field=field)
