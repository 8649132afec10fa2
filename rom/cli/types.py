"""The types of the command line's values: each refuses a malformed value with argparse's own
message (which names the flag), and an axis takes a list ``a,b,c`` or a range ``lo:hi:step``.
"""

from __future__ import annotations

import argparse
import math

__all__ = [
    "axis",
    "finite",
    "fraction",
    "nonnegative",
    "positive",
    "positive_int",
    "nonnegative_int",
]


def integer_at_least(minimum: int):
    """An argparse type: an integer >= ``minimum``, with a one-line message otherwise."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {value}")
        return value

    return parse


positive_int = integer_at_least(1)


nonnegative_int = integer_at_least(0)


def fraction(text: str) -> float:
    value = finite(text)
    if not 0.0 < value < 1.0:
        raise argparse.ArgumentTypeError(f"must lie strictly between 0 and 1, got {value:g}")
    return value


def finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def axis(kind):
    """An argparse type: one value, a list ``a,b,c`` or a range ``lo:hi:step`` (both ends
    included) of values of ``kind`` (a type function); a list of floats."""

    def parse(text: str) -> list[float]:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise argparse.ArgumentTypeError(f"a range is lo:hi:step, got {text!r}")
            lo, hi, step = (finite(x) for x in parts)
            if step <= 0 or hi < lo:
                raise argparse.ArgumentTypeError(
                    f"range {text!r}: needs lo <= hi and step > 0, e.g. 0:20:0.5"
                )
            n = math.floor((hi - lo) / step + 1e-9) + 1
            if n > 100_000:
                raise argparse.ArgumentTypeError(f"range {text!r}: {n} values, at most 100000")
            values = [lo + i * step for i in range(n)]
        else:
            values = [finite(x) for x in text.split(",") if x.strip()]
        return [kind(repr(v)) for v in values]

    return parse


def nonnegative(text: str) -> float:
    value = finite(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value:g}")
    return value


def positive(text: str) -> float:
    value = finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {value:g}")
    return value
