"""A cargo of several items on the new-assessment form, without a browser's scripts (issue
26): add, remove and move items with submit buttons, every value kept and nothing stored
until "Save for approval"; each item's messages beside its own field; and the form's answer
the API's for the same items. On SQLite and PostgreSQL."""

from __future__ import annotations

import re

import pytest
from sqlalchemy import func, select

from app import limits
from app.models import Assessment, Cargo
from app.pages import item_forms
from tests.conftest import create_api_key_headers

from .conftest import make_page_settings
from .helpers import HOUCON_40FT, by_id, elements, field_error, form

# The yacht on its cradle (tests/api/test_cargo_items.py) as a planner types it, mass in tonnes.
CRADLE = {"description": "cradle", "mass_t": "2", "length_m": "8", "width_m": "2.4", "height_m": "0.6",
          "centre_from_rear_m": "6.1", "centre_lateral_offset_m": "0"}
YACHT = {"description": "yacht", "mass_t": "18", "length_m": "11", "width_m": "4.2", "height_m": "4",
         "centre_from_rear_m": "6.1", "centre_lateral_offset_m": "0", "base_above_deck_m": "0.4",
         "cg_height_above_base_m": "1.6"}
SPARES = {"description": "spares crate", "mass_t": "0.5", "length_m": "1", "width_m": "1", "height_m": "1",
          "centre_from_rear_m": "11", "centre_lateral_offset_m": "0"}
BOX_FIELDS = ("mass_t", "length_m", "width_m", "height_m", "cg_from_rear_m", "cg_lateral_offset_m",
              "cg_height_above_deck_m")


@pytest.fixture
def page_settings(database_url):
    return make_page_settings(database_url)


def items_form(*items: dict[str, str], action: str = "check", **changes) -> dict[str, str]:
    """The form with the cargo as items (the one box's fields left as the page sends them, empty)."""
    values = form(description="Sailing yacht on cradle", booking_ref="BK-Y1", cargo_shape="items",
                  item_count=str(len(items)), action=action, **{name: "" for name in BOX_FIELDS})
    for number, item in enumerate(items, start=1):
        values.update({f"item{number}_{name}": text for name, text in item.items()})
    values.update(changes)
    return values


def _count(db, model) -> int:
    db.expire_all()
    return db.scalar(select(func.count()).select_from(model))


def _value(html: str, name: str) -> str:
    element = by_id(html, name)
    assert element is not None, f"no field {name}"
    return element.text.strip() if element.tag == "textarea" else element.attrs.get("value", "")


def _item_descriptions(html: str) -> list[str]:
    count = len(re.findall(r'<fieldset class="item" id="item\d+"', html))
    return [_value(html, f"item{number}_description") for number in range(1, count + 1)]


def test_the_form_offers_one_box_or_items_each_field_with_its_limits_and_help(planner_client):
    html = planner_client.get("/assessments/new").text
    assert "checked" in by_id(html, "cargo_shape_box").attrs
    assert "checked" not in by_id(html, "cargo_shape_items").attrs
    # The items are there for a browser without scripts to show after "Check", hidden for now.
    assert "hidden" in by_id(html, "cargo-items").attrs and "hidden" not in by_id(html, "cargo-box").attrs
    assert _item_descriptions(html) == [""]
    assert by_id(html, "item1_mass_t-help").text == "This item's mass. Limits: 0.01–1000 t."
    assert by_id(html, "item1_base_above_deck_m-help").text.endswith("Empty: 0, standing on the deck. Limits: 0–8 m.")
    assert by_id(html, "item1_centre_lateral_offset_m-help").text.endswith("Limits: −3 to 3 m.")
    assert by_id(html, "item1_inertia_yaw_kgm2-help").text.endswith("Limits: 0–10⁹ kg·m².")
    # The form's limits are the API's.
    assert item_forms.ITEM_NUMBER_FIELDS[0].limit is limits.CARGO_ITEM["mass_kg"]
    # Enter in a field checks the form rather than pressing an item's button.
    buttons = [e for e in elements(html) if e.tag == "button" and e.attrs.get("name") == "action"]
    assert buttons[0].attrs["value"] == "check_on_enter"


def test_choosing_items_and_checking_shows_the_items(planner_client, db):
    response = planner_client.post_form("/assessments/new", items_form({}, action="check"))
    html = response.text
    assert "checked" in by_id(html, "cargo_shape_items").attrs
    assert "hidden" not in by_id(html, "cargo-items").attrs and "hidden" in by_id(html, "cargo-box").attrs
    assert field_error(html, "item1_mass_t") == "Enter a value."
    # The one box's empty fields are no mistake for a cargo of items.
    assert field_error(html, "mass_t") == ""
    assert _count(db, Assessment) == 0


def test_adding_an_item_keeps_every_value_and_stores_nothing(planner_client, db):
    response = planner_client.post_form("/assessments/new", items_form(CRADLE, action="add_item"))
    assert response.status_code == 200
    html = response.text
    assert _item_descriptions(html) == ["cradle", ""]
    assert _value(html, "item1_mass_t") == "2" and _value(html, "item1_centre_from_rear_m") == "6.1"
    assert _value(html, "description") == "Sailing yacht on cradle" and _value(html, "booking_ref") == "BK-Y1"
    assert 'name="item_count" value="2"' in html
    # The new item's empty fields are still to fill in, not shown as mistakes.
    assert field_error(html, "item2_mass_t") == ""
    assert "Still to fill in: Item 2 description, Item 2 mass" in html
    assert (_count(db, Assessment), _count(db, Cargo)) == (0, 0)


def test_removing_and_moving_items_keeps_their_values_in_the_new_order(planner_client, db):
    three = items_form(CRADLE, YACHT, SPARES, action="remove_item_2")
    html = planner_client.post_form("/assessments/new", three).text
    assert _item_descriptions(html) == ["cradle", "spares crate"]
    assert _value(html, "item2_mass_t") == "0.5"
    html = planner_client.post_form("/assessments/new", items_form(CRADLE, YACHT, SPARES, action="move_up_3")).text
    assert _item_descriptions(html) == ["cradle", "spares crate", "yacht"]
    assert (_value(html, "item3_base_above_deck_m"), _value(html, "item3_cg_height_above_base_m")) == ("0.4", "1.6")
    html = planner_client.post_form("/assessments/new", items_form(CRADLE, YACHT, SPARES, action="move_down_1")).text
    assert _item_descriptions(html) == ["yacht", "cradle", "spares crate"]
    # Edits that cannot be made leave the list as it is.
    html = planner_client.post_form("/assessments/new", items_form(CRADLE, YACHT, action="move_up_1")).text
    assert _item_descriptions(html) == ["cradle", "yacht"]
    html = planner_client.post_form("/assessments/new", items_form(CRADLE, action="remove_item_1")).text
    assert _item_descriptions(html) == ["cradle"]
    assert by_id(html, "item1").tag == "fieldset"
    remove = next(e for e in elements(html) if e.attrs.get("value") == "remove_item_1")
    assert "disabled" in remove.attrs
    # With every item filled in, the edited list is assessed at once (and still not stored).
    assert 'data-category="' in html
    assert (_count(db, Assessment), _count(db, Cargo)) == (0, 0)


def test_at_most_twenty_items(planner_client):
    twenty = items_form(*([CRADLE] * limits.MAX_CARGO_ITEMS), action="add_item")
    html = planner_client.post_form("/assessments/new", twenty).text
    assert len(_item_descriptions(html)) == limits.MAX_CARGO_ITEMS
    add = next(e for e in elements(html) if e.attrs.get("value") == "add_item")
    assert "disabled" in add.attrs
    # A count beyond the limit is read as the limit.
    html = planner_client.post_form("/assessments/new", items_form(CRADLE, item_count="500")).text
    assert len(_item_descriptions(html)) == limits.MAX_CARGO_ITEMS


def test_saving_two_items_stores_them_in_order_and_the_detail_page_shows_both(planner_client, db):
    response = planner_client.post_form("/assessments/new", items_form(CRADLE, YACHT, action="save"))
    assert response.status_code == 303, response.text
    db.expire_all()
    record = db.scalars(select(Assessment)).one()
    items = record.inputs["cargo"]["items"]
    assert [item["description"] for item in items] == ["cradle", "yacht"]
    assert items[1]["mass_kg"] == 18000.0 and items[1]["base_above_deck_m"] == 0.4
    assert items[0]["base_above_deck_m"] == 0.0 and items[0]["cg_height_above_base_m"] is None
    assert record.inputs["cargo"]["mass_kg"] == 20000.0
    detail = planner_client.get(response.headers["location"]).text
    rows = [e for e in elements(detail) if e.tag == "tr" and "data-item" in e.attrs]
    assert [row.attrs["data-item"] for row in rows] == ["1", "2"]
    assert "1. cradle" in detail and "2. yacht" in detail
    assert "Item 2 (yacht) overhangs the deck by 0.80 m on the left, 0.80 m on the right." in detail
    report = planner_client.get(response.headers["location"].split("?")[0] + "/report").text
    assert "1. cradle" in report and "2. yacht" in report and "combined from its items" in report


def test_a_bad_item_is_named_beside_its_field_and_nothing_is_stored(planner_client, db):
    bad = items_form(CRADLE, {**YACHT, "mass_t": "-5", "cg_height_above_base_m": "4.5"}, action="save")
    response = planner_client.post_form("/assessments/new", bad)
    assert response.status_code == 422
    html = response.text
    assert field_error(html, "item2_mass_t") == "Must be within 0.01–1000 t."
    assert by_id(html, "item2_mass_t").attrs.get("aria-invalid") == "true"
    assert field_error(html, "item2_cg_height_above_base_m") == (
        "The centre of gravity must lie inside the item, not above its top.")
    assert field_error(html, "item1_mass_t") == ""
    assert _value(html, "item2_mass_t") == "-5"
    assert "Correct the fields marked in red: Item 2 mass, Item 2 CG height above its base" in html
    assert (_count(db, Assessment), _count(db, Cargo)) == (0, 0)


def test_the_services_refusal_of_an_item_is_shown_beside_its_field(planner_client, db):
    # Figures each within their limits, but the hull too far to one side for the trailer.
    response = planner_client.post_form("/assessments/new", items_form(
        CRADLE, {**YACHT, "centre_lateral_offset_m": "0.4"}, action="save"))
    assert response.status_code == 422
    message = field_error(response.text, "item2_centre_lateral_offset_m")
    assert message.startswith("Item 2 would overhang the right side of the deck by 1.20 m"), message
    assert _count(db, Assessment) == 0


def test_the_preview_edits_the_items_and_returns_them_drawn_again(planner_client):
    planner_client.get("/assessments/new")
    response = planner_client.http.post(
        "/pages-api/preview", data=items_form(CRADLE, YACHT, action="move_up_2"),
        headers={"X-CSRFToken": planner_client.token()})
    assert response.status_code == 200, response.text
    answer = response.json()
    assert answer["focus_item"] == 1
    assert _item_descriptions(answer["items_html"]) == ["yacht", "cradle"]
    assert answer["category"] in ("safe", "critical", "unsafe")
    typing = planner_client.http.post("/pages-api/preview", data=items_form(YACHT, CRADLE),
                                      headers={"X-CSRFToken": planner_client.token()}).json()
    assert typing["items_html"] is None and typing["result_html"] == answer["result_html"]


def test_the_forms_answer_is_the_apis_for_the_same_items(planner_client, page_app, db):
    response = planner_client.post_form("/assessments/new", items_form(CRADLE, YACHT, SPARES, action="save"))
    assert response.status_code == 303, response.text
    db.expire_all()
    saved = db.scalars(select(Assessment)).one()
    api_items = [
        {"description": "cradle", "mass_kg": 2000.0, "length_m": 8.0, "width_m": 2.4, "height_m": 0.6,
         "centre_from_rear_m": 6.1, "centre_lateral_offset_m": 0.0},
        {"description": "yacht", "mass_kg": 18000.0, "length_m": 11.0, "width_m": 4.2, "height_m": 4.0,
         "centre_from_rear_m": 6.1, "centre_lateral_offset_m": 0.0, "base_above_deck_m": 0.4,
         "cg_height_above_base_m": 1.6},
        {"description": "spares crate", "mass_kg": 500.0, "length_m": 1.0, "width_m": 1.0, "height_m": 1.0,
         "centre_from_rear_m": 11.0, "centre_lateral_offset_m": 0.0},
    ]
    from fastapi.testclient import TestClient

    headers = create_api_key_headers(page_app, "booking-desk", "booking")
    with TestClient(page_app) as api:
        answer = api.post("/api/v1/evaluate", headers=headers, json={
            "trailer_type_id": HOUCON_40FT, "design_bump_height_m": 0.05, "safety_margin_deg": 5.0,
            "cargo": {"description": "Sailing yacht on cradle", "booking_ref": "BK-Y1", "items": api_items}})
    assert answer.status_code == 200, answer.text
    api = answer.json()
    stored = saved.results
    for key in ("category", "rule", "reason", "findings", "phi0_deg", "phi2_deg", "tilt_margin_deg",
                "critical_bump_height_m", "overhang", "ground_contact"):
        assert stored[key] == api[key], key
    assert {name: check["load_kg"] for name, check in stored["load_checks"].items()} == {
        name: check["load_kg"] for name, check in api["load_checks"].items()}
    assert saved.inputs["cargo"]["items"] == api["inputs"]["cargo"]["items"]


def test_enter_in_a_field_checks_the_form_and_leaves_the_items_as_they_are(planner_client, db):
    html = planner_client.post_form("/assessments/new", items_form(CRADLE, YACHT, action="check_on_enter")).text
    assert _item_descriptions(html) == ["cradle", "yacht"]
    assert 'data-category="' in html and _count(db, Assessment) == 0
