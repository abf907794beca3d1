"""Issue 25 row 5: `rollover serve` trusts forwarded headers only from the proxies named in
ROLLOVER_TRUSTED_PROXIES, taking the right-most untrusted address of X-Forwarded-For; behind a
proxy /metrics needs its token. Real servers on loopback, on SQLite and PostgreSQL."""

from __future__ import annotations

import re

import httpx
import pytest

from app.proxies import TrustedProxies, client_address
from tests.conftest import served

CSRF_INPUT = re.compile(r'name="csrftoken" value="([^"]+)"')


def _failed_login(http: httpx.Client, username: str, forwarded_for: str | None) -> int:
    headers = {"X-Forwarded-For": forwarded_for} if forwarded_for else {}
    token = CSRF_INPUT.search(http.get("/login", headers=headers).text).group(1)
    return http.post("/login", headers=headers,
                     data={"username": username, "password": "not-the-password", "csrftoken": token}).status_code


def test_by_default_no_forwarded_header_is_trusted(database_url):
    with served(database_url, login_failures_per_address="3") as base, httpx.Client(base_url=base) as http:
        # The TCP peer is the client, whatever the header claims: the address is throttled.
        for number in range(3):
            assert _failed_login(http, f"nobody-{number}", f"198.51.100.{number}") == 401
        assert _failed_login(http, "nobody-x", "198.51.100.99") == 429
        # No proxy configured: the loopback peer itself may read the metrics.
        assert http.get("/metrics").status_code == 200


def test_behind_a_trusted_proxy_the_right_most_untrusted_address_is_the_client(database_url):
    with served(database_url, login_failures_per_address="3", trusted_proxies="127.0.0.1, 10.0.0.0/8") as base, \
            httpx.Client(base_url=base) as http:
        # What the client put on the left of the header does not change its address.
        for number in range(3):
            assert _failed_login(http, f"nobody-{number}", f"192.0.2.{number}, 203.0.113.7, 10.1.2.3") == 401
        assert _failed_login(http, "nobody-x", "192.0.2.99, 203.0.113.7") == 429
        # Another client behind the same proxy is not held up.
        assert _failed_login(http, "nobody-y", "203.0.113.8") == 401
        # A proxy is configured: loopback is no longer enough for /metrics, a forged header neither.
        assert http.get("/metrics").status_code == 403
        assert http.get("/metrics", headers={"X-Forwarded-For": "127.0.0.1"}).status_code == 403


def test_metrics_over_a_proxy_answer_to_the_token(database_url):
    token = "metrics-token-0123456789abcdef"
    with served(database_url, trusted_proxies="127.0.0.1", metrics_token=token) as base, \
            httpx.Client(base_url=base) as http:
        assert http.get("/metrics", headers={"X-Forwarded-For": "127.0.0.1"}).status_code == 401
        assert http.get("/metrics", headers={"Authorization": f"Bearer {token}"}).status_code == 200


TRUSTED = TrustedProxies.parse("127.0.0.1, 10.0.0.0/8, ::1")


@pytest.mark.parametrize(("peer", "header", "client"), [
    ("127.0.0.1", "203.0.113.7", "203.0.113.7"),
    ("127.0.0.1", "192.0.2.1, 203.0.113.7, 10.0.0.5", "203.0.113.7"),
    ("127.0.0.1", "127.0.0.1", "127.0.0.1"),  # every hop trusted: the left-most
    ("127.0.0.1", None, "127.0.0.1"),
    ("127.0.0.1", "not-an-address, 203.0.113.7", "203.0.113.7"),
    ("127.0.0.1", "203.0.113.7, garbage", "127.0.0.1"),  # an unreadable hop ends the walk at the proxy
    ("198.51.100.5", "203.0.113.7", "198.51.100.5"),  # not from a proxy: the header is ignored
    ("::1", "2001:db8::1", "2001:db8::1"),
])
def test_the_client_address_is_the_right_most_untrusted_hop(peer, header, client):
    assert client_address(peer, header, TRUSTED) == client


def test_no_proxies_means_the_peer():
    assert client_address("127.0.0.1", "203.0.113.7", TrustedProxies.parse("")) == "127.0.0.1"


def test_a_trusted_proxy_setting_that_is_not_an_address_is_refused():
    from app.settings import Settings

    with pytest.raises(ValueError, match="trusted_proxies"):
        Settings(trusted_proxies="127.0.0.1, proxy.example")
