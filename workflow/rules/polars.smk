# Static polars: read a file or run XFOIL / NeuralFoil; then fit C_L,s, k_S(α), x0(α).


rule polar:
    input:
        polar_source_input,
    output:
        "results/{ps}/polar.csv",
    log:
        "results/{ps}/logs/polar.log",
    params:
        spec=polar_spec,
    resources:
        runtime=30,
        mem_mb=2000,
    script:
        "../scripts/polar.py"


rule fit:
    input:
        "results/{ps}/polar.csv",
    output:
        csv="results/{ps}/fit.csv",
        json="results/{ps}/fit.json",
    log:
        "results/{ps}/logs/fit.log",
    params:
        spec=polar_spec,
    resources:
        runtime=5,
        mem_mb=1000,
    script:
        "../scripts/fit.py"
