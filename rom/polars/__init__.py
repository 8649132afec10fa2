"""Steady polars: reading the supported formats (:mod:`.polar`), sourcing them from XFOIL or
NeuralFoil (:mod:`.sources`, imported on use: it runs external tools) and fitting the smooth
C_L,s(α), C_D(α), k_S(α) and x0(α) the theory needs (:mod:`.fits`)."""

from .polar import (
    MIN_POINTS,
    Polar,
    PolarError,
    read_aerodyn,
    read_csv,
    read_polar,
    read_xfoil,
    write_csv,
)

__all__ = [
    "MIN_POINTS",
    "Polar",
    "PolarError",
    "read_aerodyn",
    "read_csv",
    "read_polar",
    "read_xfoil",
    "write_csv",
]
