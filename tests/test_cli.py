"""The ``rom derive`` contract and its bad-input behaviour."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from rom.cli import main


def run(*args):
    return subprocess.run([sys.executable, "-m", "rom.cli", *args], capture_output=True, text=True)


def test_derive_json_contract(capsys):
    assert main(["derive", "--motion", "plunge", "--output", "lift", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["motion"] == "plunge" and data["output"] == "lift"
    assert "C_Ls_2" in data["correction"] and data["latex"]


@pytest.mark.parametrize("fmt", ["text", "latex"])
def test_derive_formats(capsys, fmt):
    assert main(["derive", "--motion", "pitch", "--output", "separation", "--format", fmt]) == 0
    assert capsys.readouterr().out.strip()


@pytest.mark.parametrize(
    "args,needle",
    [
        (["derive", "--motion", "heave"], "--motion"),
        (["derive", "--output", "moment"], "--output"),
        (["derive", "--lift-dynamics", "fast"], "--lift-dynamics"),
        (["derive", "--tau-v", "small"], "--tau-v"),
        (["derive", "--order", "0"], "--order"),
        (["derive", "--order", "two"], "--order"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, needle):
    proc = run(*args)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]
    assert "Traceback" not in proc.stderr


def test_version_names_the_distribution_and_its_source(capsys):
    import tomllib
    from importlib.metadata import version

    from rom.cli import DISTRIBUTION

    project = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())
    assert project["project"]["name"] == DISTRIBUTION  # not PyPI's unrelated "rom"
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"rom {version(DISTRIBUTION)} (") and "rom)" in out


def test_an_impossible_plunge_amplitude_is_refused_with_its_range():
    """arctan(Hk) cannot reach 90°: the message says so (it once said "amplitudes >= 0")."""
    proc = run("averaged", "--polar", "p.csv", "--alpha-deg", "5", "--plunge-aeff-deg", "95")
    assert proc.returncode == 2
    assert "must be in [0, 90) deg, got 95" in proc.stderr


def test_parsing_the_command_line_loads_nothing_heavy():
    """`rom --help`, `--version` and a refused flag need the parser only: it imports none of
    sympy, symengine, scipy, pandas or matplotlib (each command imports what it computes with)."""
    code = (
        "import sys; from rom.cli import build_parser; build_parser(); "
        "print(','.join(m for m in ('sympy', 'symengine', 'scipy', 'pandas', 'matplotlib') "
        "if m in sys.modules))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == ""


SHIPPED_POLAR = "resources/polars/naca0012_re700000_sheldahl1981.csv"


def test_the_examples_in_rom_help_are_command_lines_rom_takes():
    """The examples `rom --help` ends with (a user's first commands) parse with today's flags
    and name files that the project ships: a renamed flag or a moved polar fails here."""
    import shlex

    from rom.cli import build_parser

    parser = build_parser()
    text = parser.format_help().split("examples:\n", 1)[1].split("\n\n", 1)[0]
    examples = [shlex.split(line) for line in text.replace("\\\n", " ").splitlines()]
    assert {e[1] for e in examples} >= {"derive", "averaged", "simulate", "verify"}
    root = Path(__file__).resolve().parents[1]
    for argv in examples:
        assert argv[0] == "rom"
        args = parser.parse_args(argv[1:])  # exits 2, failing the test, on a flag rom refuses
        polar = getattr(args, "polar", None)
        assert polar is None or (root / polar).is_file(), argv


def _loaded_by(calls: list[list[str]], modules: tuple[str, ...]) -> list[str]:
    """Which of ``modules`` a fresh process has loaded after ``rom`` ran each command line of
    ``calls`` (from the project's root)."""
    code = (
        "import sys; from rom.cli import main\n"
        f"for argv in {calls!r}: main(argv)\n"
        f"print(','.join(m for m in {modules!r} if m in sys.modules), file=sys.stderr)"
    )
    root = Path(__file__).resolve().parents[1]
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=root)
    assert proc.returncode == 0, proc.stderr
    return [m for m in proc.stderr.strip().split(",") if m]


def test_fitting_a_polar_loads_no_symbolic_engine_and_no_plotting():
    fit = ["fit", "--polar", SHIPPED_POLAR, "--mirror"]
    assert _loaded_by([fit], ("sympy", "symengine", "matplotlib")) == []


def test_a_prediction_loads_no_time_integration_and_no_plotting():
    """`rom averaged` (the series and the finite-amplitude route alike) integrates nothing in
    time: SciPy's integrators and matplotlib stay unloaded (`rom simulate` loads them)."""
    series = ["averaged", "--polar", SHIPPED_POLAR, "--mirror", "--alpha-deg", "10"]
    series += ["--plunge-aeff-deg", "5"]
    finite = [*series, "--method", "finite", "--stall-model", "kirchhoff"]
    assert _loaded_by([series, finite], ("scipy.integrate", "matplotlib")) == []
