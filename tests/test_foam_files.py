"""The OpenFOAM case files are written through foamlib; the golden files under
``tests/golden/foam_cases`` are the hand-made serializer's output of the same three cases
(steady, URANS, plunging; tiny mesh), written before it was replaced.  Both are parsed and
compared entry by entry: the cases OpenFOAM reads are the ones the committed campaign ran."""

import re
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFile

from cfd_cases.dictionaries import write_dictionaries
from cfd_cases.specs import Flow, PlungeCase, StaticCase

GOLDEN = Path(__file__).parent / "golden" / "foam_cases"
SPECS = {
    "steady": lambda: StaticCase(Flow(alpha_deg=4.0), mesh="tiny", iterations=60),
    "urans": lambda: StaticCase(Flow(alpha_deg=18.0), mesh="tiny", steady=False, processes=2),
    "plunge": lambda: PlungeCase(Flow(alpha_deg=15.0), k=0.5, H=0.1745, mesh="tiny", cycles=1),
}
# foamlib's parser is super-linear on long mixed lists (a polyLine of 40 points takes 2.7 s,
# the tiny mesh's edges minutes): blockMeshDict is compared token by token instead
TOKENIZED = {"blockMeshDict"}
_TOKEN = re.compile(r"[(){};\[\]]|[^\s(){};\[\]]+")


def _tokens(path: Path) -> list:
    """OpenFOAM's tokens of a file, numbers as numbers (``0`` and ``0.0`` are one value)."""
    out: list = []
    for t in _TOKEN.findall(path.read_text()):
        try:
            out.append(float(t))
        except ValueError:
            out.append(t)
    return out


def _same(a, b) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple, np.ndarray)) or isinstance(b, (list, tuple, np.ndarray)):
        if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
            return np.array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return a == b


@pytest.mark.parametrize("name", sorted(SPECS))
def test_the_case_files_are_the_golden_ones(name, tmp_path):
    write_dictionaries(SPECS[name](), tmp_path)
    golden = sorted(p.relative_to(GOLDEN / name) for p in (GOLDEN / name).rglob("*") if p.is_file())
    written = sorted(
        p.relative_to(tmp_path)
        for p in tmp_path.rglob("*")
        if p.is_file() and p.name != "6DoF.dat"  # a data table, not a dictionary
    )
    assert written == golden
    for rel in golden:
        old, new = GOLDEN / name / rel, tmp_path / rel
        if rel.name in TOKENIZED:
            assert _tokens(new) == _tokens(old), rel
        else:
            assert _same(FoamFile(new).as_dict(), FoamFile(old).as_dict()), rel


def test_the_comparison_sees_a_changed_entry(tmp_path):
    """The golden comparison is not vacuous: one changed number is a difference."""
    write_dictionaries(SPECS["steady"](), tmp_path)
    f = FoamFile(tmp_path / "system" / "fvSolution")
    f["solvers"]["p"]["relTol"] = 0.06
    golden = FoamFile(GOLDEN / "steady" / "system" / "fvSolution").as_dict()
    assert not _same(f.as_dict(), golden)
    mesh = tmp_path / "system" / "blockMeshDict"
    mesh.write_text(mesh.read_text().replace("edgeGrading", "simpleGrading", 1))
    assert _tokens(mesh) != _tokens(GOLDEN / "steady" / "system" / "blockMeshDict")
