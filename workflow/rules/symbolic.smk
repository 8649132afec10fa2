# The symbolic engine: every derived cycle-mean correction, as JSON and as a readable page.


rule derive:
    # derived.json is self-contained (the exact expressions): the predictions read it only
    input:
        CODE["derive"],
    output:
        json=f"{R}/derived/derived.json",
        tex=f"{R}/derived/formulas.tex",
        html=report(
            f"{R}/derived/formulas.html",
            caption="../report/formulas.rst",
            category="Derived formulas",
        ),
    log:
        f"{R}/derived/logs/derive.log",
    # first: every prediction table and most figures wait for it (the critical path)
    priority: 10
    conda:
        "../envs/rom.yaml"
    threads: 2
    resources:
        runtime=10,
        mem_mb=4000,
    params:
        # the engine's content-addressed cache (keyed by its source), kept with the results
        cache=f"{R}/derived/cache",
    script:
        "../scripts/derive.py"
