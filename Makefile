# Heapseg: `make run` serves the workbench, `make test` passes every test; each does its own set-up.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.setup-stamp

FRONTEND := frontend
DIST := $(FRONTEND)/dist/index.html
FRONTEND_SRC := $(shell find $(FRONTEND)/src -type f 2>/dev/null) $(FRONTEND)/index.html \
	$(FRONTEND)/package.json $(FRONTEND)/package-lock.json $(FRONTEND)/tsconfig.json $(FRONTEND)/vite.config.ts
CHROMIUM ?= /usr/bin/chromium

.PHONY: setup run test lint fmt bench clean frontend chromium e2e messages

setup: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	@touch $(STAMP)

frontend: $(DIST)

$(FRONTEND)/node_modules/.package-lock.json: $(FRONTEND)/package-lock.json
	cd $(FRONTEND) && npm ci --no-audit --no-fund

$(DIST): $(FRONTEND_SRC) $(FRONTEND)/node_modules/.package-lock.json
	cd $(FRONTEND) && npm run build

messages: setup  # regenerate frontend/src/generated/ (messages.ts from server/messages.py, rest.ts from the REST routes)
	$(BIN)/python -m heapseg.server.tsgen

chromium:
	@test -x $(CHROMIUM) || (apt-get update && apt-get install -y chromium)

run: setup frontend
	$(BIN)/heapseg serve --scene scenes/paper-heap.yaml --strategy strategies/strategy-1.yaml

test: setup frontend chromium
	$(BIN)/python -m pytest
	cd $(FRONTEND) && CHROMIUM=$(CHROMIUM) node --test --test-concurrency=1 e2e/

e2e: setup frontend chromium
	cd $(FRONTEND) && CHROMIUM=$(CHROMIUM) node --test --test-concurrency=1 e2e/

lint: setup
	$(BIN)/ruff check backend tests bench
	$(BIN)/ruff format --check backend tests bench
	$(BIN)/mypy
	cd $(FRONTEND) && npx tsc --noEmit

fmt: setup
	$(BIN)/ruff format backend tests bench
	$(BIN)/ruff check --fix backend tests bench

bench: setup frontend chromium
	$(BIN)/python bench/look_speed.py
	$(BIN)/python bench/look_accuracy.py
	$(BIN)/python bench/episode_speed.py
	$(BIN)/python bench/ui_rates.py
	$(BIN)/python bench/evaluate_scaling.py
	$(BIN)/python bench/paper_findings.py

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache
