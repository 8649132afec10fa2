"""How a prediction was made, recorded with it: the method, the ROM's stall model and lags, the
fit of the polar, the polar file with its SHA-256, the package version.  The command line puts
this record in its JSON and text output and the workflow beside each prediction table (a
``<table>.provenance.json`` sidecar), so a number found later says where it came from."""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

__all__ = ["package_version", "file_sha256", "prediction_provenance"]

DISTRIBUTION = "rom-averaging"  # pyproject.toml's name ("rom" on PyPI is another project)


def package_version() -> str:
    """The installed distribution's version ("unknown" when run from an uninstalled tree)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(DISTRIBUTION)
    except PackageNotFoundError:
        return "unknown (not installed)"


def file_sha256(path: Path | str) -> str:
    """The SHA-256 of a file's bytes (hex)."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 16), b""):
            h.update(block)
    return h.hexdigest()


def prediction_provenance(fit, settings, method: str, polar_file: Path | str | None) -> dict:
    """The record of how a prediction was made.

    Parameters
    ----------
    fit
        The fitted polar (:class:`rom.polars.fits.PolarFit`).
    settings
        The ROM's constants (:class:`rom.analysis.predict.ROMSettings`), or ``None`` for a
        model that has none of its own (an engineering reference model).
    method
        ``series`` (the paper's O(ε²) formulas), ``finite`` (averaged at the actual
        amplitude), ``simulate`` (the periodic orbit by time marching), or a reference model.
    polar_file
        The polar file the fit was made from (its bytes are hashed), if known.
    """
    smoothing = float(fit.lam_cl)
    return {
        "method": method,
        "stall_model": None if settings is None else settings.stall_model,
        "tau1_hat": None if settings is None else settings.tau1_hat,
        "fit": fit.curve,
        # the smoothing parameter the fit used (GCV's choice unless given; none for PCHIP)
        "fit_smoothing": smoothing
        if not math.isnan(smoothing)
        else ("GCV" if fit.curve == "gcv" else None),
        "fit_range_deg": [float(fit.polar.alpha_deg[0]), float(fit.polar.alpha_deg[-1])],
        "polar": None if polar_file is None else str(polar_file),
        "polar_sha256": None if polar_file is None else file_sha256(polar_file),
        "polar_source": fit.polar.source,
        "version": package_version(),
    }
