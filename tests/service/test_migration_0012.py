"""Migration 0012 (issue 25 row 8): API keys get a person, and assessments the person behind
their creator, filled in for those a user created; on SQLite and PostgreSQL."""

from __future__ import annotations

from datetime import datetime, timezone

import pytest
from sqlalchemy import create_engine, inspect, text

from app.migrate import downgrade_database, upgrade_database

from .test_database import INSERT_CARGO, INSERT_ASSESSMENT


@pytest.mark.parametrize("empty_database_url", ["sqlite", "postgresql"], indirect=True)
def test_migration_0012_names_the_person_behind_each_user_created_assessment(empty_database_url):
    engine = create_engine(empty_database_url)
    at = datetime.now(timezone.utc)
    creators = ["user:pia", "api-key:booking-system", "user:anna", "system:tests", "api-key:user:odd"]
    try:
        upgrade_database(empty_database_url, "0011")
        with engine.begin() as connection:
            connection.execute(text(INSERT_CARGO), {"at": at})
            for creator in creators:
                connection.execute(text(INSERT_ASSESSMENT.replace("'{}', 'x', :at", "'{}', :creator, :at")),
                                   {"at": at, "category": "safe", "rule": "within_margins", "tilt_margin_deg": 10,
                                    "inputs": "{}", "creator": creator})
        upgrade_database(empty_database_url)
        with engine.connect() as connection:
            people = connection.execute(text("SELECT created_by_person FROM assessments ORDER BY id")).scalars().all()
        assert people == ["pia", None, "anna", None, None]
        engine.dispose()
        keys = {fk["name"]: fk for fk in inspect(engine).get_foreign_keys("api_keys")}
        assert keys["fk_api_keys_user_id_users"]["referred_table"] == "users"

        downgrade_database(empty_database_url, "0011")
        engine.dispose()
        assert "created_by_person" not in {c["name"] for c in inspect(engine).get_columns("assessments")}
        assert "user_id" not in {c["name"] for c in inspect(engine).get_columns("api_keys")}
    finally:
        engine.dispose()
