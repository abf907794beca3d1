"""The OpenAPI document: FastAPI's, with what FastAPI cannot say by itself.

- Every answer declares ``X-Request-ID``, which the observation middleware adds to all.
- Each operation shows an example request and answer recorded from a real run
  (``app/openapi_examples.json``, written by ``bench/record_openapi_examples.py``), so the
  examples are what the service really sends and cannot drift from it unnoticed: the
  recorder's test fails when the answers change shape.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi

from app.api.contract import HEADERS

EXAMPLES_PATH = Path(__file__).with_name("openapi_examples.json")


def load_examples() -> dict[str, Any]:
    if not EXAMPLES_PATH.exists():
        return {}
    return json.loads(EXAMPLES_PATH.read_text(encoding="utf-8"))


def _operations(document: dict[str, Any]):
    for path, item in document.get("paths", {}).items():
        for method, operation in item.items():
            if method in ("get", "put", "post", "patch", "delete"):
                yield path, method, operation


def _add_examples(operation: dict[str, Any], example: dict[str, Any]) -> None:
    request = example.get("request")
    body = operation.get("requestBody", {}).get("content", {}).get("application/json")
    if request is not None and body is not None:
        body["example"] = request
    answer = operation["responses"].get(str(example["status"]), {}).get("content", {}).get("application/json")
    if answer is not None and "response" in example:
        answer["example"] = example["response"]


def _unused_schemas_removed(document: dict[str, Any]) -> None:
    # FastAPI adds its own 422 body's schemas even where every 422 is declared as ours.
    text = json.dumps(document["paths"])
    schemas = document.get("components", {}).get("schemas", {})
    for name in ("HTTPValidationError", "ValidationError"):
        if f"#/components/schemas/{name}" not in text:
            schemas.pop(name, None)


def build_openapi(app: FastAPI) -> dict[str, Any]:
    document = get_openapi(
        title=app.title, version=app.version, description=app.description, routes=app.routes,
        webhooks=app.webhooks.routes,
    )
    examples = load_examples()
    for _path, _method, operation in _operations(document):
        for status, answer in operation["responses"].items():
            answer.setdefault("headers", {})["X-Request-ID"] = HEADERS["X-Request-ID"]
            if status == "304":
                answer.pop("content", None)
        if operation.get("operationId") in examples:
            _add_examples(operation, examples[operation["operationId"]])
    _unused_schemas_removed(document)
    return document


def install_openapi(app: FastAPI) -> None:
    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            app.openapi_schema = build_openapi(app)
        return app.openapi_schema

    app.openapi = openapi
