# The README's two commands: `make all` (main job) and `make test` (the test suite).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin

SNAKEMAKE := $(BIN)/snakemake

.PHONY: all test venv install install-dev system-tools workflow-checks bench clean

# The main job: every figure and table from the shipped polar, then the HTML report.
all: install
	$(SNAKEMAKE) --cores 2
	$(SNAKEMAKE) --report results/report.html
	@echo "report: results/report.html"

test: system-tools install-dev
	$(BIN)/ruff check rom tests benchmarks workflow/scripts
	$(MAKE) workflow-checks
	$(BIN)/pytest -q

# Lint, format check, dry runs (their job summaries are the CI report) and the small .test
# configuration for real.
workflow-checks:
	$(SNAKEMAKE) --lint
	$(BIN)/snakefmt --check Snakefile workflow/rules
	@echo "== dry run: default configuration"
	$(SNAKEMAKE) -n --quiet rules
	@echo "== dry run: .test configuration"
	$(SNAKEMAKE) -n --quiet rules --configfile .test/config/config.yaml
	@echo "== .test configuration, for real"
	$(SNAKEMAKE) --cores 2 --quiet rules --configfile .test/config/config.yaml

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

bench: install-dev
	$(BIN)/python benchmarks/bench_derive.py
	$(BIN)/python benchmarks/bench_predict.py
	$(BIN)/python benchmarks/bench_simulate.py

clean:
	rm -rf results/derived results/verification results/report .test/results .pytest_cache
