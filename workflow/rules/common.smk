# Config validation, project checks and the input functions shared by the rules.
from pathlib import Path

from snakemake.utils import validate

from rom.pipeline import ConfigError, check_config

validate(config, schema="../schemas/config.schema.yaml")
try:
    check_config(config, Path(workflow.basedir))
except ConfigError as err:
    raise ValueError(f"config: {err}") from None

R = config["results_dir"]  # every output lives under this directory
POLAR_SETS = config["active_polar_sets"]
ENGINE = sorted(str(p) for p in Path(workflow.basedir, "rom").glob("*.py"))
FIGURES = ["fig4", "fig5a", "fig5b", "fig6", "fig7", "fig8", "fig9a", "fig12"]


wildcard_constraints:
    ps="|".join(POLAR_SETS),
    fig="fig[0-9]+[ab]?",


CFD = config["cfd"]
CFD_DIR = f"{R}/cfd/{CFD['level']}"
# with the campaign off, the validation figures come from the committed reference summaries
CFD_REFERENCE = CFD.get("reference")
CFD_SOURCE = CFD_DIR if CFD["enabled"] else CFD_REFERENCE
VALIDATION_DIR = CFD_DIR if CFD["enabled"] else f"{R}/cfd_reference/{CFD['level']}"
VORTICITY_FIGURES = {"fig11": 20, "fig13": 15}  # the paper's α* of Figs 11 and 13
MESH_STUDY = CFD.get("mesh_study")  # the attached range on a second mesh level, or None


def cfd_keys(*keys):
    return {k: CFD[k] for k in keys}


def _reference_summaries(kind):
    base = Path(workflow.basedir)
    found = (base / (CFD_REFERENCE or "-") / kind).glob(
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


def validation_vorticity():
    """Snapshots for Figs 11 and 13: the configured (campaign) or committed (reference) ones."""
    out = {}
    for fig, a in VORTICITY_FIGURES.items():
        path = f"{CFD_SOURCE}/plunge/a{a}_vorticity.npz"
        if CFD["enabled"]:
            if a in CFD["plunge_alpha_star_deg"]:
                out[fig] = path
        elif Path(workflow.basedir, path).exists():
            out[fig] = path
    return out


def validation_figures():
    return [
        "fig9a",
        "fig9b",
        "fig10",
        "fig12",
        "fig14",
        "fig15",
        *validation_vorticity(),
    ]


def reference_ready():
    """Committed summaries to validate against: plunging cases and the static polar."""
    polar = Path(workflow.basedir, CFD_REFERENCE or "-", "polar.csv")
    return bool(validation_plunges()) and polar.exists()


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


def cfd_targets():
    targets = mesh_study_targets()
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


def all_targets():
    targets = [
        f"{R}/derived/derived.json",
        f"{R}/derived/formulas.html",
        f"{R}/verification/verification_summary.csv",
        f"{R}/report/errata.html",
    ]
    for ps in POLAR_SETS:
        targets += [f"{R}/{ps}/fit.csv", f"{R}/{ps}/predictions_plunge.csv"]
        targets += [f"{R}/{ps}/figures/{fig}.png" for fig in FIGURES]
    targets += cfd_targets()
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
