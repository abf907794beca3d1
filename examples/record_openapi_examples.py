"""Record the OpenAPI document's examples from a real run: serve the app on a fresh SQLite
database, make one request per operation as a booking system and an admin would, and write
each operation's request and answer to app/openapi_examples.json, which the app shows in
its document (app/openapi.py).

    PYTHONPATH=$PWD python examples/record_openapi_examples.py

tests/api/test_openapi_examples.py checks that every example still matches the document,
so a change of a schema that leaves an example behind fails there.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import httpx
from sqlalchemy import create_engine

ROOT = Path(__file__).resolve().parents[1]
OUTPUT = ROOT / "app" / "openapi_examples.json"

CARGO = {
    "description": "Diesel generator set",
    "booking_ref": "BK-1001",
    "mass_kg": 60000.0,
    "length_m": 6.0,
    "width_m": 2.5,
    "height_m": 3.0,
    "cg_lateral_offset_m": 0.0,
    "cg_from_rear_m": 5.0,
    "cg_height_above_deck_m": 1.5,
}
TRAILER = {
    "name": "Example rolltrailer 40 ft",
    "pivot_track_m": 1.1,
    "pivot_height_m": 0.35,
    "pivot_from_rear_m": 1.5,
    "coupling_ahead_of_pivots_m": 11.0,
    "coupling_height_above_pivots_m": 0.0,
    "deck_height_m": 0.8,
    "platform_length_m": 12.2,
    "platform_width_m": 2.6,
    "tare_mass_kg": 9000.0,
    "running_gear_set_mass_kg": 1000.0,
    "swl_kg": 120000.0,
    "axle_oscillation_limit_deg": 11.0,
    "data_source": "drawing TR-40-001 rev. B",
}
SITE = {
    "name": "Example quay 9",
    "design_bump_height_m": 0.1,
    "safety_margin_deg": 5.0,
    "heel_deg": 1.0,
    "data_source": "ramp drawing Q9-02",
}


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _key(database_url: str, name: str, role: str) -> dict[str, str]:
    from app.db import create_session_factory
    from app.services.actors import Actor
    from app.services.auth import create_api_key_and_person

    engine = create_engine(database_url)
    try:
        with create_session_factory(engine).begin() as session:
            key = create_api_key_and_person(session, name=name, role=role, password=f"{name}-examples-password",
                                            actor=Actor.system("examples")).key
    finally:
        engine.dispose()
    return {"Authorization": f"Bearer {key}"}


class Recorder:
    def __init__(self, client: httpx.Client) -> None:
        self.client = client
        self.examples: dict[str, dict[str, Any]] = {}

    def __call__(self, operation: str, method: str, path: str, headers: dict, body: Any = None,
                 params: dict | None = None) -> Any:
        response = self.client.request(method, path, json=body, params=params, headers=headers)
        assert response.status_code < 300, (operation, response.status_code, response.text)
        example: dict[str, Any] = {"status": response.status_code}
        if body is not None:
            example["request"] = body
        if response.headers.get("content-type", "").startswith("application/json"):
            example["response"] = response.json()
        self.examples[operation] = example
        return example.get("response")


def record(base_url: str, database_url: str) -> dict[str, dict[str, Any]]:
    booking = _key(database_url, "booking-system", "booking")
    approver = _key(database_url, "superintendent", "approver")
    admin = _key(database_url, "catalogue-admin", "admin")
    with httpx.Client(base_url=base_url, timeout=60) as client:
        run = Recorder(client)
        run("getServerHealth", "GET", "/healthz", {})
        run("getHealth", "GET", "/api/v1/healthz", {})
        run("getReadiness", "GET", "/readyz", {})
        trailers = run("listTrailerTypes", "GET", "/api/v1/trailer-types", booking)
        run("getTrailerType", "GET", f"/api/v1/trailer-types/{trailers[0]['id']}", booking)
        trailer = run("createTrailerType", "POST", "/api/v1/trailer-types", admin, TRAILER)
        run("updateTrailerType", "PUT", f"/api/v1/trailer-types/{trailer['id']}", admin,
            {**TRAILER, "swl_kg": 110000.0})
        sites = run("listSites", "GET", "/api/v1/sites", booking)
        run("getSite", "GET", f"/api/v1/sites/{sites[0]['id']}", booking)
        site = run("createSite", "POST", "/api/v1/sites", admin, SITE)
        run("updateSite", "PUT", f"/api/v1/sites/{site['id']}", admin, {**SITE, "heel_deg": 1.5})
        cargo = run("createCargo", "POST", "/api/v1/cargo", booking, CARGO)
        run("listCargo", "GET", "/api/v1/cargo", booking, params={"limit": 1})
        run("getCargo", "GET", f"/api/v1/cargo/{cargo['id']}", booking)
        request = {"trailer_type_id": trailers[0]["id"], "cargo": CARGO}
        run("evaluateAssessment", "POST", "/api/v1/evaluate", booking, request)
        run("listTrailerOptions", "POST", "/api/v1/evaluate/trailer-options", booking, {"cargo_id": cargo["id"]})
        created = run("createAssessment", "POST", "/api/v1/assessments", booking, request)
        other = client.post("/api/v1/assessments", json=request, headers=booking).json()
        run("listAssessments", "GET", "/api/v1/assessments", booking, params={"limit": 1})
        run("getAssessment", "GET", f"/api/v1/assessments/{created['id']}", booking)
        run("approveAssessment", "POST", f"/api/v1/assessments/{created['id']}/approve", approver,
            {"comment": "Lashing as per plan L-17"})
        run("rejectAssessment", "POST", f"/api/v1/assessments/{other['id']}/reject", approver,
            {"comment": "Centre of gravity not confirmed by the shipper"})
        run("getAssessmentReportPdf", "GET", f"/api/v1/assessments/{created['id']}/report.pdf", booking)
        run("getAssessmentReportHtml", "GET", f"/api/v1/assessments/{created['id']}/report.html", booking)
        screening = run("createScreening", "POST", "/api/v1/screenings", booking, {"rows": [
            {"booking_ref": "BK-1001", "cargo": CARGO, "trailer_type_id": trailers[0]["id"]},
            {"booking_ref": "BK-1002", "cargo": {"items": [
                {"description": "Cradle", "mass_kg": 2000.0, "length_m": 8.0, "width_m": 2.4, "height_m": 0.6,
                 "centre_from_rear_m": 6.1, "centre_lateral_offset_m": 0.0},
                {"description": "Yacht", "mass_kg": 18000.0, "length_m": 11.0, "width_m": 3.0, "height_m": 4.0,
                 "centre_from_rear_m": 6.1, "centre_lateral_offset_m": 0.0, "base_above_deck_m": 0.4,
                 "cg_height_above_base_m": 1.6}]}, "trailer_type_id": None},
        ]})
        run("listScreenings", "GET", "/api/v1/screenings", booking, params={"limit": 1})
        run("getScreening", "GET", f"/api/v1/screenings/{screening['id']}", booking)
        run("assessScreeningRows", "POST", f"/api/v1/screenings/{screening['id']}/assessments", booking,
            {"rows": [{"index": 1}]})
        endpoint = run("createWebhook", "POST", "/api/v1/webhooks", admin,
                       {"url": "https://booking.example.com/rollover-events", "events": ["assessment.approved"],
                        "secret": "example-secret-0123456789abcdef", "description": "Booking system"})
        run("listWebhooks", "GET", "/api/v1/webhooks", admin)
        run("getWebhook", "GET", f"/api/v1/webhooks/{endpoint['id']}", admin)
        run("rotateWebhookSecret", "POST", f"/api/v1/webhooks/{endpoint['id']}/secret", admin,
            {"secret": "example-secret-rotated-0123456789", "overlap_seconds": 3600})
        test = run("sendTestWebhookEvent", "POST", f"/api/v1/webhooks/{endpoint['id']}/test", admin)
        run("changeWebhook", "PATCH", f"/api/v1/webhooks/{endpoint['id']}", admin, {"active": False})
        run("redeliverWebhookDelivery", "POST",
            f"/api/v1/webhooks/{endpoint['id']}/deliveries/{test['id']}/redeliver", admin)
        run("listWebhookDeliveries", "GET", f"/api/v1/webhooks/{endpoint['id']}/deliveries", admin)
    return run.examples


def main() -> None:
    sys.path.insert(0, str(ROOT))
    from app.migrate import upgrade_database

    with tempfile.TemporaryDirectory() as directory:
        database_url = f"sqlite:///{directory}/examples.db"
        upgrade_database(database_url)
        port = _free_port()
        environment = {**{k: v for k, v in os.environ.items() if not k.startswith("ROLLOVER_")},
                       "ROLLOVER_DATABASE_URL": database_url, "ROLLOVER_ENVIRONMENT": "development"}
        server = subprocess.Popen(
            [sys.executable, "-m", "app.cli", "serve", "--host", "127.0.0.1", "--port", str(port),
             "--log-level", "warning"], env=environment, cwd=ROOT,
        )
        base_url = f"http://127.0.0.1:{port}"
        try:
            deadline = time.monotonic() + 60
            while True:
                try:
                    if httpx.get(f"{base_url}/readyz", timeout=2).status_code == 200:
                        break
                    time.sleep(0.2)
                except httpx.TransportError:
                    if time.monotonic() > deadline or server.poll() is not None:
                        raise SystemExit("the server did not start")
                    time.sleep(0.2)
            examples = record(base_url, database_url)
        finally:
            server.terminate()
            server.wait(timeout=20)
    OUTPUT.write_text(json.dumps(examples, indent=1, ensure_ascii=False, sort_keys=True) + "\n", encoding="utf-8")
    print(f"{len(examples)} operations recorded in {OUTPUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
