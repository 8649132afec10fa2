"""Every input of the corpus (``tests/corpus.py``) gives its exit status and message: one line,
naming the value and the fix, never a traceback, never a number the input cannot support."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from corpus import CASES, ROOT, Case

from rom.cli import main


def _write_polar(case: Case, tmp_path: Path) -> Path:
    if isinstance(case.polar, Path):
        return case.polar
    content = case.polar()
    path = tmp_path / "polar.csv"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


def _argv(case: Case, polar: Path, tmp_path: Path) -> list[str]:
    scratch = tmp_path / "scratch"
    scratch.mkdir(exist_ok=True)
    return [a.replace("{P}", str(polar)).replace("{TMP}", str(scratch)) for a in case.argv]


def _check_config(case: Case, polar: Path) -> tuple[int, str]:
    """The configuration checks of the workflow's parse (``workflow/rules/common.smk``) on
    ``config/config.yaml`` with the first active polar set's keys changed."""
    from rom.config import ConfigError, check_config, schema_problem, typed_overrides

    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    name = cfg["active_polar_sets"][0]
    spec = cfg["polar_sets"][name]
    spec.update({k: str(v).replace("{P}", str(polar)) for k, v in case.config.items()})
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    typed_overrides(cfg, schema)
    problem = schema_problem(cfg, schema)
    if problem:
        return 2, problem
    try:
        check_config(cfg, ROOT)
    except (ConfigError, ValueError) as err:
        return 2, str(err)
    return 0, ""


def _run_subprocess(argv: list[str]) -> tuple[int, str]:
    """``rom`` as a process whose reader has gone: the pipe is closed before it writes."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "rom.cli", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
    )
    proc.stdout.close()
    err = proc.stderr.read()
    return proc.wait(timeout=120), err


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_corpus(case: Case, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)  # relative paths of the corpus (results/x) are the project's
    polar = _write_polar(case, tmp_path)
    if case.config is not None:
        code, text = _check_config(case, polar)
    elif case.subprocess:
        code, text = _run_subprocess(_argv(case, polar, tmp_path))
    else:
        try:
            code = main(_argv(case, polar, tmp_path))
        except SystemExit as stop:  # argparse's own refusals
            code = stop.code
        out, err = capsys.readouterr()
        text = err if code else out + err
        if code:
            assert not out, f"a refusal printed a result: {out[:300]}"
            assert len(err.strip().splitlines()) == 1, f"not one line: {err}"
    assert "Traceback" not in text, text
    assert code == case.exit, f"exit {code}, expected {case.exit}: {text[-600:]}"
    for needle in case.needles:
        assert needle in text, f"{needle!r} not in: {text[-1500:]}"


def test_the_corpus_is_at_least_thirty_inputs_of_each_kind_it_names():
    assert len(CASES) >= 30
    assert len({c.name for c in CASES}) == len(CASES)
    kinds = {"polar": 0, "cli": 0, "config": 0}
    for c in CASES:  # a polar case is one that fits a polar file; the rest are command lines
        kinds["config" if c.config else "polar" if c.argv[:1] == ("fit",) else "cli"] += 1
    assert all(kinds.values()), kinds


def test_a_number_yaml_reads_as_text_is_a_number():
    """``reynolds: 5e5`` (YAML 1.1: no dot, a string) is the number 5e5 where the schema wants
    a number; text where it wants text stays text."""
    from rom.config import schema_problem, typed_overrides

    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    name = cfg["active_polar_sets"][0]
    cfg["polar_sets"][name]["reynolds"] = yaml.safe_load("5e5")
    assert cfg["polar_sets"][name]["reynolds"] == "5e5"
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    typed_overrides(cfg, schema)
    assert cfg["polar_sets"][name]["reynolds"] == 5e5
    assert isinstance(cfg["polar_sets"][name]["airfoil"], str)
    assert schema_problem(cfg, schema) is None
