# Every target creates .venv and installs into it when needed (idempotent).
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-dev

.PHONY: install plan test lint bench clean

$(PY):
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)

# The main job on embedded defaults: generate the paper's layout and plan it.
plan: $(STAMP)
	mkdir -p out
	$(VENV)/bin/uavwpt generate --iotds 500 --centers 100 --seed 1 -o out/layout.json
	$(VENV)/bin/uavwpt plan out/layout.json --method heuristic --time-limit 1 \
		-o out/plan.json --plot out/map.png

test: $(STAMP)
	$(PY) -m pytest

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check uavwpt tests || true

$(VENV)/.installed-bench: $(STAMP)
	$(PY) -m pip install -q -e '.[dev,bench]'
	touch $@

bench: $(VENV)/.installed-bench
	$(VENV)/bin/uavwpt bench routing -o docs/benchmarks-routing.md

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache
