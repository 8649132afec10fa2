"""Geometric-control averaging of an oscillating wing (Taha et al. 2021, J. Fluid Mech. 926).

The public API, by layer (``rom.layers`` has the map; each name is imported on first use, so
``import rom`` stays cheap for the workflow's parse):

* engine: :class:`DeriveOptions`, :func:`derive`, :func:`thrust_control_parameter`
* polars: :class:`Polar`, :class:`PolarError`, :func:`read_polar`, :func:`write_csv`,
  :func:`make_polar`, :class:`PolarFit`, :func:`fit_polar`, :func:`load_fit`,
  :func:`save_fit`, :func:`read_fit`, :func:`through_points`
* numerics: :func:`simulate_periodic`, :class:`Case`, :class:`ModelParameters`, :func:`evaluate`
* analysis: :class:`Kinematics`, :class:`ROMSettings`, :func:`averaged`, :func:`simulated`,
  :func:`assess`, :func:`prediction_grid`,
  :func:`write_all`, :func:`read_derived`, :func:`run_study`, :func:`plunge_validation`,
  :func:`plunge_convergence`, :func:`grid_convergence_index`
* config: :func:`check_config`, :class:`ConfigError`
"""

from __future__ import annotations

import importlib

_WHERE = {
    "DeriveOptions": "rom.engine.derive",
    "derive": "rom.engine.derive",
    "thrust_control_parameter": "rom.engine.derive",
    "Polar": "rom.polars",
    "PolarError": "rom.polars",
    "read_polar": "rom.polars",
    "write_csv": "rom.polars",
    "make_polar": "rom.polars.sources",
    "PolarFit": "rom.polars.fits",
    "fit_polar": "rom.polars.fits",
    "load_fit": "rom.polars.fits",
    "save_fit": "rom.polars.fit_file",
    "read_fit": "rom.polars.fit_file",
    "through_points": "rom.polars.fits",
    "simulate_periodic": "rom.numerics.simulate",
    "Case": "rom.numerics.problem",
    "ModelParameters": "rom.numerics.problem",
    "evaluate": "rom.numerics.evaluate",
    "Kinematics": "rom.kinematics",
    "ROMSettings": "rom.analysis.predict",
    "averaged": "rom.analysis.predict",
    "simulated": "rom.analysis.predict",
    "assess": "rom.analysis.validity",
    "prediction_grid": "rom.analysis.grid",
    "write_all": "rom.analysis.formulas",
    "read_derived": "rom.analysis.formulas",
    "run_study": "rom.analysis.verification",
    "plunge_validation": "rom.analysis.validation",
    "plunge_convergence": "rom.analysis.convergence",
    "grid_convergence_index": "rom.analysis.convergence",
    "check_config": "rom.config",
    "ConfigError": "rom.config",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str):
    if name in _WHERE:
        value = getattr(importlib.import_module(_WHERE[name]), name)
        globals()[name] = value  # once imported, a plain attribute
        return value
    raise AttributeError(f"module 'rom' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
