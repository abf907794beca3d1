"""Views render the stored verdict, never compute it: the detail page, the report, its PDF
and the API's answer run no physics, and an approved report keeps its pictures whatever
later physics code says."""

from __future__ import annotations

import re
import sys

import pytest
from sqlalchemy import delete, func, select

from app.models import Assessment, Rendering

from .helpers import saved_assessment_id

# The physics core's entry points and kernels: anything a view might call to compute.
PHYSICS = ("assess", "assemble_unit", "bump_arrays", "unit_arrays", "side_results", "unit_statics", "tilt_curve",
           "simulated_curve", "phi2_against", "envelope", "worst_case_inputs", "resolved_for", "resolved_conditions",
           "simulate", "tow", "uncertainty")


def _patch_everywhere(monkeypatch, names, replacement) -> int:
    """Replace each named function in every loaded module of the core and the service
    (however it was imported there) by ``replacement(original)``."""
    patched = 0
    for module_name, module in list(sys.modules.items()):
        if module is None or not module_name.startswith(("rollover_core", "app")):
            continue
        for name in names:
            original = getattr(module, name, None)
            if callable(original) and getattr(original, "__module__", "").startswith("rollover_core"):
                monkeypatch.setattr(module, name, replacement(original))
                patched += 1
    return patched


def _forbid_physics(monkeypatch) -> None:
    def raiser(original):
        def refuse(*args, **kwargs):
            raise AssertionError(f"a view ran the physics: {original.__module__}.{original.__name__}")
        return refuse

    assert _patch_everywhere(monkeypatch, PHYSICS, raiser) >= len(PHYSICS) // 2


def _approved(planner_client, approver_client, **changes) -> int:
    assessment_id = saved_assessment_id(planner_client, **changes)
    approver_client.get(f"/assessments/{assessment_id}")
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "Lashing as per plan L-7."})
    assert response.status_code == 303
    return assessment_id


def _svgs(html: str) -> list[str]:
    return re.findall(r"<svg.*?</svg>", html, flags=re.S)


@pytest.fixture
def api_headers(page_app):
    from tests.conftest import create_api_key_headers

    return create_api_key_headers(page_app, "booking-system", "booking")


@pytest.mark.parametrize("site", ["1", "2"])
def test_viewing_an_assessment_runs_no_physics(planner_client, approver_client, api_headers, monkeypatch, site):
    assessment_id = _approved(planner_client, approver_client, site_id=site, cg_height_above_deck_m="1.0")
    _forbid_physics(monkeypatch)
    for path in (f"/assessments/{assessment_id}", f"/assessments/{assessment_id}/report",
                 f"/assessments/{assessment_id}/report.pdf", "/assessments"):
        response = planner_client.get(path)
        assert response.status_code == 200, (path, response.text[-2000:])
    detail = planner_client.get(f"/assessments/{assessment_id}").text
    assert len(_svgs(detail)) >= 3 and 'class="curve-simulation"' in detail
    answer = planner_client.http.get(f"/api/v1/assessments/{assessment_id}", headers=api_headers)
    assert answer.status_code == 200 and answer.json()["id"] == assessment_id
    # The patches bite: checking a form does run the physics.
    from .helpers import form

    with pytest.raises(AssertionError, match="ran the physics"):
        planner_client.post_form("/assessments/new", {**form(), "action": "check"})


def test_an_approved_report_keeps_its_pictures_when_the_physics_changes(planner_client, approver_client, db,
                                                                         monkeypatch):
    from rollover_core.assessment import Criteria, Site, assess

    from app.services.physics_inputs import core_cargo, core_trailer

    assessment_id = _approved(planner_client, approver_client)
    pdf = planner_client.get(f"/assessments/{assessment_id}/report.pdf").content
    pictures = _svgs(planner_client.get(f"/assessments/{assessment_id}/report").text)
    record = db.get(Assessment, assessment_id)
    trailer, cargo = core_trailer(record.inputs["trailer_type"]), core_cargo(record.inputs["cargo"])
    before = assess(trailer, cargo, Criteria(), Site()).pictures.tilt_curve

    def tilting_more(original):
        def changed(*args, **kwargs):
            out = original(*args, **kwargs)
            return {**out, "phi2": out["phi2"] * 1.01} if isinstance(out, dict) and "phi2" in out else out
        return changed

    assert _patch_everywhere(monkeypatch, ("bump_arrays",), tilting_more)
    # The stub bites: today's physics would draw another curve.
    assert assess(trailer, cargo, Criteria(), Site()).pictures.tilt_curve != before
    assert planner_client.get(f"/assessments/{assessment_id}/report.pdf").content == pdf
    # Drawn again from the stored verdict (the kept drawings thrown away), the pictures are
    # the same to the byte.
    db.execute(delete(Rendering).where(Rendering.assessment_id == assessment_id))
    db.commit()
    assert _svgs(planner_client.get(f"/assessments/{assessment_id}/report").text) == pictures


def test_pictures_and_the_pdf_are_drawn_once_per_version_and_state(planner_client, approver_client, db):
    assessment_id = saved_assessment_id(planner_client)
    for _ in range(3):
        planner_client.get(f"/assessments/{assessment_id}")
        planner_client.get(f"/assessments/{assessment_id}/report.pdf")
    kinds = lambda: sorted(db.scalars(select(Rendering.kind).where(Rendering.assessment_id == assessment_id)))  # noqa: E731
    db.expire_all()
    assert kinds() == ["pictures-print-pending", "pictures-screen-pending", "report-pdf-pending"]
    approver_client.get(f"/assessments/{assessment_id}")
    approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "Lashing as per plan L-7."})
    planner_client.get(f"/assessments/{assessment_id}/report.pdf")
    planner_client.get(f"/assessments/{assessment_id}/report.pdf")
    db.expire_all()
    assert kinds().count("report-pdf-approved") == 1


def test_an_old_assessment_is_redrawn_once_and_says_so(planner_client, db, monkeypatch):
    from app.services.assessments import software_version

    assessment_id = saved_assessment_id(planner_client)
    record = db.get(Assessment, assessment_id)
    # As stored before the verdict kept its pictures' data.
    record.results = {key: value for key, value in record.results.items() if key != "pictures"}
    db.commit()
    first = planner_client.get(f"/assessments/{assessment_id}").text
    note = f"Pictures redrawn by version {software_version()}"
    assert note in first and len(_svgs(first)) == 3
    _forbid_physics(monkeypatch)
    assert note in planner_client.get(f"/assessments/{assessment_id}").text
    report = planner_client.get(f"/assessments/{assessment_id}/report")
    assert report.status_code == 200 and note in report.text
    db.expire_all()
    redrawn = db.scalar(select(func.count()).select_from(Rendering).where(
        Rendering.assessment_id == assessment_id, Rendering.kind == "redrawn-verdict"))
    assert redrawn == 1
