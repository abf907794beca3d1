"""Issue 25 row 12: booleans are booleans in every request body (0, 1 and "true" are refused),
on SQLite and PostgreSQL."""

from __future__ import annotations

import pytest
from pydantic import BaseModel, ValidationError

from app import schemas

from .helpers import GENERATOR, LEVEL_QUAY

NOT_BOOLEANS = (0, 1, "true", "false", "yes", 1.0)


def _site(**changes) -> dict:
    return {"name": "Strict quay", "design_bump_height_m": 0.05, "safety_margin_deg": 5.0,
            "data_source": "ramp drawing 7", **changes}


@pytest.mark.parametrize("value", NOT_BOOLEANS)
def test_a_number_or_text_for_a_flag_is_refused_naming_it(client, admin, booking, value):
    answers = {
        "is_default": client.post("/api/v1/sites", headers=admin, json=_site(is_default=value)),
        "include_towing": client.post("/api/v1/evaluate/trailer-options", headers=booking,
                                      json={"cargo": GENERATOR, "include_towing": value}),
    }
    for name, response in answers.items():
        assert response.status_code == 422, (name, response.text)
        assert [f["field"] for f in response.json()["error"]["fields"]] == [name]
    assert [s["name"] for s in client.get("/api/v1/sites", headers=booking).json()].count("Strict quay") == 0
    assert client.get(f"/api/v1/sites/{LEVEL_QUAY}", headers=booking).json()["is_default"] is True


def test_true_and_false_are_taken(client, admin):
    response = client.post("/api/v1/sites", headers=admin, json=_site(is_default=False))
    assert response.status_code == 201 and response.json()["is_default"] is False


def _input_models():
    seen = set()
    pending = [schemas._Input]
    while pending:
        model = pending.pop()
        for sub in model.__subclasses__():
            if sub not in seen:
                seen.add(sub)
                pending.append(sub)
    return sorted(seen, key=lambda m: m.__name__)


def test_every_flag_of_every_request_body_is_strict():
    flags = [(model, name) for model in _input_models() for name, f in model.model_fields.items()
             if f.annotation in (bool, bool | None)]
    # is_default, include_towing and the webhook endpoint's active at least.
    assert {name for _, name in flags} >= {"is_default", "include_towing", "active"}
    for model, name in flags:
        with pytest.raises(ValidationError) as refused:
            model.model_validate({name: 0})
        assert any(e["loc"] == (name,) and e["type"] == "bool_type" for e in refused.value.errors()), (model, name)
    assert issubclass(schemas.WebhookEndpointChange, BaseModel)
