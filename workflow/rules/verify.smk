# The eps -> 0 verification of every averaged formula against simulation of the ROM.


rule verification:
    input:
        ENGINE,
    output:
        table=f"{R}/verification/verification.csv",
        summary=report(
            f"{R}/verification/verification_summary.csv",
            caption="../report/verification_table.rst",
            category="Verification",
        ),
        png=report(
            f"{R}/verification/verification.png",
            caption="../report/verification.rst",
            category="Verification",
        ),
        pdf=f"{R}/verification/verification.pdf",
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
    script:
        "../scripts/verification.py"
