"""The suite's own rule: without PostgreSQL its tests are skipped, but with CI=true they fail."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
A_POSTGRES_TEST = "tests/service/test_database.py::test_the_migrations_build_exactly_the_models_tables"


def _run_suite(ci: str) -> subprocess.CompletedProcess:
    environment = {
        **os.environ,
        "CI": ci,
        # Nothing listens on port 1.
        "ROLLOVER_TEST_POSTGRES_URL": "postgresql+psycopg://postgres@127.0.0.1:1/test?connect_timeout=2",
    }
    return subprocess.run(
        [sys.executable, "-m", "pytest", A_POSTGRES_TEST, "-p", "no:cacheprovider", "-q", "-rs"],
        cwd=ROOT, env=environment, capture_output=True, text=True, timeout=120,
    )


@pytest.mark.parametrize("ci,passes,says", [("true", False, "CI=true: PostgreSQL is required"), ("", True, "SKIPPED")])
def test_missing_postgresql_is_a_skip_locally_and_a_failure_in_ci(ci, passes, says):
    result = _run_suite(ci)
    assert (result.returncode == 0) is passes, result.stdout + result.stderr
    assert says in result.stdout
    assert "1 passed" in result.stdout  # the SQLite half still runs
