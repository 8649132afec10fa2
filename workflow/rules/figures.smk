# The figures of the analysis for each polar set (PNG for the report, PDF alongside).


rule figure:
    input:
        polar="results/{ps}/polar.csv",
        plunge="results/{ps}/predictions_plunge.csv",
        pitch="results/{ps}/predictions_pitch.csv",
        added_mass="results/{ps}/predictions_added_mass.csv",
        lesp="results/{ps}/lesp.csv",
    output:
        png=report(
            "results/{ps}/figures/{fig}.png",
            caption="../report/figure.rst",
            category="{ps}",
            subcategory="{fig}",
        ),
        pdf="results/{ps}/figures/{fig}.pdf",
    log:
        "results/{ps}/logs/{fig}.log",
    params:
        spec=polar_spec,
    resources:
        runtime=5,
        mem_mb=1000,
    script:
        "../scripts/figure.py"
