# Static polars: read a file or run XFOIL / NeuralFoil; then fit C_L,s, k_S(α), x0(α).


rule polar:
    input:
        polar_source_input,
    output:
        f"{R}/{{ps}}/polar.csv",
    log:
        f"{R}/{{ps}}/logs/polar.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=30,
        mem_mb=2000,
    params:
        spec=polar_spec,
    script:
        "../scripts/polar.py"


rule fit:
    input:
        f"{R}/{{ps}}/polar.csv",
    output:
        csv=f"{R}/{{ps}}/fit.csv",
        json=f"{R}/{{ps}}/fit.json",
    log:
        f"{R}/{{ps}}/logs/fit.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        spec=polar_spec,
    script:
        "../scripts/fit.py"
