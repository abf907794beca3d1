"""The two versioned catalogues, trailer types and site profiles, follow one set of rules
(app.services.versioned) with each its own words: these pin the answers, messages and
audit events of both, on SQLite and PostgreSQL."""

from __future__ import annotations

from dataclasses import dataclass

import pytest
from sqlalchemy import select

from app.models import AuditEvent

from .helpers import assert_error, assessment_body, trailer_body
from .test_sites import site_body


@dataclass(frozen=True)
class CatalogueCase:
    path: str
    noun: str
    key: str
    entity: str
    fallback_key: str
    body: object
    # The field of an assessment request that names a version of this catalogue.
    assessment_field: str


TRAILER_TYPES = CatalogueCase("/api/v1/trailer-types", "trailer type", "type_key", "trailer_type", "trailer-type",
                              trailer_body, "trailer_type_id")
SITES = CatalogueCase("/api/v1/sites", "site", "site_key", "site", "site", site_body, "site_id")


@pytest.fixture(params=[TRAILER_TYPES, SITES], ids=["trailer-types", "sites"])
def catalogue(request) -> CatalogueCase:
    return request.param


def _assessment_on(catalogue: CatalogueCase, record_id: int) -> dict:
    return {**assessment_body(), catalogue.assessment_field: record_id}


def test_adding_makes_a_key_from_the_name_and_refuses_a_name_in_use(client, admin, db_session, catalogue):
    response = client.post(catalogue.path, json=catalogue.body(name="Quay 3 / Berth 7"), headers=admin)
    assert response.status_code == 201, response.text
    first = response.json()
    assert response.headers["Location"] == f"{catalogue.path}/{first['id']}"
    assert (first[catalogue.key], first["version"], first["is_current"]) == ("quay-3-berth-7", 1, True)
    assert first["created_by"] == "api-key:catalogue-admin"
    event = db_session.scalars(select(AuditEvent).where(AuditEvent.action == f"{catalogue.entity}.created")).one()
    assert (event.entity, event.entity_id, event.actor) == (catalogue.entity, str(first["id"]), "api-key:catalogue-admin")
    assert event.details == {catalogue.key: "quay-3-berth-7", "version": 1, "name": "Quay 3 / Berth 7"}

    error = assert_error(client.post(catalogue.path, json=catalogue.body(name="Quay 3 / Berth 7"), headers=admin),
                         409, "conflict")
    assert error["message"] == f"a {catalogue.noun} named 'Quay 3 / Berth 7' already exists"
    # The same slug from another name gets the next free suffix; a name without letters the catalogue's word.
    again = client.post(catalogue.path, json=catalogue.body(name="Quay 3, berth 7"), headers=admin).json()
    assert again[catalogue.key] == "quay-3-berth-7-2"
    bare = client.post(catalogue.path, json=catalogue.body(name="???"), headers=admin).json()
    assert bare[catalogue.key] == catalogue.fallback_key


def test_an_edit_is_the_next_version_and_the_old_one_is_refused(client, admin, booking, db_session, catalogue):
    first = client.post(catalogue.path, json=catalogue.body(name="Quay 9"), headers=admin).json()
    response = client.put(f"{catalogue.path}/{first['id']}", json=catalogue.body(name="Quay 9, north"), headers=admin)
    assert response.status_code == 200, response.text
    second = response.json()
    assert response.headers["Location"] == f"{catalogue.path}/{second['id']}"
    assert (second[catalogue.key], second["version"], second["is_current"]) == (first[catalogue.key], 2, True)
    old = client.get(f"{catalogue.path}/{first['id']}", headers=booking).json()
    assert (old["name"], old["is_current"]) == ("Quay 9", False)
    event = db_session.scalars(select(AuditEvent).where(AuditEvent.action == f"{catalogue.entity}.updated")).one()
    assert event.entity_id == str(second["id"])
    assert event.details == {catalogue.key: "quay-9", "version": 2, "previous_id": first["id"],
                             "changes": {"name": ["Quay 9", "Quay 9, north"]}}

    current_names = [e["name"] for e in client.get(catalogue.path, headers=booking).json()]
    every_version = [(e["name"], e["version"]) for e in
                     client.get(catalogue.path, params={"include_superseded": True}, headers=booking).json()]
    assert "Quay 9, north" in current_names and "Quay 9" not in current_names
    assert {("Quay 9", 1), ("Quay 9, north", 2)} <= set(every_version)

    # A superseded id is refused, naming the field and the current id.
    error = assert_error(client.put(f"{catalogue.path}/{first['id']}", json=catalogue.body(name="Quay 9"), headers=admin),
                         409, "superseded", field=f"path.{catalogue.entity}_id")
    assert error["message"] == (f"{catalogue.noun} {first['id']} is version 1, not the current version; "
                                f"edit id {second['id']} (version 2) instead")
    assert error["fields"][0]["reason"] == f"superseded: the current version is id {second['id']}"
    error = assert_error(client.post("/api/v1/assessments", json=_assessment_on(catalogue, first["id"]),
                                     headers=booking), 409, "superseded", field=f"{catalogue.entity}_id")
    assert error["message"] == (f"{catalogue.noun} {first['id']} (Quay 9 version 1) has been superseded by id "
                                f"{second['id']} (version 2)")
    assert error["fields"][0]["reason"] == f"superseded: the current version is id {second['id']}"
    # An edit that only keeps its own name is no clash; taking another entry's name is.
    other = client.post(catalogue.path, json=catalogue.body(name="Quay 10"), headers=admin).json()
    error = assert_error(client.put(f"{catalogue.path}/{second['id']}", json=catalogue.body(name="Quay 10"),
                                    headers=admin), 409, "conflict")
    assert error["message"] == f"a {catalogue.noun} named 'Quay 10' already exists"
    kept = client.put(f"{catalogue.path}/{other['id']}", json=catalogue.body(name="Quay 10"), headers=admin)
    assert kept.status_code == 200 and kept.json()["version"] == 2


def test_unknown_versions_are_404_naming_them(client, admin, booking, catalogue):
    error = assert_error(client.get(f"{catalogue.path}/9999", headers=booking), 404, "not_found")
    assert error["message"] == f"{catalogue.noun} 9999 does not exist"
    error = assert_error(client.put(f"{catalogue.path}/9999", json=catalogue.body(), headers=admin), 404, "not_found")
    assert error["message"] == f"{catalogue.noun} 9999 does not exist"
    error = assert_error(client.post("/api/v1/assessments", json=_assessment_on(catalogue, 9999), headers=booking),
                         404, "not_found")
    assert error["message"] == f"{catalogue.noun} 9999 does not exist"
