# Predictions of the derived formulas for each polar set (plunging, pitching, added mass,
# separation), and the LESP of the plunging cycle.


rule predictions:
    input:
        fit=f"{R}/{{ps}}/fit.npz",
        # the polar the fit was made from: named and hashed in each table's provenance
        polar=f"{R}/{{ps}}/polar.csv",
        derived=f"{R}/derived/derived.json",
        code=CODE["predictions"],
    output:
        table=f"{R}/{{ps}}/predictions_{{table}}.csv",
        provenance=f"{R}/{{ps}}/predictions_{{table}}.provenance.json",
    log:
        f"{R}/{{ps}}/logs/predictions_{{table}}.log",
    wildcard_constraints:
        table="|".join(PREDICTIONS),
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        config=prediction_params,
    script:
        "../scripts/predictions.py"


rule lesp:
    input:
        code=CODE["lesp"],
    output:
        f"{R}/{{ps}}/lesp.csv",
    log:
        f"{R}/{{ps}}/logs/lesp.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=2,
        mem_mb=500,
    params:
        config=config_subset(
            {"kinematics": ("k", "a_eff_deg"), "lesp": ("alpha_star_deg",)}
        ),
    script:
        "../scripts/lesp.py"
