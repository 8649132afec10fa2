"""The URANS result records: the contract between ``cfd_cases``, which writes a case's summary,
and ``rom``, which reads it (the polar from static cases, the validation from plunging ones).

Dependency-free on purpose (the standard library and NumPy): both sides import it, and ``rom``
imports nothing of ``cfd_cases``, so the boundary runs one way.  ``cfd_cases.campaign`` writes
each summary as JSON; readers take it back through :meth:`StaticResult.from_json` /
:meth:`PlungeResult.from_json`, which check what every reader relies on (the keys, finite
numbers, the record's version) and name the file, the key and the fix when a summary is not
one.  A record is a read-only mapping of the summary as written (its keys, in their order), so
``to_dict`` gives the file's content back unchanged, and its typed fields are attributes.  The
uncertainty of a static point's mean C_L (:func:`mean_lift_uncertainty`, the polar's
``cl_std``) is part of the contract: it is computed from what a summary carries.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from .files import write_atomic
from .kinematics import effective_amplitude_deg

__all__ = [
    "RESULT_VERSION",
    "WRITE_PRECISION",
    "ResultError",
    "StaticResult",
    "PlungeResult",
    "read_result",
    "mean_lift_uncertainty",
    "mean_standard_error",
    "correlation_time",
]

# the summaries written so far carry no version key: they are version 1
RESULT_VERSION = 1

# significant digits of every field and force coefficient a case writes (its controlDict's
# writePrecision): the resolution below which a summary's numbers are not known
WRITE_PRECISION = 10


_NUMBER = (int, float)
_EXPECTED = {int: "an integer", str: "a text", list: "a list", dict: "an object"}


class ResultError(ValueError):
    """A file that is not a campaign summary of the kind asked for."""


def _check(data: Mapping, source: str, kind: str, required: Mapping[str, type]) -> None:
    if not isinstance(data, Mapping):
        raise ResultError(f"{source}: not a {kind} summary (a JSON object is expected)")
    version = data.get("version", 1)
    if not isinstance(version, int) or version > RESULT_VERSION:
        raise ResultError(
            f"{source}: {kind} summary version {version!r}; this code reads versions up to "
            f"{RESULT_VERSION} (update the project, or rewrite the summary with this version)"
        )
    for key, kind_of in required.items():
        if key not in data:
            raise ResultError(
                f"{source}: no {key!r} in this {kind} summary; it is not one written by "
                "cfd_cases (rerun the case, or restore the file from the reference data)"
            )
        value = data[key]
        number = kind_of == _NUMBER
        ok = isinstance(value, kind_of) and not isinstance(value, bool)
        if ok and number and not math.isfinite(value):
            ok = False
        if not ok:
            expected = "a finite number" if number else _EXPECTED.get(kind_of, kind_of.__name__)
            raise ResultError(
                f"{source}: {key} = {value!r} in this {kind} summary; expected {expected} (a "
                "diverged or hand-edited case: rerun it)"
            )


@dataclass(frozen=True)
class _Record(Mapping):
    data: Mapping[str, Any] = field(repr=False)
    source: str = ""
    KIND: ClassVar[str] = ""
    REQUIRED: ClassVar[dict[str, type | tuple[type, ...]]] = {}

    @classmethod
    def from_dict(cls, data: Mapping, source: str = "summary"):
        _check(data, source, cls.KIND, cls.REQUIRED)
        return cls(dict(data), source)

    @classmethod
    def from_json(cls, path: Path | str):
        path = Path(path)
        try:
            data = json.loads(path.read_text())
        except (OSError, ValueError) as e:
            raise ResultError(f"{path}: cannot read a {cls.KIND} summary ({e})") from e
        return cls.from_dict(data, str(path))

    def to_dict(self) -> dict[str, Any]:
        return dict(self.data)

    def to_json(self, path: Path | str) -> Path:
        return write_atomic(Path(path), json.dumps(self.to_dict(), indent=1))

    def __getitem__(self, key: str) -> Any:
        return self.data[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.data)

    def __len__(self) -> int:
        return len(self.data)


class _Number:
    """A typed field of a record: the summary's number under the field's own name."""

    def __set_name__(self, owner: type, name: str) -> None:
        self.key = name

    def __get__(self, record, owner=None):
        return self if record is None else float(record.data[self.key])


def _required(numbers: str, **others: type) -> dict[str, type | tuple[type, ...]]:
    """What a reader relies on: the finite numbers ``numbers`` (space-separated), the rest typed."""
    return {**dict.fromkeys(numbers.split(), _NUMBER), **others}


@dataclass(frozen=True)
class StaticResult(_Record):
    """A static case's summary: mean C_L, C_D at α and how they were taken."""

    KIND: ClassVar[str] = "static"
    REQUIRED: ClassVar[dict] = _required(
        "alpha_deg CL CD CL_std CD_std settling_change",
        method=str,
        window=list,
        samples=int,
        provenance=dict,
    )
    alpha_deg: ClassVar = _Number()
    CL: ClassVar = _Number()
    CD: ClassVar = _Number()

    @property
    def CL_uncertainty(self) -> float:
        """The standard uncertainty of the mean C_L (:func:`mean_lift_uncertainty`)."""
        return mean_lift_uncertainty(self)


@dataclass(frozen=True)
class PlungeResult(_Record):
    """A plunging case's summary: cycle-mean C_L, C_D of its periodic state, and its motion."""

    KIND: ClassVar[str] = "plunge"
    REQUIRED: ClassVar[dict] = _required(
        "alpha_star_deg k H CL_mean CD_mean periodicity periodicity_tolerance",
        cycles_run=int,
        response_period_cycles=int,
        cycle_means=dict,
        last_cycle=dict,
        provenance=dict,
    )
    alpha_star_deg: ClassVar = _Number()
    k: ClassVar = _Number()
    H: ClassVar = _Number()
    CL_mean: ClassVar = _Number()
    CD_mean: ClassVar = _Number()

    @property
    def a_eff_deg(self) -> float:
        """The effective amplitude A_eff = atan(H k) of the plunge (degrees)."""
        return effective_amplitude_deg(self.H, self.k)


def mean_lift_uncertainty(summary: Mapping) -> float:
    """The standard uncertainty of a static case's mean C_L, the ``cl_std`` of its polar point.

    Two parts, combined in quadrature: the standard error of the time mean, from the lift
    spectrum a transient summary carries (:func:`mean_standard_error` over
    the averaging window), or for a steady run the wobble of its iterations (``CL_std``); and
    the settling measure ``settling_change``, the difference of the window's half means, as the
    scale of what a drift that has not ended may still move.  What neither holds is the mesh's
    and the model's error, common to neighbouring points.  A record that never moved is known
    to the resolution of the written coefficients (:data:`WRITE_PRECISION` digits of an O(1)
    value), never exactly.
    """
    spectrum = summary.get("spectrum")
    if spectrum:
        start, end = summary["window"]
        sampling = mean_standard_error(spectrum["frequency"], spectrum["amplitude"], end - start)
    else:
        sampling = float(summary["CL_std"])
    resolution = 10.0**-WRITE_PRECISION
    return float(math.hypot(sampling, float(summary["settling_change"]), resolution))


def read_result(path: Path | str) -> StaticResult | PlungeResult:
    """The summary at ``path``, a plunging case's if it has a mean angle α*, else a static one's."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise ResultError(f"{path}: cannot read a campaign summary ({e})") from e
    kind = PlungeResult if isinstance(data, Mapping) and "alpha_star_deg" in data else StaticResult
    return kind.from_dict(data, str(path))


# The band of the spectrum whose mean power estimates its value at f = 0: up to f = c/τ with τ
# the record's integrated correlation time.  A first-order (Lorentzian) spectrum is down by
# 1/(1 + (2πf τ)²) there, so its band mean is low by at most (2πc)²/3 ≈ 13 % in power, 7 % in
# the standard error, for c = 0.1.
SE_BANDWIDTH = 0.1
SE_MIN_BINS = 2


def mean_standard_error(
    frequency, amplitude, duration: float, bandwidth: float = SE_BANDWIDTH
) -> float:
    """Standard error of a record's time mean over ``duration`` from its amplitude spectrum
    (``cfd_cases.spectra.lift_spectrum``: the lowest bins, ``frequency[0] = 0``, may be
    truncated above).

    The spectral estimate of simulation output analysis (Heidelberger & Welch 1981): the
    variance of a time mean over T of a stationary record is S(0)/T, S the two-sided spectral
    density, and one bin of the one-sided amplitude spectrum of a record of length T_s has
    E[a²] = 4 S(f)/T_s.  S(0) is the mean of 4 T_s a² over the lowest bins, as many as lie
    below ``bandwidth``/τ (τ = S(0)/(2σ²) the integrated correlation time, σ² the broadband
    variance below the dominant peak, so that a shedding frequency does not shorten it) and at
    least :data:`SE_MIN_BINS`, found by fixed-point iteration.  Unlike block means, it does not
    assume blocks longer than the correlation time; like any estimate from one record, it needs
    the record to span many correlation times (at 12, a first-order process's standard error
    comes out about 20 % low).  Periodic shedding adds only its leakage into the lowest bins:
    the error of averaging over a window that is not a whole number of its periods.
    """
    if not duration > 0:
        raise ValueError("a duration > 0")
    s0, _ = _spectral_density_at_zero(frequency, amplitude, bandwidth)
    return float(np.sqrt(s0 / duration))


def correlation_time(frequency, amplitude, bandwidth: float = SE_BANDWIDTH) -> float:
    """The integrated correlation time τ = S(0)/(2σ²) of a record from its amplitude spectrum,
    as :func:`mean_standard_error` estimates it: a mean over T is worth T/(2τ) independent
    samples, and its standard error is trustworthy where T spans many τ."""
    return _spectral_density_at_zero(frequency, amplitude, bandwidth)[1]


def _spectral_density_at_zero(frequency, amplitude, bandwidth: float) -> tuple[float, float]:
    """S(0) and τ of :func:`mean_standard_error`'s estimate."""
    f = np.asarray(frequency, float)[1:]
    power = np.asarray(amplitude, float)[1:] ** 2
    if f.size < SE_MIN_BINS or not f[0] > 0:
        raise ValueError("a spectrum of at least two bins above f = 0")
    record = 1.0 / f[0]  # the spectrum's own record length T_s
    peak = f[int(np.argmax(power))]
    below = max(SE_MIN_BINS, int(np.sum(f <= peak / 2)))
    broadband = 0.5 * float(np.sum(power[:below]))
    bins = below
    for _ in range(50):
        s0 = record * float(np.mean(power[:bins])) / 4
        tau = s0 / (2 * broadband) if broadband > 0 else 0.0
        inside = int(np.sum(f <= bandwidth / tau)) if tau > 0 else below
        new = int(np.clip(inside, SE_MIN_BINS, below))
        if new == bins:
            break
        bins = new
    return s0, tau
