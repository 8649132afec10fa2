# The README's two commands: `make all` (main job) and `make test` (the test suite).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin

SNAKEMAKE := $(BIN)/snakemake

.PHONY: all test plan venv install install-dev lock system-tools workflow-checks bench clean

# Your own configuration on top of config/config.yaml: make all CONFIG=my.yaml
CONFIG ?=
CONFIGFILE := $(if $(CONFIG),--configfile $(CONFIG))

# The main job: every figure and table from the shipped polar, then the HTML report. One run at
# a time; after a crash (kill -9, power loss) it resumes (workflow/run_workflow.sh).
all: install
	SNAKEMAKE=$(SNAKEMAKE) workflow/run_workflow.sh --cores 2 $(CONFIGFILE)
	@if [ ! -f results/report.html ] || [ -n "$$(find results -newer results/report.html -type f | head -1)" ]; then \
	  $(SNAKEMAKE) --report results/report.html $(CONFIGFILE); else echo "report up to date"; fi
	@echo "report: results/report.html"

# What `make all` would run and what it would cost, before it runs: results/plan/plan.md, .html
plan: install
	$(BIN)/python workflow/plan_report.py --out results/plan $(CONFIGFILE)

test: system-tools install-dev
	$(BIN)/ruff check rom cfd_cases tests benchmarks workflow/scripts workflow/plan_report.py
	$(MAKE) workflow-checks
	$(BIN)/pytest -q -n 2 --dist loadfile --durations=15  # both cores; the 15 slowest tests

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
	@echo "== .test configuration with a tiny URANS campaign (real OpenFOAM), for real"
	$(SNAKEMAKE) --cores 2 --quiet rules --configfile .test/config/config.yaml .test/config/cfd.yaml

# External tools the tests run for real: XFOIL (under a virtual display), OpenFOAM v1912,
# Chromium (the report's screenshot) and Slurm (a one-node cluster for the SLURM profile, with
# and without its accounting database, slurmdbd on MariaDB).
# Installed from Debian when missing and we are root; otherwise their tests skip with a
# message (and fail under CI=true).
system-tools:
	@if ! command -v xfoil >/dev/null || ! command -v xvfb-run >/dev/null || ! command -v pimpleFoam >/dev/null || ! command -v chromium >/dev/null || ! command -v sbatch >/dev/null || ! command -v slurmdbd >/dev/null || ! command -v mariadbd >/dev/null; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq xfoil xvfb xauth openfoam chromium slurm-wlm munge slurmdbd mariadb-server; \
	  else echo "note: xfoil/xvfb/openfoam/chromium/slurm missing and not root: their tests will be skipped"; fi; \
	fi

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

venv: $(BIN)/python

install: $(VENV)/.installed

install-dev: $(VENV)/.installed-dev

# the environment from the lock files (exact versions; `make lock` rewrites them from
# pyproject.toml), the project itself editable on top; re-installed when they change
$(VENV)/.installed: pyproject.toml requirements/main.txt | $(BIN)/python
	$(BIN)/pip install -q -r requirements/main.txt
	$(BIN)/pip install -q --no-deps -e .
	touch $@

$(VENV)/.installed-dev: pyproject.toml requirements/dev.txt | $(BIN)/python
	$(BIN)/pip install -q -r requirements/dev.txt
	$(BIN)/pip install -q --no-deps -e .
	touch $@ $(VENV)/.installed

# one command to update the pins: pip resolves pyproject.toml's dependencies afresh
lock: | $(BIN)/python
	$(BIN)/python requirements/compile.py

bench: install-dev
	$(BIN)/python benchmarks/bench_derive.py
	$(BIN)/python benchmarks/bench_predict.py
	$(BIN)/python benchmarks/bench_simulate.py
	$(BIN)/python benchmarks/bench_validation.py
	$(BIN)/python benchmarks/bench_finite_amplitude.py
	$(BIN)/python benchmarks/bench_workflow.py
	$(BIN)/python benchmarks/bench_reference_models.py

clean:
	rm -rf results/derived results/verification results/report .test/results .pytest_cache
