"""Throughput and latency of the real server: POST /api/v1/assessments against GET /healthz.

For every database and worker count asked for, starts ``rollover serve --workers N`` on a
free loopback port with a fresh database (a temporary SQLite file, or a temporary database
on the PostgreSQL server given), creates an API key with the CLI, then runs, with 8
concurrent clients, a health-check phase, the assessment phase (2000 POSTs, each with
slightly different cargo) and a second health-check phase. It prints requests/s, p50 and
p99 latency, error counts, and how many health checks one assessment costs (by
throughput, by median latency, and by the server's CPU time per request; the target is at
most 3, by throughput), then one summary table of all runs.

Then the detail-view phase: a planner logged in to the pages opens stored assessments' detail
pages (each opened once before, as a person returns to one), against a health-check phase
of its own (target at most 3 health checks: a view renders the stored verdict, it runs no
physics).

Then, on the same server, three site phases: assessments on a site with the seeded stern
ramp's conditions only (heel, slope, turn, wind: the envelope under conditions; target at
most 3.5 health checks), the same with its CG tolerances (the quasi-Monte Carlo; target at
most 6 with one worker, 4 with two),
and on the seeded stern ramp itself, whose route is towed at 20 speeds (target: 95 % within
300 ms). They run in rounds (``--rounds``, 3 by default), the three sites in turn, each
round of a site against a health-check phase of its own with its share of the requests: a
site's ratio is the median of its rounds', its p95 that of all its answers.

Last, the cold start: one worker on SQLite with an empty numba cache (a fresh install whose
cache was never filled), then restarted on the same, now filled, cache. For each it prints
how long /readyz took to answer 200, the first towing request's time (the seeded stern
ramp, whose route is towed) sent as soon as it is ready, and that time against the median
of the next ``--cold-start-requests`` towing requests of the same server (1 is "as fast as
the hundredth").

    .venv/bin/python bench/bench_service.py [--workers 1 2] [--database-url sqlite]
        [--database-url postgresql+psycopg://postgres@127.0.0.1:5432/test] [--requests 2000] [--clients 8]
        [--rounds 3] [--encoding-rounds 3] [--views 200] [--cold-start-requests 20] [--cold-start-only]
        [--no-cold-start]

Then the cost of gzip and of ETags (``--encoding-rounds``): plain assessments and API reads
of stored assessments sent with ``Accept-Encoding: gzip`` and with ``identity``, and the reads
revalidated with their ETag (304), in alternating rounds, each against its own health checks.

``--rounds 0`` leaves out the site phases, ``--encoding-rounds 0`` the gzip and ETag phases,
``--no-cold-start`` the cold start, for a short run. The load average of the machine is
printed before and after.
"""

from __future__ import annotations

import argparse
import os
import random
import re
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import httpx

ROLLOVER = str(Path(sys.executable).parent / "rollover")
TARGET_RATIO = 3.0


@dataclass
class PhaseResult:
    name: str
    latencies_s: list[float] = field(default_factory=list)
    errors: int = 0
    wall_s: float = 0.0

    @property
    def requests(self) -> int:
        return len(self.latencies_s) + self.errors

    @property
    def requests_per_s(self) -> float:
        return self.requests / self.wall_s

    def percentile_ms(self, p: float) -> float:
        ordered = sorted(self.latencies_s)
        index = min(len(ordered) - 1, max(0, round(p / 100 * len(ordered)) - 1))
        return ordered[index] * 1000

    def line(self) -> str:
        return (
            f"{self.name:<28} {self.requests:>6} req  {self.requests_per_s:>8.1f} req/s  "
            f"p50 {self.percentile_ms(50):>7.2f} ms  p99 {self.percentile_ms(99):>7.2f} ms  "
            f"errors {self.errors}"
        )


# The targets for an assessment on a site: conditions, tolerances (with one worker;
# with two, TARGET_TOLERANCES_RATIO_TWO_WORKERS), and towing over a route.
TARGET_CONDITIONS_RATIO = 3.5
TARGET_TOLERANCES_RATIO = 6.0
TARGET_TOLERANCES_RATIO_TWO_WORKERS = 4.0
TARGET_ROUTE_P95_MS = 300.0
SITE_FIELDS = ("name", "design_bump_height_m", "safety_margin_deg", "heel_deg", "slope_deg", "turn_radius_m",
               "towing_speed_kmh", "wind_speed_ms", "tol_cg_height_m", "tol_cg_lateral_m", "tol_cg_along_m",
               "tol_mass_fraction", "route", "note", "data_source")


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _wait_for(base_url: str, server: subprocess.Popen, timeout_s: float = 300.0, path: str = "/readyz") -> None:
    """Until the server is ready: warmed up, so that no phase measures the compiler."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if server.poll() is not None:
            raise SystemExit(f"the server exited with {server.returncode}")
        try:
            if httpx.get(f"{base_url}{path}", timeout=2).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.05)
    raise SystemExit(f"the server did not answer {path} within {timeout_s:g} s")


def _assessment_body(rng: random.Random, trailer_type_id: int) -> dict:
    return {
        "trailer_type_id": trailer_type_id,
        "cargo": {
            "description": "benchmark generator",
            "booking_ref": f"BENCH-{rng.randrange(1000):03d}",
            "mass_kg": rng.uniform(20000.0, 60000.0),
            "length_m": 6.0,
            "width_m": 2.4,
            "height_m": 3.0,
            "cg_lateral_offset_m": rng.uniform(-0.05, 0.05),
            "cg_from_rear_m": rng.uniform(4.5, 5.5),
            "cg_height_above_deck_m": rng.uniform(1.0, 1.6),
        },
    }


def _health(client: httpx.Client, rng: random.Random) -> httpx.Response:
    return client.get("/healthz")


def _assessing(trailer_ids: list[int], site_id: int | None = None):
    """A request function posting one assessment of random cargo on a random trailer type,
    on the given site (the default site if None)."""
    def assessment(client: httpx.Client, rng: random.Random) -> httpx.Response:
        body = _assessment_body(rng, rng.choice(trailer_ids))
        if site_id is not None:
            body["site_id"] = site_id
        return client.post("/api/v1/assessments", json=body)
    return assessment


def _run_phase(name: str, base_url: str, headers: dict, clients: int, total: int, make_request) -> PhaseResult:
    result = PhaseResult(name)
    lock = threading.Lock()
    counter = iter(range(total))

    def worker(seed: int) -> None:
        rng = random.Random(seed)
        latencies, errors = [], 0
        with httpx.Client(base_url=base_url, headers=headers, timeout=30) as client:
            while True:
                with lock:
                    if next(counter, None) is None:
                        break
                started = time.perf_counter()
                try:
                    response = make_request(client, rng)
                    ok = response.status_code in (200, 201)
                except httpx.HTTPError:
                    ok = False
                elapsed = time.perf_counter() - started
                if ok:
                    latencies.append(elapsed)
                else:
                    errors += 1
        with lock:
            result.latencies_s.extend(latencies)
            result.errors += errors

    threads = [threading.Thread(target=worker, args=(seed,)) for seed in range(clients)]
    started = time.perf_counter()
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    result.wall_s = time.perf_counter() - started
    return result


def _cpu_seconds(pid: int) -> float:
    """CPU time (user + system, all threads) a process and its descendants have used so far
    [s]; Linux /proc. The workers of ``rollover serve --workers N`` are its children."""
    parents: dict[int, int] = {}
    times: dict[int, float] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue  # the process ended meanwhile
        process = int(stat.parent.name)
        parents[process] = int(fields[1])
        times[process] = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    tree, frontier = {pid}, [pid]
    while frontier:
        parent = frontier.pop()
        children = [process for process, ppid in parents.items() if ppid == parent and process not in tree]
        tree.update(children)
        frontier.extend(children)
    return sum(times.get(process, 0.0) for process in tree)


def _physics_cost_ms(calls: int = 300) -> float:
    """The physics alone, as the service calls it (trailer type 2 of the seed, a generator)."""
    from rollover_core.assessment import assess, dump_verdict
    from rollover_core.unit import Cargo, TrailerType

    trailer = TrailerType(
        name="Houcon RR-GC-40ft/120t", pivot_track_m=1.1, pivot_height_m=0.35, pivot_from_rear_m=1.5,
        coupling_ahead_of_pivots_m=11.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
        platform_length_m=12.2, platform_width_m=2.6, tare_mass_kg=9000.0, running_gear_set_mass_kg=1000.0,
        swl_kg=120000.0, axle_oscillation_limit_deg=11.0, side_overhang_limit_m=1.0, rear_overhang_limit_m=1.0,
        front_overhang_limit_m=0.5, running_gear_set_capacity_kg=45000.0, coupling_capacity_kg=60000.0,
    )
    cargo = Cargo(mass_kg=50000.0, length_m=6.0, width_m=2.4, height_m=3.0, cg_lateral_offset_m=0.0,
                  cg_from_rear_m=5.0, cg_height_above_deck_m=1.4)
    for _ in range(20):
        dump_verdict(assess(trailer, cargo))
    started = time.perf_counter()
    for _ in range(calls):
        dump_verdict(assess(trailer, cargo))
    return (time.perf_counter() - started) / calls * 1000


@dataclass
class SiteRound:
    """One round of a site phase: assessments on the site against a health-check phase run
    just before them."""

    health: PhaseResult
    assessments: PhaseResult
    assessment_cpu_ms: float
    health_cpu_ms: float

    @property
    def ratio(self) -> float:
        return self.health.requests_per_s / self.assessments.requests_per_s


@dataclass
class SitePhase:
    """Assessments on one site in several rounds, each against its own health checks.

    The machine's speed drifts over minutes (it shares its cores), so one long pair of
    phases can land on a fast and a slow minute; the rounds of the three sites alternate,
    and the phase's ratio is the median of its rounds'."""

    name: str
    rounds: list[SiteRound] = field(default_factory=list)

    @property
    def ratios(self) -> list[float]:
        return [one.ratio for one in self.rounds]

    @property
    def ratio(self) -> float:
        return statistics.median(self.ratios)

    @property
    def assessments(self) -> PhaseResult:
        """Every round's assessments together (for latency percentiles over all of them)."""
        return PhaseResult(self.rounds[0].assessments.name,
                           [latency for one in self.rounds for latency in one.assessments.latencies_s],
                           sum(one.assessments.errors for one in self.rounds),
                           sum(one.assessments.wall_s for one in self.rounds))

    @property
    def errors(self) -> int:
        return sum(one.assessments.errors + one.health.errors for one in self.rounds)

    def cpu_ms(self) -> tuple[float, float]:
        """Server CPU per assessment and per health check over all rounds [ms]."""
        def per_request(rounds: list[tuple[float, int]]) -> float:
            return sum(ms * requests for ms, requests in rounds) / sum(requests for _, requests in rounds)
        return (per_request([(one.assessment_cpu_ms, one.assessments.requests) for one in self.rounds]),
                per_request([(one.health_cpu_ms, one.health.requests) for one in self.rounds]))


@dataclass
class Run:
    database: str
    workers: int
    health: PhaseResult
    assessments: PhaseResult
    assessment_cpu_ms: float
    health_cpu_ms: float
    sites: list[SitePhase] = field(default_factory=list)
    views: SiteRound | None = None
    encodings: list[SitePhase] = field(default_factory=list)

    @property
    def ratio(self) -> float:
        return self.health.requests_per_s / self.assessments.requests_per_s


TARGET_VIEW_RATIO = 3.0
VIEWER = ("bench-viewer", "bench-viewer-password-0123456789")


def _page_login(base_url: str, environment: dict) -> dict:
    """A planner's page session: the headers (cookies) a logged-in browser sends."""
    subprocess.run([ROLLOVER, "user", "create", VIEWER[0], "--role", "planner", "--password", VIEWER[1]],
                   env=environment, capture_output=True, text=True, check=True)
    with httpx.Client(base_url=base_url, timeout=30) as browser:
        # The token is bound to the session: it is in the login form, not in a cookie.
        form = browser.get("/login").text
        token = re.search(r'name="csrftoken" value="([^"]+)"', form).group(1)
        response = browser.post("/login", data={"username": VIEWER[0], "password": VIEWER[1], "csrftoken": token})
        if response.status_code != 303:
            raise SystemExit(f"the bench user could not log in: {response.status_code}")
        return {"Cookie": "; ".join(f"{name}={value}" for name, value in browser.cookies.items())}


def _view_phase(base_url: str, environment: dict, headers: dict, pid: int, args: argparse.Namespace) -> SiteRound:
    """Detail pages of stored assessments, each opened once first, against health checks."""
    listed = httpx.get(f"{base_url}/api/v1/assessments?limit=50", headers=headers, timeout=30).json()["items"]
    ids = [item["id"] for item in listed]
    browser = _page_login(base_url, environment)

    def opening(client: httpx.Client, rng: random.Random) -> httpx.Response:
        return client.get(f"/assessments/{rng.choice(ids)}")

    with httpx.Client(base_url=base_url, headers=browser, timeout=120) as client:
        for assessment_id in ids:
            if client.get(f"/assessments/{assessment_id}").status_code != 200:
                raise SystemExit(f"the detail page of assessment {assessment_id} did not open")
    requests = args.views
    health_requests = max(1, args.health_requests // 2)
    cpu = [_cpu_seconds(pid)]
    health = _run_phase("GET /healthz", base_url, headers, args.clients, health_requests, _health)
    cpu.append(_cpu_seconds(pid))
    views = _run_phase(f"GET /assessments/{{id}} ({len(ids)} stored)", base_url, browser, args.clients, requests, opening)
    cpu.append(_cpu_seconds(pid))
    return SiteRound(health, views, 1000 * (cpu[2] - cpu[1]) / requests, 1000 * (cpu[1] - cpu[0]) / health_requests)


@contextmanager
def _database(spec: str, directory: str):
    """A fresh database for one run: a SQLite file, or a new database on a PostgreSQL server."""
    if spec == "sqlite":
        yield f"sqlite:///{Path(directory) / f'bench-{uuid.uuid4().hex[:8]}.db'}"
        return
    from sqlalchemy import create_engine, text
    from sqlalchemy.engine import make_url

    name = f"rollover_bench_{uuid.uuid4().hex[:10]}"
    admin = create_engine(spec, isolation_level="AUTOCOMMIT")
    try:
        with admin.connect() as connection:
            connection.execute(text(f'CREATE DATABASE "{name}"'))
        try:
            yield make_url(spec).set(database=name).render_as_string(hide_password=False)
        finally:
            with admin.connect() as connection:
                connection.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
    finally:
        admin.dispose()


def _run(database_url: str, label: str, workers: int, args: argparse.Namespace) -> Run:
    environment = {
        **os.environ,
        "ROLLOVER_DATABASE_URL": database_url,
        "ROLLOVER_ENVIRONMENT": "development",
    }
    port = _free_port()
    base_url = f"http://127.0.0.1:{port}"
    server = subprocess.Popen(
        [ROLLOVER, "serve", "--host", "127.0.0.1", "--port", str(port), "--log-level", "warning",
         "--workers", str(workers)],
        env=environment,
    )
    try:
        _wait_for(base_url, server)
        created = subprocess.run(
            [ROLLOVER, "api-key", "create", "bench", "--role", "booking"],
            env=environment, capture_output=True, text=True, check=True,
        )
        headers = {"Authorization": f"Bearer {created.stdout.splitlines()[-1]}"}
        trailer_ids = [t["id"] for t in httpx.get(f"{base_url}/api/v1/trailer-types", headers=headers).json()]
        assessment = _assessing(trailer_ids)

        # Warm-up: imports, connection pools, first physics calls, in every worker.
        _run_phase("warm-up", base_url, headers, args.clients, 200 * workers, _health)
        _run_phase("warm-up", base_url, headers, args.clients, 100 * workers, assessment)

        cpu = [_cpu_seconds(server.pid)]
        health_before = _run_phase("GET /healthz (before)", base_url, headers, args.clients, args.health_requests, _health)
        cpu.append(_cpu_seconds(server.pid))
        assessments = _run_phase("POST /api/v1/assessments", base_url, headers, args.clients, args.requests, assessment)
        cpu.append(_cpu_seconds(server.pid))
        health_after = _run_phase("GET /healthz (after)", base_url, headers, args.clients, args.health_requests, _health)
        cpu.append(_cpu_seconds(server.pid))
        views = _view_phase(base_url, environment, headers, server.pid, args)
        site_phases = _site_phases(base_url, environment, headers, trailer_ids, server.pid, args) if args.rounds else []
        encodings = _encoding_phases(base_url, headers, trailer_ids, server.pid, args) if args.encoding_rounds else []
    finally:
        server.terminate()
        server.wait(timeout=30)

    baseline = PhaseResult(
        "GET /healthz (both)",
        health_before.latencies_s + health_after.latencies_s,
        health_before.errors + health_after.errors,
        health_before.wall_s + health_after.wall_s,
    )
    print(f"\n{args.clients} concurrent clients, rollover serve --workers {workers} on {label}")
    for phase in (health_before, assessments, health_after, baseline):
        print(phase.line())
    # The clients share the machine with the server, so throughput also depends on them;
    # the server's own CPU time per request is the cost without them.
    health_cpu_ms = 1000 * (cpu[1] - cpu[0] + cpu[3] - cpu[2]) / (2 * args.health_requests)
    assessment_cpu_ms = 1000 * (cpu[2] - cpu[1]) / args.requests
    run = Run(label, workers, baseline, assessments, assessment_cpu_ms, health_cpu_ms, site_phases, views, encodings)
    latency_ratio = assessments.percentile_ms(50) / baseline.percentile_ms(50)
    mean_ratio = statistics.fmean(assessments.latencies_s) / statistics.fmean(baseline.latencies_s)
    print(f"cost of an assessment in health checks: {run.ratio:.2f} by throughput, "
          f"{latency_ratio:.2f} by p50 latency, {mean_ratio:.2f} by mean latency (target <= {TARGET_RATIO:g})")
    print(f"server CPU per request: assessment {assessment_cpu_ms:.2f} ms, health check {health_cpu_ms:.2f} ms, "
          f"ratio {assessment_cpu_ms / health_cpu_ms:.2f}")
    print(f"\ndetail view of a stored assessment, opened again (target <= {TARGET_VIEW_RATIO:g} health checks)")
    print(views.health.line())
    print(views.assessments.line())
    print(f"cost of a detail view in health checks: {views.ratio:.2f} by throughput; server CPU "
          f"{views.assessment_cpu_ms:.2f} ms against {views.health_cpu_ms:.2f} ms "
          f"(ratio {views.assessment_cpu_ms / views.health_cpu_ms:.2f})")
    for phase in site_phases + encodings:
        print(f"\n{phase.name}")
        for number, one in enumerate(phase.rounds, start=1):
            print(f"round {number}: {one.health.line()}")
            print(f"round {number}: {one.assessments.line()}  ratio {one.ratio:.2f}")
        assessment_cpu, health_cpu = phase.cpu_ms()
        print(f"cost in health checks: {phase.ratio:.2f} by throughput (median of rounds "
              f"{', '.join(f'{ratio:.2f}' for ratio in phase.ratios)}), server CPU {assessment_cpu:.2f} ms "
              f"against {health_cpu:.2f} ms (ratio {assessment_cpu / health_cpu:.2f}); "
              f"p95 {phase.assessments.percentile_ms(95):.1f} ms over all rounds")
    return run


def _site_phases(base_url: str, environment: dict, headers: dict, trailer_ids: list[int], pid: int,
                 args: argparse.Namespace) -> list[SitePhase]:
    """The three site phases: conditions, conditions with tolerances, and the seeded route."""
    # An admin's key acts for a person.
    subprocess.run([ROLLOVER, "user", "create", "bench-admin", "--role", "admin", "--password-stdin"],
                   input="bench-admin-password\n", env=environment, capture_output=True, text=True, check=True)
    created = subprocess.run([ROLLOVER, "api-key", "create", "bench-admin", "--role", "admin", "--for", "bench-admin"],
                             env=environment, capture_output=True, text=True, check=True)
    admin = {"Authorization": f"Bearer {created.stdout.splitlines()[-1]}"}
    sites = httpx.get(f"{base_url}/api/v1/sites", headers=admin).json()
    sites = sites["items"] if isinstance(sites, dict) else sites
    ramp = next(site for site in sites if site["route"])
    base = {name: ramp[name] for name in SITE_FIELDS}

    def new_site(name: str, **changes) -> int:
        response = httpx.post(f"{base_url}/api/v1/sites", headers=admin, json={**base, "name": name, **changes})
        response.raise_for_status()
        return response.json()["id"]

    no_tolerances = {"tol_cg_height_m": 0.0, "tol_cg_lateral_m": 0.0, "tol_cg_along_m": 0.0, "tol_mass_fraction": 0.0}
    plans = [
        (f"site with conditions (target <= {TARGET_CONDITIONS_RATIO:g} health checks)",
         new_site("Bench: conditions", route=[], **no_tolerances), args.requests),
        (f"site with conditions and CG tolerances (target <= {TARGET_TOLERANCES_RATIO:g} health checks; "
         f"{TARGET_TOLERANCES_RATIO_TWO_WORKERS:g} with 2 workers)",
         new_site("Bench: tolerances", route=[]), max(1, args.requests // 4)),
        (f"seeded site with its route (target p95 <= {TARGET_ROUTE_P95_MS:g} ms)", ramp["id"],
         max(1, args.requests // 10)),
    ]

    phases = [SitePhase(name) for name, _, _ in plans]
    for _, site_id, _ in plans:
        _run_phase("warm-up", base_url, headers, args.clients, 2 * args.clients, _assessing(trailer_ids, site_id))
    health_requests = max(1, args.health_requests // args.rounds)
    for _ in range(args.rounds):
        for phase, (_, site_id, requests) in zip(phases, plans):
            requests = max(1, requests // args.rounds)
            cpu = [_cpu_seconds(pid)]
            health_phase = _run_phase("GET /healthz", base_url, headers, args.clients, health_requests, _health)
            cpu.append(_cpu_seconds(pid))
            assessments = _run_phase(f"POST /api/v1/assessments ({requests})", base_url, headers, args.clients,
                                     requests, _assessing(trailer_ids, site_id))
            cpu.append(_cpu_seconds(pid))
            phase.rounds.append(SiteRound(health_phase, assessments, 1000 * (cpu[2] - cpu[1]) / requests,
                                          1000 * (cpu[1] - cpu[0]) / health_requests))
    return phases


GZIP, IDENTITY = {"Accept-Encoding": "gzip"}, {"Accept-Encoding": "identity"}


def _encoding_phases(base_url: str, headers: dict, trailer_ids: list[int], pid: int,
                     args: argparse.Namespace) -> list[SitePhase]:
    """What gzip and ETags cost: plain assessments and API reads of stored ones, each sent
    with ``Accept-Encoding: gzip`` and with ``identity`` (uncompressed), and the reads once
    more with the ETag of the answer in ``If-None-Match`` (a 304), in alternating rounds,
    each against a health-check phase of its own."""
    listed = httpx.get(f"{base_url}/api/v1/assessments?limit=50", headers=headers, timeout=30).json()["items"]
    ids = [item["id"] for item in listed]
    etags = {assessment_id: httpx.get(f"{base_url}/api/v1/assessments/{assessment_id}", headers=headers,
                                      timeout=30).headers["etag"] for assessment_id in ids}

    def reading(client: httpx.Client, rng: random.Random) -> httpx.Response:
        return client.get(f"/api/v1/assessments/{rng.choice(ids)}")

    def revalidating(client: httpx.Client, rng: random.Random) -> httpx.Response:
        assessment_id = rng.choice(ids)
        response = client.get(f"/api/v1/assessments/{assessment_id}", headers={"If-None-Match": etags[assessment_id]})
        # A 304 is the answer asked for; anything else counts as an error.
        return httpx.Response(200) if response.status_code == 304 else httpx.Response(599)

    posting = _assessing(trailer_ids)
    plans = [
        ("POST /api/v1/assessments, Accept-Encoding: gzip", GZIP, posting),
        ("POST /api/v1/assessments, Accept-Encoding: identity", IDENTITY, posting),
        ("GET /api/v1/assessments/{id}, Accept-Encoding: gzip", GZIP, reading),
        ("GET /api/v1/assessments/{id}, Accept-Encoding: identity", IDENTITY, reading),
        ("GET /api/v1/assessments/{id}, If-None-Match (304)", GZIP, revalidating),
    ]
    phases = [SitePhase(name) for name, _, _ in plans]
    rounds = args.encoding_rounds
    requests = max(1, args.requests // (2 * rounds))
    health_requests = max(1, args.health_requests // (2 * rounds))
    for _ in range(rounds):
        for phase, (_, encoding, make_request) in zip(phases, plans):
            cpu = [_cpu_seconds(pid)]
            health_phase = _run_phase("GET /healthz", base_url, {**headers, **encoding}, args.clients,
                                      health_requests, _health)
            cpu.append(_cpu_seconds(pid))
            answers = _run_phase(phase.name, base_url, {**headers, **encoding}, args.clients, requests, make_request)
            cpu.append(_cpu_seconds(pid))
            phase.rounds.append(SiteRound(health_phase, answers, 1000 * (cpu[2] - cpu[1]) / requests,
                                          1000 * (cpu[1] - cpu[0]) / health_requests))
    return phases


@dataclass
class ColdStart:
    name: str
    ready_s: float
    first_ms: float
    steady_ms: float


def _cold_starts(directory: str, args: argparse.Namespace) -> list[ColdStart]:
    """One worker on SQLite with an empty numba cache, then restarted on the filled one."""
    environment = {
        **os.environ,
        "ROLLOVER_DATABASE_URL": f"sqlite:///{Path(directory) / 'cold-start.db'}",
        "ROLLOVER_ENVIRONMENT": "development",
        "NUMBA_CACHE_DIR": str(Path(directory) / "numba-cache"),
    }
    results, headers, ramp_id, trailer_id = [], None, None, None
    for name in ("fresh install (empty cache)", "restart (cache filled)"):
        port = _free_port()
        base_url = f"http://127.0.0.1:{port}"
        started = time.perf_counter()
        server = subprocess.Popen(
            [ROLLOVER, "serve", "--host", "127.0.0.1", "--port", str(port), "--log-level", "warning", "--workers", "1"],
            env=environment,
        )
        try:
            _wait_for(base_url, server)
            ready_s = time.perf_counter() - started
            if headers is None:
                keys = {}
                for role in ("booking", "admin"):
                    created = subprocess.run([ROLLOVER, "api-key", "create", f"cold-{role}", "--role", role],
                                             env=environment, capture_output=True, text=True, check=True)
                    keys[role] = {"Authorization": f"Bearer {created.stdout.splitlines()[-1]}"}
                headers = keys["booking"]
                sites = httpx.get(f"{base_url}/api/v1/sites", headers=keys["admin"]).json()
                sites = sites["items"] if isinstance(sites, dict) else sites
                ramp_id = next(site["id"] for site in sites if site["route"])
                trailer_id = httpx.get(f"{base_url}/api/v1/trailer-types", headers=headers).json()[0]["id"]
            rng = random.Random(7)
            times_ms = []
            with httpx.Client(base_url=base_url, headers=headers, timeout=300) as client:
                for _ in range(1 + args.cold_start_requests):
                    body = {**_assessment_body(rng, trailer_id), "site_id": ramp_id}
                    start = time.perf_counter()
                    response = client.post("/api/v1/assessments", json=body)
                    times_ms.append(1000 * (time.perf_counter() - start))
                    if response.status_code != 201:
                        raise SystemExit(f"a towing request failed: {response.status_code} {response.text[:200]}")
            results.append(ColdStart(name, ready_s, times_ms[0], statistics.median(times_ms[1:] or times_ms)))
        finally:
            server.terminate()
            server.wait(timeout=30)
    return results


def _print_cold_starts(results: list[ColdStart]) -> None:
    print(f"\nCold start: one worker on SQLite, the seeded stern ramp's route towed at 20 speeds")
    print(f"{'start':<30} | {'ready after s':>13} | {'first towing ms':>15} | {'next ones, median ms':>20} | "
          f"{'first / next':>12}")
    for result in results:
        print(f"{result.name:<30} | {result.ready_s:>13.1f} | {result.first_ms:>15.0f} | {result.steady_ms:>20.0f} | "
              f"{result.first_ms / result.steady_ms:>12.2f}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=2000, help="POST /api/v1/assessments requests")
    parser.add_argument("--health-requests", type=int, default=2000, help="GET /healthz requests per phase (the site phases' rounds share them)")
    parser.add_argument("--clients", type=int, default=8)
    parser.add_argument("--views", type=int, default=400, help="GET /assessments/{id} requests of the detail-view phase")
    parser.add_argument("--rounds", type=int, default=3,
                        help="rounds of the site phases, each with its share of the requests (the ratio is their "
                        "median); 0 leaves them out")
    parser.add_argument("--workers", type=int, nargs="+", default=[1], help="worker counts to run, e.g. 1 2")
    parser.add_argument(
        "--database-url", action="append", dest="databases",
        help="'sqlite' (a temporary file) or a PostgreSQL server URL, on which a temporary database is "
        "made; repeat for several (default: sqlite)",
    )
    parser.add_argument("--cold-start-requests", type=int, default=20,
                        help="towing requests after the first one of each cold start, the baseline of its ratio")
    parser.add_argument("--cold-start-only", action="store_true", help="run only the cold-start phase")
    parser.add_argument("--no-cold-start", action="store_true", help="leave out the cold-start phase")
    parser.add_argument("--encoding-rounds", type=int, default=3,
                        help="rounds of the gzip / identity / If-None-Match phases; 0 leaves them out")
    args = parser.parse_args()
    if args.cold_start_only:
        with tempfile.TemporaryDirectory(prefix="rollover-bench-") as directory:
            _print_cold_starts(_cold_starts(directory, args))
        return 0
    if args.rounds < 0:
        parser.error("--rounds must be 0 or more")
    databases = args.databases or ["sqlite"]

    runs: list[Run] = []
    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory(prefix="rollover-bench-") as directory:
        for spec in databases:
            label = "SQLite" if spec == "sqlite" else "PostgreSQL"
            for workers in args.workers:
                with _database(spec, directory) as database_url:
                    runs.append(_run(database_url, label, workers, args))

    print(f"\nSummary: {args.clients} clients on this machine's {os.cpu_count()} cores, shared with the server; "
          f"load average {load_before[0]:.2f} before, {os.getloadavg()[0]:.2f} after")
    print(f"{'database':<11} {'workers':>7} | {'POST /api/v1/assessments':^33} | {'GET /healthz':^33} | "
          f"{'ratio':>5} {'errors':>6}")
    print(f"{'':<11} {'':>7} | {'req/s':>9} {'p50 ms':>11} {'p99 ms':>11} | {'req/s':>9} {'p50 ms':>11} "
          f"{'p99 ms':>11} |")
    for run in runs:
        print(f"{run.database:<11} {run.workers:>7} | {run.assessments.requests_per_s:>9.1f} "
              f"{run.assessments.percentile_ms(50):>11.2f} {run.assessments.percentile_ms(99):>11.2f} | "
              f"{run.health.requests_per_s:>9.1f} {run.health.percentile_ms(50):>11.2f} "
              f"{run.health.percentile_ms(99):>11.2f} | {run.ratio:>5.2f} "
              f"{run.assessments.errors + run.health.errors:>6}")
    print(f"\n{'database':<11} {'workers':>7} | {'detail view, opened again':^33} | {'GET /healthz':^33} | "
          f"{'ratio':>5} {'errors':>6}")
    for run in runs:
        views = run.views
        print(f"{run.database:<11} {run.workers:>7} | {views.assessments.requests_per_s:>9.1f} "
              f"{views.assessments.percentile_ms(50):>11.2f} {views.assessments.percentile_ms(99):>11.2f} | "
              f"{views.health.requests_per_s:>9.1f} {views.health.percentile_ms(50):>11.2f} "
              f"{views.health.percentile_ms(99):>11.2f} | {views.ratio:>5.2f} "
              f"{views.assessments.errors + views.health.errors:>6}")
    print(f"\n{'database':<11} {'workers':>7} | {'site phase':<86} | {'ratio':>5} {'rounds':>17} {'p95 ms':>8} "
          f"{'errors':>6}")
    for run in runs:
        for phase in run.sites:
            spread = f"{min(phase.ratios):.2f}-{max(phase.ratios):.2f}"
            print(f"{run.database:<11} {run.workers:>7} | {phase.name:<86} | {phase.ratio:>5.2f} {spread:>17} "
                  f"{phase.assessments.percentile_ms(95):>8.1f} {phase.errors:>6}")
    print(f"\n{'database':<11} {'workers':>7} | {'gzip and ETags':<86} | {'ratio':>5} {'rounds':>17} {'p95 ms':>8} "
          f"{'errors':>6}")
    for run in runs:
        for phase in run.encodings:
            spread = f"{min(phase.ratios):.2f}-{max(phase.ratios):.2f}"
            print(f"{run.database:<11} {run.workers:>7} | {phase.name:<86} | {phase.ratio:>5.2f} {spread:>17} "
                  f"{phase.assessments.percentile_ms(95):>8.1f} {phase.errors:>6}")
    if not args.no_cold_start:
        with tempfile.TemporaryDirectory(prefix="rollover-bench-") as directory:
            _print_cold_starts(_cold_starts(directory, args))
    physics_ms = _physics_cost_ms()
    print(f"physics: rollover_core assess() costs {physics_ms:.2f} ms per call in-process")
    errors = sum(run.assessments.errors + run.health.errors for run in runs)
    errors += sum(phase.errors for run in runs for phase in run.sites + run.encodings)
    errors += sum(run.views.assessments.errors + run.views.health.errors for run in runs)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
