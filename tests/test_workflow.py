"""The Snakemake workflow refuses bad configurations at parse time, naming the key."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))


def dry_run(tmp_path, mutate):
    cfg = yaml.safe_load((ROOT / ".test/config/config.yaml").read_text())
    cfg["results_dir"] = str(tmp_path / "results")
    mutate(cfg)
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(cfg))
    # --configfile replaces the default file here: the mutated config is the whole config
    return subprocess.run(
        [SNAKEMAKE, "-n", "--quiet", "rules", "--configfiles", str(path), "--cores", "1"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )


def test_the_test_configuration_parses(tmp_path):
    proc = dry_run(tmp_path, lambda c: None)
    assert proc.returncode == 0, proc.stderr


@pytest.mark.parametrize(
    "mutate,needles",
    [
        (lambda c: c.update(colour="blue"), ["colour"]),
        (lambda c: c["kinematics"].update(k="fast"), ["fast", "k"]),
        (
            lambda c: next(iter(c["polar_sets"].values())).update(path="nope.csv"),
            ["path", "nope.csv", "does not exist"],
        ),
        (
            lambda c: next(iter(c["polar_sets"].values())).update(
                alpha_grid={"start_deg": 0.0, "stop_deg": 29.0}
            ),
            ["alpha_grid", "a_eff_deg", "-5..34", "drop it"],
        ),
        (lambda c: c["kinematics"].update(a_eff_deg=31.0), ["kinematics.a_eff_deg = 31"]),
        (lambda c: c["rom"].update(k_hff=0.5), ["unknown key rom.k_hff", "did you mean rom.k_hf"]),
        (
            lambda c: c["cfd"].update(branches={"alpha_deg": [14, 25], "up_from_deg": 15}),
            ["cfd.branches.up_from_deg = 15", "not below the branch", "lower it"],
        ),
        (
            lambda c: c["cfd"].update(branches={"alpha_deg": [14, 26], "up_from_deg": 13}),
            ["cfd.branches: [26]", "cfd.static_alpha_deg", "add them"],
        ),
        (
            lambda c: c.update(active_polar_sets=["missing_set"]),
            ["active_polar_sets", "missing_set"],
        ),
    ],
)
def test_bad_configurations_fail_at_parse_time(tmp_path, mutate, needles):
    proc = dry_run(tmp_path, mutate)
    assert proc.returncode != 0
    text = proc.stdout + proc.stderr
    for n in needles:
        assert n in text, text[-2000:]
    assert not (tmp_path / "results").exists()  # nothing was produced
    assert len(text.splitlines()) < 40, "the message, not a schema dump"
    # our message alone: not wrapped in Snakemake's "ValueError in file …, line …" and a trace
    assert "Error in file" not in text and 'File "' not in text, text[-2000:]


def test_a_global_grid_beyond_the_polar_follows_it_and_says_so(tmp_path):
    """alpha_grid to 29 deg with A_eff = 5 deg on a polar to ±30 deg: the set's α* stop at
    25 deg, and the run says so once, naming the set, its α* and the polar's range."""
    proc = dry_run(tmp_path, lambda c: c["alpha_grid"].update(stop_deg=29.0))
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (
        "note: polar set naca0015_re7e5_sheldahl: mean angles 0..25 deg of alpha_grid 0..29"
        in proc.stderr
    )
    assert "(-30..30 deg)" in proc.stderr


def test_a_polar_set_needs_no_fit_keys(tmp_path):
    """A polar swap of source, path, airfoil and Reynolds number alone parses: mirror,
    fit_range_deg, smoothing, cd_friction and fit take the schema's defaults (the command
    line's: no mirror, ±30°, GCV, C_D,f from the zero-lift drag)."""

    def minimal(c):
        name = next(iter(c["polar_sets"]))
        spec = c["polar_sets"][name]
        c["polar_sets"][name] = {k: spec[k] for k in ("source", "path", "airfoil", "reynolds")}
        c["polar_sets"][name]["path"] = "resources/polars/naca0012_re700000_sheldahl1981.csv"
        c["polar_sets"][name]["mirror"] = True  # a one-sided table needs it for α* < 5°

    proc = dry_run(tmp_path, minimal)
    assert proc.returncode == 0, proc.stderr[-2000:]


def test_the_schemas_fit_window_is_the_command_lines():
    from rom.parameters import FIT_RANGE_DEG

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    prop = schema["definitions"]["polar_set"]["properties"]["fit_range_deg"]
    assert tuple(prop["default"]) == FIT_RANGE_DEG


def test_every_schema_problem_is_reported_at_once(tmp_path):
    """Two missing keys, a wrong type and a misspelt key: four lines, one each."""

    def broken(c):
        spec = next(iter(c["polar_sets"].values()))
        del spec["airfoil"], spec["reynolds"]
        spec["mirror"] = "sometimes"
        c["rom"]["k_hff"] = 0.5

    proc = dry_run(tmp_path, broken)
    assert proc.returncode != 0
    text = proc.stdout + proc.stderr
    for needle in (
        "'airfoil' is a required",
        "'reynolds' is a required",
        "'sometimes' is not of type",
    ):
        assert needle in text, text[-2000:]
    assert "did you mean rom.k_hf" in text


def test_a_relative_polar_path_is_read_beside_its_config_file(tmp_path):
    """A config file in its own folder names its polar relative to that folder (a user's
    project next to their data); the shipped configs' paths, relative to the project root,
    still resolve there."""
    shutil.copy2(ROOT / "resources/polars/naca0012_re700000_sheldahl1981.csv", tmp_path / "my.csv")

    def beside(c):
        name = next(iter(c["polar_sets"]))
        c["polar_sets"][name]["path"] = "my.csv"

    proc = dry_run(tmp_path, beside)
    assert proc.returncode == 0, proc.stderr[-2000:]
    (tmp_path / "my.csv").unlink()
    proc = dry_run(tmp_path, beside)
    assert proc.returncode != 0
    assert f"my.csv does not exist (looked in its config file's folder {tmp_path}" in proc.stderr
    assert str(ROOT) in proc.stderr


def test_a_config_file_that_is_not_yaml_names_its_line(tmp_path):
    """Snakemake's own message names neither the file nor the line: the runners of make all and
    make plan ask first."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("polar_sets:\n  mine:\n    source: file\n    path: [oops\n")
    for argv in (
        [str(ROOT / "workflow/run_workflow.sh"), "-n", "--configfile", str(bad)],
        [sys.executable, str(ROOT / "workflow/plan_report.py"), "--out", str(tmp_path / "p")]
        + ["--configfile", str(bad)],
    ):
        env = {**__import__("os").environ, "SNAKEMAKE": SNAKEMAKE}
        proc = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, env=env)
        assert proc.returncode == 2, proc.stdout + proc.stderr
        assert f"{bad}, line 5, column 1: not YAML" in proc.stderr
        assert "it began at line 4, column 11" in proc.stderr
        assert len(proc.stderr.splitlines()) == 1, proc.stderr
