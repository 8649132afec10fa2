"""The corpus of bad and odd inputs: polars, command-line values and configurations, each with
the exit status and the message it must give (``tests/test_corpus.py`` runs them all).

Every case is a command line of ``rom`` (or a configuration checked as the workflow checks it)
on a polar written for the case from the shipped Sheldahl & Klimas table, edited as the case
says.  ``python tests/corpus.py`` prints the corpus as a Markdown table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "resources/polars/naca0012_re700000_sheldahl1981.csv"
FIXTURES = ROOT / "tests/fixtures/polars"


def _rows() -> list[list[str]]:
    lines = [r.strip() for r in SHIPPED.read_text().splitlines() if r and not r.startswith("#")]
    return [r.split(",") for r in lines[1:]]


def _csv(rows, header="alpha_deg,cl,cd") -> str:
    return header + "\n" + "\n".join(",".join(r) for r in rows) + "\n"


def shipped() -> str:
    return SHIPPED.read_text()


def radians_in_degree_column() -> str:
    return _csv([[f"{math.radians(float(a)):.6f}", cl, cd] for a, cl, cd in _rows()])


def degrees_in_radian_column() -> str:
    return _csv(_rows(), header="alpha_rad,cl,cd")


def negative_drag() -> str:
    rows = _rows()
    rows.insert(3, ["2.5", "0.275", "-0.01"])
    return _csv(rows)


def cell(row: int, col: int, value: str) -> str:
    rows = _rows()
    rows[row][col] = value
    return _csv(rows)


def lift_in_percent() -> str:
    return _csv([[a, f"{100 * float(cl):g}", cd] for a, cl, cd in _rows()])


def byte_order_mark() -> bytes:
    return b"\xef\xbb\xbf" + SHIPPED.read_bytes()


def one_sided_small() -> str:
    return _csv([r for r in _rows() if float(r[0]) <= 25])


def few_rows() -> str:
    return _csv(_rows()[:5])


def ragged() -> str:
    rows = _rows()
    rows[4] = rows[4] + ["0.1"]
    return _csv(rows)


def conflicting_duplicate() -> str:
    rows = _rows()
    rows.insert(5, [rows[4][0], "0.9", rows[4][2]])
    return _csv(rows)


def unsorted() -> str:
    rows = _rows()
    rows[2], rows[3] = rows[3], rows[2]
    return _csv(rows)


def no_lift_column() -> str:
    return "alpha_deg,lift,cd\n" + "\n".join(",".join(r) for r in _rows()) + "\n"


def bad_reynolds_line() -> str:
    return "# reynolds: high\n" + shipped()


def zero_cl_std() -> str:
    return _csv([[a, cl, cd, "0"] for a, cl, cd in _rows()], header="alpha_deg,cl,cd,cl_std")


@dataclass(frozen=True)
class Case:
    """One input: ``argv`` of ``rom`` with ``{P}`` for the case's polar (written from
    ``polar``, a function of this module, or the path of a fixture) and ``{TMP}`` for a
    scratch directory; the exit status; the strings the message (standard error, or standard
    output for a success) must hold.  ``config``: instead of a command line, these keys
    of the first active polar set of ``config/config.yaml`` changed (``{P}`` the polar
    again), checked as the workflow checks a configuration."""

    name: str
    argv: tuple[str, ...] = ()
    exit: int = 2
    needles: tuple[str, ...] = ()
    polar: object = shipped
    config: dict | None = field(default=None, hash=False)
    subprocess: bool = False  # run as a process (a pipe, the console script)


A = ("--alpha-deg", "12", "--plunge-aeff-deg", "5")
FIT = ("fit", "--polar", "{P}")
AVG = ("averaged", "--polar", "{P}", "--mirror")

CASES = [
    # polars
    Case(
        "radians under alpha_deg",
        FIT,
        2,
        ("look like radians", "57.5×", "alpha_rad"),
        radians_in_degree_column,
    ),
    Case(
        "degrees under alpha_rad",
        FIT,
        2,
        ("looks like degrees", "name the column alpha_deg"),
        degrees_in_radian_column,
    ),
    Case(
        "negative drag point",
        FIT,
        2,
        ("cd = -0.01 at α = 2.5 deg is negative", "fix the row"),
        negative_drag,
    ),
    Case("C_L in percent", FIT, 2, ("lift slope", "C_L is not a coefficient"), lift_in_percent),
    Case("NaN cell", FIT, 2, ("cl is nan", "row 3"), lambda: cell(2, 1, "nan")),
    Case("infinite drag", FIT, 2, ("cd is inf",), lambda: cell(6, 2, "inf")),
    Case(
        "text in a number cell",
        FIT,
        2,
        ("'abc' is not a number", "column cd"),
        lambda: cell(3, 2, "abc"),
    ),
    Case("lift column misnamed", FIT, 2, ("column(s) cl missing", "lift"), no_lift_column),
    Case("too few angles", FIT, 2, ("5 angles", "at least 8"), few_rows),
    Case("a row with an extra cell", FIT, 2, ("has 4 cells, the header has 3",), ragged),
    Case("one angle twice, two values", FIT, 2, ("appears twice",), conflicting_duplicate),
    Case(
        "Reynolds number not a number",
        FIT,
        2,
        ("reynolds 'high' is not a number",),
        bad_reynolds_line,
    ),
    Case("zero uncertainty", FIT, 2, ("cl_std is 0.0", "must be > 0"), zero_cl_std),
    Case("empty file", FIT, 2, ("the file is empty",), lambda: ""),
    Case("binary file", FIT, 2, ("binary file",), FIXTURES / "binary.csv"),
    Case("no such file", ("fit", "--polar", "{TMP}/none.csv"), 2, ("no such file",)),
    Case("a directory for the polar", ("fit", "--polar", "{TMP}"), 2, ("is a directory",)),
    Case(
        "lift above potential flow",
        (*AVG, *A),
        2,
        ("Kirchhoff's x0 (5.21) is undefined",),
        FIXTURES / "above_potential.csv",
    ),
    Case(
        "UTF-8 byte-order mark: read",
        ("fit", "--polar", "{P}", "--mirror"),
        0,
        ("peaks_deg",),
        byte_order_mark,
    ),
    Case(
        "unsorted rows: sorted, one-line warning",
        ("fit", "--polar", "{P}", "--mirror"),
        0,
        ("rom: warning:", "angles were not sorted"),
        unsorted,
    ),
    Case(
        "XFOIL polar: read", ("fit", "--polar", "{P}"), 0, ('"fit": "gcv"',), FIXTURES / "xfoil.pol"
    ),
    # command-line values
    Case("no amplitude", (*AVG, "--alpha-deg", "3"), 2, ("no oscillation", "--plunge-aeff-deg 5")),
    Case(
        "reference model without amplitude",
        ("reference-model", "--polar", "{P}", "--mirror", "--alpha-deg", "3"),
        2,
        ("no oscillation",),
    ),
    Case("H and A_eff both", (*AVG, *A, "--plunge-H", "0.1"), 2, ("not both",)),
    Case(
        "A_eff of 95 deg",
        (*AVG, "--alpha-deg", "3", "--plunge-aeff-deg", "95"),
        2,
        ("must be in [0, 90) deg, got 95",),
    ),
    Case("k = 0", (*AVG, *A, "--k", "0"), 2, ("--k", "must be > 0")),
    Case("k = nan", (*AVG, *A, "--k", "nan"), 2, ("--k", "finite")),
    Case(
        "fit range reversed",
        (*FIT, "--fit-range-deg", "20", "-20"),
        2,
        ("low angle must come first", "--fit-range-deg -20 20"),
    ),
    Case(
        "fit window narrower than the oscillation",
        (*AVG, *A, "--fit-range-deg", "-15", "15"),
        2,
        ("reach outside the fitted angles -15..15 deg", "widen the fit range (--fit-range-deg"),
    ),
    Case(
        "one-sided polar, oscillation below zero",
        ("averaged", "--polar", "{P}", "--alpha-deg", "2", "--plunge-aeff-deg", "5"),
        2,
        ("-3..7 deg", "add --mirror"),
        one_sided_small,
    ),
    Case(
        "mirrored polar too short: no --mirror advice",
        (*AVG, "--alpha-deg", "22", "--plunge-aeff-deg", "5"),
        2,
        ("17..27 deg", "use a polar that covers them"),
        one_sided_small,
    ),
    Case("series on PCHIP", (*AVG, *A, "--fit", "pchip"), 2, ("--method finite",)),
    Case(
        "band level 1.5",
        (*AVG, *A, "--bootstrap", "0", "--band-level", "1.5"),
        2,
        ("strictly between 0 and 1",),
    ),
    Case("negative bootstrap", (*AVG, *A, "--bootstrap", "-1"), 2, ("must be >= 0",)),
    # physical magnitudes of the ROM: a negative one would compute a number of no flow
    Case("negative high-frequency gain", (*AVG, *A, "--khf", "-0.5"), 2, ("--khf", ">= 0")),
    Case("negative added mass", (*AVG, *A, "--mu-v", "-1"), 2, ("--mu-v", ">= 0")),
    Case("negative separation delay", (*AVG, *A, "--tau2-hat", "-3"), 2, ("--tau2-hat", ">= 0")),
    Case("unknown stall model", (*AVG, *A, "--stall-model", "beddoes"), 2, ("invalid choice",)),
    Case(
        "a range that runs backwards",
        (*AVG, "--alpha-deg", "20:0:1", "--plunge-aeff-deg", "5"),
        2,
        ("needs lo <= hi and step > 0",),
    ),
    Case(
        "a grid asked for as JSON",
        (*AVG, "--alpha-deg", "0,5", "--plunge-aeff-deg", "5", "--json"),
        2,
        ("a grid is a CSV table",),
    ),
    Case(
        "verify into the workflow's results",
        ("verify", "--quick", "--out", "results/x"),
        2,
        ("only the workflow writes there",),
    ),
    Case(
        "series past stall: printed, judged invalid",
        (*AVG, *A),
        0,
        ("validity  invalid", "crosses the polar's peak at 10.7 deg", "polar_sha256"),
    ),
    Case("closed pipe: no traceback", (*FIT, "--mirror", "--json"), 1, (), subprocess=True),
    # configurations (the polar set's file)
    Case(
        "config: polar with negative drag",
        (),
        2,
        ("is negative",),
        negative_drag,
        config={"path": "{P}"},
    ),
    Case(
        "config: polar in radians",
        (),
        2,
        ("look like radians",),
        radians_in_degree_column,
        config={"path": "{P}"},
    ),
]


def markdown() -> str:
    """The corpus as a Markdown table: input, exit status, what the message must say."""
    lines = ["| input | exit | the message holds |", "|---|---|---|"]
    for c in CASES:
        says = "; ".join(f"`{n}`" for n in c.needles) or "(nothing: no traceback)"
        lines.append(f"| {c.name} | {c.exit} | {says} |")
    return "\n".join(lines)


if __name__ == "__main__":
    print(markdown())
