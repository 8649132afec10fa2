# The figures of the analysis for each polar set (PNG for the report, PDF alongside).


rule figure:
    input:
        polar=f"{R}/{{ps}}/polar.csv",
        plunge=f"{R}/{{ps}}/predictions_plunge.csv",
        pitch=f"{R}/{{ps}}/predictions_pitch.csv",
        added_mass=f"{R}/{{ps}}/predictions_added_mass.csv",
        lesp=f"{R}/{{ps}}/lesp.csv",
    output:
        png=report(
            f"{R}/{{ps}}/figures/{{fig}}.png",
            caption="../report/figure.rst",
            category="{ps}",
            subcategory="{fig}",
        ),
        pdf=f"{R}/{{ps}}/figures/{{fig}}.pdf",
    log:
        f"{R}/{{ps}}/logs/{{fig}}.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        spec=polar_spec,
    script:
        "../scripts/figure.py"
