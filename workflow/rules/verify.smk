# The eps -> 0 verification of every averaged formula against simulation of the ROM.


rule verification:
    input:
        CODE["verification"],
    output:
        table=f"{R}/verification/verification.csv",
        summary=report(
            f"{R}/verification/verification_summary.csv",
            caption="../report/verification_table.rst",
            category="Verification",
        ),
    log:
        f"{R}/verification/logs/verification.log",
    conda:
        "../envs/rom.yaml"
    threads: 1
    resources:
        runtime=10,
        mem_mb=4000,
    params:
        quick=config["verification"]["quick"],
        cache=f"{R}/derived/cache",
    script:
        "../scripts/verification.py"


rule verification_figure:
    # drawn apart from the study: a plot change reruns no simulation
    input:
        table=f"{R}/verification/verification.csv",
        code=CODE["verification_figure"],
    output:
        png=report(
            f"{R}/verification/verification.png",
            caption="../report/verification.rst",
            category="Verification",
        ),
        pdf=f"{R}/verification/verification.pdf",
    log:
        f"{R}/verification/logs/verification_figure.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=1000,
    script:
        "../scripts/verification_figure.py"
