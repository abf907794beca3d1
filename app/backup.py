"""``rollover db backup`` and ``rollover db restore``: a consistent copy of the database
while the servers run, and its return once they are stopped.

SQLite: the online backup API (a snapshot of the whole file, taken while writers go on; WAL
readers do not block them). PostgreSQL: ``pg_dump`` in its custom format (one transaction,
so one snapshot), restored with ``pg_restore``. A restore replaces the configured database
and refuses while anything else has it open: a server would go on with the old data.
"""

from __future__ import annotations

import fcntl
import os
import shutil
import sqlite3
import subprocess
from pathlib import Path

from sqlalchemy import create_engine, text
from sqlalchemy.engine import make_url

from app.services.errors import ServiceError

_SQLITE_SHM_DMS_BYTE = 128
"""The byte of a WAL database's -shm file that every open connection holds a shared lock on
(SQLite's os_unix.c: UNIX_SHM_DMS); an exclusive lock on it succeeds only when none is open."""


def _sqlite_path(database_url: str) -> Path | None:
    url = make_url(database_url)
    if url.get_backend_name() != "sqlite":
        return None
    if not url.database or url.database == ":memory:":
        raise ServiceError("an in-memory SQLite database cannot be backed up")
    return Path(url.database)


def _libpq_url(database_url: str) -> str:
    """The URL as pg_dump and pg_restore read it (no SQLAlchemy driver name)."""
    return make_url(database_url).set(drivername="postgresql").render_as_string(hide_password=False)


def backup(database_url: str, destination: Path) -> None:
    """Write a consistent copy of the database to ``destination`` (which must not exist)."""
    destination = Path(destination)
    if destination.exists():
        raise ServiceError(f"{destination} exists; give a new file name")
    destination.parent.mkdir(parents=True, exist_ok=True)
    partial = destination.with_name(destination.name + ".partial")
    source_path = _sqlite_path(database_url)
    try:
        if source_path is not None:
            if not source_path.exists():
                raise ServiceError(f"there is no database at {source_path}")
            source = sqlite3.connect(source_path, timeout=30)
            target = sqlite3.connect(partial)
            try:
                source.backup(target)
                if target.execute("PRAGMA integrity_check").fetchone()[0] != "ok":
                    raise ServiceError("the copy fails SQLite's integrity check")
            finally:
                target.close()
                source.close()
        else:
            done = subprocess.run(["pg_dump", "--format=custom", "--no-owner", f"--file={partial}",
                                   _libpq_url(database_url)], capture_output=True, text=True)
            if done.returncode != 0:
                raise ServiceError(f"pg_dump failed: {done.stderr.strip()}")
        os.replace(partial, destination)
    finally:
        partial.unlink(missing_ok=True)


def _sqlite_in_use(path: Path) -> bool:
    shm = path.with_name(path.name + "-shm")
    if not shm.exists():
        return False
    with open(shm, "rb+") as handle:
        try:
            fcntl.lockf(handle, fcntl.LOCK_EX | fcntl.LOCK_NB, 1, _SQLITE_SHM_DMS_BYTE)
        except OSError:
            return True
        fcntl.lockf(handle, fcntl.LOCK_UN, 1, _SQLITE_SHM_DMS_BYTE)
    return False


def _postgres_sessions(database_url: str) -> int:
    engine = create_engine(database_url)
    try:
        with engine.connect() as connection:
            return connection.scalar(text(
                "SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() AND pid <> pg_backend_pid()"
            ))
    finally:
        engine.dispose()


def restore(database_url: str, source: Path) -> None:
    """Replace the database with the backup at ``source``; refused while the database is open."""
    source = Path(source)
    if not source.is_file():
        raise ServiceError(f"there is no backup at {source}")
    target_path = _sqlite_path(database_url)
    if target_path is not None:
        if _sqlite_in_use(target_path):
            raise ServiceError(f"{target_path} is in use: stop every server and sender that uses it, then restore")
        check = sqlite3.connect(f"file:{source}?mode=ro", uri=True)
        try:
            if check.execute("PRAGMA integrity_check").fetchone()[0] != "ok":
                raise ServiceError(f"{source} fails SQLite's integrity check")
        finally:
            check.close()
        target_path.parent.mkdir(parents=True, exist_ok=True)
        partial = target_path.with_name(target_path.name + ".restoring")
        shutil.copyfile(source, partial)
        for leftover in ("-wal", "-shm"):
            target_path.with_name(target_path.name + leftover).unlink(missing_ok=True)
        os.replace(partial, target_path)
        return
    sessions = _postgres_sessions(database_url)
    if sessions:
        raise ServiceError(f"the database is in use ({sessions} other sessions): stop every server and sender, "
                           "then restore")
    done = subprocess.run(["pg_restore", "--clean", "--if-exists", "--no-owner", "--single-transaction",
                           f"--dbname={_libpq_url(database_url)}", str(source)], capture_output=True, text=True)
    if done.returncode != 0:
        raise ServiceError(f"pg_restore failed: {done.stderr.strip()}")
