"""Running the Alembic migrations from code (the CLI, the server start, the tests)."""

from __future__ import annotations

import os
from pathlib import Path

from alembic import command
from alembic.config import Config

_SOURCE_ROOT = Path(__file__).resolve().parent.parent


def _alembic_ini() -> Path:
    # The checkout (or the image's working directory) holds alembic.ini and migrations/.
    for root in (Path(os.environ.get("ROLLOVER_ALEMBIC_ROOT", _SOURCE_ROOT)), Path.cwd()):
        candidate = root / "alembic.ini"
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(
        f"alembic.ini not found in {_SOURCE_ROOT} or {Path.cwd()}; set ROLLOVER_ALEMBIC_ROOT"
    )


def alembic_config(database_url: str, *, configure_logging: bool = False) -> Config:
    config = Config(str(_alembic_ini()))
    # Passed as an attribute, not as sqlalchemy.url: the ini parser would treat any '%' in
    # a password as interpolation.
    config.attributes["database_url"] = database_url
    config.attributes["configure_logging"] = configure_logging
    return config


def upgrade_database(database_url: str, revision: str = "head") -> None:
    command.upgrade(alembic_config(database_url), revision)


def downgrade_database(database_url: str, revision: str) -> None:
    command.downgrade(alembic_config(database_url), revision)
