"""A cargo of several items through the API (issue 26): the alternative to the single box,
field errors by item, and the items kept in the stored snapshot."""

import copy

import pytest
from sqlalchemy import func, select

from app.models import Assessment, Cargo

from .helpers import HOUCON_40FT, assert_error, cargo

CRADLE = {"description": "cradle", "mass_kg": 2000.0, "length_m": 8.0, "width_m": 2.4, "height_m": 0.6,
          "centre_from_rear_m": 6.1, "centre_lateral_offset_m": 0.0}
YACHT = {"description": "yacht", "mass_kg": 18000.0, "length_m": 11.0, "width_m": 4.2, "height_m": 4.0,
         "centre_from_rear_m": 6.1, "centre_lateral_offset_m": 0.0, "base_above_deck_m": 0.4,
         "cg_height_above_base_m": 1.6}


def yacht_body(**item_changes) -> dict:
    items = [copy.deepcopy(CRADLE), {**copy.deepcopy(YACHT), **item_changes}]
    return {"trailer_type_id": HOUCON_40FT,
            "cargo": {"description": "Sailing yacht on cradle", "booking_ref": "BK-Y1", "items": items}}


def test_the_yacht_on_its_cradle_is_assessed_and_stored_with_its_items(client, booking, db_session):
    response = client.post("/api/v1/assessments", json=yacht_body(), headers=booking)
    assert response.status_code == 201, response.text
    stored = response.json()
    assert stored["overhang"]["left_m"] == pytest.approx(0.8)
    for contact in stored["ground_contact"].values():
        assert contact["item"] == (1 if contact["body"] == "cargo" else None)
    items = stored["inputs"]["cargo"]["items"]
    assert [item["description"] for item in items] == ["cradle", "yacht"]
    assert items[1]["base_above_deck_m"] == 0.4 and items[0]["base_above_deck_m"] == 0.0
    # The combined figures beside them.
    assert stored["inputs"]["cargo"]["mass_kg"] == 20000.0
    assert stored["inputs"]["cargo"]["cg_height_above_deck_m"] == pytest.approx((2000 * 0.3 + 18000 * 2.0) / 20000)
    again = client.get(f"/api/v1/assessments/{stored['id']}", headers=booking).json()
    assert again["inputs"]["cargo"]["items"] == items
    record = client.get(f"/api/v1/cargo/{stored['cargo_id']}", headers=booking).json()
    assert record["items"] == items and record["mass_kg"] == 20000.0
    # Assessed again from the stored record, the answer is the same.
    by_id = client.post("/api/v1/evaluate", json={"trailer_type_id": HOUCON_40FT, "cargo_id": stored["cargo_id"]},
                        headers=booking).json()
    assert by_id["phi2_deg"] == stored["phi2_deg"] and by_id["category"] == stored["category"]


def test_items_and_the_single_box_together_are_422(client, booking, db_session):
    body = yacht_body()
    body["cargo"]["mass_kg"] = 20000.0
    error = assert_error(client.post("/api/v1/assessments", json=body, headers=booking), 422, field="cargo.mass_kg")
    assert "not both" in error["fields"][0]["reason"]
    assert db_session.scalar(select(func.count()).select_from(Assessment)) == 0


def test_every_item_error_comes_at_once_naming_the_item_and_field(client, booking, db_session):
    body = yacht_body(mass_kg=-5.0, cg_height_above_base_m=4.5)
    body["cargo"]["items"][0]["width_m"] = "wide"
    body["cargo"]["items"].append({**CRADLE, "description": "spare"})
    body["cargo"]["items"][2].pop("mass_kg")
    error = assert_error(client.post("/api/v1/evaluate", json=body, headers=booking), 422)
    fields = {item["field"] for item in error["fields"]}
    assert {"cargo.items[1].mass_kg", "cargo.items[0].width_m", "cargo.items[2].mass_kg",
            "cargo.items[1].cg_height_above_base_m"} <= fields, fields


def test_an_item_with_its_cg_above_its_top_is_named(client, booking):
    error = assert_error(client.post("/api/v1/evaluate", json=yacht_body(cg_height_above_base_m=4.5),
                                     headers=booking), 422)
    assert [item["field"] for item in error["fields"]] == ["cargo.items[1].cg_height_above_base_m"]


def test_an_item_beyond_the_overhang_limit_is_named(client, booking):
    assert_error(client.post("/api/v1/evaluate", json=yacht_body(centre_lateral_offset_m=0.4), headers=booking), 422,
                 field="cargo.items[1].centre_lateral_offset_m")


def test_more_than_twenty_items_or_none_are_refused(client, booking, db_session):
    body = yacht_body()
    body["cargo"]["items"] = [dict(CRADLE, description=f"part {i}", mass_kg=100.0) for i in range(21)]
    assert_error(client.post("/api/v1/cargo", json=body["cargo"], headers=booking), 422, field="items")
    body["cargo"]["items"] = []
    assert_error(client.post("/api/v1/assessments", json=body, headers=booking), 422, field="cargo.items")
    assert db_session.scalar(select(func.count()).select_from(Cargo)) == 0


def test_a_single_box_without_its_figures_names_each_missing_one(client, booking):
    body = {"trailer_type_id": HOUCON_40FT, "cargo": {"description": "nothing"}}
    error = assert_error(client.post("/api/v1/evaluate", json=body, headers=booking), 422)
    assert {"cargo.mass_kg", "cargo.cg_height_above_deck_m"} <= {item["field"] for item in error["fields"]}


def test_the_single_box_still_works(client, booking):
    response = client.post("/api/v1/evaluate", json={"trailer_type_id": HOUCON_40FT, "cargo": cargo()},
                           headers=booking)
    assert response.status_code == 200, response.text
    assert response.json()["inputs"]["cargo"]["items"] is None
