# Software of every rule: the project package and its dependencies (pyproject.toml).
# Used with `snakemake --sdm conda`; the Makefile's .venv provides the same locally.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - ../..
