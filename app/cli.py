"""The ``rollover`` command: serve, migrate, and create API keys and users."""

from __future__ import annotations

import argparse
import getpass
import os
import signal
import sys
import tempfile
import threading
from contextlib import contextmanager
from pathlib import Path

from app.services.errors import ServiceError
from app.settings import get_settings


LOG_LEVELS = ["critical", "error", "warning", "info", "debug"]


def _worker_count(text: str) -> int:
    count = int(text)
    if count < 1:
        raise argparse.ArgumentTypeError("must be at least 1")
    return count


def _session_factory():
    from app.db import create_db_engine, create_session_factory

    settings = get_settings()
    engine = create_db_engine(settings.database_url, sqlite_busy_timeout_ms=settings.sqlite_busy_timeout_ms)
    return engine, create_session_factory(engine)


def _cli_actor():
    from app.services.actors import Actor

    return Actor.system(f"cli:{getpass.getuser()}")


@contextmanager
def _metrics_directory():
    """Where the worker processes keep their metrics for /metrics to add up.

    prometheus-client's multiprocess mode reads the variable when it is first imported, so
    it is set here, before anything imports the app, and the worker processes inherit it.
    A directory given by the deployment is kept; one made here is removed at the end.
    """
    if os.environ.get("PROMETHEUS_MULTIPROC_DIR"):
        yield
        return
    with tempfile.TemporaryDirectory(prefix="rollover-metrics-") as directory:
        os.environ["PROMETHEUS_MULTIPROC_DIR"] = directory
        try:
            yield
        finally:
            del os.environ["PROMETHEUS_MULTIPROC_DIR"]


def cmd_serve(args: argparse.Namespace) -> int:
    import uvicorn

    from app.logs import logging_config
    from app.migrate import upgrade_database
    from app.server import UnsafeToServe, check_safe_to_serve, uvicorn_options

    settings = get_settings()
    try:
        check_safe_to_serve(settings, args.host)
    except UnsafeToServe as error:
        print(f"rollover: {error}", file=sys.stderr)
        return 2
    workers = args.workers or settings.workers
    with _metrics_directory():
        # Migrating also seeds: the trailer catalogue is a data migration.
        upgrade_database(settings.database_url)
        from app.webhook_sender import SenderThread

        sender = SenderThread(settings).start() if settings.webhook_sender else None
        try:
            # An import string, so that each worker process builds its own app (and engine).
            uvicorn.run(
                "app.main:create_app", factory=True, host=args.host, port=args.port, workers=workers,
                log_config=logging_config(settings.log_format, args.log_level), log_level=args.log_level,
                access_log=False, **uvicorn_options(settings),
            )
        finally:
            if sender is not None:
                sender.stop()
    return 0


def cmd_webhooks_run(args: argparse.Namespace) -> int:
    from app.logs import configure_process_logging
    from app.webhook_sender import sender_for

    settings = get_settings()
    configure_process_logging(settings.log_format, args.log_level)
    sender, dispose = sender_for(settings)
    stop = threading.Event()
    for signal_number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signal_number, lambda *_: stop.set())
    try:
        sender.run(stop, settings.webhook_poll_seconds)
    finally:
        dispose()
    return 0


def cmd_db_upgrade(args: argparse.Namespace) -> int:
    from app.migrate import upgrade_database

    upgrade_database(get_settings().database_url, args.revision)
    print(f"database at revision {args.revision}")
    return 0


def cmd_db_backup(args: argparse.Namespace) -> int:
    from app.backup import backup

    backup(get_settings().database_url, args.path)
    print(f"backed up to {args.path}")
    return 0


def cmd_db_restore(args: argparse.Namespace) -> int:
    from app.backup import restore

    restore(get_settings().database_url, args.path)
    print(f"restored from {args.path}; `rollover db upgrade` (or serve) brings it to this version's schema")
    return 0


def cmd_api_key_create(args: argparse.Namespace) -> int:
    from app.services.auth import create_api_key

    engine, session_factory = _session_factory()
    try:
        with session_factory.begin() as session:
            created = create_api_key(session, name=args.name, role=args.role, actor=_cli_actor(),
                                     for_user=args.for_user)
            key = created.key
    finally:
        engine.dispose()
    person = f" for {args.for_user}" if args.for_user else ""
    print(f"Created API key {args.name!r} with role {args.role}{person}. It is shown only now; keep it safe:")
    print(key)
    return 0


def cmd_api_key_revoke(args: argparse.Namespace) -> int:
    from app.services.auth import revoke_api_key

    engine, session_factory = _session_factory()
    try:
        with session_factory.begin() as session:
            revoke_api_key(session, name=args.name, actor=_cli_actor())
    finally:
        engine.dispose()
    seconds = get_settings().api_key_cache_seconds
    print(f"Revoked API key {args.name!r}; running servers refuse it within {seconds:g} s.")
    return 0


def _read_password(args: argparse.Namespace) -> str:
    if args.password_stdin:
        return sys.stdin.readline().rstrip("\r\n")
    if args.password is not None:
        return args.password
    first = getpass.getpass("Password: ")
    if getpass.getpass("Repeat the password: ") != first:
        raise ServiceError("the passwords differ")
    return first


def cmd_user_create(args: argparse.Namespace) -> int:
    from app.services.auth import create_user

    password = _read_password(args)
    engine, session_factory = _session_factory()
    try:
        with session_factory.begin() as session:
            create_user(session, username=args.name, role=args.role, password=password, actor=_cli_actor())
    finally:
        engine.dispose()
    print(f"Created user {args.name!r} with role {args.role}.")
    return 0


def cmd_user_password(args: argparse.Namespace) -> int:
    from app.services.auth import change_password

    password = _read_password(args)
    engine, session_factory = _session_factory()
    try:
        with session_factory.begin() as session:
            change_password(session, username=args.name, password=password, actor=_cli_actor())
    finally:
        engine.dispose()
    print(f"Changed the password of {args.name!r}; their sessions have ended.")
    return 0


def cmd_user_disable(args: argparse.Namespace) -> int:
    from app.services.auth import disable_user

    engine, session_factory = _session_factory()
    try:
        with session_factory.begin() as session:
            disable_user(session, username=args.name, actor=_cli_actor())
    finally:
        engine.dispose()
    print(f"Disabled user {args.name!r}; their sessions have ended.")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="rollover", description="Rollover assessment service")
    commands = parser.add_subparsers(dest="command", required=True)

    serve = commands.add_parser("serve", help="migrate and seed the database, then serve HTTP")
    serve.add_argument("--host", default="127.0.0.1")
    serve.add_argument("--port", type=int, default=8000)
    serve.add_argument("--log-level", default="info", choices=LOG_LEVELS)
    serve.add_argument(
        "--workers", type=_worker_count, default=None, metavar="N",
        help="worker processes (default: ROLLOVER_WORKERS, else 1); more than one wants PostgreSQL",
    )
    serve.set_defaults(handler=cmd_serve)

    webhooks = commands.add_parser("webhooks", help="decision webhooks").add_subparsers(
        dest="webhooks_command", required=True
    )
    run_sender = webhooks.add_parser(
        "run", help="run the webhook sender on its own (with ROLLOVER_WEBHOOK_SENDER=false for the servers)"
    )
    run_sender.add_argument("--log-level", default="info", choices=LOG_LEVELS)
    run_sender.set_defaults(handler=cmd_webhooks_run)

    db = commands.add_parser("db", help="database maintenance").add_subparsers(dest="db_command", required=True)
    upgrade = db.add_parser("upgrade", help="apply the migrations (and the seed data)")
    upgrade.add_argument("revision", nargs="?", default="head")
    upgrade.set_defaults(handler=cmd_db_upgrade)
    backup = db.add_parser("backup", help="a consistent copy of the database, also while servers write to it")
    backup.add_argument("path", type=Path, help="the backup file to write (must not exist)")
    backup.set_defaults(handler=cmd_db_backup)
    restore = db.add_parser("restore", help="replace the database with a backup; refused while it is in use")
    restore.add_argument("path", type=Path, help="a file written by rollover db backup")
    restore.set_defaults(handler=cmd_db_restore)

    api_key = commands.add_parser("api-key", help="API keys").add_subparsers(dest="api_key_command", required=True)
    create_key = api_key.add_parser("create", help="create a key; it is printed once, on the last line")
    create_key.add_argument("name")
    create_key.add_argument("--role", required=True, choices=["booking", "approver", "admin"])
    create_key.add_argument(
        "--for", dest="for_user", metavar="USER", default=None,
        help="the user the key acts for (needed for approver and admin keys): nobody decides, with "
        "their own key, what they created on the pages, nor the reverse",
    )
    create_key.set_defaults(handler=cmd_api_key_create)
    revoke_key = api_key.add_parser("revoke", help="revoke a key by name")
    revoke_key.add_argument("name")
    revoke_key.set_defaults(handler=cmd_api_key_revoke)

    user = commands.add_parser("user", help="user accounts for the pages").add_subparsers(
        dest="user_command", required=True
    )
    create_user = user.add_parser("create", help="create a user; prompts for the password")
    create_user.add_argument("name")
    create_user.add_argument("--role", required=True, choices=["planner", "approver", "admin"])
    source = create_user.add_mutually_exclusive_group()
    source.add_argument("--password-stdin", action="store_true", help="read the password from standard input")
    source.add_argument("--password", help="the password (visible to other users of this machine)")
    create_user.set_defaults(handler=cmd_user_create)
    password = user.add_parser("password", help="set a new password; ends the user's sessions")
    password.add_argument("name")
    source = password.add_mutually_exclusive_group()
    source.add_argument("--password-stdin", action="store_true", help="read the password from standard input")
    source.add_argument("--password", help="the password (visible to other users of this machine)")
    password.set_defaults(handler=cmd_user_password)
    disable = user.add_parser("disable", help="disable a user: no more logins, and their sessions end")
    disable.add_argument("name")
    disable.set_defaults(handler=cmd_user_disable)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except ServiceError as error:
        print(f"rollover: {error.message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
