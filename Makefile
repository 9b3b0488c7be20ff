# Heapseg: `make run` serves the workbench, `make test` passes every test; each does its own set-up.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.setup-stamp

.PHONY: setup run test lint fmt bench clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	@touch $(STAMP)

run: setup
	$(BIN)/heapseg look scenes/paper-heap.yaml

test: setup
	$(BIN)/python -m pytest

lint: setup
	$(BIN)/ruff check backend tests bench
	$(BIN)/ruff format --check backend tests bench
	$(BIN)/mypy

fmt: setup
	$(BIN)/ruff format backend tests bench
	$(BIN)/ruff check --fix backend tests bench

bench: setup
	$(BIN)/python bench/look_speed.py
	$(BIN)/python bench/look_accuracy.py

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache
