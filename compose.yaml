# A site: the rollover service with PostgreSQL, the documented way to run one.
#
#   export ROLLOVER_SECRET_KEY=... POSTGRES_PASSWORD=... ROLLOVER_METRICS_TOKEN=...
#   docker compose up -d --build
#
# The secrets come from the environment (or an .env file beside this file) and nothing
# starts without them. POSTGRES_PASSWORD goes into a URL: use letters, digits and -._~ only.
# The service migrates and seeds the database on start; PostgreSQL keeps it in the
# rollover-db volume. TLS ends at the load balancer in front of port 8000.
name: rollover

services:
  rollover:
    build: .
    image: rollover:latest
    depends_on:
      db:
        condition: service_healthy
    ports:
      - "8000:8000"
    environment:
      ROLLOVER_ENVIRONMENT: production
      ROLLOVER_DATABASE_URL: "postgresql+psycopg://rollover:${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD}@db:5432/rollover"
      ROLLOVER_SECRET_KEY: "${ROLLOVER_SECRET_KEY:?set ROLLOVER_SECRET_KEY}"
      ROLLOVER_METRICS_TOKEN: "${ROLLOVER_METRICS_TOKEN:?set ROLLOVER_METRICS_TOKEN (Prometheus sends it as a Bearer token)}"
      ROLLOVER_WORKERS: "${ROLLOVER_WORKERS:-2}"
      ROLLOVER_LOG_FORMAT: json
      ROLLOVER_SESSION_COOKIE_SECURE: "${ROLLOVER_SESSION_COOKIE_SECURE:-true}"
    healthcheck:
      # Healthy once ready (/readyz): the integrator is warmed up and the database answers.
      # /healthz is liveness only: 200 as soon as the process serves.
      test: ["CMD", "python", "-c", "import sys, urllib.request; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/readyz', timeout=4).status == 200 else 1)"]
      interval: 30s
      timeout: 5s
      retries: 3
      start_period: 30s
    restart: unless-stopped

  db:
    image: postgres:16
    environment:
      POSTGRES_DB: rollover
      POSTGRES_USER: rollover
      POSTGRES_PASSWORD: "${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD}"
    volumes:
      - rollover-db:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U rollover -d rollover"]
      interval: 5s
      timeout: 5s
      retries: 10
    restart: unless-stopped

volumes:
  rollover-db:
