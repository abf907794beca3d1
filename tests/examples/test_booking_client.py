"""examples/booking_client.py against the real server: it posts an assessment and waits
for the decision, which a second API key, an approver's, makes while it polls."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from tests.conftest import ROLLOVER, cli_environment, served

CLIENT = Path(__file__).resolve().parents[2] / "examples" / "booking_client.py"
HIGH_CG_GENERATOR = {
    "description": "Diesel generator set, high CG", "booking_ref": "BK-1002", "mass_kg": 60000,
    "length_m": 6.0, "width_m": 2.5, "height_m": 3.0, "cg_lateral_offset_m": 0.0, "cg_from_rear_m": 5.0,
    "cg_height_above_deck_m": 1.7,
}


def _api_key(database_url: str, name: str, role: str) -> str:
    person = []
    if role != "booking":
        # An approver's key acts for a person.
        made = subprocess.run(
            [ROLLOVER, "user", "create", name, "--role", role, "--password-stdin"], input="a-long-password\n",
            capture_output=True, text=True, env=cli_environment(database_url), timeout=60,
        )
        assert made.returncode == 0, made.stderr
        person = ["--for", name]
    created = subprocess.run(
        [ROLLOVER, "api-key", "create", name, "--role", role, *person],
        capture_output=True, text=True, env=cli_environment(database_url), timeout=60,
    )
    assert created.returncode == 0, created.stderr
    return created.stdout.splitlines()[-1]


@pytest.fixture
def live_api(database_url):
    """Base URL of ``rollover serve`` on the database, a booking key and an approver key."""
    with served(database_url) as base:
        yield base, _api_key(database_url, "booking-system", "booking"), _api_key(database_url, "superintendent", "approver")


def _start_client(base: str, key: str, *arguments: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, str(CLIENT), "--base-url", base, "--trailer-type-id", "2", "--interval", "0.2",
         "--timeout", "120", *arguments],
        env={**os.environ, "ROLLOVER_API_KEY": key}, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )


def _finish(client: subprocess.Popen) -> tuple[int, list[str], str]:
    try:
        out, err = client.communicate(timeout=60)
    finally:
        if client.poll() is None:
            client.kill()
            client.communicate()
    return client.returncode, out.splitlines(), err


def _pending_assessment(base: str, key: str, booking_ref: str, client: subprocess.Popen) -> int:
    """The id of the client's assessment once it is stored; the client must still be waiting."""
    deadline = time.monotonic() + 60
    while True:
        listed = httpx.get(f"{base}/api/v1/assessments", params={"status": "pending", "booking_ref": booking_ref},
                           headers={"Authorization": f"Bearer {key}"}, timeout=10).json()
        if listed["items"]:
            break
        assert client.poll() is None, _finish(client)
        assert time.monotonic() < deadline, "the client stored no assessment within 60 s"
        time.sleep(0.1)
    assert listed["total"] == 1
    assert client.poll() is None, "the client stopped before the assessment was decided"
    return listed["items"][0]["id"]


def _decide(base: str, approver_key: str, assessment_id: int, decision: str, comment: str) -> None:
    answer = httpx.post(f"{base}/api/v1/assessments/{assessment_id}/{decision}", json={"comment": comment},
                        headers={"Authorization": f"Bearer {approver_key}"}, timeout=10)
    assert answer.status_code == 200, answer.text


def test_the_client_waits_for_the_approval(live_api):
    base, booking_key, approver_key = live_api
    client = _start_client(base, booking_key)
    assessment_id = _pending_assessment(base, booking_key, "BK-1001", client)
    _decide(base, approver_key, assessment_id, "approve", "Lashing plan LP-17 checked")

    status, lines, err = _finish(client)
    assert status == 0, err
    assert lines[0].startswith(f"assessment {assessment_id}: safe (within_margins) - After a 5 cm drop")
    assert lines[-1].startswith(f"assessment {assessment_id}: approved by api-key:superintendent at ")
    assert lines[-1].endswith("(Lashing plan LP-17 checked)")


def _booking_total(base: str, key: str, booking_ref: str) -> int:
    return httpx.get(f"{base}/api/v1/assessments", params={"booking_ref": booking_ref},
                     headers={"Authorization": f"Bearer {key}"}, timeout=10).json()["total"]


def test_a_wrong_field_is_named_then_a_rejection_ends_the_wait_and_a_retry_gets_the_same_assessment(
    live_api, tmp_path
):
    base, booking_key, approver_key = live_api
    cargo = tmp_path / "cargo.json"
    cargo.write_text(json.dumps({**HIGH_CG_GENERATOR, "cg_height_above_deck_m": 3.5}))
    status, lines, err = _finish(_start_client(base, booking_key, "--cargo", str(cargo)))
    assert status == 2 and lines == []
    assert "422 validation_error" in err
    assert "cargo.cg_height_above_deck_m: the centre of gravity must lie inside the cargo" in err
    assert _booking_total(base, booking_key, "BK-1002") == 0

    cargo.write_text(json.dumps(HIGH_CG_GENERATOR))
    retry = ("--cargo", str(cargo), "--idempotency-key", "booking-BK-1002")
    client = _start_client(base, booking_key, *retry)
    assessment_id = _pending_assessment(base, booking_key, "BK-1002", client)
    _decide(base, approver_key, assessment_id, "reject", "Tilt margin too small; use the CIMIC 72 ft trailer")

    status, lines, err = _finish(client)
    assert status == 1, err
    assert lines[0].startswith(f"assessment {assessment_id}: critical (tilt_margin_below_safety_margin)")
    assert lines[-1].endswith("(Tilt margin too small; use the CIMIC 72 ft trailer)")

    status, lines, err = _finish(_start_client(base, booking_key, *retry))
    assert status == 1, err
    assert lines[-1].startswith(f"assessment {assessment_id}: rejected by api-key:superintendent")
    assert _booking_total(base, booking_key, "BK-1002") == 1
