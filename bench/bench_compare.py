"""Two versions of the service side by side, for a before-and-after on a shared machine.

``make bench`` compares an assessment with a health check of the same server; on a machine
whose load swings from minute to minute (2 cores shared by several people) two such runs,
minutes apart, still differ by more than a change is worth. Here both versions run at
once, each ``rollover serve`` on its own fresh SQLite file (or PostgreSQL database), and
short phases alternate between them: health checks on A, assessments on A, health checks
on B, assessments on B, round after round, so that each pair of rounds sees the same
minute of the machine. Printed per kind of assessment (plain, the stern ramp's conditions,
with its CG tolerances, with its route): each version's ratio (health checks per
assessment, by throughput) as the median of its rounds, and B's throughput against A's
in the same round (the median of the rounds, with their range).

``--before`` and ``--after`` are source trees (a checkout or ``git archive`` of a
commit) put first on the servers' PYTHONPATH:

    git archive <commit> | tar -x -C /tmp/before
    .venv/bin/python bench/bench_compare.py --before /tmp/before --after . [--rounds 8]
        [--database-url sqlite] [--workers 1]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from contextlib import ExitStack
from pathlib import Path

import httpx

from bench_service import (
    ROLLOVER,
    SITE_FIELDS,
    _assessing,
    _database,
    _free_port,
    _health,
    _run_phase,
    _wait_for,
)

KINDS = ("plain", "conditions", "tolerances", "route")
# Requests per round: a route's assessment costs some ten plain ones.
REQUESTS = {"plain": 200, "conditions": 200, "tolerances": 100, "route": 30}
NO_TOLERANCES = {"tol_cg_height_m": 0.0, "tol_cg_lateral_m": 0.0, "tol_cg_along_m": 0.0, "tol_mass_fraction": 0.0}


class Server:
    """One version's server on a fresh database, with a booking key and the bench's sites."""

    def __init__(self, label: str, source: Path, database_url: str, workers: int, log: Path) -> None:
        self.label = label
        self.source = source.resolve()
        self.environment = {**os.environ, "PYTHONPATH": str(source.resolve()), "ROLLOVER_DATABASE_URL": database_url,
                            "ROLLOVER_ENVIRONMENT": "development"}
        port = _free_port()
        self.base_url = f"http://127.0.0.1:{port}"
        self.process = subprocess.Popen([ROLLOVER, "serve", "--host", "127.0.0.1", "--port", str(port), "--log-level",
                                         "warning", "--workers", str(workers)], env=self.environment,
                                        stdout=log.open("w"), stderr=subprocess.STDOUT,
                                        # uvicorn puts its working directory first on the path.
                                        cwd=source)

    def key(self, name: str, role: str, *extra: str) -> dict:
        created = subprocess.run([ROLLOVER, "api-key", "create", name, "--role", role, *extra],
                                 env=self.environment, cwd=self.source, capture_output=True, text=True, check=True)
        return {"Authorization": f"Bearer {created.stdout.splitlines()[-1]}"}

    def prepare(self) -> None:
        _wait_for(self.base_url, self.process)
        self.headers = self.key("compare", "booking")
        subprocess.run([ROLLOVER, "user", "create", "compare-admin", "--role", "admin", "--password-stdin"],
                       input="compare-admin-password\n", env=self.environment, cwd=self.source, capture_output=True, text=True,
                       check=True)
        admin = self.key("compare-admin", "admin", "--for", "compare-admin")
        self.trailer_ids = [t["id"] for t in httpx.get(f"{self.base_url}/api/v1/trailer-types",
                                                       headers=self.headers).json()]
        sites = httpx.get(f"{self.base_url}/api/v1/sites", headers=admin).json()
        sites = sites["items"] if isinstance(sites, dict) else sites
        ramp = next(site for site in sites if site["route"])
        base = {name: ramp[name] for name in SITE_FIELDS}

        def new_site(name: str, **changes) -> int:
            response = httpx.post(f"{self.base_url}/api/v1/sites", headers=admin, json={**base, "name": name, **changes})
            response.raise_for_status()
            return response.json()["id"]

        self.sites = {"plain": None, "conditions": new_site("Compare: conditions", route=[], **NO_TOLERANCES),
                      "tolerances": new_site("Compare: tolerances", route=[]), "route": ramp["id"]}
        for kind, site_id in self.sites.items():
            _run_phase("warm-up", self.base_url, self.headers, 8, 40, _assessing(self.trailer_ids, site_id))
        _run_phase("warm-up", self.base_url, self.headers, 8, 400, _health)

    def round(self, kind: str, clients: int, health_requests: int) -> tuple[float, float]:
        """Health checks per second, then assessments per second, of one round."""
        health = _run_phase("GET /healthz", self.base_url, self.headers, clients, health_requests, _health)
        posts = _run_phase(kind, self.base_url, self.headers, clients, REQUESTS[kind],
                           _assessing(self.trailer_ids, self.sites[kind]))
        if health.errors or posts.errors:
            raise SystemExit(f"{self.label}: {health.errors + posts.errors} requests failed")
        return health.requests_per_s, posts.requests_per_s

    def stop(self) -> None:
        self.process.terminate()
        self.process.wait(timeout=30)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", type=Path, required=True, help="source tree of version A")
    parser.add_argument("--after", type=Path, required=True, help="source tree of version B")
    parser.add_argument("--database-url", default="sqlite", help="'sqlite' or a PostgreSQL server URL")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--rounds", type=int, default=8)
    parser.add_argument("--clients", type=int, default=8)
    parser.add_argument("--health-requests", type=int, default=300, help="health checks per round")
    parser.add_argument("--kinds", nargs="+", default=list(KINDS), choices=KINDS)
    args = parser.parse_args()

    load_before = os.getloadavg()
    ratios = {(label, kind): [] for label in "AB" for kind in args.kinds}
    gains = {kind: [] for kind in args.kinds}
    with tempfile.TemporaryDirectory(prefix="rollover-compare-") as directory, ExitStack() as stack:
        servers = []
        for label, source in (("A", args.before), ("B", args.after)):
            database_url = stack.enter_context(_database(args.database_url, directory))
            server = Server(label, source, database_url, args.workers, Path(directory) / f"{label}.log")
            stack.callback(server.stop)
            servers.append(server)
        for server in servers:
            server.prepare()
        for number in range(args.rounds):
            for kind in args.kinds:
                # Who goes first alternates, so that neither always meets the other's wake.
                order = servers if number % 2 == 0 else servers[::-1]
                rates = {server.label: server.round(kind, args.clients, args.health_requests) for server in order}
                for label, (health, posts) in rates.items():
                    ratios[(label, kind)].append(health / posts)
                gains[kind].append(rates["B"][1] / rates["A"][1])
            print(f"round {number + 1}: " + "  ".join(
                f"{kind} A {ratios[('A', kind)][-1]:.2f} B {ratios[('B', kind)][-1]:.2f}" for kind in args.kinds),
                flush=True)

    print(f"\n{args.database_url.split(':')[0]}, {args.workers} worker(s), {args.clients} clients, {args.rounds} rounds; "
          f"load average {load_before[0]:.2f} before, {os.getloadavg()[0]:.2f} after")
    print(f"{'assessment':<11} | {'A: ratio':>9} {'range':>11} | {'B: ratio':>9} {'range':>11} | "
          f"{'B/A throughput':>14} {'range':>11}")
    for kind in args.kinds:
        a, b, gain = ratios[("A", kind)], ratios[("B", kind)], gains[kind]
        print(f"{kind:<11} | {statistics.median(a):>9.2f} {min(a):>5.2f}-{max(a):<5.2f} | "
              f"{statistics.median(b):>9.2f} {min(b):>5.2f}-{max(b):<5.2f} | "
              f"{statistics.median(gain):>14.2f} {min(gain):>5.2f}-{max(gain):<5.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
