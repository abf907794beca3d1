"""Site configuration, read from ``ROLLOVER_*`` environment variables."""

from __future__ import annotations

from functools import lru_cache
from typing import Literal

from pydantic import Field, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

# Deliberately recognisable so that a deployment that forgot to set a key is refused.
DEVELOPMENT_SECRET_KEY = "development-only-secret-key-change-me"


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="ROLLOVER_", extra="ignore")

    database_url: str = "sqlite:///./var/rollover.db"
    secret_key: str = DEVELOPMENT_SECRET_KEY
    environment: Literal["development", "test", "staging", "production"] = "development"
    session_cookie_secure: bool = False
    sqlite_busy_timeout_ms: int = Field(default=5000, ge=0)
    # How long a running server trusts an API key it has verified; a revoked key stops
    # working within this time. 0 checks the database on every request.
    api_key_cache_seconds: float = Field(default=30.0, ge=0.0, allow_inf_nan=False)
    # Requests that run at once in the server's thread pool (route code, database calls);
    # more wait for a free thread.
    worker_threads: int = Field(default=40, ge=1, le=1000)
    # JSON API requests that run at once, in a lane of their own (app/api/routing.py);
    # more wait their turn. Raise it when the database is far away, so that requests
    # waiting on the network do not hold up the others.
    api_threads: int = Field(default=1, ge=1, le=1000)

    @model_validator(mode="after")
    def _refuse_default_secret_outside_development(self) -> "Settings":
        if self.environment != "development" and self.secret_key == DEVELOPMENT_SECRET_KEY:
            raise ValueError(
                "ROLLOVER_SECRET_KEY must be set to a private random value when "
                f"ROLLOVER_ENVIRONMENT is {self.environment!r}"
            )
        return self


@lru_cache
def get_settings() -> Settings:
    return Settings()
