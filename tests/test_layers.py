"""The package's architecture: layers that import only downwards, a public API, and the workflow's
code inputs read from the scripts' imports."""

import ast
import re
from pathlib import Path

import pytest

import rom
from rom.layers import CFD_CASES_LAYER, ENGINE_FILES, LAYERS, PACKAGE, code_files

ROOT = PACKAGE.parent
MODULES = sorted(PACKAGE.rglob("*.py"))
CFD_MODULES = sorted((ROOT / "cfd_cases").rglob("*.py"))


def layer_of(path: Path) -> int:
    rel = path.relative_to(PACKAGE)
    return LAYERS[rel.parts[0] if len(rel.parts) > 1 else rel.stem]


def imported_modules(path: Path) -> list[tuple[int, str]]:
    """(line, module) of every import in ``path``, inside functions too, relative ones resolved."""
    here = path.relative_to(ROOT).parent.parts
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(here[: len(here) - node.level + 1])
                out.append((node.lineno, ".".join(base + ([node.module] if node.module else []))))
            elif node.module:
                out.append((node.lineno, node.module))
        elif isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
    return out


def imported_rom_modules(path: Path) -> list[tuple[int, str]]:
    """(line, module) of every ``rom`` import in ``path``, inside functions too."""
    return [(line, m) for line, m in imported_modules(path) if m.split(".")[0] == "rom"]


def layer_of_module(module: str) -> int:
    parts = module.split(".")[1:]
    return LAYERS[parts[0]] if parts else LAYERS["__init__"]


def test_every_module_has_a_layer():
    unplaced = [str(p.relative_to(ROOT)) for p in MODULES if p.parent == PACKAGE]
    unplaced = [p for p in unplaced if Path(p).stem not in LAYERS]
    subpackages = {p.relative_to(PACKAGE).parts[0] for p in MODULES if p.parent != PACKAGE}
    assert not unplaced and subpackages <= set(LAYERS), (unplaced, subpackages - set(LAYERS))


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_imports_from_a_higher_layer(path):
    mine = layer_of(path)
    upward = [
        f"line {line}: {module} (layer {layer_of_module(module)})"
        for line, module in imported_rom_modules(path)
        if layer_of_module(module) > mine
    ]
    assert not upward, f"{path.relative_to(ROOT)} (layer {mine}) imports upwards: {upward}"


def test_the_engine_is_self_contained():
    """The engine's source keys the derivation cache: it may use nothing outside ``engine/``
    but the file writer and the layer map (whose content cannot change a formula)."""
    for path in (PACKAGE / "engine").glob("*.py"):
        outside = {
            m
            for _, m in imported_rom_modules(path)
            if not m.startswith("rom.engine") and m not in ("rom.files", "rom.layers")
        }
        assert not outside, (path.name, outside)
    assert set(ENGINE_FILES) == {
        p.relative_to(PACKAGE).as_posix() for p in (PACKAGE / "engine").glob("*.py")
    }


def test_the_public_api_resolves_every_name():
    namespace: dict = {}
    exec("from rom import *", namespace)  # noqa: S102
    missing = [n for n in rom.__all__ if n not in namespace]
    assert not missing and len(rom.__all__) == len(set(rom.__all__))
    for name in rom.__all__:
        assert name in rom.__doc__, f"{name} is public but not in rom's docstring"
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        rom.nonsense  # noqa: B018


def test_a_script_runs_the_files_it_imports_and_no_others(tmp_path):
    fit = set(code_files(ROOT / "workflow/scripts/fit.py"))
    assert {"rom/polars/fits.py", "rom/polars/polar.py", "rom/files.py"} <= fit
    assert not any(f.startswith(("rom/engine", "rom/analysis", "rom/plots")) for f in fit)
    script = tmp_path / "new.py"
    script.write_text("import json\n\nfrom rom.analysis.paper import URANS_CLAIMS\n")
    found = set(code_files(script))
    # the import, what it imports in turn (the engine's symbols), and the packages' __init__
    assert {"rom/analysis/paper.py", "rom/engine/model.py", "rom/analysis/__init__.py"} <= found
    assert "rom/analysis/predict.py" not in found


def test_the_architecture_page_lists_every_module():
    page = (ROOT / "docs/architecture.md").read_text()
    cfd = sorted((ROOT / "cfd_cases").glob("*.py"))
    missing = [
        str(p.relative_to(ROOT))
        for p in MODULES + cfd
        if p.name != "__init__.py" or p.parent == PACKAGE
        if f"`{p.relative_to(ROOT).as_posix()}`" not in page
    ]
    assert not missing, f"docs/architecture.md does not list {missing}"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_rom_imports_nothing_of_cfd_cases_nor_foamlib(path):
    """The boundary runs one way: ``cfd_cases`` writes the records of ``rom.records``; ``rom``
    reads them and knows nothing of OpenFOAM cases or their file formats."""
    across = [
        f"line {line}: {m}"
        for line, m in imported_modules(path)
        if m.split(".")[0] in ("cfd_cases", "foamlib")
    ]
    assert not across, f"{path.relative_to(ROOT)} imports {across}"


@pytest.mark.parametrize("path", CFD_MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_cfd_cases_imports_only_rom_s_lower_layers(path):
    high = [
        f"line {line}: {m} (layer {layer_of_module(m)})"
        for line, m in imported_rom_modules(path)
        if layer_of_module(m) > CFD_CASES_LAYER
    ]
    assert not high, f"{path.relative_to(ROOT)} imports {high}"


def test_a_cfd_job_runs_cfd_cases_and_a_polar_job_does_not():
    """``cfd_cases`` files are code inputs of the jobs that run them, and of no others."""
    static = set(code_files(ROOT / "workflow/scripts/cfd_static.py"))
    assert {"cfd_cases/mesh.py", "cfd_cases/run.py", "rom/records.py"} <= static
    for script in ("cfd_polar.py", "plunge_validation.py", "regime_validation.py", "fit.py"):
        found = code_files(ROOT / "workflow/scripts" / script)
        assert not [f for f in found if f.startswith("cfd_cases/")], (script, found)
    assert "rom/records.py" in code_files(ROOT / "workflow/scripts/cfd_polar.py")


@pytest.mark.parametrize("path", MODULES + CFD_MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_module_outgrows_one_responsibility(path):
    """A module over 400 lines has, so far, always held more than one idea (the runner held
    process, guards and resume; the campaign static, branch and plunge): split it by what it
    does, and give each part its row in docs/architecture.md."""
    lines = len(path.read_text().splitlines())
    assert lines <= 400, f"{path.relative_to(ROOT)}: {lines} lines"


def test_symbols_become_numbers_in_one_place():
    """SymPy's code generation (``lambdify``) is called by ``rom.engine.numeric`` alone: the
    compiled ROM, a derived formula's value, Kirchhoff's x0, Øye's separated lift and the
    verification's curves all go through its ``numpy_function``."""
    callers = sorted(
        str(p.relative_to(PACKAGE))
        for p in PACKAGE.rglob("*.py")
        if re.search(r"\blambdify\(", p.read_text())
    )
    assert callers == ["engine/numeric.py"]
