"""Engine and per-request session.

SQLite is the single-machine default; every connection is switched to WAL (readers do not
block the writer), foreign keys on (SQLite ignores them otherwise) and a busy timeout (a
writer waits for the lock instead of failing at once). PostgreSQL is used through
psycopg 3 (``postgresql+psycopg://...``).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from sqlalchemy import Engine, create_engine, event
from sqlalchemy.engine import make_url
from sqlalchemy.orm import Session, sessionmaker
from starlette.requests import HTTPConnection


def is_sqlite(database_url: str) -> bool:
    return make_url(database_url).get_backend_name() == "sqlite"


def _ensure_sqlite_directory(database_url: str) -> None:
    database = make_url(database_url).database
    if database and database != ":memory:" and not database.startswith("file:"):
        Path(database).expanduser().resolve().parent.mkdir(parents=True, exist_ok=True)


def create_db_engine(database_url: str, *, sqlite_busy_timeout_ms: int = 5000) -> Engine:
    if not is_sqlite(database_url):
        return create_engine(database_url, pool_pre_ping=True)

    # The server handles requests on a thread pool, so a pooled connection may be used by
    # a thread other than the one that opened it (never by two at once).
    engine = create_engine(database_url, connect_args={"check_same_thread": False})

    @event.listens_for(engine, "do_connect")
    def _create_database_directory(_dialect, _connection_record, _cargs, _cparams) -> None:
        try:
            _ensure_sqlite_directory(database_url)
        except OSError:
            pass  # connecting then fails with the driver's own, clearer error

    @event.listens_for(engine, "connect")
    def _configure_sqlite_connection(dbapi_connection, _connection_record) -> None:
        cursor = dbapi_connection.cursor()
        try:
            cursor.execute("PRAGMA journal_mode=WAL")
            cursor.execute("PRAGMA foreign_keys=ON")
            cursor.execute(f"PRAGMA busy_timeout={int(sqlite_busy_timeout_ms)}")
            # WAL with synchronous=NORMAL is durable against application crashes and
            # avoids an fsync per commit.
            cursor.execute("PRAGMA synchronous=NORMAL")
        finally:
            cursor.close()

    return engine


def create_session_factory(engine: Engine) -> sessionmaker[Session]:
    # Objects stay readable after commit so a route can build its answer from them.
    return sessionmaker(bind=engine, expire_on_commit=False)


def get_session(connection: HTTPConnection) -> Iterator[Session]:
    """One session per request, committed once at the end and rolled back on any error.

    Declare it with ``Depends(get_session, scope="function")`` so that the commit happens
    before the response is sent: a failing commit then becomes an error response rather
    than a success the client cannot trust.
    """
    session_factory: sessionmaker[Session] = connection.app.state.session_factory
    session = session_factory()
    try:
        yield session
        session.commit()
    except BaseException:
        session.rollback()
        raise
    finally:
        session.close()
