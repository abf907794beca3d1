"""Browser-like clients and HTML checks shared by the page tests."""

from __future__ import annotations

import re
from html.parser import HTMLParser

from fastapi.testclient import TestClient

PASSWORDS = {
    "pia": "pia-planner-password",
    "paul": "paul-planner-password",
    "anna": "anna-approver-password",
    "otto": "otto-approver-password",
    "adam": "adam-admin-password",
}
ROLES = {"pia": "planner", "paul": "planner", "anna": "approver", "otto": "approver", "adam": "admin"}

# Trailer ids as seeded by the catalogue migration (docs/design.md's table order).
HOUCON_40FT = 2

# A generator on the Houcon 40 ft trailer, as a planner types it (mass in tonnes).
GENERATOR_FORM = {
    "trailer_type_id": str(HOUCON_40FT),
    "description": "Diesel generator set",
    "booking_ref": "BK-2001",
    "mass_t": "40",
    "length_m": "6",
    "width_m": "2.4",
    "height_m": "3.2",
    "cg_from_rear_m": "4",
    "cg_lateral_offset_m": "0",
    "cg_height_above_deck_m": "1.2",
    "design_bump_height_m": "0.05",
    "safety_margin_deg": "5",
}

CSRF_INPUT = re.compile(r'name="csrftoken" value="([^"]+)"')


def form(**changes) -> dict[str, str]:
    values = dict(GENERATOR_FORM)
    values.update(changes)
    return values


class PageClient:
    """A browser session: its own cookie jar, and the CSRF token of the last page it saw."""

    def __init__(self, app):
        self.http = TestClient(app, follow_redirects=False)
        self.csrf_token: str | None = None

    def get(self, path: str, **kwargs):
        response = self.http.get(path, **kwargs)
        self._remember_token(response)
        return response

    def _remember_token(self, response) -> None:
        match = CSRF_INPUT.search(response.text) if "html" in response.headers.get("content-type", "") else None
        if match:
            self.csrf_token = match.group(1)

    def token(self) -> str:
        if self.csrf_token is None:
            # The login page, or for someone logged in the page it sends them to.
            response = self.get("/login")
            for _ in range(3):
                if response.status_code != 303:
                    break
                response = self.get(response.headers["location"])
        assert self.csrf_token, "no page with a CSRF token was loaded"
        return self.csrf_token

    def post_form(self, path: str, data: dict[str, str] | None = None, *, with_token: bool = True, **kwargs):
        data = dict(data or {})
        if with_token:
            data.setdefault("csrftoken", self.token())
        response = self.http.post(path, data=data, **kwargs)
        self._remember_token(response)
        return response

    def login(self, username: str, password: str | None = None):
        self.get("/login")
        response = self.post_form("/login", {"username": username, "password": password or PASSWORDS[username]})
        if response.status_code == 303:
            # The token belongs to the session, and a login starts a new one.
            self.csrf_token = None
        return response


def saved_assessment_id(client: PageClient, **changes) -> int:
    """Save an assessment through the form and return its id."""
    response = client.post_form("/assessments/new", {**form(**changes), "action": "save"})
    assert response.status_code == 303, response.text
    match = re.fullmatch(r"/assessments/(\d+)\?saved=1", response.headers["location"])
    assert match, response.headers["location"]
    return int(match.group(1))


class Element:
    def __init__(self, tag: str, attrs: dict[str, str | None]):
        self.tag = tag
        self.attrs = attrs
        self.text = ""


class ElementCollector(HTMLParser):
    """Every element with its attributes and the text directly inside it."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.elements: list[Element] = []
        self._open: list[Element] = []

    def handle_starttag(self, tag, attrs):
        element = Element(tag, dict(attrs))
        self.elements.append(element)
        if tag not in {"input", "br", "meta", "link", "img", "hr", "line", "circle", "polygon",
                       "polyline", "rect", "path"}:
            self._open.append(element)

    def handle_startendtag(self, tag, attrs):
        self.elements.append(Element(tag, dict(attrs)))

    def handle_endtag(self, tag):
        while self._open:
            element = self._open.pop()
            if element.tag == tag:
                break

    def handle_data(self, data):
        if self._open:
            self._open[-1].text += data


def elements(html: str) -> list[Element]:
    collector = ElementCollector()
    collector.feed(html)
    return collector.elements


def by_id(html: str, element_id: str) -> Element | None:
    return next((e for e in elements(html) if e.attrs.get("id") == element_id), None)


def field_error(html: str, name: str) -> str:
    """The message shown next to a form field (empty if none)."""
    element = by_id(html, f"{name}-error")
    assert element is not None, f"no error slot next to {name}"
    return "" if "hidden" in element.attrs else element.text.strip()
