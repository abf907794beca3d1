"""Logging: JSON lines or text (``ROLLOVER_LOG_FORMAT``), with the request id on every record.

``rollover serve`` hands :func:`logging_config` to uvicorn, which applies it in every worker
process, so uvicorn's own messages come out in the same format as ours.
"""

from __future__ import annotations

import contextvars
import logging
from datetime import datetime, timezone
from typing import Any

import orjson

REQUEST_LOGGER = "rollover.request"

current_request_id: contextvars.ContextVar[str | None] = contextvars.ContextVar("rollover_request_id", default=None)

# Attributes every LogRecord has; anything else on a record was passed in ``extra``.
_STANDARD_ATTRIBUTES = set(vars(logging.makeLogRecord({}))) | {"message", "asctime", "taskName", "color_message"}


class RequestIdFilter(logging.Filter):
    """Puts the id of the request being handled (if any) on every record."""

    def filter(self, record: logging.LogRecord) -> bool:
        if not hasattr(record, "request_id"):
            record.request_id = current_request_id.get()
        return True


class JsonFormatter(logging.Formatter):
    """One JSON object per line: time, level, logger, message, pid, and the record's extras."""

    def format(self, record: logging.LogRecord) -> str:
        event: dict[str, Any] = {
            "time": datetime.fromtimestamp(record.created, timezone.utc).isoformat(timespec="milliseconds"),
            "level": record.levelname.lower(),
            "logger": record.name,
            "message": record.getMessage(),
            "pid": record.process,
        }
        for key, value in vars(record).items():
            if key not in _STANDARD_ATTRIBUTES and not key.startswith("_") and value is not None:
                event[key] = value
        if record.exc_info:
            event["exception"] = self.formatException(record.exc_info)
        return orjson.dumps(event, default=str).decode()


class TextFormatter(logging.Formatter):
    """A line for people; a request's fields follow its message as key=value."""

    def __init__(self) -> None:
        super().__init__("%(asctime)s %(levelname)s [%(process)d] %(name)s: %(message)s")

    def format(self, record: logging.LogRecord) -> str:
        line = super().format(record)
        extras = [
            f"{key}={value}"
            for key, value in vars(record).items()
            if key not in _STANDARD_ATTRIBUTES and not key.startswith("_") and value is not None
        ]
        return " ".join([line, *extras]) if extras else line


def logging_config(log_format: str, level: str = "info") -> dict[str, Any]:
    """A ``logging.config.dictConfig`` for the service and uvicorn, in one format."""
    formatter = "app.logs.JsonFormatter" if log_format == "json" else "app.logs.TextFormatter"
    handler = {"class": "logging.StreamHandler", "formatter": "default", "filters": ["request_id"],
               "stream": "ext://sys.stderr"}
    level = level.upper()
    return {
        "version": 1,
        "disable_existing_loggers": False,
        "filters": {"request_id": {"()": "app.logs.RequestIdFilter"}},
        "formatters": {"default": {"()": formatter}},
        "handlers": {"default": handler},
        "loggers": {
            "": {"handlers": ["default"], "level": level},
            "uvicorn": {"handlers": [], "level": level, "propagate": True},
            "uvicorn.error": {"handlers": [], "level": level, "propagate": True},
            # Our request events replace uvicorn's access log.
            "uvicorn.access": {"handlers": [], "level": "WARNING", "propagate": False},
            # The webhook sender logs each delivery itself; httpx would add a line per request.
            "httpx": {"handlers": [], "level": "WARNING", "propagate": True},
        },
    }


def configure_process_logging(log_format: str, level: str = "info") -> None:
    """For commands that run without uvicorn (``rollover webhooks run``)."""
    import logging.config

    logging.config.dictConfig(logging_config(log_format, level))
