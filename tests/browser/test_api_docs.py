"""The interactive API docs on a network without a way out: Swagger UI (/docs) and ReDoc
(/redoc) load their scripts from the server itself, and list the operations."""

from __future__ import annotations

import ipaddress
from urllib.parse import urlsplit

import pytest


def _loopback(url: str) -> bool:
    host = urlsplit(url).hostname or ""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


@pytest.fixture
def offline_page(new_page):
    """A page whose every request beyond loopback is refused, as on a closed network."""
    page = new_page()
    page.blocked = []

    def only_loopback(route):
        if _loopback(route.request.url):
            route.continue_()
        else:
            page.blocked.append((route.request.resource_type, route.request.url))
            route.abort()

    page.route("**/*", only_loopback)
    return page


def _needed(blocked: list[tuple[str, str]]) -> list[str]:
    """The blocked requests a page needs to work (ReDoc's footer links Redocly's logo, an image)."""
    return [url for resource_type, url in blocked if resource_type != "image"]


def test_swagger_ui_lists_the_operations_with_the_network_blocked(offline_page):
    page = offline_page
    page.goto("/docs")
    page.locator(".opblock-summary-path", has_text="/api/v1/assessments").first.wait_for()
    paths = set(page.locator(".opblock-summary-path").all_inner_texts())
    assert {"/api/v1/assessments", "/api/v1/evaluate/trailer-options", "/readyz"} <= {p.replace("\u200b", "") for p in paths}
    assert _needed(page.blocked) == []


def test_redoc_lists_the_operations_with_the_network_blocked(offline_page):
    page = offline_page
    page.goto("/redoc")
    page.locator("h2", has_text="Ready for work: warmed up, database reachable").first.wait_for()
    assert page.locator("h2", has_text="Assess a trailer and cargo, and store the result as pending").count() == 1
    assert _needed(page.blocked) == []
