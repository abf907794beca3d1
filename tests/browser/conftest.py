"""Browser tests: the real server in a subprocess, driven by Playwright through Debian's Chromium.

Without /usr/bin/chromium (or ROLLOVER_TEST_CHROMIUM) the tests are skipped, except when CI=true: there a missing
browser is a failure. Screenshots go to test-artifacts/; those the README shows also to
test-artifacts/readme/, from where `make screenshots` copies them into docs/screenshots/
(the tests themselves leave the checkout as they found it).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from tests.conftest import free_port, stop_server

# Debian's Chromium; ROLLOVER_TEST_CHROMIUM points elsewhere (or nowhere, to check the skip).
CHROMIUM = Path(os.environ.get("ROLLOVER_TEST_CHROMIUM", "/usr/bin/chromium"))
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--no-first-run",
]
ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
README_SCREENSHOTS = ARTIFACTS / "readme"
"""The README's screenshots as this run took them; `make screenshots` publishes them."""
ROLLOVER = [sys.executable, "-m", "app.cli"]

USERS = {
    "pia": ("planner", "pia-planner-password"),
    "anna": ("approver", "anna-approver-password"),
    "otto": ("approver", "otto-approver-password"),
    "adam": ("admin", "adam-admin-password"),
}


def pytest_collection_modifyitems(config, items):
    here = Path(__file__).parent
    for item in items:
        if here in Path(item.fspath).parents:
            item.add_marker(pytest.mark.browser)


def _unavailable(reason: str) -> None:
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"{reason} (CI=true: the browser tests must run)", pytrace=False)
    pytest.skip(reason)


def _run(args: list[str], env: dict[str, str], stdin: str | None = None) -> None:
    done = subprocess.run(ROLLOVER + args, env=env, input=stdin, capture_output=True, text=True, timeout=120,
                          cwd=Path(__file__).resolve().parents[2])
    assert done.returncode == 0, done.stderr


@pytest.fixture(scope="session")
def live_server(tmp_path_factory):
    """Base URL of ``rollover serve`` on a free loopback port with a fresh SQLite database."""
    directory = tmp_path_factory.mktemp("live-server")
    env = {
        **os.environ,
        "ROLLOVER_DATABASE_URL": f"sqlite:///{directory / 'rollover.db'}",
        "ROLLOVER_SECRET_KEY": "browser-tests-secret-key-0123456789abcdef",
        "ROLLOVER_ENVIRONMENT": "test",
        # The test server speaks plain HTTP on loopback.
        "ROLLOVER_SESSION_COOKIE_SECURE": "false",
    }
    _run(["db", "upgrade"], env)
    for name, (role, password) in USERS.items():
        _run(["user", "create", name, "--role", role, "--password-stdin"], env, stdin=password + "\n")
    port = free_port()
    log = open(directory / "server.log", "w")
    server = subprocess.Popen(
        ROLLOVER + ["serve", "--host", "127.0.0.1", "--port", str(port), "--log-level", "warning"],
        env=env, stdout=log, stderr=subprocess.STDOUT, cwd=Path(__file__).resolve().parents[2],
    )
    base_url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        while True:
            if server.poll() is not None:
                raise RuntimeError(f"the server stopped: {(directory / 'server.log').read_text()}")
            try:
                if httpx.get(f"{base_url}/readyz", timeout=2).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError("the server was not ready within 120 s")
            time.sleep(0.2)
        yield base_url
    finally:
        stop_server(server, timeout_s=15)
        log.close()


@pytest.fixture(scope="session")
def browser():
    if not CHROMIUM.exists():
        _unavailable(f"{CHROMIUM} is not installed")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _unavailable("the playwright package is not installed")
    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        try:
            yield chromium
        finally:
            chromium.close()


@pytest.fixture
def new_page(browser, live_server):
    """``new_page()`` opens a page in a fresh browser context (its own cookies)."""
    contexts = []

    def _open(javascript: bool = True):
        context = browser.new_context(
            base_url=live_server, viewport={"width": 1360, "height": 900}, java_script_enabled=javascript,
            accept_downloads=True,
        )
        context.set_default_timeout(20_000)
        contexts.append(context)
        page = context.new_page()
        page.console_errors = []
        page.on("console", lambda message: message.type == "error" and page.console_errors.append(message.text))
        page.on("pageerror", lambda error: page.console_errors.append(str(error)))
        return page

    yield _open
    for context in contexts:
        context.close()


def screenshot(page, name: str, full_page: bool = True, readme: bool = False) -> Path:
    """A PNG in test-artifacts/, and with ``readme`` also in test-artifacts/readme/ for the README."""
    ARTIFACTS.mkdir(exist_ok=True)
    path = ARTIFACTS / f"{name}.png"
    page.screenshot(path=str(path), full_page=full_page)
    if readme:
        README_SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        (README_SCREENSHOTS / path.name).write_bytes(path.read_bytes())
    return path


def log_in(page, username: str) -> None:
    page.goto("/login")
    page.fill("#username", username)
    page.fill("#password", USERS[username][1])
    page.click("button[type=submit]")
