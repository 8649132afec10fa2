# Config validation, project checks and the input functions shared by the rules.
import json
import os
import sys
from pathlib import Path

from snakemake.utils import validate

import yaml

from rom.config import (
    ConfigError,
    check_config,
    grid_note,
    polar_set_config,
    regime_case_name,
    schema_problem,
    typed_overrides,
)
from rom.config_files import (
    record_build_config,
    resolve_polar_paths,
    share_given_config,
)
from rom.figures import theory_figure, theory_ids, vorticity_figures
from rom.figures import validation_figures as urans_validation_figures
from rom.layers import ENGINE_FILES, code_files

SCHEMA = yaml.safe_load(
    (Path(workflow.basedir) / "workflow/schemas/config.schema.yaml").read_text()
)


def refuse(message):
    """A configuration the workflow cannot run: the message alone (no traceback), exit 1."""
    print(message, file=sys.stderr)
    sys.exit(1)


typed_overrides(config, SCHEMA)  # --config 'kinematics={k: 1}' arrives as text
# the configuration as given (before the schema's defaults): what a successful run records
# for the next dry-run report to compare with (rom.config_files.record_build_config)
GIVEN_CONFIG = json.loads(json.dumps(config))
# and, where a dry-run report asks for it (workflow/plan_report.py), to that report
share_given_config(GIVEN_CONFIG)
problem = schema_problem(config, SCHEMA)  # a line each, naming the key: no dump
if problem:
    refuse(f"config (config/config.yaml and any --configfile/--config):\n{problem}")
validate(config, schema="../schemas/config.schema.yaml")
# a relative polar path is read beside the config file that gives it, else from the root
CONFIG_FOLDERS = resolve_polar_paths(config, workflow.configfiles, workflow.basedir)
try:
    # the α range each polar set's fit covers: a set's α* grid follows it (rom.config)
    POLAR_RANGES = check_config(config, Path(workflow.basedir), CONFIG_FOLDERS)
except ConfigError as err:
    refuse(f"config: {err}")
for (
    name,
    polar_range,
) in POLAR_RANGES.items():  # a set whose α* the polar cut, said once
    note = grid_note(config, name, polar_range)
    if note:
        print(f"note: {note}", file=sys.stderr)

R = config["results_dir"]  # every output lives under this directory
POLAR_SETS = config["active_polar_sets"]
FIGURES = theory_ids()  # each polar set's figures (rom.figures, the one registry)


wildcard_constraints:
    ps="|".join(POLAR_SETS),
    fig="fig[0-9]+[ab]?",


CFD = config["cfd"]
CFD_DIR = f"{R}/cfd/{CFD['level']}"
# with the campaign off, the validation figures come from the committed reference summaries
CFD_REFERENCE = CFD.get("reference")
# the mesh and time-step convergence study of the plunging cases, if committed
CFD_CONVERGENCE = CFD.get("convergence")
CFD_SOURCE = CFD_DIR if CFD["enabled"] else CFD_REFERENCE
VALIDATION_DIR = CFD_DIR if CFD["enabled"] else f"{R}/cfd_reference/{CFD['level']}"
# the paper's α* of Figs 11 and 13 (rom.figures)
VORTICITY_FIGURES = vorticity_figures()
MESH_STUDY = CFD.get("mesh_study")  # the attached range on a second mesh level, or None
BRANCHES = CFD.get("branches")  # both static branches past stall, or None
REGIME = CFD.get("regime") or []  # the regime sweep: plunges at other k and A_eff


def cfd_keys(*keys):
    return {k: CFD[k] for k in keys}


# --- what each job reads ----------------------------------------------------------------------
# Config reaches a job only through its params, narrowed to the keys it reads, so that a change
# reruns exactly the jobs that read the changed value (tests/test_dag.py checks every key).
ALL = None  # every key of a block


def canonical(value):
    """Mappings with sorted keys, recursively: Snakemake compares params by their text, so the
    order of keys in a user's YAML must not rerun a job."""
    if isinstance(value, dict):
        return {k: canonical(value[k]) for k in sorted(value)}
    if isinstance(value, list | tuple):
        return [canonical(v) for v in value]
    return value


def config_subset(blocks, cfg=None):
    """``{block: {key: value}}`` of the named keys (``ALL``: the whole block) of a config."""
    cfg = config if cfg is None else cfg
    return canonical(
        {
            b: dict(cfg[b]) if keys is ALL else {k: cfg[b][k] for k in keys}
            for b, keys in blocks.items()
        }
    )


def polar_set_keys(*keys):
    """Params: the named keys of polar set ``{ps}`` (a change of another set reruns nothing)."""

    def get(wildcards):
        spec = config["polar_sets"][wildcards.ps]
        return canonical({k: spec[k] for k in keys if k in spec})

    return get


# the keys of a polar set that make its polar, by source: a file polar does not depend on the
# grid or the Mach number a tool would run
POLAR_SOURCE_KEYS = {
    "file": ("source", "path", "airfoil", "reynolds"),
    "openfoam": ("source", "airfoil", "reynolds"),
    "xfoil": ("source", "airfoil", "reynolds", "mach", "n_crit", "alpha_deg"),
    "neuralfoil": ("source", "airfoil", "reynolds", "mach", "n_crit", "alpha_deg"),
}


def polar_params(wildcards):
    spec = config["polar_sets"][wildcards.ps]
    return polar_set_keys(*POLAR_SOURCE_KEYS[spec["source"]])(wildcards)


FIT_KEYS = ("mirror", "fit_range_deg", "smoothing", "cd_friction", "fit")

# prediction table -> the config it reads (alpha_grid: the polar set's own range if it has one,
# else the global grid where the set's polar carries the oscillation)
PREDICTION_KEYS = {
    "plunge": {
        "kinematics": ("k", "a_eff_deg"),
        "rom": ALL,
        "alpha_grid": ALL,
        "uncertainty": ALL,
    },
    "pitch": {
        "kinematics": ("pitch_amplitude_deg", "pitch_k", "pitch_axes_a"),
        "rom": ALL,
        "alpha_grid": ALL,
    },
    "added_mass": {
        "kinematics": ("pitch_amplitude_deg", "added_mass_k"),
        "rom": ALL,
        "alpha_grid": ALL,
    },
    "separation": {"kinematics": ("k", "a_eff_deg"), "rom": ALL},
}
PREDICTIONS = list(PREDICTION_KEYS)


def prediction_params(wildcards):
    return config_subset(
        PREDICTION_KEYS[wildcards.table],
        polar_set_config(config, wildcards.ps, POLAR_RANGES[wildcards.ps]),
    )


# figure -> the files it draws from (fit: the fitted polar; the rest: prediction tables), as
# the figure registry (rom.figures) lists them
def figure_inputs(wildcards):
    files = {
        "fit": f"{R}/{wildcards.ps}/fit.npz",
        "lesp": f"{R}/{wildcards.ps}/lesp.csv",
        "code": CODE["plots"],
    }
    for table in PREDICTIONS:
        files[table] = f"{R}/{wildcards.ps}/predictions_{table}.csv"
    return {k: files[k] for k in [*theory_figure(wildcards.fig).inputs, "code"]}


def figure_params(wildcards):
    return config_subset(theory_figure(wildcards.fig).config_keys)


SCRIPTS = Path(workflow.current_basedir).parent / "scripts"


def code(script, *extra):
    """The ``rom`` and ``cfd_cases`` files ``script`` runs (its module-level imports,
    transitively), and ``extra``."""
    return sorted({*code_files(SCRIPTS / script), *extra})


# The code a job runs, as its input: a change reruns the jobs that compute with it (a figure
# label reruns figures only; the engine reruns the derivation and what uses its formulas).
# Read from each script's imports, so that a new import is a new input without a list to edit;
# the derivation and the ε-study call the whole engine (its routes are imported on use).
ENGINE = [f"rom/{f}" for f in ENGINE_FILES]
CODE = {
    "polar": code("polar.py"),
    "fit": code("fit.py"),
    "predictions": code("predictions.py"),
    "lesp": code("lesp.py"),
    "derive": code("derive.py", *ENGINE),
    "verification": code("verification.py", *ENGINE),
    "validation": code("plunge_validation.py"),
    "cfd_static": code("cfd_static.py"),
    "cfd_plunge": code("cfd_plunge.py"),
    "cfd_mesh_study": code("cfd_mesh_study.py"),
    "cfd_polar": code("cfd_polar.py"),
    "cfd_branch": code("cfd_branch.py"),
    "static_hysteresis_figure": code("static_hysteresis_figure.py"),
    "branch_validation": code("branch_validation.py"),
    "regime_validation": code("regime_validation.py"),
    "regime_figures": code("regime_figures.py"),
    "plots": code("figure.py"),
    "verification_figure": code("verification_figure.py"),
    "mesh_sensitivity_figure": code("mesh_sensitivity_figure.py"),
    "convergence": code("plunge_convergence.py"),
    "mesh_validation": code("mesh_validation.py"),
    "report_page": code("report_page.py"),
}


def _reference_summaries(kind, reference=None):
    base = Path(workflow.basedir)
    found = (base / (reference or CFD_REFERENCE or "-") / kind).glob(
        "a*.json"
    )  # an absolute path stays
    return sorted(
        str(p.relative_to(base)) if p.is_relative_to(base) else str(p) for p in found
    )


def validation_plunges():
    if CFD["enabled"]:
        return expand(f"{CFD_DIR}/plunge/a{{a}}.json", a=CFD["plunge_alpha_star_deg"])
    return _reference_summaries("plunge")


def validation_statics():
    if CFD["enabled"]:
        return expand(f"{CFD_DIR}/static/a{{a}}.json", a=CFD["static_alpha_deg"])
    return _reference_summaries("static")


def _regime_found():
    names = [regime_case_name(c) for c in REGIME]
    if CFD["enabled"]:
        return [f"{CFD_DIR}/regime/{n}.json" for n in names]
    found = [
        f"{CFD_REFERENCE}/regime/{n}.json"
        for n in names
        if Path(workflow.basedir, CFD_REFERENCE or "-", "regime", f"{n}.json").exists()
    ]
    if names and len(found) < len(names):
        print(
            f"note: cfd.regime: {len(found)} of {len(names)} cases committed under "
            f"{CFD_REFERENCE}/regime; the regime validation scores those",
            file=sys.stderr,
        )
    return found


REGIME_PLUNGES = _regime_found()  # once: its note is said once


def regime_plunges():
    """The regime sweep's summaries: run (campaign), or the committed ones (reference)."""
    return REGIME_PLUNGES


def regime_targets():
    """The regime validation and its figures, where any regime case is run or committed."""
    if not regime_plunges() or not (CFD["enabled"] or reference_ready()):
        return []
    return [
        f"{VALIDATION_DIR}/regime/regime_validation.csv",
        f"{VALIDATION_DIR}/regime/model_ranking_by_regime.csv",
        f"{VALIDATION_DIR}/figures/regime_lift_change.png",
        f"{VALIDATION_DIR}/figures/regime_error_map.png",
    ]


def regime_polar():
    """The polar the regime sweep is scored on: the campaign's, or where its static angles were
    carried past 25 deg (an oscillation of A_eff = 10 deg leaves the campaign's), the polar
    extended by them (cfd_cases/reference/README.md)."""
    extended = f"{CFD_SOURCE}/polar_extended.csv"
    if not CFD["enabled"] and Path(workflow.basedir, extended).exists():
        return extended
    return f"{CFD_SOURCE}/polar.csv"


def validation_vorticity():
    """Snapshots for Figs 11 and 13: the configured (campaign) or committed (reference) ones."""
    out = {}
    for fig, a in VORTICITY_FIGURES.items():
        path = f"{CFD_SOURCE}/plunge/a{a:g}_vorticity.npz"
        if CFD["enabled"]:
            if a in CFD["plunge_alpha_star_deg"]:
                out[fig] = path
        elif Path(workflow.basedir, path).exists():
            out[fig] = path
    return out


def validation_observations():
    """The leading-edge-vortex judgement from the snapshots (observations.json), where the
    polar's directory has one: an input of the comparison with the paper."""
    path = f"{CFD_SOURCE}/observations.json"
    return [path] if Path(workflow.basedir, path).exists() else []


def validation_figures():
    return [*urans_validation_figures(), *validation_vorticity()]


def reference_ready():
    """Committed summaries to validate against: plunging cases and the static polar."""
    polar = Path(workflow.basedir, CFD_REFERENCE or "-", "polar.csv")
    return bool(validation_plunges()) and polar.exists()


def _mesh_references():
    """The meshes of the ranking per mesh (cfd.mesh_references) whose directory holds a
    polar and plunging cases; the others named in a note."""
    found, missing = {}, []
    for mesh, directory in (CFD.get("mesh_references") or {}).items():
        if directory is None:  # left out (a config on top can set a key, not remove it)
            continue
        polar = f"{directory}/polar.csv"
        plunges = _reference_summaries("plunge", directory)
        observations = f"{directory}/observations.json"  # the LEV from its snapshots
        upward = f"{directory}/branches/polar_up.csv"  # its upward sweep past stall
        if Path(workflow.basedir, polar).is_file() and plunges:
            found[mesh] = {"polar": polar, "plunge": plunges}
            if Path(workflow.basedir, observations).is_file():
                found[mesh]["observations"] = [observations]
            if Path(workflow.basedir, upward).is_file():
                found[mesh]["upward"] = [upward]
        else:
            missing.append(f"{mesh} ({directory})")
    if missing:
        print(
            f"note: cfd.mesh_references: no polar.csv and plunge/a*.json in "
            f"{', '.join(missing)}; the ranking per mesh leaves them out",
            file=sys.stderr,
        )
    return found


MESH_REFERENCES = _mesh_references()  # once: its note is said once


def mesh_validation_inputs(wildcards):
    """Each mesh's polar, plunging cases, LEV observations and upward sweep (where it has
    them), named polar_<mesh>, plunge_<mesh>, observations_<mesh>, upward_<mesh>."""
    return {
        f"{key}_{mesh}": files
        for mesh, ref in MESH_REFERENCES.items()
        for key, files in ref.items()
    }


def mesh_targets():
    if not MESH_REFERENCES:
        return []
    return [
        f"{R}/cfd_reference/meshes/mesh_validation.csv",
        f"{R}/cfd_reference/meshes/model_ranking_by_mesh.csv",
        f"{R}/cfd_reference/meshes/paper_comparison_by_mesh.csv",
        f"{R}/cfd_reference/meshes/figures/mesh_lift_change.png",
        f"{R}/cfd_reference/meshes/figures/mesh_static_polars.png",
    ]


def convergence_summaries():
    """The summaries the convergence manifest names (paths relative to it), as inputs."""
    manifest = Path(workflow.basedir, CFD_CONVERGENCE or "-", "cases.json")
    if not manifest.is_file():
        return []
    cases = json.loads(manifest.read_text())["cases"]
    base = Path(CFD_CONVERGENCE)
    return sorted(
        {
            os.path.normpath(base / c[key])
            for c in cases
            for key in ("plunge", "static")
            if c.get(key) is not None  # a static case still running
        }
    )


def convergence_targets():
    if not Path(workflow.basedir, CFD_CONVERGENCE or "-", "cases.json").is_file():
        return []
    return [
        f"{R}/cfd_reference/convergence/plunge_convergence.csv",
        f"{R}/cfd_reference/convergence/grid_convergence_index.csv",
        f"{R}/cfd_reference/convergence/paper_comparison_refined.csv",
    ]


def mesh_study_inputs(level):
    if level is None:
        return []
    return expand(f"{R}/cfd/{level}/static/a{{a}}.json", a=MESH_STUDY["alpha_deg"])


def mesh_study_targets():
    """The mesh-sensitivity figure: from the campaign's mesh study, or the committed one."""
    if CFD["enabled"]:
        present = bool(MESH_STUDY)
    else:
        present = Path(
            workflow.basedir, CFD_REFERENCE or "-", "mesh_study.csv"
        ).exists()
    return [f"{VALIDATION_DIR}/figures/mesh_sensitivity.png"] if present else []


def branch_start(wildcards):
    """The campaign angle a static branch starts from: below it (up), its top angle (down)."""
    a = (
        BRANCHES["up_from_deg"]
        if wildcards.direction == "up"
        else max(BRANCHES["alpha_deg"])
    )
    # the config's own spelling of the angle (13, not 13.0): the name the static rule writes
    a = next(x for x in CFD["static_alpha_deg"] if x == a)
    return f"{CFD_DIR}/static/a{a}.json"


def branch_runtime(wildcards):
    """Minutes for a whole branch: its angles one after another, at the static rule's 60
    each (the cluster profile sets its own)."""
    return 60 * len(BRANCHES["alpha_deg"])


def branch_targets():
    """Both static branches and the hysteresis figure: run (campaign) or committed."""
    if CFD["enabled"]:
        present = bool(BRANCHES)
    else:
        present = all(
            Path(
                workflow.basedir, CFD_REFERENCE or "-", f"branches/polar_{d}.csv"
            ).exists()
            for d in ("up", "down")
        )
    if not present:
        return []
    return [
        f"{VALIDATION_DIR}/figures/static_hysteresis.png",
        f"{VALIDATION_DIR}/branches/branch_validation.csv",
    ]


def cfd_targets():
    targets = mesh_study_targets() + branch_targets() + regime_targets()
    if not CFD["enabled"] and not reference_ready():
        return targets
    return (
        targets
        + [
            f"{VALIDATION_DIR}/plunge_validation.csv",
            f"{VALIDATION_DIR}/paper_comparison.csv",
        ]
        + [f"{VALIDATION_DIR}/figures/{fig}.png" for fig in validation_figures()]
    )


def polar_spec(wildcards):
    return config["polar_sets"][wildcards.ps]


def polar_source_input(wildcards):
    spec = polar_spec(wildcards)
    if spec["source"] == "file":
        return [spec["path"]]
    if spec["source"] == "openfoam":  # the static polar of the URANS campaign (cfd.smk)
        return [f"{R}/cfd/{config['cfd']['level']}/polar.csv"]
    return []


def front_page_urans_figures():
    """The URANS figures the front page shows: those the validation draws, if it runs."""
    return [f for f in cfd_targets() + mesh_targets() if f.endswith(".png")]


def front_page_urans_tables():
    tables = [f for f in cfd_targets() if f.endswith(".csv")]
    more = [
        f"{VALIDATION_DIR}/model_ranking.csv",
        f"{VALIDATION_DIR}/model_cost.csv",
        f"{VALIDATION_DIR}/campaign_cost.csv",
    ]
    return (
        tables
        + (more if tables else [])
        + [t for t in convergence_targets() + mesh_targets() if t.endswith(".csv")]
    )


def all_targets():
    targets = [
        f"{R}/derived/derived.json",
        f"{R}/derived/formulas.html",
        f"{R}/verification/verification_summary.csv",
        f"{R}/verification/verification.png",
        f"{R}/report/errata.html",
        f"{R}/report/index.html",
    ]
    for ps in POLAR_SETS:
        targets += [f"{R}/{ps}/fit.csv", f"{R}/{ps}/fit.json"]
        targets += [f"{R}/{ps}/predictions_{t}.csv" for t in PREDICTIONS]
        targets += [f"{R}/{ps}/lesp.csv"]
        targets += [f"{R}/{ps}/figures/{fig}.png" for fig in FIGURES]
    targets += cfd_targets() + convergence_targets() + mesh_targets()
    return targets


def startup_message():
    sets = ", ".join(POLAR_SETS)
    if CFD["enabled"]:
        cfd = "on (the URANS campaign runs)"
    elif reference_ready():
        cfd = f"off; validation figures from the reference data in {CFD_REFERENCE}"
    elif validation_plunges():
        cfd = (
            f"off; {CFD_REFERENCE} has plunging cases but no static polar.csv yet (campaign "
            "incomplete): the URANS validation figures are skipped"
        )
    else:
        cfd = "off (no reference data: the URANS validation figures are skipped)"
    return f"polar sets: {sets}; CFD: {cfd}"
