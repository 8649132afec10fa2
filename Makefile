# The README's two commands: `make all` (main job) and `make test` (the test suite).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin

.PHONY: all test venv install install-dev system-tools derive bench clean

all: install derive

test: system-tools install-dev
	$(BIN)/ruff check rom tests benchmarks
	$(BIN)/pytest -q

# External tools the tests run for real (XFOIL under a virtual display).  Installed from
# Debian when missing and we are root; otherwise their tests skip with a message (and fail
# under CI=true).
system-tools:
	@if ! command -v xfoil >/dev/null || ! command -v xvfb-run >/dev/null; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq xfoil xvfb xauth; \
	  else echo "note: xfoil/xvfb missing and not root: their tests will be skipped"; fi; \
	fi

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
