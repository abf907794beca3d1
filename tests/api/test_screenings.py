"""Screening a booking list through the API (issue 26): stored, listed, read back, never
changed; rows answered by trailer type with the best one; bad rows by field; agreement
with /evaluate at a site without tolerances or a route; rows turned into assessments."""

import copy

import pytest
from sqlalchemy import func, select

from app.models import Assessment, Screening

from .helpers import CIMIC_62FT, HOUCON_30FT, HOUCON_40FT, LEVEL_QUAY, STERN_RAMP, assert_error, cargo
from .test_cargo_items import CRADLE, YACHT


def booking_list() -> list[dict]:
    """Twelve units: single boxes and a yacht on its cradle, on a named type or on every one."""
    rows = []
    for index, (mass, height, trailer) in enumerate(((60000.0, 1.5, None), (30000.0, 1.2, HOUCON_40FT),
                                                     (90000.0, 1.4, None), (45000.0, 2.4, CIMIC_62FT),
                                                     (20000.0, 1.0, None), (110000.0, 1.3, None),
                                                     (15000.0, 2.8, HOUCON_30FT), (70000.0, 1.6, None),
                                                     (52000.0, 1.5, None), (38000.0, 1.9, HOUCON_40FT))):
        rows.append({"booking_ref": f"BK-{index:02d}", "trailer_type_id": trailer,
                     "cargo": cargo(mass_kg=mass, cg_height_above_deck_m=height, booking_ref=None)})
    rows.append({"booking_ref": "BK-YACHT", "trailer_type_id": None,
                 "cargo": {"description": "yacht on cradle", "items": [dict(CRADLE), dict(YACHT)]}})
    bad_items = [dict(CRADLE), {**YACHT, "mass_kg": -1.0}]
    rows.append({"booking_ref": "BK-BAD", "trailer_type_id": 999, "cargo": {"items": bad_items}})
    return rows


def test_a_booking_list_is_screened_stored_and_read_back(client, booking, db_session):
    response = client.post("/api/v1/screenings", json={"rows": booking_list()}, headers=booking)
    assert response.status_code == 201, response.text
    screening = response.json()
    assert response.headers["Location"] == f"/api/v1/screenings/{screening['id']}"
    rows = screening["rows"]
    assert [row["index"] for row in rows] == list(range(12))
    assert screening["counts"]["rows"] == 12 and screening["counts"]["errors"] == 1
    types = client.get("/api/v1/trailer-types", headers=booking).json()
    current = len(types["items"]) if isinstance(types, dict) else len(types)
    for row in rows[:11]:
        assert row["errors"] == [] and row["site_id"] == LEVEL_QUAY
        assert row["not_screened"] == ["envelope", "cg_tolerances", "towing"]
        assert row["assessment_may_be_stricter"] is False
        for result in row["results"]:
            assert result["fits"] is False or result["category"] in ("safe", "critical", "unsafe")
            assert result["reason"]
    every = [row for row, raw in zip(rows, booking_list()) if raw["trailer_type_id"] is None][:-1]
    for row in every:
        assert len(row["results"]) == current
        best = min((r for r in row["results"] if r["fits"]),
                   key=lambda r: ({"safe": 0, "critical": 1, "unsafe": 2}[r["category"]],
                                  -(r["tilt_margin_deg"] if r["tilt_margin_deg"] is not None else -1e9)))
        assert row["best_trailer_type_id"] == best["trailer_type_id"] and row["category"] == best["category"]
    assert rows[1]["best_trailer_type_id"] is None and [r["trailer_type_id"] for r in rows[1]["results"]] == [HOUCON_40FT]
    bad = rows[11]
    assert bad["results"] == [] and bad["category"] is None
    assert {e["field"] for e in bad["errors"]} == {"cargo.items[1].mass_kg", "trailer_type_id"}
    # Read back: the same answer, and listed with its counts.
    assert client.get(f"/api/v1/screenings/{screening['id']}", headers=booking).json() == screening
    listed = client.get("/api/v1/screenings", headers=booking).json()
    assert listed["total"] == 1 and listed["items"][0]["counts"] == screening["counts"]
    # Never changed.
    for method in ("put", "patch", "delete"):
        assert getattr(client, method)(f"/api/v1/screenings/{screening['id']}", headers=booking).status_code == 405


def test_each_screened_row_agrees_with_evaluate_at_a_site_without_tolerances_or_a_route(client, booking):
    rows = booking_list()[:11]
    screening = client.post("/api/v1/screenings", json={"rows": rows}, headers=booking).json()
    compared = 0
    for raw, row in zip(rows, screening["rows"]):
        for result in row["results"]:
            answer = client.post("/api/v1/evaluate", json={"trailer_type_id": result["trailer_type_id"],
                                                           "cargo": raw["cargo"], "site_id": LEVEL_QUAY},
                                 headers=booking)
            if not result["fits"]:
                assert answer.status_code == 422
                assert result["field"] in {f["field"] for f in answer.json()["error"]["fields"]}
                continue
            evaluated = answer.json()
            assert (result["category"], result["rule"], result["reason"]) == (
                evaluated["category"], evaluated["rule"], evaluated["reason"])
            assert result["tilt_margin_deg"] == evaluated["tilt_margin_deg"]
            if evaluated["critical_bump_height_m"] is None:
                assert result["critical_bump_height_m"] is None
            else:
                # Both solvers narrow the crossing to 1e-9 m.
                assert result["critical_bump_height_m"] == pytest.approx(evaluated["critical_bump_height_m"],
                                                                         abs=1e-9)
            # The screening names each support by its key only.
            assert result["load_checks"] == {support: {name: value for name, value in check.items() if name != "support"}
                                             for support, check in evaluated["load_checks"].items()}
            assert all(check["support"] == support for support, check in evaluated["load_checks"].items())
            compared += 1
    assert compared >= 11


def test_at_a_site_with_tolerances_and_a_route_the_row_says_the_assessment_may_be_stricter(client, booking):
    rows = [{"booking_ref": "BK-1", "cargo": cargo(), "trailer_type_id": HOUCON_40FT, "site_id": STERN_RAMP}]
    row = client.post("/api/v1/screenings", json={"rows": rows}, headers=booking).json()["rows"][0]
    assert row["assessment_may_be_stricter"] is True and row["site_id"] == STERN_RAMP


def test_rows_become_pending_assessments_in_one_call(client, booking, db_session):
    screening = client.post("/api/v1/screenings", json={"rows": booking_list()}, headers=booking).json()
    response = client.post(f"/api/v1/screenings/{screening['id']}/assessments",
                           json={"rows": [{"index": 0}, {"index": 1}, {"index": 10},
                                          {"index": 2, "trailer_type_id": HOUCON_30FT}]}, headers=booking)
    assert response.status_code == 201, response.text
    made = response.json()["assessments"]
    assert [a["status"] for a in made] == ["pending"] * 4
    rows = screening["rows"]
    assert made[0]["trailer_type_id"] == rows[0]["best_trailer_type_id"]
    assert made[1]["trailer_type_id"] == HOUCON_40FT and made[1]["booking_ref"] == "BK-01"
    assert made[2]["inputs"]["cargo"]["items"][1]["description"] == "yacht"
    assert made[3]["trailer_type_id"] == HOUCON_30FT
    assert made[0]["category"] == rows[0]["category"]


def test_a_bad_pick_stores_no_assessment(client, booking, db_session):
    screening = client.post("/api/v1/screenings", json={"rows": booking_list()}, headers=booking).json()
    error = assert_error(client.post(f"/api/v1/screenings/{screening['id']}/assessments",
                                     json={"rows": [{"index": 0}, {"index": 11}, {"index": 40}]}, headers=booking),
                         422)
    assert {f["field"] for f in error["fields"]} == {"rows[1].index", "rows[2].index"}
    assert db_session.scalar(select(func.count()).select_from(Assessment)) == 0
    assert_error(client.post("/api/v1/screenings/9999/assessments", json={"rows": [{"index": 0}]}, headers=booking),
                 404)


def test_too_many_rows_or_none_are_refused_and_nothing_is_stored(client, booking, db_session):
    row = {"cargo": cargo()}
    assert_error(client.post("/api/v1/screenings", json={"rows": [row] * 2001}, headers=booking), 422, field="rows")
    assert_error(client.post("/api/v1/screenings", json={"rows": []}, headers=booking), 422, field="rows")
    answer = client.post("/api/v1/screenings", json={"rows": ["not a row", {"cargo": cargo(), "extra": 1}]},
                         headers=booking).json()
    assert [e["field"] for e in answer["rows"][0]["errors"]] == ["row"]
    assert [e["field"] for e in answer["rows"][1]["errors"]] == ["extra"]
    assert db_session.scalar(select(func.count()).select_from(Screening)) == 1
