# Predictions of the derived formulas for each polar set (plunging, pitching, added mass, LESP).


rule predictions:
    input:
        polar="results/{ps}/polar.csv",
        derived="results/derived/derived.json",
    output:
        plunge="results/{ps}/predictions_plunge.csv",
        pitch="results/{ps}/predictions_pitch.csv",
        added_mass="results/{ps}/predictions_added_mass.csv",
        lesp="results/{ps}/lesp.csv",
    log:
        "results/{ps}/logs/predictions.log",
    params:
        spec=polar_spec,
    resources:
        runtime=10,
        mem_mb=2000,
    script:
        "../scripts/predictions.py"
