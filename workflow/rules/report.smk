# Material for the HTML report (`snakemake --report results/report.html`).


rule errata_page:
    input:
        "docs/errata.md",
    output:
        report(
            f"{R}/report/errata.html",
            caption="../report/errata.rst",
            category="Errata",
        ),
    log:
        f"{R}/report/logs/errata.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=2,
        mem_mb=500,
    script:
        "../scripts/errata_page.py"
