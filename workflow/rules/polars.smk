# Static polars: read a file or run XFOIL / NeuralFoil; then fit C_L,s, k_S(α), x0(α).


rule polar:
    input:
        polar=polar_source_input,
        code=CODE["polar"],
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
        spec=polar_params,
    script:
        "../scripts/polar.py"


rule fit:
    # fit.npz is the fit itself (every later job evaluates it); fit.csv/fit.json are its tables
    input:
        polar=f"{R}/{{ps}}/polar.csv",
        code=CODE["fit"],
    output:
        npz=f"{R}/{{ps}}/fit.npz",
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
        spec=polar_set_keys(*FIT_KEYS),
    script:
        "../scripts/fit.py"
