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


def cfd_targets():
    if not CFD["enabled"]:
        return []
    return [f"{CFD_DIR}/plunge_validation.csv"] + [
        f"{CFD_DIR}/figures/{fig}.png" for fig in ("fig9b", "fig10", "fig14", "fig15")
    ]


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
    cfd = "on" if config["cfd"]["enabled"] else "off (Figs 9b, 10, 14, 15 are skipped)"
    return f"polar sets: {sets}; CFD: {cfd}"
