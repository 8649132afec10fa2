# Continuous integration in the Snakemake workflow catalog's style: lint and formatting of the
# workflow, the dry-run plan as the job summary and an artifact, and the small .test
# configuration for real. tests/test_ci_workflow.py runs every `run:` step below on each
# `make test`, so what this file promises is what the test suite checks.
name: CI

on:
  push:
    branches: [main]
  pull_request:

jobs:
  linting:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install
        run: make install-dev
      - name: Snakemake lint
        run: .venv/bin/snakemake --lint
      - name: Python lint
        run: .venv/bin/ruff check rom cfd_cases tests benchmarks workflow/scripts workflow/plan_report.py

  formatting:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install
        run: make install-dev
      - name: Snakefmt
        run: .venv/bin/snakefmt --check Snakefile workflow/rules

  plan:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install
        run: make install-dev
      - name: Plan (what a build would run, with its CPU and wall-time estimates)
        run: make plan
      - name: Job summary
        run: cat results/plan/plan.md >> "$GITHUB_STEP_SUMMARY"
      - uses: actions/upload-artifact@v4
        with:
          name: plan
          path: results/plan/

  run-workflow:
    runs-on: ubuntu-latest
    needs: [linting, formatting]
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install
        run: make install-dev
      - name: The .test configuration, for real
        run: .venv/bin/snakemake --cores 2 --quiet rules --configfile .test/config/config.yaml
