# Geometric-control averaging of an oscillating wing (Taha et al. 2021): from a static polar to
# every figure of the analysis and an HTML report. See README.md and config/README.md.
from snakemake.utils import min_version

min_version("8.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/polars.smk"
include: "workflow/rules/symbolic.smk"
include: "workflow/rules/predict.smk"
include: "workflow/rules/verify.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/cfd.smk"
include: "workflow/rules/report.smk"


report: "workflow/report/workflow.rst"


onstart:
    print(startup_message())


onsuccess:
    record_build_config(GIVEN_CONFIG, R)


rule all:
    default_target: True
    input:
        all_targets(),
