"""Site configuration, read from ``ROLLOVER_*`` environment variables."""

from __future__ import annotations

import os
from functools import lru_cache
from typing import Literal

from pydantic import Field, field_validator, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from app.limits import CONDITIONS, DEFAULT_MAX_BODY_BYTES
from app.proxies import TrustedProxies

_SAFETY_MARGIN = CONDITIONS["safety_margin_deg"]
_DESIGN_BUMP = CONDITIONS["design_bump_height_m"]

# Deliberately recognisable so that a deployment that forgot to set a key is refused.
DEVELOPMENT_SECRET_KEY = "development-only-secret-key-change-me"


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="ROLLOVER_", extra="ignore")

    database_url: str = "sqlite:///./var/rollover.db"
    secret_key: str = DEVELOPMENT_SECRET_KEY
    environment: Literal["development", "test", "staging", "production"] = "development"
    # HTTPS-only session cookie; by default on everywhere but in development.
    session_cookie_secure: bool | None = None
    # Page sessions end after this long, and at logout [s].
    session_lifetime_seconds: float = Field(default=12 * 3600, gt=0, allow_inf_nan=False)
    # Failed logins in a row before attempts are refused for a while (app/services/login_throttle.py).
    login_failures_per_user: int = Field(default=5, ge=1)
    login_failures_per_address: int = Field(default=20, ge=1)
    login_throttle_seconds: float = Field(default=30.0, gt=0, allow_inf_nan=False)
    login_throttle_max_seconds: float = Field(default=900.0, gt=0, allow_inf_nan=False)
    # Largest request body on any route; larger ones get 413 [bytes].
    max_body_bytes: int = Field(default=DEFAULT_MAX_BODY_BYTES, ge=1024)
    # A connection's request headers must be complete this soon after it opens (or after
    # the request's first byte); an idle keep-alive connection closes after the second [s].
    header_timeout_seconds: float = Field(default=10.0, gt=0, allow_inf_nan=False)
    keep_alive_timeout_seconds: int = Field(default=5, ge=1)
    # Reports (PDF and HTML) rendered at once in one server process, and how many more may
    # wait; beyond that a request gets 503 with Retry-After before any of its work is done.
    pdf_renders: int = Field(default=1, ge=1, le=64)
    pdf_render_queue: int = Field(default=4, ge=0, le=1000)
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
    # The C library's allocator in each server process (glibc only): blocks up to this size
    # come from the heap rather than from fresh pages of their own, and up to the trim
    # threshold of free heap is kept for the next request rather than handed back. The
    # Monte Carlo's temporaries are a few hundred kB each: with glibc's defaults (128 kB)
    # every one is mapped, faulted in and unmapped again, which doubles its cost. The two go
    # together (a raised mmap threshold without a raised trim threshold still hands the
    # memory back): 0 in either leaves both as the C library has them [bytes].
    allocator_mmap_threshold_bytes: int = Field(default=1 << 20, ge=0, le=1 << 25)
    allocator_trim_threshold_bytes: int = Field(default=16 << 20, ge=0, le=1 << 30)
    # Each server process runs the integrator once when it starts (app/warm_up.py), and
    # /readyz answers 503 until it has. false: ready at once, and the first towing request
    # waits for numba instead.
    warm_up: bool = True
    # Worker processes of `rollover serve` (uvicorn's process manager). More than one
    # wants PostgreSQL; SQLite allows it with one writer at a time.
    workers: int = Field(default=1, ge=1, le=64)
    # Threads each worker process gives the towing simulation's speed sweep, whose speeds
    # run at once. Unset: the machine's cores shared among the workers, at least one each,
    # so that N workers do not start N × cores threads (towing_thread_count).
    towing_threads: int | None = Field(default=None, ge=1, le=256)
    # One log event per request, as JSON lines for a log collector or as text for people.
    log_format: Literal["json", "text"] = "text"
    # GET /metrics answers loopback clients only, unless a token is set: then it answers
    # whoever sends `Authorization: Bearer <token>`, and nobody else.
    metrics_token: str | None = Field(default=None, min_length=16)
    # The reverse proxies in front of the service, whose X-Forwarded-For is believed:
    # addresses or networks, comma-separated ("127.0.0.1, 10.0.0.0/8"). Empty: none, the
    # client is the TCP peer. With a proxy, /metrics needs the token (docs/operations.md).
    trusted_proxies: str = ""
    # Decision webhooks: `rollover serve` runs the sender unless this is false (then run
    # `rollover webhooks run` separately).
    webhook_sender: bool = True
    # How often the sender looks for due deliveries [s].
    webhook_poll_seconds: float = Field(default=1.0, gt=0.0, le=3600.0, allow_inf_nan=False)
    # The first retry waits this long, each further one twice as long, up to the cap [s].
    webhook_retry_base_seconds: float = Field(default=10.0, gt=0.0, le=86400.0, allow_inf_nan=False)
    webhook_retry_max_seconds: float = Field(default=3600.0, gt=0.0, le=86400.0, allow_inf_nan=False)
    # Attempts before a delivery is given up as failed.
    webhook_max_attempts: int = Field(default=15, ge=1, le=100)
    # How long one attempt may take in all: connecting, sending and the answer [s].
    webhook_timeout_seconds: float = Field(default=10.0, gt=0.0, le=300.0, allow_inf_nan=False)
    # Deliveries in flight at once, each to a different endpoint.
    webhook_workers: int = Field(default=16, ge=1, le=256)
    # Ports a webhook URL may use: "80,443" or with ranges, "80,443,8000-8099".
    webhook_allowed_ports: str = "80,443"
    # true lets webhooks reach loopback and private addresses (a terminal's own network);
    # by default the sender only connects to public addresses.
    webhook_allow_private: bool = False

    @field_validator("webhook_allowed_ports")
    @classmethod
    def _ports_readable(cls, value: str) -> str:
        from app.services.webhook_urls import parse_ports

        if not parse_ports(value):
            raise ValueError("name at least one port")
        return value

    @field_validator("trusted_proxies")
    @classmethod
    def _proxies_are_addresses(cls, value: str) -> str:
        TrustedProxies.parse(value)
        return value

    @property
    def proxies(self) -> TrustedProxies:
        return TrustedProxies.parse(self.trusted_proxies)

    @model_validator(mode="after")
    def _refuse_default_secret_outside_development(self) -> "Settings":
        if self.environment != "development" and self.secret_key == DEVELOPMENT_SECRET_KEY:
            raise ValueError(
                "ROLLOVER_SECRET_KEY must be set to a private random value when "
                f"ROLLOVER_ENVIRONMENT is {self.environment!r}"
            )
        return self

    @property
    def cookie_secure(self) -> bool:
        """Whether cookies are sent over HTTPS only: yes unless set, outside development."""
        if self.session_cookie_secure is not None:
            return self.session_cookie_secure
        return self.environment != "development"

    @property
    def towing_thread_count(self) -> int:
        """The towing sweep's threads per worker process: the setting, or cores ÷ workers."""
        if self.towing_threads is not None:
            return self.towing_threads
        return max(1, (os.cpu_count() or 1) // self.workers)

    @property
    def uses_development_secret(self) -> bool:
        return self.secret_key == DEVELOPMENT_SECRET_KEY


@lru_cache
def get_settings() -> Settings:
    return Settings()
