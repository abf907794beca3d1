"""Where the time of a plain POST /api/v1/assessments goes, in the real server.

Starts ``rollover serve`` (one worker) on a fresh SQLite file, warms it up, then samples
the server process with py-spy (``pip install py-spy``; it needs ptrace rights), only the
thread that holds the interpreter lock (``--gil``: the others wait), while 8
clients post plain assessments, and prints each part's share of the server's sampled
time: the physics, storing the verdict, the database, the answer's serialising, gzip, the
HTTP machinery. The collapsed stacks are kept with ``--stacks FILE`` for a flame graph.

    .venv/bin/python bench/profile_service.py [--requests 3000] [--clients 8] [--stacks FILE]
        [--accept-encoding gzip] [--summarise FILE]
"""

from __future__ import annotations

import argparse
import collections
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx

from bench_service import ROLLOVER, _assessing, _free_port, _health, _run_phase, _wait_for

# What a sampled stack is counted as: the first of these (in this order) whose marker is
# on it. A marker is a "function (file" fragment of py-spy's collapsed frames.
PARTS = (
    ("physics: the core's assess()", ("assess (rollover_core/assessment/run.py",)),
    ("verdict to JSON values (dump_verdict)", ("dump_verdict (rollover_core/assessment/types.py",)),
    ("the answer: schema and JSON", ("assessment_out (app/schemas.py", "serialize_response (fastapi",
                                     "render (starlette/responses.py", "render (fastapi/responses.py",
                                     "jsonable_encoder (fastapi")),
    ("database: commit", ("commit (sqlalchemy/orm/session.py",)),
    ("database: statements", ("execute (sqlalchemy/engine/base.py", "_execute_context (sqlalchemy",
                              "one_or_none (sqlalchemy")),
    ("request body validation", ("request_body_to_args (fastapi", "_validate_request_body (fastapi",
                                 "validate_cargo (app/services/cargo.py")),
    ("authentication", ("app/api/deps.py", "app/services/auth.py")),
    # The leaf's own: every request's frames run inside the gzip middleware's.
    ("gzip", ("_compress_body (starlette/middleware/gzip.py",)),
    ("logs and metrics", ("app/logs.py", "app/metrics.py", "logging/__init__.py", "prometheus_client")),
    ("other service code", ("app/services/",)),
    ("HTTP server and framework", ("uvicorn/", "starlette/", "fastapi/", "anyio/", "asyncio/", "h11", "httptools")),
)
IDLE = ("select (selectors.py", "wait (threading.py", "_worker (concurrent", "epoll", "run_forever (asyncio")


def _part_of(stack: str) -> str | None:
    """The part a stack counts for; None for an idle thread's (waiting on the event loop or
    a lock)."""
    leaf = stack.rsplit(";", 1)[-1]
    if any(marker in leaf for marker in IDLE):
        return None
    for name, markers in PARTS:
        if any(marker in stack for marker in markers):
            return name
    return "other"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=3000)
    parser.add_argument("--clients", type=int, default=8)
    parser.add_argument("--accept-encoding", default="gzip", help="what the clients accept (gzip, identity)")
    parser.add_argument("--stacks", type=Path, help="keep py-spy's collapsed stacks in this file")
    parser.add_argument("--top", type=int, default=25, help="functions listed by their own time")
    parser.add_argument("--summarise", type=Path, help="only summarise the collapsed stacks of an earlier run")
    args = parser.parse_args()
    if args.summarise:
        _summarise(args.summarise.read_text(), args.top)
        return 0
    py_spy = shutil.which("py-spy") or str(Path(sys.executable).parent / "py-spy")

    with tempfile.TemporaryDirectory(prefix="rollover-profile-") as directory:
        environment = {**os.environ, "ROLLOVER_DATABASE_URL": f"sqlite:///{directory}/profile.db",
                       "ROLLOVER_ENVIRONMENT": "development"}
        port = _free_port()
        base_url = f"http://127.0.0.1:{port}"
        server = subprocess.Popen([ROLLOVER, "serve", "--host", "127.0.0.1", "--port", str(port),
                                   "--log-level", "warning", "--workers", "1"], env=environment)
        stacks = Path(directory) / "stacks.txt"
        try:
            _wait_for(base_url, server)
            created = subprocess.run([ROLLOVER, "api-key", "create", "profile", "--role", "booking"],
                                     env=environment, capture_output=True, text=True, check=True)
            headers = {"Authorization": f"Bearer {created.stdout.splitlines()[-1]}",
                       "Accept-Encoding": args.accept_encoding}
            trailer_ids = [t["id"] for t in httpx.get(f"{base_url}/api/v1/trailer-types", headers=headers).json()]
            assessment = _assessing(trailer_ids)
            _run_phase("warm-up", base_url, headers, args.clients, 200, _health)
            _run_phase("warm-up", base_url, headers, args.clients, 300, assessment)
            sampler = subprocess.Popen([py_spy, "record", "--pid", str(server.pid), "--subprocesses", "--rate", "500", "--gil",
                                        "--format", "raw", "--output", str(stacks), "--nonblocking"],
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(1.0)  # py-spy attaches
            phase = _run_phase("POST /api/v1/assessments", base_url, headers, args.clients, args.requests, assessment)
            sampler.send_signal(2)  # SIGINT: py-spy writes its file and ends
            sampler.wait(timeout=60)
        finally:
            server.terminate()
            server.wait(timeout=30)
        print(phase.line())
        text = stacks.read_text()
        if args.stacks:
            args.stacks.write_text(text)
    _summarise(text, args.top)
    return 0


def _summarise(text: str, top: int) -> None:
    shares: collections.Counter[str] = collections.Counter()
    own: collections.Counter[str] = collections.Counter()
    for line in text.splitlines():
        stack, _, count = line.rpartition(" ")
        part = _part_of(stack)
        if part is None:
            continue
        shares[part] += int(count)
        own[stack.rsplit(";", 1)[-1].strip()] += int(count)
    busy = sum(shares.values())
    print(f"\nbusy samples of the server: {busy} (idle threads left out); per part:")
    for name, count in shares.most_common():
        print(f"  {100 * count / busy:5.1f} %  {name}")
    print(f"\nfunctions by their own time (top {top}):")
    for frame, count in own.most_common(top):
        print(f"  {100 * count / busy:5.1f} %  {frame}")


if __name__ == "__main__":
    sys.exit(main())
