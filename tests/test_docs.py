"""Docs are tests: every fenced command block of README.md and config/README.md runs here.

Each document runs in order in a scratch copy of the project (its tracked files, this
checkout's ``.venv``), so commands that write ``results/`` or a user's file do so there.  An
HTML comment just above a block (invisible when the page is rendered) says how it runs:

* no comment, or ``<!-- doc-test: run -->``: every command as written; each must succeed.
  ``make`` runs with ``-o install -o install-dev``: the environment is the test's own (a
  ``make`` in the copy would point this checkout's editable install at the copy).
* ``<!-- doc-test: plan -->``: long jobs (the main job, the URANS campaign, a cluster run).
  Each command is checked without its hours of work: ``make T`` must plan (``make -n``) and,
  for the main job, Snakemake must plan the run the recipe would start (its ``-n``);
  ``snakemake …`` runs with ``-n``; ``python -m cfd_cases …`` must parse (the flags are a
  contract) without running a solver.
* ``<!-- doc-test: file NAME -->`` on a ``yaml`` block: the block is written to ``NAME`` in the
  copy, for the commands after it (and must be YAML).

A block in another language, or a ``yaml`` block without a file name, fails the test: an
example nobody runs is the one that rots.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml
from project_copy import ROOT, environment, project_copy

DOCS = ("README.md", "config/README.md")
MARKER = re.compile(r"<!--\s*doc-test:\s*(\w+)\s*(\S*)\s*-->")
FENCE = re.compile(r"^```(\w*)\n(.*?)^```\s*$", re.M | re.S)
SHELLS = ("sh", "bash", "console")


@dataclass(frozen=True)
class Block:
    doc: str
    line: int
    lang: str
    mode: str
    arg: str
    text: str

    @property
    def id(self) -> str:
        return f"{self.doc}:{self.line}"


def blocks(doc: str) -> list[Block]:
    """The fenced blocks of a document with the marker of the line above each."""
    text = (ROOT / doc).read_text()
    found = []
    for m in FENCE.finditer(text):
        before = text[: m.start()].rstrip("\n").rsplit("\n", 1)[-1]
        marker = MARKER.search(before)
        mode, arg = marker.groups() if marker else ("run", "")
        line = text.count("\n", 0, m.start()) + 1
        found.append(Block(doc, line, m.group(1), mode, arg, m.group(2)))
    return found


def commands(text: str) -> list[list[str]]:
    """A shell block's commands: continuation lines joined, comments dropped."""
    joined = re.sub(r"\\\n", " ", text)
    return [words for line in joined.splitlines() if (words := shlex.split(line, comments=True))]


@pytest.fixture(scope="module")
def scratch(tmp_path_factory) -> Path:
    """A copy of the project (as checked out, edits included) with this .venv and a warm
    derivation cache for the workflow and for `rom derive`."""
    root = tmp_path_factory.mktemp("docs") / "project"
    return project_copy(root, caches=("results/derived/cache", ".rom-cache"))


def shell(cmd: list[str] | str, cwd: Path, timeout: float = 900) -> subprocess.CompletedProcess:
    env = {  # a make of the docs is the user's, not a sub-make of `make test`
        k: v for k, v in environment(cwd).items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")
    }
    env["ROM_CACHE_DIR"] = str(cwd / ".rom-cache")
    if isinstance(cmd, list):
        cmd = shlex.join(cmd)
    t0 = time.perf_counter()
    try:
        return subprocess.run(
            ["bash", "-euo", "pipefail", "-c", cmd],
            cwd=cwd,
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    finally:  # measured, not asserted: `pytest -s` shows where a doc's run spends its time
        print(f"{time.perf_counter() - t0:6.1f} s  {cmd}")


def ok(proc: subprocess.CompletedProcess, what: str) -> None:
    assert proc.returncode == 0, (
        f"{what} failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    )


def as_run(words: list[str]) -> list[str]:
    if words[0] == "make":
        return ["make", "-o", "install", "-o", "install-dev", *words[1:]]
    return words


def plan(words: list[str], cwd: Path) -> None:
    """Check a long job's command without doing its work (see the module docstring)."""
    what = shlex.join(words)
    if words[0] == "make":
        dry = shell(["make", "-n", *as_run(words)[1:]], cwd)
        ok(dry, f"make -n of `{what}`")
        for line in dry.stdout.splitlines():
            if "run_workflow.sh" in line:  # the main job: Snakemake plans the run
                ok(shell(f"{line} -n", cwd), f"the plan of `{what}` ({line} -n)")
    elif Path(words[0]).name == "snakemake":
        ok(shell([*words, "-n"], cwd), f"`{what} -n`")
    elif words[:3] == ["python", "-m", "cfd_cases"]:
        from cfd_cases.__main__ import parser

        try:
            parser().parse_args(words[3:])
        except SystemExit as exc:  # argparse's way of refusing
            raise AssertionError(f"`{what}`: python -m cfd_cases refuses these arguments") from exc
    else:
        raise AssertionError(f"`{what}`: no way to plan this command; mark its block run")


@pytest.mark.parametrize("doc", DOCS)
def test_every_block_says_how_it_runs(doc):
    for b in blocks(doc):
        assert b.mode in ("run", "plan", "file"), f"{b.id}: unknown doc-test mode {b.mode!r}"
        if b.lang == "yaml":
            assert b.mode == "file" and b.arg, f"{b.id}: a yaml block needs doc-test: file NAME"
        else:
            assert b.lang in (*SHELLS, "python"), f"{b.id}: a {b.lang!r} block cannot run"
            assert b.mode != "file", f"{b.id}: doc-test: file is for yaml blocks"


@pytest.mark.parametrize("doc", DOCS)
def test_the_command_blocks_run_as_documented(doc, scratch):
    ran = 0
    for b in blocks(doc):
        if b.lang == "yaml":
            yaml.safe_load(b.text)  # a broken example fails here, not in the user's run
            (scratch / b.arg).write_text(b.text)
        elif b.lang == "python":
            ok(shell([".venv/bin/python", "-c", b.text], scratch), f"{b.id} (python)")
        elif b.mode == "plan":
            for words in commands(b.text):
                plan(words, scratch)
        else:
            for words in commands(b.text):
                ok(shell(as_run(words), scratch), f"{b.id}: `{shlex.join(words)}`")
        ran += 1
    assert ran, f"{doc} has no command block"
