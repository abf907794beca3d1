"""Walk the OpenAPI document: for each operation, every declared bound of a number, a text
or a list (in the path, the query, the headers and the body) is sent at the bound and just
past it, in an otherwise valid request (the operation's recorded example). Just past it the
answer is a 422 naming the field, as the document says; at the bound it is not refused for
that reason (it may still be refused for another, such as a cargo that no longer fits its
deck, which the document states in words, not in bounds). On SQLite and PostgreSQL."""

from __future__ import annotations

import copy
import itertools
import math
import re
from dataclasses import dataclass
from typing import Any

import pytest

from app.openapi import load_examples

from .helpers import assessment_body

_counter = itertools.count()


@dataclass(frozen=True)
class Bound:
    where: str  # "path", "query", "header" or "body"
    location: tuple  # the field's path in the body, or the parameter's name
    at: Any
    past: Any

    @property
    def field(self) -> str:
        if self.where == "body":
            return ".".join(str(part) for part in self.location)
        name = self.location[0]
        return f"{self.where}.{name.lower() if self.where == 'header' else name}"


def _resolved(document, schema: dict) -> dict:
    while "$ref" in schema:
        schema = document["components"]["schemas"][schema["$ref"].rsplit("/", 1)[1]]
    if "anyOf" in schema:
        schema = next(option for option in schema["anyOf"] if option.get("type") != "null")
        return _resolved(document, schema)
    return schema


def _number_bounds(schema: dict) -> list[tuple[Any, Any]]:
    integer = schema.get("type") == "integer"
    step_down = (lambda v: v - 1) if integer else (lambda v: math.nextafter(v, -math.inf))
    step_up = (lambda v: v + 1) if integer else (lambda v: math.nextafter(v, math.inf))
    bounds = []
    if "minimum" in schema:
        bounds.append((schema["minimum"], step_down(schema["minimum"])))
    if "exclusiveMinimum" in schema:
        bounds.append((step_up(schema["exclusiveMinimum"]), schema["exclusiveMinimum"]))
    if "maximum" in schema:
        bounds.append((schema["maximum"], step_up(schema["maximum"])))
    if "exclusiveMaximum" in schema:
        bounds.append((step_down(schema["exclusiveMaximum"]), schema["exclusiveMaximum"]))
    return [(int(at), int(past)) for at, past in bounds] if integer else bounds


def _text(length: int) -> str:
    # Unique, so that a name that must be unique stays so; letters only, so that any pattern holds.
    unique = "".join(chr(ord("a") + int(digit)) for digit in str(next(_counter)))
    return (unique + "x" * length)[:length] if length >= len(unique) else "x" * length


def _bounds_of(document, schema: dict, example: Any, where: str, location: tuple) -> list[Bound]:
    schema = _resolved(document, schema)
    kind = schema.get("type")
    if kind in ("number", "integer"):
        return [Bound(where, location, at, past) for at, past in _number_bounds(schema)]
    if kind == "string":
        bounds = []
        if schema.get("minLength", 0) > 0:
            bounds.append(Bound(where, location, _text(schema["minLength"]), _text(schema["minLength"] - 1)))
        if "maxLength" in schema:
            bounds.append(Bound(where, location, _text(schema["maxLength"]), _text(schema["maxLength"] + 1)))
        return bounds
    if kind == "array" and isinstance(example, list) and example:
        bounds = []
        item = example[0]
        if "minItems" in schema and schema["minItems"] > 0:
            bounds.append(Bound(where, location, [item] * schema["minItems"], [item] * (schema["minItems"] - 1)))
        if "maxItems" in schema:
            bounds.append(Bound(where, location, [item] * schema["maxItems"], [item] * (schema["maxItems"] + 1)))
        for bound in _bounds_of(document, schema["items"], item, where, (*location, 0)):
            bounds.append(bound)
        return bounds
    if kind == "object" and "properties" in schema:
        if example is None and schema.get("required"):
            return []  # an object the example leaves out, which cannot be made up from nothing
        bounds = []
        for name, property_schema in schema["properties"].items():
            value = example.get(name) if isinstance(example, dict) else None
            bounds.extend(_bounds_of(document, property_schema, value, where, (*location, name)))
        return bounds
    return []


def _with_value(body: Any, location: tuple, value: Any) -> Any:
    body = copy.deepcopy(body)
    target = body
    for part in location[:-1]:
        if isinstance(target, dict) and part not in target:
            target[part] = {}
        target = target[part]
    target[location[-1]] = value
    return body


_INERTIA_AXES = ("Ixx", "Iyy", "Izz")


def _error_field(bound: Bound) -> str:
    parts = [str(part) for part in bound.location]
    for index, part in enumerate(parts[:-1]):
        if part == "inertia_kgm2":
            parts[index + 1] = _INERTIA_AXES[int(parts[index + 1])]
    if bound.where != "body":
        return bound.field
    # A list's element as the service names it: rows[0].index.
    return "".join(f"[{part}]" if part.isdigit() else (f".{part}" if i else part) for i, part in enumerate(parts))


class Requests:
    """Makes one operation's requests, with the records each needs made fresh."""

    def __init__(self, client, keys, examples):
        self.client, self.keys, self.examples = client, keys, examples

    def _assessment(self) -> int:
        return self.client.post("/api/v1/assessments", json=assessment_body(), headers=self.keys["booking"]).json()["id"]

    def path_values(self, operation_id: str, path: str) -> dict[str, int]:
        admin = self.keys["admin"]
        if operation_id == "updateTrailerType":
            body = {**self.examples["createTrailerType"]["request"], "name": _text(20)}
            return {"trailer_type_id": self.client.post("/api/v1/trailer-types", json=body, headers=admin).json()["id"]}
        if operation_id == "updateSite":
            body = {**self.examples["createSite"]["request"], "name": _text(20)}
            return {"site_id": self.client.post("/api/v1/sites", json=body, headers=admin).json()["id"]}
        values = {}
        if "{assessment_id}" in path:
            values["assessment_id"] = self._assessment()
        if "{trailer_type_id}" in path:
            values["trailer_type_id"] = 2
        if "{site_id}" in path:
            values["site_id"] = 1
        if "{cargo_id}" in path:
            values["cargo_id"] = self.client.post("/api/v1/cargo", json=self.examples["createCargo"]["request"],
                                                  headers=self.keys["booking"]).json()["id"]
        if "{screening_id}" in path:
            values["screening_id"] = self.client.post(
                "/api/v1/screenings", json=self.examples["createScreening"]["request"],
                headers=self.keys["booking"]).json()["id"]
        if "{endpoint_id}" in path:
            values["endpoint_id"] = self.client.post(
                "/api/v1/webhooks", json=self.examples["createWebhook"]["request"], headers=admin).json()["id"]
        if "{delivery_id}" in path:
            values["delivery_id"] = self.client.post(
                f"/api/v1/webhooks/{values['endpoint_id']}/test", headers=admin).json()["id"]
        return values

    def headers(self, operation: dict) -> dict[str, str]:
        security = operation.get("security")
        if not security:
            return {}
        operation_id = operation["operationId"]
        if operation_id in ("approveAssessment", "rejectAssessment"):
            return self.keys["approver"]
        if "webhook" in operation_id.lower() or operation_id in ("createTrailerType", "updateTrailerType",
                                                                 "createSite", "updateSite"):
            return self.keys["admin"]
        return self.keys["booking"]

    def send(self, method: str, path: str, operation: dict, bound: Bound | None, value: Any):
        operation_id = operation["operationId"]
        path_values = self.path_values(operation_id, path)
        body = copy.deepcopy(self.examples[operation_id].get("request"))
        if isinstance(body, dict) and "name" in body and operation_id != "createWebhook":
            body["name"] = _text(20)
        headers = dict(self.headers(operation))
        query = {}
        if bound is not None:
            if bound.where == "path":
                path_values[bound.location[0]] = value
            elif bound.where == "query":
                query[bound.location[0]] = value
            elif bound.where == "header":
                headers[bound.location[0]] = value
            else:
                body = _with_value(body, bound.location, value)
        url = path.format(**path_values)
        return self.client.request(method.upper(), url, json=body, params=query, headers=headers)


def _bounds(document, operation: dict, example: dict) -> list[Bound]:
    bounds = []
    for parameter in operation.get("parameters", []):
        bounds.extend(_bounds_of(document, parameter["schema"], None, parameter["in"], (parameter["name"],)))
    body = operation.get("requestBody", {}).get("content", {}).get("application/json")
    if body is not None:
        bounds.extend(_bounds_of(document, body["schema"], example.get("request"), "body", ()))
    return bounds


def _reasons(response, field: str) -> list[str]:
    if response.status_code != 422:
        return []
    return [problem["reason"] for problem in response.json()["error"]["fields"] if problem["field"] == field]


_COMPARISONS = ("greater than", "less than", "at least", "at most", "above", "below", "should have")


def _refused_for_its_range(reasons: list[str], bound: Bound) -> bool:
    """Whether a reason refuses the value for the range itself: a comparison with one of the
    bound's numbers ("must be greater than 0"), not a relation to another field."""
    numbers = set()
    for value in (bound.at, bound.past):
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            numbers |= {str(value), f"{value:g}"} | ({str(int(value))} if float(value).is_integer() else set())
        elif isinstance(value, (str, list)):
            numbers |= {str(len(value)), str(len(value) - 1), str(len(value) + 1)}
    # A number as a whole ("0", not the 0 of "3.00").
    mentioned = [re.compile(rf"(?<![\d.]){re.escape(number)}(?![\d.])") for number in numbers]
    return any(word in reason and any(number.search(reason) for number in mentioned)
               for reason in reasons for word in _COMPARISONS)


@pytest.mark.thorough
def test_every_declared_bound_holds_at_the_bound_and_just_past_it(client, api_keys):
    document = client.get("/openapi.json").json()
    examples = load_examples()
    requests = Requests(client, api_keys, examples)
    walked, mismatches = 0, []
    for path, item in document["paths"].items():
        for method, operation in item.items():
            if operation["operationId"] in ("getAssessmentReportPdf", "getAssessmentReportHtml"):
                continue  # their only bound is the id's, as getAssessment's; a report takes seconds
            declared = operation["responses"]
            for bound in _bounds(document, operation, examples[operation["operationId"]]):
                field = _error_field(bound)
                where = (operation["operationId"], field)
                past = requests.send(method, path, operation, bound, bound.past)
                if str(past.status_code) not in declared or past.status_code != 422 or not _reasons(past, field):
                    mismatches.append((*where, "past", bound.past, past.status_code, past.text[:300]))
                at = requests.send(method, path, operation, bound, bound.at)
                refused = _reasons(at, field)
                if (str(at.status_code) not in declared or set(refused) & set(_reasons(past, field))
                        or _refused_for_its_range(refused, bound)):
                    mismatches.append((*where, "at", bound.at, at.status_code, at.text[:300]))
                walked += 1
    for mismatch in mismatches:
        print(*mismatch)
    assert mismatches == []
    assert walked > 150, walked
