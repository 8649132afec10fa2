# Software of every rule: the project package and its dependencies at the versions of the lock
# file (requirements/main.txt, written by `make lock`), as `make all` installs them into .venv.
# Used with `snakemake --sdm conda`; OpenFOAM and XFOIL are system packages (README.md).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r ../../requirements/main.txt
      - --no-deps -e ../..
