# The figures of the analysis for each polar set (PNG for the report, PDF alongside); each
# figure job takes the files its figure draws from (FIGURE_INPUTS).


rule figure:
    input:
        unpack(figure_inputs),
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
        config=figure_params,
    script:
        "../scripts/figure.py"
