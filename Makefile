# The README's two commands: `make all` (main job) and `make test` (the test suite).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin

.PHONY: all test venv install install-dev derive bench clean

all: install derive

test: install-dev
	$(BIN)/ruff check rom tests benchmarks
	$(BIN)/pytest -q

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

venv: $(BIN)/python

install: venv
	$(BIN)/pip install -q -e .

install-dev: venv
	$(BIN)/pip install -q -e '.[dev]'

derive:
	$(BIN)/rom derive --all --out results/derived

bench: install-dev
	$(BIN)/python benchmarks/bench_derive.py

clean:
	rm -rf results/derived .pytest_cache
