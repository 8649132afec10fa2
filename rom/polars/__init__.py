"""Steady polars: the polar record and its checks (:mod:`.polar`), reading the supported
formats (:mod:`.formats`), sourcing them from XFOIL or NeuralFoil (:mod:`.sources`, imported on
use: it runs external tools) and fitting the smooth C_L,s(α), C_D(α), k_S(α) and x0(α) the
theory needs (:mod:`.fits`)."""

from .formats import read_aerodyn, read_csv, read_polar, read_xfoil, write_csv
from .polar import MIN_POINTS, Polar, PolarError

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
