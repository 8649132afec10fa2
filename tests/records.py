"""Campaign summaries as the workflow reads them, made up for the tests that feed them to the
validation and the polar sources (the keys the readers require; values as the test sets)."""

from __future__ import annotations

import numpy as np

from rom.records import PlungeResult


def plunge_record(alpha, cl_mean, cd_mean, k=0.5, a_eff=5.0) -> PlungeResult:
    """A plunging case's result record, as the workflow reads it from a summary."""
    return PlungeResult.from_dict(
        {
            "alpha_star_deg": alpha,
            "H": np.tan(np.radians(a_eff)) / k,
            "k": k,
            "CL_mean": cl_mean,
            "CD_mean": cd_mean,
            "periodicity": 1e-4,
            "cycles_run": 8,
            "cycle_means": {"CL": [cl_mean] * 8, "CD": [cd_mean] * 8},
            "periodicity_tolerance": 5e-3,
            "response_period_cycles": 1,
            "last_cycle": {"t_over_T": [0.0, 1.0], "Cl": [cl_mean, cl_mean]},
            "provenance": {"mesh_level": "coarse", "cells": 14300, "steps_per_cycle": 430},
            "spec": {"time_scheme": "Euler"},
        }
    )


def static_record(
    alpha, cl, method="transient pimpleFoam URANS, backward", case=None, start=None
) -> dict:
    """A static summary as ``cfd_cases.static.run_static`` writes it; with ``start``, as
    ``run_sweep`` records the case (under results/cfd/branches/) the angle started from."""
    d = {
        "alpha_deg": float(alpha),
        "CL": cl,
        "CD": 0.02 + alpha / 100,
        "CL_std": 0.01,
        "CD_std": 0.001,
        "settling_change": 1e-4,
        "method": method,
        "case": case or f"urans_a{alpha:g}",
        "window": [60.0, 120.0],
        "samples": 600,
        "provenance": {
            "solver": "v1912",
            "turbulence_model": "k-omega SST",
            "mesh_level": "coarse",
            "cells": 14300,
            "airfoil": "NACA 0012",
            "reynolds": 500000.0,
            "wall_time_s": 60.0,
        },
    }
    if start is not None:
        d["sweep"] = {"start": f"results/cfd/branches/{start}", "urans_time": 120.0}
    return d
