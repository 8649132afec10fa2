# The symbolic engine: every derived cycle-mean correction, as JSON and as a readable page.


rule derive:
    input:
        ENGINE,
    output:
        json="results/derived/derived.json",
        html=report(
            "results/derived/formulas.html",
            caption="../report/formulas.rst",
            category="Derived formulas",
        ),
    log:
        "results/derived/logs/derive.log",
    threads: 2
    resources:
        runtime=10,
        mem_mb=4000,
    script:
        "../scripts/derive.py"
