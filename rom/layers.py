"""The layers of ``rom``, lowest first (standard library only: the workflow reads this at parse
time, and the import-graph test checks that no module imports from a higher layer).

====  ===========================  ====================================================
 0    ``files``, ``layers``,        writing result files; this map; the ROM's constants
      ``parameters``,               and the motion's vocabulary, with one set of defaults;
      ``kinematics``, ``records``,  the motion (3.1) and its α_eff, defined once; the URANS
      ``figures``                   result records (the contract with cfd_cases); the figure
                                    registry (the rules, the figure script and the report)
 1    ``engine/``                   the symbolic engine: ROM, Lie brackets, VOC, averaging
 1    ``polars/``                   reading, sourcing and fitting steady polars
 2    ``numerics/``                 time integration of the ROM, numeric evaluation
 2    ``config``, ``config_files``  the workflow configuration's checks; its files (YAML
                                    errors with their line, relative polar paths)
 3    ``analysis/``                 predictions, tables, the paper's claims, ε-study, URANS
 4    ``plots/``                    figures only: they draw tables, they compute nothing
 5    ``cli``, ``__init__``         the command line and the public API
====  ===========================  ====================================================

``cfd_cases`` (writing, running and reading OpenFOAM cases) sits above ``rom``'s layers 0 and 1:
it writes the records of :mod:`rom.records` and builds branch polars with :mod:`rom.polars`, and
``rom`` never imports it (nor foamlib), so the boundary runs one way (``CFD_CASES_LAYER``).

``ENGINE_FILES``: the engine's source files (relative to the package).  Their hash keys the
derivation cache (:mod:`rom.engine.derive`) and they are the code input of the workflow's
derive job; changing any other module re-derives nothing.
"""

import functools
from pathlib import Path

PACKAGE = Path(__file__).parent

LAYERS = {
    "files": 0,
    "layers": 0,
    "parameters": 0,
    "records": 0,
    "kinematics": 0,
    "figures": 0,
    "engine": 1,
    "polars": 1,
    "numerics": 2,
    "config": 2,
    "config_files": 2,
    "analysis": 3,
    "plots": 4,
    "cli": 5,
    "__init__": 5,
}

# the highest rom layer cfd_cases may import: the records, files, constants and polars
CFD_CASES_LAYER = 1
# the project's packages whose files a job runs (its code inputs): rom and cfd_cases
PROJECT = PACKAGE.parent
PACKAGES = (PACKAGE, PROJECT / "cfd_cases")

ENGINE_FILES = tuple(
    sorted(p.relative_to(PACKAGE).as_posix() for p in (PACKAGE / "engine").glob("*.py"))
)


def _package_of(path: Path) -> Path | None:
    return next((p for p in PACKAGES if p in path.parents), None)


def module_file(module: str) -> Path | None:
    """The source file of a project module (``rom.analysis.tables``, ``cfd_cases.mesh``), or
    None if it is not one."""
    parts = module.split(".")
    if parts[0] not in {p.name for p in PACKAGES}:
        return None
    base = PROJECT.joinpath(*parts)
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _package_inits(path: Path) -> list[Path]:
    """The ``__init__.py`` files that run when the module at ``path`` is imported."""
    out, d, package = [], path.parent, _package_of(path)
    while d == package or package in d.parents:
        out.append(d / "__init__.py")
        d = d.parent
    return [p for p in out if p.is_file()]


@functools.cache  # the workflow asks once per job: parse each file once
def _imports(path: Path) -> tuple[Path, ...]:
    """The project modules that ``path`` imports at module level (not inside functions: a
    function-level import is a dependency of that function only, see :func:`code_files`)."""
    import ast

    tree = ast.parse(path.read_text(), str(path))
    here = path.relative_to(PROJECT).parent.parts if _package_of(path) else None
    found = []
    for node in tree.body:
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if here is None:
                    continue
                base = list(here[: len(here) - node.level + 1])
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            names = [mod] + [f"{mod}.{a.name}" for a in node.names]  # a name may be a module
        for name in names:
            f = module_file(name)
            if f is not None:
                found.append(f)
    return tuple(found)


def code_files(*paths: Path | str) -> list[str]:
    """Every ``rom`` and ``cfd_cases`` source file that runs when the given files (workflow
    scripts or modules) are imported: the transitive closure of their module-level imports, with
    the packages' ``__init__.py``.  Paths relative to the project root (the workflow's code
    inputs).

    Imports inside functions are not followed: ``rom`` keeps only optional work there (the
    engine when no ``derived.json`` is given, XFOIL when a polar set asks for it).
    """
    todo = [Path(p).resolve() for p in paths]
    seen: set[Path] = set()
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        todo += _imports(p)
        if _package_of(p):
            todo += _package_inits(p)
    return sorted(p.relative_to(PROJECT).as_posix() for p in seen if _package_of(p))
