#!/usr/bin/env bash
# The main job's runner (`make all`): snakemake with the given arguments, one run at a time in
# this directory, resuming after a crash.
#   workflow/run_workflow.sh [snakemake arguments...]
# * A second run while one is going stops at once with a message (exit 75), instead of failing
#   later on Snakemake's lock.
# * A Snakemake lock left by a killed run (no Snakemake process runs in this directory) is
#   cleared with `snakemake --unlock`; files a killed job left half-written are redone
#   (the default profile asks for rerun-incomplete).
set -euo pipefail
cd "$(dirname "$0")/.."
SNAKEMAKE=${SNAKEMAKE:-.venv/bin/snakemake}
mkdir -p .snakemake
exec 9>.snakemake/run_workflow.lock
if ! flock -n 9; then
  echo "make all: another run of the workflow is going on in $PWD; wait for it to finish" \
       "(or stop it) and run make all again" >&2
  exit 75
fi
if [ -n "$(ls -A .snakemake/locks 2>/dev/null)" ]; then
  here=$(pwd -P)
  running=no
  for pid in $(pgrep -f 'bin/snakemake' || true); do
    if [ "$pid" != "$$" ] && [ "$(readlink "/proc/$pid/cwd" 2>/dev/null)" = "$here" ]; then
      running=yes
    fi
  done
  if [ "$running" = yes ]; then
    echo "make all: a Snakemake process (started by hand) is running in $PWD; wait for it" >&2
    exit 75
  fi
  echo "make all: clearing the lock of an interrupted run (no Snakemake process runs here)"
  "$SNAKEMAKE" --unlock "$@" >/dev/null
fi
"$SNAKEMAKE" "$@" 9>&-
