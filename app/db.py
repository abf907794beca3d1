"""Engine and per-request session.

SQLite is the single-machine default; every connection is switched to WAL (readers do not
block the writer), foreign keys on (SQLite ignores them otherwise) and a busy timeout (a
writer waits for the lock instead of failing at once). PostgreSQL is used through
psycopg 3 (``postgresql+psycopg://...``).
"""

from __future__ import annotations

import functools
import inspect
import threading
from collections.abc import AsyncIterator, Callable
from pathlib import Path
from typing import Any

import anyio
import anyio.to_thread
import orjson
from fastapi.routing import APIRoute
from sqlalchemy import Engine, create_engine, event, insert
from sqlalchemy import inspect as inspect_record
from sqlalchemy.engine import make_url
from sqlalchemy.orm import Session, make_transient_to_detached, sessionmaker
from starlette.concurrency import run_in_threadpool
from starlette.requests import HTTPConnection


def is_sqlite(database_url: str) -> bool:
    return make_url(database_url).get_backend_name() == "sqlite"


def _ensure_sqlite_directory(database_url: str) -> None:
    database = make_url(database_url).database
    if database and database != ":memory:" and not database.startswith("file:"):
        Path(database).expanduser().resolve().parent.mkdir(parents=True, exist_ok=True)


def _json_text(value: Any) -> str:
    # Accepts what the standard library's encoder accepts here: numpy numbers (a float64
    # is a float) and non-text keys, which become text.
    return orjson.dumps(value, option=orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_NON_STR_KEYS).decode()


# JSON columns (an assessment's inputs and results) are written and read with orjson: the
# standard library's encoder took a tenth of the cost of storing an assessment.
_JSON_CODEC = {"json_serializer": _json_text, "json_deserializer": orjson.loads}


def create_db_engine(database_url: str, *, sqlite_busy_timeout_ms: int = 5000) -> Engine:
    if not is_sqlite(database_url):
        return create_engine(database_url, pool_pre_ping=True, **_JSON_CODEC)

    # The server handles requests on a thread pool, so a pooled connection may be used by
    # a thread other than the one that opened it (never by two at once).
    engine = create_engine(database_url, connect_args={"check_same_thread": False}, **_JSON_CODEC)

    _serialise_writes_in_this_process(engine, timeout_s=sqlite_busy_timeout_ms / 1000)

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


_WRITE_STATEMENTS = ("INSERT", "UPDATE", "DELETE", "REPLACE")
_HOLDS_WRITE_LOCK = "rollover_holds_write_lock"


def _serialise_writes_in_this_process(engine: Engine, timeout_s: float) -> None:
    """Let one write transaction at a time into SQLite from this process, first come first served.

    SQLite allows one writer; a second one waits in its busy handler, which polls with
    sleeps of up to 100 ms, so under concurrent requests the database often sits idle while
    writers sleep. Waiting on a lock in the process hands over at once. The lock is taken
    by a connection's first write and released when the connection goes back to the pool,
    which is after its commit or rollback. If it cannot be had within the busy timeout, the
    writer goes ahead and SQLite's own locking decides, as it would without this lock; the
    busy timeout also still covers writers in other processes.
    """
    write_lock = threading.Lock()

    @event.listens_for(engine, "before_cursor_execute")
    def _take_write_lock(connection, _cursor, statement, _parameters, _context, _executemany) -> None:
        record_info = connection.connection.info
        if record_info.get(_HOLDS_WRITE_LOCK) is None and statement.lstrip()[:7].upper().startswith(
            _WRITE_STATEMENTS
        ):
            record_info[_HOLDS_WRITE_LOCK] = write_lock.acquire(timeout=timeout_s)

    @event.listens_for(engine, "checkin")
    def _release_write_lock(_dbapi_connection, connection_record) -> None:
        if connection_record.info.pop(_HOLDS_WRITE_LOCK, False):
            write_lock.release()


def create_session_factory(engine: Engine) -> sessionmaker[Session]:
    # Objects stay readable after commit so a route can build its answer from them.
    return sessionmaker(bind=engine, expire_on_commit=False)


@functools.lru_cache(maxsize=64)
def _insert_returning(table, returned_columns):
    # Built once per shape: building a new statement on every call adds about a third
    # to the cost of executing it.
    return insert(table).returning(*returned_columns)


def insert_record(session: Session, record, *, attach: bool = True) -> None:
    """Store one new ORM record with a single ``INSERT ... RETURNING``, and attach it.

    Columns the record leaves unset get their defaults in the statement, and come back
    with the new id. This does what ``session.add(record); session.flush()`` does for a new
    row at half the cost, because it skips the unit of work, which dominates the database
    time of ``POST /assessments``. The statement goes straight to the transaction's
    connection: the session has nothing to add to a Core INSERT. The record ends up
    persistent in the session, as after a flush; relationships are not followed, so
    related rows must already be stored.

    ``attach=False`` leaves the record detached instead (stored and complete, but not in
    the session), which saves a fifth of the cost, for a record that the transaction
    will not change again.
    """
    mapper = inspect_record(record).mapper
    table = mapper.local_table
    values, unset = {}, []
    for attribute in mapper.column_attrs:
        column = attribute.columns[0]
        if attribute.key in record.__dict__:
            values[column.key] = record.__dict__[attribute.key]
        else:
            unset.append((attribute.key, column))
    statement = _insert_returning(table, tuple(column for _, column in unset))
    returned = session.connection().execute(statement, values).one()
    for (key, _), value in zip(unset, returned):
        setattr(record, key, value)
    make_transient_to_detached(record)
    if attach:
        session.add(record)


def _end_session(session: Session, *, commit: bool) -> None:
    try:
        if commit:
            session.commit()
        else:
            session.rollback()
    finally:
        session.close()


async def get_session(connection: HTTPConnection) -> AsyncIterator[Session]:
    """One session per request, committed once and rolled back on any error.

    Declare it with ``Depends(get_session, scope="function")`` and define the route on a
    router with ``route_class=CommittingRoute``. A sync endpoint's session is then
    committed at the end of the endpoint, in its thread: before the response is sent, so
    a failing commit becomes an error response rather than a success the client cannot
    trust, and without a second hand-over to the thread pool. The latter matters: a
    transaction that holds SQLite's write lock while it waits for a free thread to commit
    in can be starved by requests that occupy every thread waiting for that lock.

    What is left afterwards (work an async route or a late lazy load did) is committed
    here, in the thread pool. Opening a session does no I/O, so it happens on the event
    loop, and so does closing one that holds no connection.
    """
    session_factory: sessionmaker[Session] = connection.app.state.session_factory
    session = session_factory()
    try:
        yield session
    except BaseException:
        # Shielded: a client that disconnects must not leave a transaction open.
        with anyio.CancelScope(shield=True):
            await run_in_threadpool(_end_session, session, commit=False)
        raise
    if session.in_transaction():
        with anyio.CancelScope(shield=True):
            await run_in_threadpool(_end_session, session, commit=True)
    else:
        session.close()


def _in_thread_then_commit(endpoint: Callable[..., Any], thread_limiter: Callable[[], anyio.CapacityLimiter]):
    def endpoint_then_commit(arguments: dict[str, Any]) -> Any:
        result = endpoint(**arguments)
        for argument in arguments.values():
            if isinstance(argument, Session):
                argument.commit()
                break
        return result

    @functools.wraps(endpoint)
    async def endpoint_in_thread(**arguments: Any) -> Any:
        return await anyio.to_thread.run_sync(endpoint_then_commit, arguments, limiter=thread_limiter())

    return endpoint_in_thread


class CommittingRoute(APIRoute):
    """A route whose sync endpoint runs in a worker thread and commits the request's session there.

    FastAPI hands a sync endpoint its arguments as keywords; the session among them (see
    ``get_session``) is committed once the endpoint returns. If the endpoint raises,
    nothing is committed and ``get_session`` rolls back.

    The endpoint is wrapped as an async one that makes the hand-over to the thread pool
    itself: FastAPI would otherwise hand over a second time, only to validate the answer,
    which here is already a schema instance. ``thread_limiter`` chooses the threads: the
    default pool, or a lane of the subclass' own.
    """

    thread_limiter: Callable[[], anyio.CapacityLimiter] = staticmethod(anyio.to_thread.current_default_thread_limiter)

    def __init__(self, path: str, endpoint: Callable[..., Any], **kwargs: Any) -> None:
        if not inspect.iscoroutinefunction(endpoint):
            endpoint = _in_thread_then_commit(endpoint, self.thread_limiter)
        super().__init__(path, endpoint, **kwargs)
