"""Helpers shared by the workflow's scripts (Snakemake puts this directory on ``sys.path``)."""

from __future__ import annotations

import contextlib
import sys
import traceback
from pathlib import Path

__all__ = ["logged"]


@contextlib.contextmanager
def logged(path: str | Path):
    """Send a rule's output to its log; on error, write the traceback there and re-raise."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    out, err = sys.stdout, sys.stderr
    with open(path, "w") as log:
        sys.stdout = sys.stderr = log
        try:
            yield log
        except BaseException:
            traceback.print_exc(file=log)
            log.flush()
            raise
        finally:
            sys.stdout, sys.stderr = out, err
