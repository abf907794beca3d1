"""Issue 25 row 7: no input gives a 500, on any route, API or page, on SQLite and PostgreSQL.

Every route of the app (walked from ``app.routes``) has a case below; a new route without one
fails ``test_every_route_has_a_case``. For each route, every text value of a valid request in
turn gets a NUL (refused with 422), every id in the path gets numbers beyond any record
(404 or 422), every query parameter gets a NUL or a huge number, and then the valid request
itself is sent, to show that the refusals were the poison's doing.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from html.parser import HTMLParser
from typing import Any

import pytest
from fastapi.routing import APIRoute, iter_route_contexts

from app.services.actors import Actor
from app.services.assessments import create_assessment
from app.services.auth import create_api_key, create_user
from app.services.webhook_urls import AddressPolicy
from app.services.webhooks import EndpointValues, register_endpoint, send_test_event

from .conftest import make_page_settings
from .helpers import GENERATOR_FORM, PASSWORDS, PageClient

BOOKING_LIST = ("booking_ref,description,mass_kg,length_m,width_m,height_m,cg_lateral_offset_m,cg_from_rear_m,"
                "cg_height_above_deck_m,trailer_type_id,site_id\nBK-1001,Diesel generator set,40000,6,2.4,3.2,0,4,1.2,2,\n"
                ).encode()
HUGE_IDS = ("2147483648", "9223372036854775808", "1" + "0" * 20)
NUL = "bad\x00text"
CARGO = {
    "description": "Diesel generator set", "booking_ref": "BK-1001", "mass_kg": 40000.0, "length_m": 6.0,
    "width_m": 2.4, "height_m": 3.2, "cg_lateral_offset_m": 0.0, "cg_from_rear_m": 4.0,
    "cg_height_above_deck_m": 1.2,
}


@pytest.fixture
def page_settings(database_url):
    return make_page_settings(database_url)


@dataclass(frozen=True)
class Case:
    """How to exercise one route with a valid request."""

    api: bool = True
    body: Any = None  # JSON body (API), or a callable(world) -> body
    form_from: str | None = None  # page: a GET page whose form posts here gives the valid form
    form: dict[str, str] | None = None  # page: the valid form, when no page shows it filled in
    success: tuple[int, ...] = (200, 201, 303)
    # Form values that choose between actions rather than carry text: a NUL there picks none.
    choices: tuple[str, ...] = ()
    # Query parameters that filter by text: a NUL there is a 422; other flags just fall back.
    text_filters: tuple[str, ...] = ()
    pending: str | None = None  # a known finding on SQLite, fixed elsewhere: strict xfail there
    no_input: bool = False  # takes nothing from the request that could be poisoned
    refusal: tuple[int, ...] = (422,)
    errors_in_json: bool = False  # the refusal names the field in {"errors": {field: message}}
    files: dict[str, tuple[str, bytes, str]] | None = None  # page: files uploaded with the form
    # A booking list: a bad row is answered with the others, its errors naming the field.
    errors_in_rows: bool = False


def _trailer_body(world) -> dict:
    body = world.api_get("/api/v1/trailer-types/1")
    for name in ("id", "type_key", "version", "is_current", "created_by", "created_at"):
        body.pop(name)
    return {**body, "name": "Trailer from the route test"}


def _site_body(world) -> dict:
    body = world.api_get(f"/api/v1/sites/{world.ids['site_id']}")
    for name in ("id", "site_key", "version", "is_current", "created_by", "created_at"):
        body.pop(name)
    body["route"] = [{"position_m": 10.0, "height_change_m": -0.1, "side": "left"}]
    # PUT edits the default site, which stays the default; POST adds another site.
    return {**body, "name": "Site from the route test"}


WEBHOOK = {"url": "https://receiver.example/hooks", "events": ["assessment.created"],
           "secret": "s" * 32, "description": "booking system"}
NEW_SECRET = "t" * 32

CASES: dict[tuple[str, str], Case] = {
    ("GET", "/openapi.json"): Case(no_input=True),
    ("GET", "/docs"): Case(no_input=True),
    ("GET", "/docs/oauth2-redirect"): Case(no_input=True),
    ("GET", "/redoc"): Case(no_input=True),
    ("GET", "/api/v1/trailer-types"): Case(),
    ("GET", "/api/v1/trailer-types/{trailer_type_id}"): Case(),
    ("POST", "/api/v1/trailer-types"): Case(body=_trailer_body),
    ("PUT", "/api/v1/trailer-types/{trailer_type_id}"): Case(body=_trailer_body),
    ("GET", "/api/v1/sites"): Case(),
    ("GET", "/api/v1/sites/{site_id}"): Case(),
    ("POST", "/api/v1/sites"): Case(body=_site_body),
    ("PUT", "/api/v1/sites/{site_id}"): Case(body=_site_body),
    ("POST", "/api/v1/cargo"): Case(body=CARGO),
    ("GET", "/api/v1/cargo"): Case(text_filters=("booking_ref",)),
    ("GET", "/api/v1/cargo/{cargo_id}"): Case(),
    ("POST", "/api/v1/assessments"): Case(body={"trailer_type_id": 2, "cargo": CARGO, "formulation": "impulse"}),
    ("GET", "/api/v1/assessments"): Case(text_filters=("booking_ref", "category", "status")),
    ("GET", "/api/v1/assessments/{assessment_id}"): Case(),
    ("GET", "/api/v1/assessments/{assessment_id}/report.pdf"): Case(),
    ("GET", "/api/v1/assessments/{assessment_id}/report.html"): Case(),
    ("POST", "/api/v1/assessments/{assessment_id}/approve"): Case(body={"comment": "ok"}),
    ("POST", "/api/v1/assessments/{assessment_id}/reject"): Case(body={"comment": "no"}),
    ("POST", "/api/v1/evaluate"): Case(body={"trailer_type_id": 2, "cargo": CARGO}),
    ("POST", "/api/v1/evaluate/trailer-options"): Case(body={"cargo": CARGO}),
    ("GET", "/api/v1/webhooks"): Case(),
    ("POST", "/api/v1/webhooks"): Case(body=WEBHOOK),
    ("GET", "/api/v1/webhooks/{endpoint_id}"): Case(),
    ("PATCH", "/api/v1/webhooks/{endpoint_id}"): Case(body={"active": False}),
    ("POST", "/api/v1/webhooks/{endpoint_id}/secret"): Case(body={"secret": NEW_SECRET, "overlap_seconds": 3600}),
    ("POST", "/api/v1/webhooks/{endpoint_id}/test"): Case(success=(202,)),
    ("GET", "/api/v1/webhooks/{endpoint_id}/deliveries"): Case(),
    ("POST", "/api/v1/webhooks/{endpoint_id}/deliveries/{delivery_id}/redeliver"): Case(success=(202,)),
    ("POST", "/api/v1/screenings"): Case(body={"rows": [{"booking_ref": "BK-1001", "cargo": CARGO,
                                                          "trailer_type_id": None}]},
                                         refusal=(201,), errors_in_rows=True),
    ("GET", "/api/v1/screenings"): Case(),
    ("GET", "/api/v1/screenings/{screening_id}"): Case(),
    ("POST", "/api/v1/screenings/{screening_id}/assessments"): Case(body={"rows": [{"index": 0}]}),
    ("GET", "/api/v1/healthz"): Case(),
    ("GET", "/healthz"): Case(),
    # Ready at once: the page settings skip the warm-up (see the world fixture).
    ("GET", "/readyz"): Case(),
    # The test client is no loopback peer and sends no token.
    ("GET", "/metrics"): Case(no_input=True, success=(403,)),
    ("GET", "/login"): Case(api=False),
    ("POST", "/login"): Case(api=False, form={"username": "adam", "password": "adam-admin-password", "next": "/"},
                             choices=("next",)),
    ("POST", "/logout"): Case(api=False, form={}),
    ("GET", "/"): Case(api=False, no_input=True, success=(303,)),
    ("GET", "/catalogue/trailer-types"): Case(api=False),
    ("GET", "/catalogue/trailer-types/new"): Case(api=False, no_input=True),
    ("POST", "/catalogue/trailer-types/new"): Case(api=False, form_from="/catalogue/trailer-types/1/edit"),
    ("GET", "/catalogue/trailer-types/{trailer_type_id}/edit"): Case(api=False),
    ("POST", "/catalogue/trailer-types/{trailer_type_id}/edit"): Case(
        api=False, form_from="/catalogue/trailer-types/1/edit"),
    ("GET", "/catalogue/sites"): Case(api=False),
    ("GET", "/catalogue/sites/new"): Case(api=False, no_input=True),
    ("POST", "/catalogue/sites/new"): Case(api=False, form_from="/catalogue/sites/{site_id}/edit",
                                           choices=("is_default",)),
    ("GET", "/catalogue/sites/{site_id}/edit"): Case(api=False),
    ("POST", "/catalogue/sites/{site_id}/edit"): Case(api=False, form_from="/catalogue/sites/{site_id}/edit",
                                                      choices=("is_default",)),
    ("GET", "/catalogue/webhooks"): Case(api=False),
    ("POST", "/catalogue/webhooks"): Case(api=False, form=WEBHOOK | {"events": "assessment.created"}),
    ("GET", "/catalogue/webhooks/{endpoint_id}"): Case(api=False),
    ("POST", "/catalogue/webhooks/{endpoint_id}/active"): Case(api=False, form={"active": "false"},
                                                               choices=("active",)),
    ("POST", "/catalogue/webhooks/{endpoint_id}/test"): Case(api=False, form={}),
    ("POST", "/catalogue/webhooks/{endpoint_id}/secret"): Case(
        api=False, form={"secret": NEW_SECRET, "overlap_hours": "2"}),
    ("POST", "/catalogue/webhooks/{endpoint_id}/deliveries/{delivery_id}/redeliver"): Case(api=False, form={}),
    ("GET", "/assessments/new"): Case(api=False),
    ("POST", "/assessments/new"): Case(api=False, form=GENERATOR_FORM | {"action": "save"}, choices=("action",)),
    # The live preview answers 200 with the fields' messages.
    ("POST", "/pages-api/preview"): Case(api=False, form=GENERATOR_FORM, success=(200,), refusal=(200,),
                                         errors_in_json=True),
    ("GET", "/assessments"): Case(api=False, text_filters=("booking_ref",)),
    ("GET", "/assessments/{assessment_id}"): Case(api=False),
    ("POST", "/assessments/{assessment_id}/approve"): Case(api=False, form={"comment": "ok"}),
    ("POST", "/assessments/{assessment_id}/reject"): Case(api=False, form={"comment": "no"}),
    ("GET", "/assessments/{assessment_id}/report"): Case(api=False),
    ("GET", "/assessments/{assessment_id}/report.pdf"): Case(api=False),
    ("GET", "/screenings"): Case(api=False),
    ("GET", "/screenings/template.csv"): Case(api=False, no_input=True),
    ("GET", "/screenings/template.xlsx"): Case(api=False, no_input=True),
    ("POST", "/screenings"): Case(api=False, form={}, files={"booking_list": ("list.csv", BOOKING_LIST, "text/csv")}),
    ("GET", "/screenings/{screening_id}"): Case(api=False),
    ("GET", "/screenings/{screening_id}/results.csv"): Case(api=False),
    ("GET", "/screenings/{screening_id}/results.xlsx"): Case(api=False),
    ("POST", "/screenings/{screening_id}/assessments"): Case(api=False, form={"row": "0"}),
}


def _app_routes(app) -> dict[tuple[str, str], APIRoute | None]:
    routes = {}
    for context in iter_route_contexts(app.routes):
        for method in sorted(context.methods or ()):
            if method != "HEAD":
                route = context.original_route
                routes[(method, context.path)] = route if isinstance(route, APIRoute) else None
    return routes


def test_every_route_has_a_case(page_app):
    assert set(_app_routes(page_app)) == set(CASES)


class _Forms(HTMLParser):
    """Every form's fields by its action, as a browser would submit them unchanged."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.forms: dict[str, dict[str, str]] = {}
        self._fields: dict[str, str] | None = None
        self._text_name: str | None = None
        self._select: str | None = None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "form":
            self._fields = self.forms.setdefault(attrs.get("action") or "", {})
        elif self._fields is None or not attrs.get("name"):
            return
        elif tag == "input" and attrs.get("type") not in ("submit", "button"):
            if attrs.get("type") in ("checkbox", "radio") and "checked" not in attrs:
                return
            default = "on" if attrs.get("type") in ("checkbox", "radio") else ""
            self._fields[attrs["name"]] = attrs.get("value") or default
        elif tag == "textarea":
            self._text_name = attrs["name"]
            self._fields[attrs["name"]] = ""
        elif tag == "select":
            self._select = attrs["name"]
        elif tag == "option" and self._select and ("selected" in attrs or self._select not in self._fields):
            self._fields[self._select] = attrs.get("value") or ""

    def handle_data(self, data):
        if self._text_name and self._fields is not None:
            self._fields[self._text_name] += data

    def handle_endtag(self, tag):
        if tag == "form":
            self._fields = None
        elif tag == "textarea":
            self._text_name = None
        elif tag == "select":
            self._select = None


@dataclass
class World:
    """The records the routes name, and clients for the API and the pages."""

    page: PageClient
    api_headers: dict[str, str]
    ids: dict[str, int] = field(default_factory=dict)

    def api_get(self, path: str) -> dict:
        response = self.page.http.get(path, headers=self.api_headers)
        assert response.status_code == 200, response.text
        return response.json()

    def path(self, template: str, **replace: str) -> str:
        return template.format(**{name: str(value) for name, value in self.ids.items()} | replace)

    def send(self, case: Case, method: str, path: str, *, body=None, params=None):
        if case.api:
            return self.page.http.request(method, path, headers=self.api_headers, json=body, params=params)
        if method == "GET":
            return self.page.http.get(path, params=params)
        return self.page.post_form(path, body, files=case.files)


@pytest.fixture
def world(page_app) -> World:
    system = Actor.system("tests")
    with page_app.state.session_factory.begin() as session:
        # One admin: a password hash costs a second on a busy machine.
        create_user(session, username="adam", role="admin", password=PASSWORDS["adam"], actor=system)
        key = create_api_key(session, name="route-test-admin", role="admin", actor=system, for_user="adam").key
        assessment = create_assessment(session, trailer_type_id=2, cargo=CARGO,
                                       actor=Actor(kind="user", name="pia", role="planner"))
        endpoint = register_endpoint(session, values=EndpointValues(
            url=WEBHOOK["url"], events=("assessment.created",), secret=WEBHOOK["secret"]),
            addresses=AddressPolicy.from_settings(page_app.state.settings), actor=system)
        # A delivery for the redeliver routes (the test event, as the test routes make one).
        delivery = send_test_event(session, endpoint.id, actor=system)
        ids = {"assessment_id": assessment.id, "cargo_id": assessment.cargo_id, "trailer_type_id": 1,
               "site_id": assessment.site_id, "endpoint_id": endpoint.id, "delivery_id": delivery.id}
    # What the lifespan does with ROLLOVER_WARM_UP=false; the test client runs no lifespan.
    page_app.state.warm_up.skip()
    page = PageClient(page_app)
    assert page.login("adam").status_code == 303
    headers = {"Authorization": f"Bearer {key}"}
    screening = page.http.post("/api/v1/screenings", headers=headers,
                               json={"rows": [{"booking_ref": "BK-1001", "cargo": CARGO, "trailer_type_id": 2}]})
    assert screening.status_code == 201, screening.text
    return World(page=page, api_headers=headers, ids=ids | {"screening_id": screening.json()["id"]})


def _text_leaves(value, path=()):
    """Paths to every text value in a JSON body."""
    if isinstance(value, str):
        yield path
    elif isinstance(value, dict):
        for name, item in value.items():
            yield from _text_leaves(item, path + (name,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _text_leaves(item, path + (index,))


def _poisoned(body, path):
    body = copy.deepcopy(body)
    target = body
    for step in path[:-1]:
        target = target[step]
    target[path[-1]] = NUL
    return body


def _valid_body(world: World, case: Case, template: str):
    if case.api:
        return case.body(world) if callable(case.body) else copy.deepcopy(case.body)
    if case.form is not None:
        return dict(case.form)
    if case.form_from is not None:
        source = world.path(case.form_from)
        forms = _Forms()
        forms.feed(world.page.get(source).text)
        fields = forms.forms[world.path(template)] if world.path(template) in forms.forms else forms.forms[source]
        fields.pop("csrftoken", None)
        if "name" in fields:
            fields["name"] += " (route test)"
        return fields
    return None


@pytest.mark.parametrize(("method", "template", "case"),
                         [pytest.param(*key, case, id=" ".join(key)) for key, case in CASES.items()])
def test_no_route_answers_500_and_text_and_ids_are_checked(request, world, page_app, database_url,
                                                           method, template, case):
    if case.pending and database_url.startswith("sqlite"):
        request.applymarker(pytest.mark.xfail(strict=True, reason=case.pending))
    route = _app_routes(page_app)[(method, template)]
    problems: list[str] = []

    def check(label: str, response, expected: tuple[int, ...]):
        if response.status_code not in expected:
            problems.append(f"{label}: {response.status_code} (expected {expected}) {response.text[:200]!r}")

    body = _valid_body(world, case, template)
    # Ids beyond any record, in every place of the path.
    path_names = [p.name for p in route.dependant.path_params] if route else []
    for name in path_names:
        for huge in HUGE_IDS:
            response = world.send(case, method, world.path(template, **{name: huge}), body=body)
            check(f"{name}={huge}", response, (404, 422))
    # Every query parameter, with a NUL and with a huge number.
    query_names = [p.alias or p.name for p in route.dependant.query_params] if route else []
    for name in query_names:
        for value in (NUL, HUGE_IDS[-1]):
            response = world.send(case, method, world.path(template), params={name: value}, body=body)
            if name in case.text_filters and value == NUL:
                check(f"query {name}={value!r}", response, (422,))
            else:
                check(f"query {name}={value!r}", response, tuple(range(200, 500)))
    # Every text value of the body, one at a time.
    leaves = []
    if body:
        leaves = list(_text_leaves(body)) if case.api else [(name,) for name in body]
    for leaf in (leaf for leaf in leaves if leaf[0] not in case.choices):
        label = f"body {'.'.join(map(str, leaf))}"
        response = world.send(case, method, world.path(template), body=_poisoned(body, leaf))
        check(label, response, case.refusal)
        if case.errors_in_json and leaf[0] not in response.json()["errors"]:
            problems.append(f"{label}: not named in {response.json()['errors']}")
        if case.errors_in_rows:
            row = response.json()["rows"][leaf[1]]
            named = [error["field"] for error in row["errors"]]
            if ".".join(map(str, leaf[2:])) not in named or row["results"]:
                problems.append(f"{label}: not named in the row's errors {named}, or the row was screened")
    # The valid request (a decision can be made once) ...
    check("valid request", world.send(case, method, world.path(template), body=body), case.success)
    # ... and a NUL in a value that chooses, which may then pick no choice and succeed; a
    # record it stores gets a name of its own.
    for leaf in (leaf for leaf in leaves if leaf[0] in case.choices):
        poisoned = _poisoned(body, leaf)
        if "name" in poisoned:
            poisoned["name"] += f" ({leaf[0]})"
        check(f"body {leaf[0]}", world.send(case, method, world.path(template), body=poisoned),
              tuple(range(200, 500)))
    assert not problems, "\n".join(problems)
