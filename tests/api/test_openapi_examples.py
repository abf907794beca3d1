"""The document's examples (recorded from a real run by examples/record_openapi_examples.py)
are in the document, one request and answer per operation, and still match its schemas."""

from openapi_schema_validator import OAS31Validator

from app.openapi import load_examples


def _valid(document, schema, value) -> list[str]:
    validator = OAS31Validator({"components": document["components"], **schema})
    return [f"{'/'.join(map(str, error.absolute_path))}: {error.message}" for error in validator.iter_errors(value)]


def test_every_operation_shows_a_recorded_example_that_matches_its_schemas(client):
    document = client.get("/openapi.json").json()
    examples = load_examples()
    # The references resolve: a cargo without its figures is not one.
    assert _valid(document, {"$ref": "#/components/schemas/CargoIn"}, {"mass_kg": 1.0})
    for path, item in document["paths"].items():
        for method, operation in item.items():
            example = examples[operation["operationId"]]
            answer = operation["responses"][str(example["status"])]
            body = operation.get("requestBody", {}).get("content", {}).get("application/json")
            if body is not None and "request" in example:
                assert body["example"] == example["request"]
                assert _valid(document, body["schema"], example["request"]) == [], (path, method)
            json_answer = answer.get("content", {}).get("application/json")
            if json_answer is None:
                assert "response" not in example, (path, method)
                continue
            assert json_answer["example"] == example["response"]
            assert _valid(document, json_answer["schema"], example["response"]) == [], (path, method)
