"""A scratch copy of the project for tests that run or edit it as a user would.

The copy holds the project's files as checked out (edits included, ignored files left out),
this checkout's ``.venv``, and optionally a warm derivation cache; :func:`environment` makes
subprocesses import the copy's ``rom`` and ``cfd_cases`` (not the checkout's editable install).
Tests that edit files (tests/test_dag.py) or write ``results/`` (tests/test_docs.py) do it
there, so tests running beside them in the checkout never see an edit.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# the derivation's content-addressed cache of the .test run `make test` does first: keyed by
# the engine's source, so a stale entry is never read
DERIVED_CACHE = ROOT / ".test/results/derived/cache"


def project_copy(dest: Path, caches: tuple[str, ...] = ()) -> Path:
    """Copy the project into ``dest`` (created) with a link to this ``.venv``; ``caches``:
    directories of the copy that get the warm derivation cache."""
    listed = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        check=True,
    ).stdout.decode()
    for rel in filter(None, listed.split("\0")):
        src, dst = ROOT / rel, dest / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_symlink():  # `profiles` -> workflow/profiles: Snakemake's default profile
            dst.symlink_to(os.readlink(src))
        elif src.is_file():
            shutil.copy2(src, dst)
    (dest / ".venv").symlink_to(Path(sys.prefix))
    for cache in caches:
        if DERIVED_CACHE.is_dir():
            shutil.copytree(DERIVED_CACHE, dest / cache)
    return dest


def environment(project: Path) -> dict[str, str]:
    """The environment of a command in the copy: its code first on the path."""
    return {
        **os.environ,
        "PATH": f"{project / '.venv/bin'}{os.pathsep}{os.environ['PATH']}",
        "PYTHONPATH": str(project),
    }
