#!/usr/bin/env python3
"""A booking system's side of the rollover assessment API, with the standard library only.

Posts one assessment (with an Idempotency-Key, so that a retry after a lost answer never
stores a second one), prints its category, and polls until an approver has decided it:

    python3 examples/booking_client.py --base-url http://127.0.0.1:8000 --key "$KEY" \\
        --trailer-type-id 2 --cargo cargo.json

``cargo.json`` holds the cargo object of ``POST /api/v1/assessments`` (see the README);
without ``--cargo`` the README's 60 t generator is assessed. The key may also come from
the environment variable ROLLOVER_API_KEY.

Exit status: 0 approved, 1 rejected, 2 an error or no decision within ``--timeout``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import urllib.error
import urllib.request
import uuid

EXAMPLE_CARGO = {
    "description": "Diesel generator set",
    "booking_ref": "BK-1001",
    "mass_kg": 60000,
    "length_m": 6.0,
    "width_m": 2.5,
    "height_m": 3.0,
    "cg_lateral_offset_m": 0.0,
    "cg_from_rear_m": 5.0,
    "cg_height_above_deck_m": 1.5,
}
# Answers worth the same request again: the server or the way to it had a problem, or
# (409) a request with the same Idempotency-Key was being processed at the same moment.
RETRYABLE = {409, 429, 500, 502, 503, 504}


def _retry_after_s(header: str | None, attempt: int) -> float:
    """The server's Retry-After in seconds if it gave one, else 2, 4, 8 ... seconds."""
    try:
        return float(header)
    except (TypeError, ValueError):
        return float(2 ** attempt)


def _json_or_empty(raw: bytes) -> dict:
    """An error body; a proxy in between may answer with something that is not JSON."""
    try:
        body = json.loads(raw)
    except ValueError:
        return {}
    return body if isinstance(body, dict) else {}


class ApiError(Exception):
    """An error answer, in the API's one shape: {"error": {status, code, message, fields}}."""

    def __init__(self, status: int, body: dict):
        error = body.get("error", {})
        self.status = status
        self.code = error.get("code", "error")
        self.fields = error.get("fields", [])
        super().__init__(f"{status} {self.code}: {error.get('message', '')}")


class RolloverApi:
    def __init__(self, base_url: str, key: str, *, attempts: int = 4, timeout_s: float = 30.0):
        self.api = base_url.rstrip("/") + "/api/v1"
        self.key = key
        self.attempts = attempts
        self.timeout_s = timeout_s

    def _request(self, method: str, path: str, body: dict | None = None, headers: dict | None = None) -> dict:
        data = None if body is None else json.dumps(body).encode()
        request_headers = {"Authorization": f"Bearer {self.key}", "Accept": "application/json", **(headers or {})}
        if data is not None:
            request_headers["Content-Type"] = "application/json"
        attempt = 1
        while True:
            request = urllib.request.Request(self.api + path, data=data, method=method, headers=request_headers)
            try:
                with urllib.request.urlopen(request, timeout=self.timeout_s) as response:
                    return json.load(response)
            except urllib.error.HTTPError as answer:
                error = ApiError(answer.code, _json_or_empty(answer.read()))
                if answer.code not in RETRYABLE or attempt >= self.attempts:
                    raise error from None
                wait_s = _retry_after_s(answer.headers.get("Retry-After"), attempt)
            except (urllib.error.URLError, TimeoutError, ConnectionError):
                if attempt >= self.attempts:
                    raise
                wait_s = _retry_after_s(None, attempt)
            time.sleep(wait_s)
            attempt += 1

    def create_assessment(self, trailer_type_id: int, cargo: dict, idempotency_key: str) -> dict:
        # The same key on every retry: the server answers a repeat with the first assessment.
        return self._request("POST", "/assessments", {"trailer_type_id": trailer_type_id, "cargo": cargo},
                             headers={"Idempotency-Key": idempotency_key})

    def assessment(self, assessment_id: int) -> dict:
        return self._request("GET", f"/assessments/{assessment_id}")

    def wait_for_decision(self, assessment_id: int, *, interval_s: float, timeout_s: float) -> dict | None:
        """The assessment once it is approved or rejected (a decision is final); None on timeout."""
        deadline = time.monotonic() + timeout_s
        while True:
            assessment = self.assessment(assessment_id)
            if assessment["status"] != "pending":
                return assessment
            if time.monotonic() + interval_s > deadline:
                return None
            time.sleep(interval_s)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base-url", default="http://127.0.0.1:8000")
    parser.add_argument("--key", default=os.environ.get("ROLLOVER_API_KEY"),
                        help="API key with the booking role (default: $ROLLOVER_API_KEY)")
    parser.add_argument("--trailer-type-id", type=int, default=2)
    parser.add_argument("--cargo", help="JSON file with the cargo object (default: the README's generator)")
    parser.add_argument("--idempotency-key", help="default: a new random one")
    parser.add_argument("--interval", type=float, default=30.0, help="seconds between polls (default 30)")
    parser.add_argument("--timeout", type=float, default=3600.0, help="seconds to wait for a decision")
    args = parser.parse_args(argv)
    if not args.key:
        parser.error("give --key or set ROLLOVER_API_KEY")
    cargo = EXAMPLE_CARGO
    if args.cargo:
        with open(args.cargo, encoding="utf-8") as file:
            cargo = json.load(file)

    api = RolloverApi(args.base_url, args.key)
    try:
        created = api.create_assessment(args.trailer_type_id, cargo, args.idempotency_key or str(uuid.uuid4()))
        print(f"assessment {created['id']}: {created['category']} ({created['rule']}) - {created['reason']}",
              flush=True)
        decided = api.wait_for_decision(created["id"], interval_s=args.interval, timeout_s=args.timeout)
    except ApiError as error:
        print(f"error: {error}", file=sys.stderr)
        for problem in error.fields:
            print(f"  {problem['field']}: {problem['reason']}", file=sys.stderr)
        return 2
    except (urllib.error.URLError, TimeoutError, ConnectionError) as error:
        print(f"error: cannot reach {args.base_url}: {error}", file=sys.stderr)
        return 2
    if decided is None:
        print(f"error: assessment {created['id']} is still pending after {args.timeout:g} s", file=sys.stderr)
        return 2
    comment = decided["decision_comment"] or "no comment"
    print(f"assessment {decided['id']}: {decided['status']} by {decided['decided_by']} "
          f"at {decided['decided_at']} ({comment})")
    return 0 if decided["status"] == "approved" else 1


if __name__ == "__main__":
    sys.exit(main())
