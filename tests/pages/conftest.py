"""Fixtures for the page tests: the app on a fresh migrated SQLite database, one user per
role, and browser-like clients that keep their own cookies and send the CSRF token the
way a form does.

The pages hold no database logic of their own, so they run on SQLite only; the service
tests cover both backends.
"""

from __future__ import annotations

import pytest

from app.settings import Settings

from .helpers import PASSWORDS, ROLES, PageClient

TEST_SECRET_KEY = "page-tests-secret-key-0123456789abcdef"


def make_page_settings(database_url: str, **overrides) -> Settings:
    # The test client speaks plain HTTP, so the cookies must not be HTTPS-only.
    values = {"session_cookie_secure": False, "warm_up": False, **overrides}
    return Settings(database_url=database_url, environment="test", secret_key=TEST_SECRET_KEY, **values)


@pytest.fixture
def page_settings(sqlite_database_url):
    return make_page_settings(sqlite_database_url)


@pytest.fixture
def page_app(page_settings):
    from app.main import create_app

    return create_app(page_settings)


@pytest.fixture
def users(page_app):
    from app.services.actors import Actor
    from app.services.auth import create_user

    with page_app.state.session_factory.begin() as session:
        for name, role in ROLES.items():
            create_user(session, username=name, role=role, password=PASSWORDS[name], actor=Actor.system("tests"))
    return dict(ROLES)


@pytest.fixture
def anonymous(page_app) -> PageClient:
    return PageClient(page_app)


@pytest.fixture
def login_as(page_app, users):
    """``login_as("pia")`` gives a logged-in PageClient for that user."""

    def _login(username: str) -> PageClient:
        client = PageClient(page_app)
        response = client.login(username)
        assert response.status_code == 303, response.text
        return client

    return _login


@pytest.fixture
def planner_client(login_as) -> PageClient:
    return login_as("pia")


@pytest.fixture
def approver_client(login_as) -> PageClient:
    return login_as("anna")


@pytest.fixture
def second_approver_client(login_as) -> PageClient:
    return login_as("otto")


@pytest.fixture
def admin_client(login_as) -> PageClient:
    return login_as("adam")


@pytest.fixture
def db(page_app):
    session = page_app.state.session_factory()
    try:
        yield session
    finally:
        session.rollback()
        session.close()


