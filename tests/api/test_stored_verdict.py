"""The API answers from the stored verdict, and renderings are kept once, on SQLite and
PostgreSQL."""

from __future__ import annotations

from rollover_core.assessment import load_verdict
from sqlalchemy import func, select

from app.models import Assessment, Rendering
from app.services import renderings
from tests.pages.test_views_render import _forbid_physics

from .helpers import assessment_body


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
