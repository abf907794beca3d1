"""Issue 25 row 6: the login throttle reserves an attempt before the password is checked,
so parallel wrong passwords cannot get more checks than the limit, on SQLite and PostgreSQL."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest
from fastapi.testclient import TestClient

from app.services import auth as auth_service

from .conftest import make_page_settings
from .helpers import CSRF_INPUT


@pytest.fixture
def page_settings(database_url):
    return make_page_settings(database_url)


class CountingHasher:
    """The password hasher, counting the checks and making each one slow enough to race."""

    def __init__(self, real):
        self.real = real
        self.checks = 0
        self._lock = threading.Lock()

    def _count(self):
        with self._lock:
            self.checks += 1
        time.sleep(0.05)

    def verify(self, *args, **kwargs):
        self._count()
        return self.real.verify(*args, **kwargs)

    def verify_and_update(self, *args, **kwargs):
        self._count()
        return self.real.verify_and_update(*args, **kwargs)

    def __getattr__(self, name):
        return getattr(self.real, name)


def test_sixty_parallel_wrong_passwords_check_at_most_the_limit(page_app, users, monkeypatch):
    hasher = CountingHasher(auth_service._password_hash)
    monkeypatch.setattr(auth_service, "_password_hash", hasher)
    limit = page_app.state.settings.login_failures_per_user
    with TestClient(page_app, follow_redirects=False) as http:
        token = CSRF_INPUT.search(http.get("/login").text).group(1)

        def attempt(_):
            return http.post("/login", data={"username": "pia", "password": "wrong-password", "csrftoken": token})

        with ThreadPoolExecutor(max_workers=60) as pool:
            statuses = [response.status_code for response in pool.map(attempt, range(60))]
    assert hasher.checks <= limit, (hasher.checks, statuses)
    assert statuses.count(401) == hasher.checks
    assert statuses.count(429) == 60 - hasher.checks
