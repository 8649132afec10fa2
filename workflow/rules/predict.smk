# Predictions of the derived formulas for each polar set (plunging, pitching, added mass, LESP).


rule predictions:
    input:
        polar=f"{R}/{{ps}}/polar.csv",
        derived=f"{R}/derived/derived.json",
    output:
        plunge=f"{R}/{{ps}}/predictions_plunge.csv",
        pitch=f"{R}/{{ps}}/predictions_pitch.csv",
        added_mass=f"{R}/{{ps}}/predictions_added_mass.csv",
        lesp=f"{R}/{{ps}}/lesp.csv",
    log:
        f"{R}/{{ps}}/logs/predictions.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        spec=polar_spec,
    script:
        "../scripts/predictions.py"
