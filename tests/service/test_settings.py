import pytest
from pydantic import ValidationError

from app.settings import Settings, get_settings


@pytest.fixture
def clean_environment(monkeypatch):
    for name in ("DATABASE_URL", "SECRET_KEY", "ENVIRONMENT", "SAFETY_MARGIN_DEG", "DESIGN_BUMP_HEIGHT_M",
                 "SESSION_COOKIE_SECURE"):
        monkeypatch.delenv(f"ROLLOVER_{name}", raising=False)
    get_settings.cache_clear()
    yield monkeypatch
    get_settings.cache_clear()


def test_defaults(clean_environment):
    settings = Settings()
    assert settings.database_url == "sqlite:///./var/rollover.db"
    assert settings.environment == "development"
    assert settings.cookie_secure is False
    # The design bump and the safety margin are the site profile's, not global settings.
    assert not hasattr(settings, "safety_margin_deg") and not hasattr(settings, "design_bump_height_m")


def test_cookies_are_https_only_by_default_outside_development(clean_environment):
    for environment in ("test", "staging", "production"):
        settings = Settings(environment=environment, secret_key="a-private-value-0123456789")
        assert settings.cookie_secure is True
    assert Settings(environment="production", secret_key="x" * 20, session_cookie_secure=False).cookie_secure is False


def test_values_come_from_rollover_prefixed_environment_variables(clean_environment):
    clean_environment.setenv("ROLLOVER_DATABASE_URL", "postgresql+psycopg://u@db/rollover")
    clean_environment.setenv("ROLLOVER_SESSION_COOKIE_SECURE", "true")
    clean_environment.setenv("SESSION_COOKIE_SECURE", "false")  # no prefix: ignored
    settings = get_settings()
    assert settings.database_url == "postgresql+psycopg://u@db/rollover"
    assert settings.session_cookie_secure is True
    assert get_settings() is settings


@pytest.mark.parametrize("environment", ["production", "staging", "test"])
def test_the_default_secret_key_is_refused_outside_development(clean_environment, environment):
    clean_environment.setenv("ROLLOVER_ENVIRONMENT", environment)
    with pytest.raises(ValidationError, match="ROLLOVER_SECRET_KEY"):
        Settings()
    clean_environment.setenv("ROLLOVER_SECRET_KEY", "a-long-random-production-secret")
    assert Settings().secret_key == "a-long-random-production-secret"


def test_the_towing_threads_share_the_cores_among_the_workers(clean_environment, monkeypatch):
    monkeypatch.setattr("app.settings.os.cpu_count", lambda: 8)
    assert Settings().towing_thread_count == 8
    assert Settings(workers=3).towing_thread_count == 2
    assert Settings(workers=16).towing_thread_count == 1
    assert Settings(workers=4, towing_threads=6).towing_thread_count == 6
    clean_environment.setenv("ROLLOVER_TOWING_THREADS", "3")
    assert Settings().towing_thread_count == 3
    with pytest.raises(ValidationError):
        Settings(towing_threads=0)


def test_the_app_sizes_the_towing_pool_from_the_settings(clean_environment, tmp_path):
    from app.main import create_app
    from rollover_core.simulation import towing

    try:
        create_app(Settings(database_url=f"sqlite:///{tmp_path / 'threads.db'}", towing_threads=3))
        assert towing.branch_threads() == 3
        assert towing._branch_pool()._max_workers == 3
    finally:
        towing.set_branch_threads(None)
