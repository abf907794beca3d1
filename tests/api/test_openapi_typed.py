"""No free-form value in the contract: every object of every request, answer and webhook
payload names its properties, and every array its items' type. A generated client then has
a class for each, never a bare dict."""

from __future__ import annotations

import pytest

# The one place that takes any value, as the service does: a screening's row that is not a
# ScreeningRowIn is answered with its errors, the other rows still screened (issue 26). The
# document offers the ScreeningRowIn beside it.
ANY_VALUE_ALLOWED = ("ScreeningRequest.rows[].anyOf[0]",)


def _untyped(schema, where: str, components: dict, seen: set[str]) -> list[str]:
    """The places under ``schema`` that say nothing of their values' type."""
    if not isinstance(schema, dict):
        return []
    if "$ref" in schema:
        name = schema["$ref"].rsplit("/", 1)[-1]
        if name in seen:
            return []
        seen.add(name)
        return _untyped(components[name], name, components, seen)
    found = []
    for key in ("anyOf", "oneOf", "allOf"):
        for i, branch in enumerate(schema.get(key, [])):
            found += _untyped(branch, f"{where}.{key}[{i}]", components, seen)
    kinds = schema.get("type")
    kinds = set(kinds) if isinstance(kinds, list) else {kinds} if kinds else set()
    if not kinds and not any(key in schema for key in ("anyOf", "oneOf", "allOf", "enum", "const")):
        if where not in ANY_VALUE_ALLOWED:
            found.append(f"{where}: no type")
    extra = schema.get("additionalProperties")
    if extra is True or extra == {}:
        found.append(f"{where}: additionalProperties free")
    if "object" in kinds:
        if not schema.get("properties") and not isinstance(extra, dict):
            found.append(f"{where}: an object without properties")
        for name, value in schema.get("properties", {}).items():
            found += _untyped(value, f"{where}.{name}", components, seen)
        if isinstance(extra, dict) and extra:
            found += _untyped(extra, f"{where}.*", components, seen)
    if "array" in kinds:
        items = schema.get("items")
        if not items:
            found.append(f"{where}: array items untyped")
        else:
            found += _untyped(items, f"{where}[]", components, seen)
        for i, item in enumerate(schema.get("prefixItems", [])):
            found += _untyped(item, f"{where}[{i}]", components, seen)
    return found


def _bodies(document):
    for path, item in [*document["paths"].items(), *document.get("webhooks", {}).items()]:
        for method, operation in item.items():
            body = operation.get("requestBody", {}).get("content", {})
            for media, content in body.items():
                yield f"{method} {path} request {media}", content.get("schema", {})
            for status, answer in operation.get("responses", {}).items():
                for media, content in answer.get("content", {}).items():
                    if media == "application/json":
                        yield f"{method} {path} {status}", content.get("schema", {})


def test_no_request_answer_or_payload_holds_a_free_form_value(client):
    document = client.get("/openapi.json").json()
    components = document["components"]["schemas"]
    problems = []
    for where, schema in _bodies(document):
        problems += [f"{where}: {problem}" for problem in _untyped(schema, where, components, set())]
    assert problems == []


@pytest.mark.parametrize("schema, problem", [
    ({"type": "object"}, "an object without properties"),
    ({"type": "object", "additionalProperties": True}, "additionalProperties free"),
    ({"type": "array"}, "array items untyped"),
    ({"type": "array", "items": {}}, "array items untyped"),
    ({"type": "object", "properties": {"x": {}}}, "no type"),
    ({"anyOf": [{"type": "object"}, {"type": "null"}]}, "an object without properties"),
])
def test_the_walk_finds_each_kind_of_free_form_value(schema, problem):
    found = _untyped({"$ref": "#/components/schemas/Loose"}, "Loose", {"Loose": schema}, set())
    assert any(place.endswith(problem) for place in found), found


def test_the_stored_answers_parts_are_the_verdicts_types(client):
    components = client.get("/openapi.json").json()["components"]["schemas"]
    evaluation = components["EvaluationOut"]["properties"]
    for part, name in (("statics", "Statics"), ("sides", "Sides"), ("conditions", "AssessedConditions"),
                       ("envelope", "Envelope"), ("uncertainty", "Uncertainty"), ("nominal", "Nominal"),
                       ("towing", "Towing"), ("ground_contact", "GroundContacts"), ("load_checks", "LoadChecks"),
                       ("inputs", "AssessmentInputs")):
        refs = [branch.get("$ref") for branch in evaluation[part].get("anyOf", [evaluation[part]])]
        assert f"#/components/schemas/{name}" in refs, part
    cargo_items = components["CargoOut"]["properties"]["items"]["anyOf"][0]["items"]
    assert cargo_items == {"$ref": "#/components/schemas/CargoItemIn"}
    rows = components["ScreeningRequest"]["properties"]["rows"]["items"]
    assert rows == {"anyOf": [{}, {"$ref": "#/components/schemas/ScreeningRowIn"}]}


def test_a_typed_schema_passes_the_walk():
    typed = {"type": "object", "properties": {"x": {"type": "array", "items": {"type": "number"}},
                                              "y": {"anyOf": [{"type": "string"}, {"type": "null"}]}}}
    assert _untyped({"$ref": "#/components/schemas/T"}, "T", {"T": typed}, set()) == []
