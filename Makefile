# Every target creates .venv and installs into it when needed (idempotent).
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-dev

.PHONY: install serve plan test lint bench openapi lock loadtest clean

$(PY):
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

# torch (CPU build, 2.13.0) for training, export and their tests; the service does not need it
$(VENV)/.installed-train: $(STAMP)
	$(PY) -m pip install -q -e '.[dev,train]'
	touch $@

install: $(STAMP)

# The main job on embedded defaults: the service on 127.0.0.1:8000, jobs in-process.
serve: $(STAMP)
	$(VENV)/bin/uavwpt warm-up
	$(VENV)/bin/uavwpt serve --host 127.0.0.1 --port 8000

# Generate the paper's layout and plan it from the command line.
plan: $(STAMP)
	mkdir -p out
	$(VENV)/bin/uavwpt generate --iotds 500 --centers 100 --seed 1 -o out/layout.json
	$(VENV)/bin/uavwpt plan out/layout.json --method heuristic --time-limit 1 \
		-o out/plan.json --plot out/map.png

test: $(VENV)/.installed-train
	$(PY) -m pytest

# ruff's rules and its format over the tree, mypy (pyproject.toml) over the whole package;
# any of them failing fails the target (CI runs it before the tests)
lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy

$(VENV)/.installed-bench: $(STAMP)
	$(PY) -m pip install -q -e '.[dev,bench]'
	touch $@

bench: $(VENV)/.installed-bench
	$(VENV)/bin/uavwpt bench core -o docs/bench-core.md
	$(VENV)/bin/uavwpt bench routing --instances 4 -o docs/bench-routing.md
	$(VENV)/bin/uavwpt bench service -o docs/bench-service.md

openapi: $(STAMP)
	$(VENV)/bin/uavwpt openapi -o openapi.yaml

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache

# the image's pinned, hashed dependencies (pip-tools)
lock: $(STAMP)
	$(PY) -m pip install -q pip-tools
	PIP_CONSTRAINT= $(VENV)/bin/pip-compile --quiet --generate-hashes --strip-extras \
	    --no-emit-index-url --no-emit-find-links -o docker/requirements.lock pyproject.toml

# locust against a local API: 48 and 96 clients, 60 s each, and three hostile requests
loadtest: $(STAMP)
	$(PY) -m pip install -q -e '.[bench]'
	$(VENV)/bin/uavwpt bench load -o docs/bench-load.md
