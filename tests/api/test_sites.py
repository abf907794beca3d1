"""Site profiles over the API: the seeded two, versioning, role checks, and assessments on
a site with its conditions, tolerances and route; every test on SQLite and PostgreSQL."""

import json
import math
from types import SimpleNamespace

import pytest
from sqlalchemy import select

from rollover_core.assessment import Criteria, assess
from rollover_core.unit import Cargo as Core_Cargo

from app.models import Assessment, Cargo
from app.services.trailers import to_core as trailer_to_core

from .helpers import HOUCON_40FT, assert_error, assessment_body, cargo

LEVEL_QUAY, STERN_RAMP = 1, 2


def site_body(**changes) -> dict:
    body = {
        "name": "Quay 3, rail crossing",
        "design_bump_height_m": 0.04,
        "safety_margin_deg": 5.0,
        "heel_deg": 0.0,
        "slope_deg": 2.0,
        "turn_radius_m": None,
        "towing_speed_kmh": 8.0,
        "wind_speed_ms": 10.0,
        "tol_cg_height_m": 0.1,
        "tol_cg_lateral_m": 0.0,
        "tol_cg_along_m": 0.0,
        "tol_mass_fraction": 0.0,
        "route": [{"position_m": 0.0, "height_change_m": -0.02, "side": "both"}],
        "note": "Two rails across the quay.",
        "data_source": "survey 2026-11",
    }
    body.update(changes)
    return body


def test_the_two_seeded_sites(client, booking):
    sites = client.get("/api/v1/sites", headers=booking).json()
    assert [s["name"] for s in sites] == ["Level quay, still air", "Stern ramp, loading"]
    level, ramp = sites
    assert level["is_default"] and not ramp["is_default"]
    assert (level["design_bump_height_m"], level["safety_margin_deg"]) == (0.05, 5.0)
    assert all(level[k] == 0.0 for k in ("heel_deg", "slope_deg", "towing_speed_kmh", "wind_speed_ms",
                                         "tol_cg_height_m", "tol_cg_lateral_m", "tol_cg_along_m", "tol_mass_fraction"))
    assert level["turn_radius_m"] is None and level["route"] == []
    assert (ramp["heel_deg"], ramp["slope_deg"], ramp["turn_radius_m"], ramp["towing_speed_kmh"],
            ramp["wind_speed_ms"]) == (1.0, 7.0, 15.0, 5.0, 15.0)
    assert (ramp["tol_cg_height_m"], ramp["tol_cg_lateral_m"], ramp["tol_cg_along_m"],
            ramp["tol_mass_fraction"]) == (0.2, 0.05, 0.25, 0.03)
    assert ramp["route"] == [{"position_m": 0.0, "height_change_m": -0.03, "side": "right"},
                             {"position_m": 1.8, "height_change_m": -0.02, "side": "right"}]
    assert ramp["data_source"].startswith("representative") and "site choice" in ramp["data_source"]
    assert client.get(f"/api/v1/sites/{STERN_RAMP}", headers=booking).json() == ramp


def test_admins_add_and_edit_sites_and_an_edit_is_a_new_version(client, admin, booking):
    created = client.post("/api/v1/sites", json=site_body(), headers=admin)
    assert created.status_code == 201, created.text
    first = created.json()
    assert created.headers["Location"] == f"/api/v1/sites/{first['id']}"
    assert (first["version"], first["is_current"], first["is_default"]) == (1, True, False)
    edited = client.put(f"/api/v1/sites/{first['id']}", json=site_body(heel_deg=0.5), headers=admin)
    assert edited.status_code == 200, edited.text
    second = edited.json()
    assert second["id"] != first["id"] and second["version"] == 2 and second["heel_deg"] == 0.5
    old = client.get(f"/api/v1/sites/{first['id']}", headers=booking).json()
    assert old["heel_deg"] == 0.0 and not old["is_current"]
    # The superseded version can be neither edited nor assessed on.
    assert_error(client.put(f"/api/v1/sites/{first['id']}", json=site_body(), headers=admin), 409)
    assert_error(client.post("/api/v1/evaluate", json={**assessment_body(), "site_id": first["id"]},
                             headers=booking), 409)
    names = [s["name"] for s in client.get("/api/v1/sites?include_superseded=true", headers=booking).json()]
    assert names.count("Quay 3, rail crossing") == 2


def test_only_admins_edit_sites(client, booking, approver):
    for headers in (booking, approver):
        assert_error(client.post("/api/v1/sites", json=site_body(), headers=headers), 403)
        assert_error(client.put(f"/api/v1/sites/{LEVEL_QUAY}", json=site_body(), headers=headers), 403)
    assert_error(client.get("/api/v1/sites"), 401)


def test_a_new_default_site_takes_over_and_the_default_cannot_be_dropped(client, admin, booking):
    new = client.post("/api/v1/sites", json=site_body(is_default=True), headers=admin).json()
    sites = client.get("/api/v1/sites", headers=booking).json()
    assert [s["id"] for s in sites if s["is_default"]] == [new["id"]]
    body = client.post("/api/v1/evaluate", json=assessment_body(), headers=booking).json()
    assert body["site"]["id"] == new["id"] and body["design_bump_height_m"] == 0.04
    assert_error(client.put(f"/api/v1/sites/{new['id']}", json=site_body(is_default=False), headers=admin),
                 422, field="is_default")


@pytest.mark.parametrize(
    "changes,field",
    [
        ({"heel_deg": 10.5}, "heel_deg"),
        ({"slope_deg": -16.0}, "slope_deg"),
        ({"turn_radius_m": 4.0}, "turn_radius_m"),
        ({"towing_speed_kmh": 31.0}, "towing_speed_kmh"),
        ({"wind_speed_ms": 41.0}, "wind_speed_ms"),
        ({"tol_cg_height_m": 1.5}, "tol_cg_height_m"),
        ({"tol_mass_fraction": 0.3}, "tol_mass_fraction"),
        ({"design_bump_height_m": 0.0}, "design_bump_height_m"),
        ({"data_source": ""}, "data_source"),
        ({"route": [{"position_m": 2.0, "height_change_m": -0.02, "side": "right"},
                    {"position_m": 1.0, "height_change_m": -0.02, "side": "right"}]}, "route"),
        ({"route": [{"position_m": 0.0, "height_change_m": 0.0, "side": "right"}]}, "route.height_change_m"),
        ({"route": [{"position_m": 0.0, "height_change_m": -0.02, "side": "middle"}]}, "route.0.side"),
    ],
)
def test_site_limits_are_a_422_naming_the_field(client, admin, changes, field):
    assert_error(client.post("/api/v1/sites", json=site_body(**changes), headers=admin), 422, field=field)


def _answer_without_site(body: dict) -> dict:
    return {k: v for k, v in body.items() if k not in ("site", "conditions", "envelope", "envelope_words",
                                                        "uncertainty", "nominal", "towing", "inputs")}


def test_the_default_site_gives_todays_answer(client, booking):
    body = client.post("/api/v1/evaluate", json=assessment_body(), headers=booking).json()
    # The README's generator on the Houcon 40 ft as the core assesses it on level, still
    # ground with the former settings' 5 cm bump and 5° margin.
    trailer = client.get(f"/api/v1/trailer-types/{HOUCON_40FT}", headers=booking).json()
    today = assess(trailer_to_core(SimpleNamespace(**trailer)), Core_Cargo(**{k: v for k, v in cargo().items() if k not in ("description", "booking_ref")}), Criteria(design_bump_height_m=0.05, safety_margin_deg=5.0))
    assert (body["category"], body["rule"], body["reason"]) == (today.category, today.rule, today.reason)
    assert body["critical_bump_height_m"] == today.critical_bump_height_m
    assert body["tilt_margin_deg"] == today.tilt_margin_deg and body["phi2_deg"] == today.phi2_deg
    assert body["category"] == "safe" and body["reason"].startswith("After a 5 cm drop")
    assert body["uncertainty"] is None and body["nominal"] is None and body["towing"] is None
    assert body["conditions"]["lateral_accel_g"] == 0.0 and body["conditions"]["heel_deg"] == 0.0
    assert body["site"] == {"id": LEVEL_QUAY, "version": 1, "name": "Level quay, still air"}
    named = client.post("/api/v1/evaluate", json={**assessment_body(), "site_id": LEVEL_QUAY}, headers=booking).json()
    assert _answer_without_site(named) == _answer_without_site(body)


def test_on_the_stern_ramp_the_worst_case_and_the_route_are_in_the_answer(client, booking, db_session):
    response = client.post("/api/v1/assessments", json={**assessment_body(), "site_id": STERN_RAMP}, headers=booking)
    assert response.status_code == 201, response.text
    json.loads(response.text, parse_constant=lambda name: pytest.fail(f"{name} in the answer"))
    body = response.json()
    conditions = body["conditions"]
    assert (conditions["heel_deg"], conditions["slope_deg"], conditions["turn_radius_m"]) == pytest.approx((1.0, 7.0, 15.0))
    assert conditions["towing_speed_kmh"] == pytest.approx(5.0)
    assert conditions["lateral_accel_g"] == pytest.approx((5 / 3.6) ** 2 / 15.0 / 9.80665, rel=1e-2)
    assert conditions["wind_accel_g"] > 0.0
    assert set(body["envelope"]) == {"max_heel_deg", "max_towing_speed_kmh", "max_wind_speed_ms"}
    # The envelope's words never contradict the category.
    assert body["envelope_words"].startswith({"safe": "stays safe up to", "critical": ("critical", "stays critical"),
                                              "unsafe": "unsafe"}[body["category"]])
    uncertainty = body["uncertainty"]
    assert uncertainty["samples"] == 4096 and 0.0 <= uncertainty["p_rollover"] <= uncertainty["p_below_margin"] <= 1.0
    # The answer states the error of each probability: 0 only when it is certain.
    for name in ("p_rollover", "p_below_margin"):
        error = uncertainty[f"{name}_standard_error"]
        assert 0.0 <= error <= 0.5 and (error > 0.0 or uncertainty[name] in (0.0, 1.0))
    assert uncertainty["tolerances"] == {"cg_height_m": 0.2, "cg_lateral_m": 0.05, "cg_along_m": 0.25,
                                         "mass_fraction": 0.03}
    # The worst case within the tolerances decides; the declared cargo's own result stays beside it.
    assert body["nominal"] is not None
    rank = {"safe": 0, "critical": 1, "unsafe": 2}
    assert rank[body["category"]] >= rank[body["nominal"]["category"]]
    assert body["phi2_deg"] >= body["nominal"]["phi2_deg"] or body["rollover"]
    assert body["category"] == "unsafe"
    towing = body["towing"]
    assert towing["speed_kmh"] == pytest.approx(5.0) and towing["roll_period_s"] > 0.0
    assert len(towing["speeds_kmh"]) == 20 and towing["route"][0]["height_change_m"] == -0.03
    # The stored snapshot keeps the site version, the conditions and the tolerances used.
    stored = db_session.get(Assessment, body["id"])
    assert stored.inputs["site"]["id"] == STERN_RAMP and stored.inputs["site"]["version"] == 1
    assert stored.inputs["conditions"] == conditions
    assert stored.inputs["tolerances"]["values"]["tol_cg_height_m"] == 0.2
    assert set(stored.inputs["tolerances"]["sources"].values()) == {"site"}
    assert client.get(f"/api/v1/assessments/{body['id']}", headers=booking).json()["towing"] == towing


def test_conditions_override_the_site(client, booking):
    heeled = {**assessment_body(), "conditions": {"heel_deg": 2.0}}
    body = client.post("/api/v1/evaluate", json=heeled, headers=booking).json()
    # MODEL.md: at 2° heel the README's generator rolls over at the 5 cm design bump.
    assert body["category"] == "unsafe" and body["rule"] == "rollover_at_design_bump"
    assert body["reason"].startswith("With 2.0° heel")
    assert body["inputs"]["conditions_requested"]["heel_deg"] == {"value": 2.0, "source": "request"}
    assert body["inputs"]["conditions_requested"]["slope_deg"] == {"value": 0.0, "source": "site"}
    turn = {**assessment_body(), "conditions": {"turn_radius_m": 15.0, "towing_speed_kmh": 10.0}}
    body = client.post("/api/v1/evaluate", json=turn, headers=booking).json()
    assert body["critical_bump_height_m"] == pytest.approx(0.037, abs=0.001)
    # A null turn radius drives the stern ramp's route straight.
    straight = {**assessment_body(), "site_id": STERN_RAMP,
                "conditions": {"turn_radius_m": None, "wind_speed_ms": 0.0, "heel_deg": 0.0}}
    body = client.post("/api/v1/evaluate", json=straight, headers=booking).json()
    assert body["conditions"]["turn_radius_m"] is None and body["conditions"]["lateral_accel_g"] == 0.0


def test_a_wind_too_light_to_square_is_still_air(client, booking, admin, db_session):
    # A wind speed whose square underflows to 0 once made the envelope divide by zero.
    still = client.post("/api/v1/evaluate", json=assessment_body(), headers=booking).json()
    light = {**assessment_body(), "conditions": {"wind_speed_ms": 1e-170}}
    response = client.post("/api/v1/assessments", json=light, headers=booking)
    assert response.status_code == 201, response.text
    body = response.json()
    assert body["envelope"] == still["envelope"] and body["category"] == still["category"]
    assert db_session.get(Assessment, body["id"]).inputs["conditions"]["wind_speed_ms"] == 1e-170
    site = client.post("/api/v1/sites", json=site_body(wind_speed_ms=1e-170), headers=admin).json()
    on_site = client.post("/api/v1/evaluate", json={**assessment_body(), "site_id": site["id"]}, headers=booking)
    assert on_site.status_code == 200, on_site.text


def test_the_cargos_own_tolerances_replace_the_sites(client, booking, db_session):
    own = {"trailer_type_id": HOUCON_40FT, "site_id": STERN_RAMP,
           "cargo": cargo(tol_cg_height_m=0.0, tol_cg_lateral_m=0.0, tol_cg_along_m=0.0, tol_mass_fraction=0.0)}
    body = client.post("/api/v1/assessments", json=own, headers=booking).json()
    assert body["uncertainty"] is None and body["nominal"] is None
    record = db_session.get(Cargo, body["cargo_id"])
    assert (record.tol_cg_height_m, record.tol_mass_fraction) == (0.0, 0.0)
    assert set(body["inputs"]["tolerances"]["sources"].values()) == {"cargo"}
    # Stored with the cargo: naming the cargo again uses them.
    again = client.post("/api/v1/evaluate", json={"trailer_type_id": HOUCON_40FT, "site_id": STERN_RAMP,
                                                  "cargo_id": body["cargo_id"]}, headers=booking).json()
    assert again["uncertainty"] is None
    partial = {**own, "cargo": cargo(tol_cg_height_m=0.1)}
    body = client.post("/api/v1/evaluate", json=partial, headers=booking).json()
    assert body["uncertainty"]["tolerances"]["cg_height_m"] == 0.1
    assert body["uncertainty"]["tolerances"]["cg_lateral_m"] == 0.05
    assert body["inputs"]["tolerances"]["sources"]["tol_cg_height_m"] == "cargo"


@pytest.mark.parametrize(
    "changes,field",
    [
        ({"conditions": {"heel_deg": 11.0}}, "conditions.heel_deg"),
        ({"conditions": {"heel_deg": -1.0}}, "conditions.heel_deg"),
        ({"conditions": {"slope_deg": 15.5}}, "conditions.slope_deg"),
        ({"conditions": {"turn_radius_m": 4.9}}, "conditions.turn_radius_m"),
        ({"conditions": {"towing_speed_kmh": 30.5}}, "conditions.towing_speed_kmh"),
        ({"conditions": {"wind_speed_ms": 40.5}}, "conditions.wind_speed_ms"),
        ({"conditions": {"wind_drag_coefficient": 0.4}}, "conditions.wind_drag_coefficient"),
        ({"conditions": {"wind_area_m2": 0.0}}, "conditions.wind_area_m2"),
        ({"conditions": {"wind_area_m2": 501.0}}, "conditions.wind_area_m2"),
        ({"conditions": {"heel_deg": None}}, "conditions.heel_deg"),
        ({"conditions": {"gust_ms": 3.0}}, "conditions.gust_ms"),
        ({"site_id": 999}, None),
        ({"cargo": cargo(tol_cg_height_m=1.2)}, "cargo.tol_cg_height_m"),
        ({"cargo": cargo(tol_cg_lateral_m=0.6)}, "cargo.tol_cg_lateral_m"),
        ({"cargo": cargo(tol_cg_along_m=2.5)}, "cargo.tol_cg_along_m"),
        ({"cargo": cargo(tol_mass_fraction=0.25)}, "cargo.tol_mass_fraction"),
        ({"safety_margin_deg": 50.0}, "safety_margin_deg"),
    ],
)
def test_condition_and_tolerance_limits_are_a_422_naming_the_field(client, booking, changes, field):
    body = {**assessment_body(), **changes}
    for path in ("/api/v1/evaluate", "/api/v1/assessments"):
        response = client.post(path, json=body, headers=booking)
        if field is None:
            assert_error(response, 404)
        else:
            assert_error(response, 422, field=field)


def test_nothing_is_stored_when_an_override_is_refused(client, booking, db_session):
    body = {**assessment_body(), "conditions": {"heel_deg": 20.0}}
    client.post("/api/v1/assessments", json=body, headers=booking)
    assert db_session.scalars(select(Cargo)).all() == []


def test_trailer_options_on_a_site_tow_only_when_asked(client, booking):
    request = {"cargo": cargo(), "site_id": STERN_RAMP}
    plain = client.post("/api/v1/evaluate/trailer-options", json=request, headers=booking)
    assert plain.status_code == 200, plain.text
    body = plain.json()
    assert body["site"]["id"] == STERN_RAMP and body["conditions"]["heel_deg"]["value"] == 1.0
    assert not any(option["towing_assessed"] for option in body["options"])
    towed = client.post("/api/v1/evaluate/trailer-options", json={**request, "include_towing": True},
                        headers=booking).json()
    assert all(option["towing_assessed"] == option["fits"] for option in towed["options"])
    # Without a route there is nothing to tow, whatever was asked.
    level = client.post("/api/v1/evaluate/trailer-options", json={"cargo": cargo(), "include_towing": True},
                        headers=booking).json()
    assert not any(option["towing_assessed"] for option in level["options"])


def test_an_assessment_keeps_its_site_version_after_the_site_is_edited(client, booking, admin):
    created = client.post("/api/v1/assessments", json={**assessment_body(), "site_id": STERN_RAMP},
                          headers=booking).json()
    ramp = client.get(f"/api/v1/sites/{STERN_RAMP}", headers=booking).json()
    edit = {k: ramp[k] for k in site_body()}
    client.put(f"/api/v1/sites/{STERN_RAMP}", json={**edit, "heel_deg": 0.0}, headers=admin)
    again = client.get(f"/api/v1/assessments/{created['id']}", headers=booking).json()
    assert again["site"] == {"id": STERN_RAMP, "version": 1, "name": "Stern ramp, loading"}
    assert again["conditions"]["heel_deg"] == pytest.approx(1.0)
    assert math.isclose(again["inputs"]["site"]["heel_deg"], 1.0)
