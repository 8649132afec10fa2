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
# Is a Snakemake process (the program itself, not a shell that names it) running in this
# directory?
snakemake_running_here() {
  local here d args
  here=$(pwd -P)
  for d in /proc/[0-9]*; do
    [ "${d#/proc/}" = "$$" ] && continue
    [ "$(readlink "$d/cwd" 2>/dev/null)" = "$here" ] || continue
    mapfile -d '' -t args < "$d/cmdline" 2>/dev/null || continue
    # a process that is exiting (a killed run's job) has an empty command line
    [ "${#args[@]}" -gt 0 ] || continue
    args+=("" "")  # the program alone: no arguments to look at
    case " ${args[0]##*/} ${args[1]##*/} ${args[2]} " in
      " snakemake "* | *" python"*" snakemake "* | *" -m snakemake ") return 0 ;;
    esac
  done
  return 1
}

if [ -n "$(ls -A .snakemake/locks 2>/dev/null)" ]; then
  if snakemake_running_here; then
    echo "make all: a Snakemake process (started by hand) is running in $PWD; wait for it" >&2
    exit 75
  fi
  echo "make all: clearing the lock of an interrupted run (no Snakemake process runs here)"
  "$SNAKEMAKE" --unlock "$@" >/dev/null
fi
# a config file that is not YAML: its file, line and column (Snakemake's message names neither)
PYTHON=$(dirname "$(command -v "$SNAKEMAKE")")/python
[ -x "$PYTHON" ] || PYTHON=python3
"$PYTHON" -m rom.config_files "$@" || exit 2
"$SNAKEMAKE" "$@" 9>&-
