"""Catalogue pages: admins list, add and edit trailer types; an edit is a new version."""

from __future__ import annotations

import pytest
from sqlalchemy import func, select

from app.models import AuditEvent, TrailerType

from .helpers import HOUCON_40FT, by_id, elements, field_error, form, saved_assessment_id

HOUCON_40FT_FORM = {
    "name": "Houcon RR-GC-40ft/120t",
    "platform_length_m": "12.2",
    "platform_width_m": "2.6",
    "deck_height_m": "0.8",
    "pivot_track_m": "1.1",
    "pivot_height_m": "0.35",
    "pivot_from_rear_m": "1.5",
    "coupling_ahead_of_pivots_m": "11",
    "coupling_height_above_pivots_m": "0",
    "tare_t": "9",
    "running_gear_set_t": "1",
    "swl_t": "120",
    "axle_oscillation_limit_deg": "11",
    "tyre_stiffness_n_per_m": "10000000",
    "tyre_damping_ns_per_m": "150000",
    "side_overhang_limit_m": "1",
    "rear_overhang_limit_m": "1",
    "front_overhang_limit_m": "0.5",
    "running_gear_set_capacity_t": "45",
    "coupling_capacity_t": "60",
    "data_source": "Houcon drawing HC-40-120 rev. C",
    "limits_data_source": "Houcon load diagram HC-40-120-LD rev. A",
}


def trailer_form(**changes) -> dict[str, str]:
    values = dict(HOUCON_40FT_FORM)
    values.update(changes)
    return values


def _versions(db, type_key: str) -> list[TrailerType]:
    db.expire_all()
    return list(db.scalars(select(TrailerType).where(TrailerType.type_key == type_key).order_by(TrailerType.version)))


@pytest.mark.parametrize(
    "method, path",
    [("get", "/catalogue/trailer-types"), ("get", "/catalogue/trailer-types/new"),
     ("get", f"/catalogue/trailer-types/{HOUCON_40FT}/edit"), ("post", f"/catalogue/trailer-types/{HOUCON_40FT}/edit"),
     ("post", "/catalogue/trailer-types/new")],
)
@pytest.mark.parametrize("who", ["planner_client", "approver_client"])
def test_only_admins_keep_the_catalogue(request, db, who, method, path):
    client = request.getfixturevalue(who)
    before = db.scalar(select(func.count()).select_from(TrailerType))
    if method == "get":
        response = client.get(path)
    else:
        client.get("/assessments")
        response = client.post_form(path, trailer_form(swl_t="1"))
    assert response.status_code == 403
    assert "Admins only" in response.text
    db.expire_all()
    assert db.scalar(select(func.count()).select_from(TrailerType)) == before


def test_the_list_shows_the_seeded_types_with_their_source(admin_client):
    html = admin_client.get("/catalogue/trailer-types").text
    for name in ("Houcon RR-GC-30ft/140t", "Houcon RR-GC-40ft/120t", "CIMIC Rolltrailer 62'/90T",
                 "CIMIC Rolltrailer 72'/80T", "ROKO ROLLTRAILER 40 f SWL 100 t"):
        assert name.replace("'", "&#39;") in html
    assert html.count("representative") >= 5
    assert f'/catalogue/trailer-types/{HOUCON_40FT}/edit' in html


def test_the_edit_form_shows_the_stored_figures_in_form_units(admin_client):
    html = admin_client.get(f"/catalogue/trailer-types/{HOUCON_40FT}/edit").text
    assert by_id(html, "swl_t").attrs["value"] == "120"
    assert by_id(html, "tare_t").attrs["value"] == "9"
    assert by_id(html, "pivot_track_m").attrs["value"] == "1.1"
    assert "Save as version 2" in html
    page = elements(html)
    labelled = {e.attrs.get("for") for e in page if e.tag == "label"}
    controls = [e for e in page if e.tag in ("input", "textarea") and e.attrs.get("type") != "hidden"]
    assert all(e.attrs.get("id") in labelled for e in controls)


def test_an_edit_stores_a_new_version_and_keeps_the_old_one(admin_client, db):
    key = db.get(TrailerType, HOUCON_40FT).type_key
    admin_client.get(f"/catalogue/trailer-types/{HOUCON_40FT}/edit")
    response = admin_client.post_form(f"/catalogue/trailer-types/{HOUCON_40FT}/edit", trailer_form(swl_t="110"))
    assert response.status_code == 303
    versions = _versions(db, key)
    assert [(v.version, v.is_current, v.swl_kg) for v in versions] == [(1, False, 120000.0), (2, True, 110000.0)]
    assert versions[1].data_source == "Houcon drawing HC-40-120 rev. C"
    assert versions[1].created_by == "user:adam"
    flash = admin_client.get(response.headers["location"]).text
    assert "as version 2" in flash
    event = db.scalars(select(AuditEvent).where(AuditEvent.action == "trailer_type.updated")).one()
    assert event.actor == "user:adam"


def test_an_edit_leaves_earlier_assessments_as_they_were(admin_client, planner_client, db):
    assessment_id = saved_assessment_id(planner_client)
    admin_client.get(f"/catalogue/trailer-types/{HOUCON_40FT}/edit")
    admin_client.post_form(f"/catalogue/trailer-types/{HOUCON_40FT}/edit", trailer_form(swl_t="110"))
    html = planner_client.get(f"/assessments/{assessment_id}").text
    assert "version 1" in html
    assert "120.0\u00a0t" in html


def test_physically_impossible_figures_are_reported_next_to_the_field(admin_client, db):
    key = db.get(TrailerType, HOUCON_40FT).type_key
    admin_client.get(f"/catalogue/trailer-types/{HOUCON_40FT}/edit")
    response = admin_client.post_form(
        f"/catalogue/trailer-types/{HOUCON_40FT}/edit", trailer_form(deck_height_m="0.3")
    )
    assert response.status_code == 422
    assert field_error(response.text, "deck_height_m") == "Must be above the pivot height."
    assert by_id(response.text, "deck_height_m").attrs["value"] == "0.3"
    assert len(_versions(db, key)) == 1


def test_malformed_and_missing_figures_are_reported(admin_client, db):
    key = db.get(TrailerType, HOUCON_40FT).type_key
    admin_client.get(f"/catalogue/trailer-types/{HOUCON_40FT}/edit")
    response = admin_client.post_form(
        f"/catalogue/trailer-types/{HOUCON_40FT}/edit", trailer_form(pivot_track_m="wide", data_source="")
    )
    assert response.status_code == 422
    assert field_error(response.text, "pivot_track_m") == "Not a number. Enter digits, e.g. 1.25."
    assert field_error(response.text, "data_source") == "Enter a value."
    assert "nothing has been saved" in response.text
    assert len(_versions(db, key)) == 1


def test_a_superseded_version_cannot_be_edited_again(admin_client, db):
    admin_client.get(f"/catalogue/trailer-types/{HOUCON_40FT}/edit")
    admin_client.post_form(f"/catalogue/trailer-types/{HOUCON_40FT}/edit", trailer_form(swl_t="110"))
    response = admin_client.post_form(f"/catalogue/trailer-types/{HOUCON_40FT}/edit", trailer_form(swl_t="100"))
    assert response.status_code == 422
    assert "not the current version" in response.text


def test_admins_can_add_a_trailer_type(admin_client, planner_client, db):
    admin_client.get("/catalogue/trailer-types/new")
    response = admin_client.post_form(
        "/catalogue/trailer-types/new", trailer_form(name="Test rolltrailer 40 ft", data_source="drawing T-1")
    )
    assert response.status_code == 303
    db.expire_all()
    added = db.scalars(select(TrailerType).where(TrailerType.name == "Test rolltrailer 40 ft")).one()
    assert (added.version, added.is_current, added.swl_kg) == (1, True, 120000.0)
    assert "Test rolltrailer 40 ft" in planner_client.get("/assessments/new").text
    checked = planner_client.post_form(
        "/assessments/new", {**form(trailer_type_id=str(added.id)), "action": "check"}
    )
    assert 'data-category="safe"' in checked.text


def test_a_duplicate_name_is_refused(admin_client, db):
    before = db.scalar(select(func.count()).select_from(TrailerType))
    admin_client.get("/catalogue/trailer-types/new")
    response = admin_client.post_form("/catalogue/trailer-types/new", trailer_form())
    assert response.status_code == 422
    assert "already exists" in response.text
    db.expire_all()
    assert db.scalar(select(func.count()).select_from(TrailerType)) == before


def test_unknown_trailer_type_is_a_404_page(admin_client):
    response = admin_client.get("/catalogue/trailer-types/999/edit")
    assert response.status_code == 404
    assert "does not exist" in response.text


def test_markup_in_a_trailer_name_is_shown_as_text(admin_client, planner_client):
    admin_client.get("/catalogue/trailer-types/new")
    admin_client.post_form(
        "/catalogue/trailer-types/new", trailer_form(name="<b>Bold</b> trailer", data_source="<i>src</i>")
    )
    for client, path in ((admin_client, "/catalogue/trailer-types"), (planner_client, "/assessments/new")):
        html = client.get(path).text
        assert "<b>Bold</b>" not in html
        assert "&lt;b&gt;Bold&lt;/b&gt; trailer" in html


def test_an_admin_sets_overhang_limits_and_capacities_with_their_source(admin_client, db):
    response = admin_client.post_form(
        f"/catalogue/trailer-types/{HOUCON_40FT}/edit",
        trailer_form(side_overhang_limit_m="0.8", running_gear_set_capacity_t="50", coupling_capacity_t=""),
    )
    assert response.status_code == 303, response.text
    current = _versions(db, "houcon-rr-gc-40ft-120t")[-1]
    assert current.side_overhang_limit_m == 0.8 and current.front_overhang_limit_m == 0.5
    assert current.running_gear_set_capacity_kg == 50000.0 and current.coupling_capacity_kg is None
    assert current.limits_data_source == "Houcon load diagram HC-40-120-LD rev. A"
    listing = admin_client.get("/catalogue/trailer-types").text
    assert "50\u00a0t / —" in listing
    edit = admin_client.get(f"/catalogue/trailer-types/{current.id}/edit").text
    assert 'value="50"' in edit and "Houcon load diagram HC-40-120-LD rev. A" in edit


@pytest.mark.parametrize("field, value, message", [
    ("side_overhang_limit_m", "4", "Must be within 0–3 m."),
    ("running_gear_set_capacity_t", "0", "Must be within 0.1–1000 t."),
    ("limits_data_source", "", "Enter a value."),
])
def test_bad_limits_get_their_message_next_to_the_field(admin_client, db, field, value, message):
    before = len(_versions(db, "houcon-rr-gc-40ft-120t"))
    response = admin_client.post_form(f"/catalogue/trailer-types/{HOUCON_40FT}/edit", trailer_form(**{field: value}))
    assert response.status_code == 422
    assert field_error(response.text, field) == message
    assert len(_versions(db, "houcon-rr-gc-40ft-120t")) == before
