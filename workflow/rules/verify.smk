# The eps -> 0 verification of every averaged formula against simulation of the ROM.


rule verification:
    input:
        ENGINE,
    output:
        table="results/verification/verification.csv",
        summary=report(
            "results/verification/verification_summary.csv",
            caption="../report/verification_table.rst",
            category="Verification",
        ),
        png=report(
            "results/verification/verification.png",
            caption="../report/verification.rst",
            category="Verification",
        ),
        pdf="results/verification/verification.pdf",
    log:
        "results/verification/logs/verification.log",
    params:
        quick=config["verification"]["quick"],
    threads: 1
    resources:
        runtime=10,
        mem_mb=4000,
    script:
        "../scripts/verification.py"
