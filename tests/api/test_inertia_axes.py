"""The cargo's measured inertia is named by axis, and each name reaches the physics core's
axis: a roll inertia entered as roll (by API or by form) gives the core's answer for that
roll inertia, and a different one when the same figure is entered as pitch."""

from __future__ import annotations

import pytest
from rollover_core.assessment import Criteria, Detail, Site, assess
from rollover_core.unit import Cargo as CoreCargo

from app.models import TrailerType
from app.services import trailers as trailer_service

from .helpers import GENERATOR, HOUCON_40FT, assessment_body

# Measured figures of the generator (60 t, 6 × 2.5 × 3 m) [kg·m²]: a roll inertia a little
# above the uniform box's and one of the pitch inertias it would be confused with.
ROLL, PITCH, YAW = 8.0e4, 2.0e5, 1.9e5


def core_answer(db_session, *, roll: float, pitch: float, yaw: float):
    """The core's own assessment on the default (level) site, the inertia in its (Ixx, Iyy, Izz)."""
    trailer = trailer_service.to_core(db_session.get(TrailerType, HOUCON_40FT))
    figures = {name: GENERATOR[name] for name in ("mass_kg", "length_m", "width_m", "height_m",
                                                  "cg_lateral_offset_m", "cg_from_rear_m", "cg_height_above_deck_m")}
    # Ixx is about the lateral axis (pitch), Iyy about the longitudinal axis (roll).
    return assess(trailer, CoreCargo(**figures, inertia_kgm2=(pitch, roll, yaw)), Criteria(), Site(), Detail.VERDICT)


def test_a_roll_inertia_entered_as_roll_is_the_cores_roll_inertia(client, booking, db_session):
    as_roll = client.post("/api/v1/assessments", headers=booking, json=assessment_body(
        inertia_roll_kgm2=ROLL, inertia_pitch_kgm2=PITCH, inertia_yaw_kgm2=YAW))
    assert as_roll.status_code == 201, as_roll.text
    as_pitch = client.post("/api/v1/assessments", headers=booking, json=assessment_body(
        inertia_roll_kgm2=PITCH, inertia_pitch_kgm2=ROLL, inertia_yaw_kgm2=YAW))
    assert as_pitch.status_code == 201, as_pitch.text
    expected = core_answer(db_session, roll=ROLL, pitch=PITCH, yaw=YAW)
    answer = as_roll.json()
    assert answer["phi2_deg"] == pytest.approx(expected.phi2_deg, abs=1e-9)
    assert answer["tilt_margin_deg"] == pytest.approx(expected.tilt_margin_deg, abs=1e-9)
    assert answer["inputs"]["cargo"]["inertia_roll_kgm2"] == ROLL
    assert abs(as_pitch.json()["phi2_deg"] - expected.phi2_deg) > 0.01


def test_the_deprecated_tuple_is_the_cores_axis_order(client, booking, db_session):
    response = client.post("/api/v1/assessments", headers=booking,
                           json=assessment_body(inertia_kgm2=[PITCH, ROLL, YAW]))
    assert response.status_code == 201, response.text
    expected = core_answer(db_session, roll=ROLL, pitch=PITCH, yaw=YAW)
    assert response.json()["phi2_deg"] == pytest.approx(expected.phi2_deg, abs=1e-9)
    cargo = client.get(f"/api/v1/cargo/{response.json()['cargo_id']}", headers=booking).json()
    assert (cargo["inertia_roll_kgm2"], cargo["inertia_pitch_kgm2"], cargo["inertia_yaw_kgm2"]) == (ROLL, PITCH, YAW)


def test_openapi_names_the_axes_and_marks_the_tuple_deprecated(client):
    schemas = client.get("/openapi.json").json()["components"]["schemas"]
    cargo = schemas["CargoIn"]["properties"]
    assert {"inertia_roll_kgm2", "inertia_pitch_kgm2", "inertia_yaw_kgm2"} <= set(cargo)
    assert cargo["inertia_kgm2"]["deprecated"] is True
    assert "Iyy about the longitudinal axis (roll)" in cargo["inertia_kgm2"]["description"]
    assert "longitudinal axis" in cargo["inertia_roll_kgm2"]["description"]
