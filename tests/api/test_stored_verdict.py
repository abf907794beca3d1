"""The API answers from the stored verdict, and renderings are kept once, on SQLite and
PostgreSQL."""

from __future__ import annotations

from rollover_core.assessment import load_verdict
from sqlalchemy import func, select

from app.models import Assessment, Rendering
from app.services import renderings
from tests.pages.test_views_render import _forbid_physics

from .helpers import HOUCON_40FT, assessment_body, cargo


def test_the_api_answers_from_the_stored_verdict_without_physics(client, booking, approver, db_session, monkeypatch):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    decided = client.post(f"/api/v1/assessments/{created['id']}/approve", json={"comment": "ok"}, headers=approver)
    assert decided.status_code == 200, decided.text
    _forbid_physics(monkeypatch)
    answer = client.get(f"/api/v1/assessments/{created['id']}", headers=booking)
    assert answer.status_code == 200
    assert client.get("/api/v1/assessments", headers=booking).status_code == 200
    stored = load_verdict(db_session.get(Assessment, created["id"]).results)
    assert answer.json()["phi2_deg"] == stored.phi2_deg and answer.json()["reason"] == stored.reason
    # The decision added the multibody curve to the stored verdict.
    assert stored.pictures.simulated_curve is not None


def test_a_rendering_is_kept_once(client, booking, db_session):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    drawn = []

    def draw() -> bytes:
        drawn.append(1)
        return b"<svg/>"

    for _ in range(2):
        assert renderings.drawn_once(db_session, created["id"], "9.9", "pictures-screen-pending",
                                     "application/json", draw) == b"<svg/>"
    db_session.commit()
    assert len(drawn) == 1
    assert db_session.scalar(select(func.count()).select_from(Rendering)) == 1


def test_an_assessment_stored_before_the_whole_verdict_answers_its_stored_figures(client, booking, db_session):
    created = client.post("/api/v1/assessments", headers=booking, json={
        "trailer_type_id": HOUCON_40FT, "cargo": cargo(tol_cg_height_m=0.1, tol_mass_fraction=0.03)}).json()
    assert created["uncertainty"] is not None and created["statics"] is not None
    record = db_session.get(Assessment, created["id"])
    # As the answer was stored before the verdict was stored whole: no pictures, criteria or
    # roll angles, the uncertainty without its standard errors, the statics without the rigid
    # unit's figures, and the cargo's inertia as the (Ixx, Iyy, Izz) tuple.
    old = {key: value for key, value in record.results.items()
           if key not in ("pictures", "criteria", "roll_from_rest_deg", "roll_to_tip_deg")}
    old["uncertainty"] = {key: value for key, value in old["uncertainty"].items() if "standard_error" not in key}
    old["statics"] = {key: value for key, value in old["statics"].items() if "rigid" not in key}
    old_cargo = {key: value for key, value in record.inputs["cargo"].items() if not key.startswith("inertia_")}
    record.results = old
    record.inputs = {**record.inputs, "cargo": {**old_cargo, "inertia_kgm2": [9.0e5, 1.1e5, 9.5e5]}}
    db_session.commit()

    answer = client.get(f"/api/v1/assessments/{created['id']}", headers=booking)
    assert answer.status_code == 200, answer.text
    body = answer.json()
    # The parts that no longer have their present form are null; the figures are the stored ones.
    assert body["uncertainty"] is None and body["statics"] is None
    assert body["static_rollover_threshold_rigid_g"] is None
    assert (body["category"], body["phi2_deg"], body["reason"]) == (old["category"], old["phi2_deg"], old["reason"])
    assert body["normal_force_a_n"] == old["statics"]["normal_force_a_n"]
    assert body["sides"] == old["sides"] and body["envelope"] == old["envelope"]
    assert body["nominal"] == old["nominal"] and body["load_checks"] == old["load_checks"]
    assert body["inputs"]["site"] == created["inputs"]["site"]
    assert [body["inputs"]["cargo"][name] for name in ("inertia_pitch_kgm2", "inertia_roll_kgm2",
                                                       "inertia_yaw_kgm2")] == [9.0e5, 1.1e5, 9.5e5]
