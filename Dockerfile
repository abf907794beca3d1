# The rollover assessment service. Build: docker build -t rollover .
# Run:   docker run -p 8000:8000 -e ROLLOVER_SECRET_KEY=... -v rollover-data:/srv/rollover/var rollover
# A site with PostgreSQL and several workers: compose.yaml.
# The container migrates and seeds its database on start (rollover serve), and runs
# ROLLOVER_WORKERS worker processes (1 on the built-in SQLite database).
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1

# Pango, HarfBuzz and fonts for the PDF reports (WeasyPrint).
RUN apt-get update \
    && apt-get install -y --no-install-recommends \
        libpango-1.0-0 libpangoft2-1.0-0 libharfbuzz0b fonts-dejavu-core \
    && rm -rf /var/lib/apt/lists/*

RUN useradd --create-home --uid 10001 --shell /usr/sbin/nologin rollover

WORKDIR /srv/rollover
COPY pyproject.toml README.md alembic.ini ./
COPY rollover_core ./rollover_core
COPY app ./app
COPY charts ./charts
COPY migrations ./migrations
COPY templates ./templates
# The integrator's machine code is compiled here, into numba's cache, so that the first
# towing request after the container starts does not wait some 25 s for it. The cache is
# keyed by the CPU: on a different kind of machine each process compiles once at start,
# and /readyz answers 503 until it has.
ENV NUMBA_CACHE_DIR=/srv/rollover/numba-cache
RUN pip install . \
    && PYTHONPATH=/srv/rollover python -m rollover_core warm \
    && mkdir -p var \
    && chown -R rollover:rollover var numba-cache

# The application reads its templates and migrations beside its packages, so the source
# tree in the working directory is the one imported (the install provides the
# dependencies and the rollover command).
ENV PYTHONPATH=/srv/rollover \
    ROLLOVER_ENVIRONMENT=production \
    ROLLOVER_DATABASE_URL=sqlite:////srv/rollover/var/rollover.db \
    ROLLOVER_WORKERS=1 \
    ROLLOVER_LOG_FORMAT=json

USER rollover
VOLUME ["/srv/rollover/var"]
EXPOSE 8000

# Healthy once ready: warmed up and the database reachable (/healthz is liveness only).
HEALTHCHECK --interval=30s --timeout=5s --start-period=60s --retries=3 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/readyz', timeout=4).status == 200 else 1)"]

# The number of workers comes from ROLLOVER_WORKERS.
CMD ["rollover", "serve", "--host", "0.0.0.0", "--port", "8000"]
