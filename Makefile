# make install - create .venv if needed, install, and compile the integrator into numba's cache
# make run   - install, warm, migrate and seed, serve at http://127.0.0.1:8000
#              (another address: make run HOST=0.0.0.0 PORT=8010)
# make test-fast - the developer's loop: core and API tests on SQLite, in parallel; no server
#              processes, no browser, no PostgreSQL, no long sweeps or whole-document walks
#              (marked thorough; about a minute and a half)
# make test  - create .venv if needed, install, run the whole test suite in parallel (both
#              databases, the real browser); TEST_WORKERS processes (default: one per core)
# make screenshots - the README's screenshots in docs/screenshots/, taken by the browser tests
# make docs-examples - replay every request shown in README.md and docs/ against a fresh
#              server and write the live answers in (tests/docs/test_examples.py checks them)
# make bench - throughput of POST /api/v1/assessments against GET /healthz, for 1 and 2
#              workers on SQLite and PostgreSQL (BENCH_WORKERS, BENCH_DATABASES)
# make validate - the drop in MuJoCo against the simulation and the analytic model; writes
#              docs/validation.md (a few minutes; rerun whenever the physics changes)

PYTHON_FOR_VENV ?= python3
VENV := .venv
PYTHON := $(VENV)/bin/python
# Reinstall only when the package definition changes; the source is installed editable.
INSTALLED := $(VENV)/.installed
HOST ?= 127.0.0.1
PORT ?= 8000
TEST_WORKERS ?= auto
PYTEST := $(PYTHON) -m pytest -n $(TEST_WORKERS) --dist worksteal
BENCH_WORKERS ?= 1 2
# 'sqlite' is a temporary file; a PostgreSQL URL names the server the bench makes a temporary database on.
BENCH_DATABASES ?= sqlite postgresql+psycopg://postgres@127.0.0.1:5432/test

.PHONY: install warm run test test-fast screenshots docs-examples bench validate

$(PYTHON):
	$(PYTHON_FOR_VENV) -m venv $(VENV)

$(INSTALLED): pyproject.toml | $(PYTHON)
	$(PYTHON) -m pip install --quiet -e '.[test]'
	touch $(INSTALLED)

install: warm

# numba keeps the compiled integrator in __pycache__ beside its source and compiles again
# only when the source changes; with a full cache this takes a second or two.
warm: $(INSTALLED)
	$(PYTHON) -m rollover_core warm

run: warm
	$(VENV)/bin/rollover serve --host $(HOST) --port $(PORT)

test: warm
	$(PYTEST) --durations=15

test-fast: warm
	$(PYTEST) tests/core tests/api tests/docs -m "not postgresql and not thorough"

screenshots: $(INSTALLED)
	rm -rf test-artifacts/readme
	$(PYTHON) -m pytest tests/browser -q
	cp test-artifacts/readme/*.png docs/screenshots/

docs-examples: $(INSTALLED)
	$(PYTHON) tools/docs_examples.py

bench: $(INSTALLED)
	$(PYTHON) bench/bench_service.py --workers $(BENCH_WORKERS) $(addprefix --database-url ,$(BENCH_DATABASES))

validate: $(INSTALLED)
	$(PYTHON) bench/validate.py
