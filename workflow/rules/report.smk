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


rule report_page:
    # the front page: every figure with its caption, the formulas, the tables, the errata
    input:
        derived=f"{R}/derived/derived.json",
        errata="docs/errata.md",
        captions="workflow/report/captions.yaml",
        table_captions=expand(
            "workflow/report/{name}.rst",
            name=[
                "plunge_validation",
                "paper_comparison",
                "model_ranking",
                "model_cost",
                "plunge_convergence",
                "grid_convergence_index",
                "paper_comparison_refined",
                "campaign_cost",
                "branch_validation",
                "regime_validation",
                "model_ranking_by_regime",
                "mesh_validation",
                "model_ranking_by_mesh",
                "paper_comparison_by_mesh",
                "verification",
                "verification_table",
            ],
        ),
        theory_figures=expand(
            f"{R}/{{ps}}/figures/{{fig}}.png", ps=POLAR_SETS, fig=FIGURES
        ),
        urans_figures=front_page_urans_figures(),
        urans_tables=front_page_urans_tables(),
        verification_figure=f"{R}/verification/verification.png",
        verification_table=f"{R}/verification/verification_summary.csv",
        code=CODE["report_page"],
    output:
        report(
            f"{R}/report/index.html",
            caption="../report/front_page.rst",
            category="0. Front page",
        ),
    log:
        f"{R}/report/logs/index.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        polar_sets=POLAR_SETS,
    script:
        "../scripts/report_page.py"
