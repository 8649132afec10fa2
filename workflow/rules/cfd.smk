# URANS with OpenFOAM: the static polar and the plunging sweep (one job per case), and the
# validation of the averaged theory against them (Figs 9b, 10, 14, 15). The case directories live
# under {R}/cfd/<level>/cases/ and are not rule outputs, so an interrupted case resumes from its
# latest written time; only the small JSON summaries are outputs.


rule cfd_static:
    # any mesh level: the campaign's (cfd.level) and the mesh study's (cfd.mesh_study.level)
    input:
        code=CODE["cfd_static"],
    output:
        f"{R}/cfd/{{level}}/static/a{{alpha}}.json",
    log:
        f"{R}/cfd/{{level}}/logs/static_a{{alpha}}.log",
    wildcard_constraints:
        level="tiny|coarse|medium|fine",
    conda:
        "../envs/rom.yaml"
    threads: CFD["processes"]
    resources:
        runtime=60,
        mem_mb=3000,
    params:
        # only what defines a static case: a changed sweep list must not rerun finished cases
        cfd=lambda w: {
            "level": w.level,
            **cfd_keys(
                "airfoil",
                "reynolds",
                "iterations",
                "urans_time",
                "urans_dt",
                "urans_mean_uncertainty",
                "urans_max_time",
            ),
        },
        urans=lambda w: float(w.alpha) >= CFD["urans_from_deg"],
        cases=lambda w: f"{R}/cfd/{w.level}/cases",
    script:
        "../scripts/cfd_static.py"


rule cfd_polar:
    input:
        summaries=expand(
            f"{CFD_DIR}/static/a{{alpha}}.json", alpha=CFD["static_alpha_deg"]
        ),
        code=CODE["cfd_polar"],
    output:
        polar=f"{CFD_DIR}/polar.csv",
        provenance=f"{CFD_DIR}/polar_provenance.json",
    log:
        f"{CFD_DIR}/logs/polar.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=500,
    script:
        "../scripts/cfd_polar.py"


rule cfd_branch:
    # one flow state past stall: each angle from its neighbour's final state; the
    # per-angle summaries (not outputs, like the case directories) let a stopped branch resume
    input:
        start=branch_start,
        campaign=expand(
            f"{CFD_DIR}/static/a{{alpha}}.json", alpha=CFD["static_alpha_deg"]
        ),
        code=CODE["cfd_branch"],
    output:
        polar=f"{CFD_DIR}/branches/polar_{{direction}}.csv",
        provenance=f"{CFD_DIR}/branches/polar_{{direction}}_provenance.json",
    log:
        f"{CFD_DIR}/logs/branch_{{direction}}.log",
    wildcard_constraints:
        direction="up|down",
    conda:
        "../envs/rom.yaml"
    threads: CFD["processes"]
    resources:
        runtime=branch_runtime,
        mem_mb=3000,
    params:
        cfd=cfd_keys(
            "level",
            "airfoil",
            "reynolds",
            "iterations",
            "urans_time",
            "urans_dt",
            "urans_mean_uncertainty",
            "urans_max_time",
        ),
        alpha_deg=lambda w: BRANCHES["alpha_deg"],
        cases=lambda w: f"{CFD_DIR}/cases/branch_{w.direction}",
        campaign_cases=f"{CFD_DIR}/cases",
        summaries=lambda w: f"{CFD_DIR}/branches/{w.direction}",
    script:
        "../scripts/cfd_branch.py"


rule static_hysteresis_figure:
    input:
        polar=f"{CFD_SOURCE}/polar.csv",
        up=f"{CFD_SOURCE}/branches/polar_up.csv",
        down=f"{CFD_SOURCE}/branches/polar_down.csv",
        provenance=f"{CFD_SOURCE}/branches/polar_up_provenance.json",
        code=CODE["static_hysteresis_figure"],
    output:
        report(
            f"{VALIDATION_DIR}/figures/static_hysteresis.png",
            caption="../report/static_hysteresis.rst",
            category="URANS validation",
        ),
    log:
        f"{VALIDATION_DIR}/logs/static_hysteresis.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=500,
    script:
        "../scripts/static_hysteresis_figure.py"


rule branch_validation:
    input:
        campaign=f"{CFD_SOURCE}/polar.csv",
        up=f"{CFD_SOURCE}/branches/polar_up.csv",
        down=f"{CFD_SOURCE}/branches/polar_down.csv",
        plunge=validation_plunges(),
        derived=f"{R}/derived/derived.json",
        code=CODE["branch_validation"],
    output:
        table=report(
            f"{VALIDATION_DIR}/branches/branch_validation.csv",
            caption="../report/branch_validation.rst",
            category="URANS validation",
        ),
        ranking=report(
            f"{VALIDATION_DIR}/branches/model_ranking_by_branch.csv",
            caption="../report/branch_validation.rst",
            category="URANS validation",
        ),
    log:
        f"{VALIDATION_DIR}/logs/branch_validation.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        # what plunge_validation reads (the theory's ROM constants; the URANS kinematics)
        config=config_subset(
            {
                "rom": ALL,
                "alpha_grid": ALL,
                "cfd": ("k", "a_eff_deg"),
                "lesp": ("critical",),
            }
        ),
    script:
        "../scripts/branch_validation.py"


rule cfd_plunge:
    input:
        static=f"{CFD_DIR}/static/a{{alpha}}.json",
        code=CODE["cfd_plunge"],
    output:
        summary=f"{CFD_DIR}/plunge/a{{alpha}}.json",
        vorticity=f"{CFD_DIR}/plunge/a{{alpha}}_vorticity.npz",
    log:
        f"{CFD_DIR}/logs/plunge_a{{alpha}}.log",
    conda:
        "../envs/rom.yaml"
    threads: CFD["processes"]
    resources:
        runtime=120,
        mem_mb=3000,
    params:
        cfd=cfd_keys(
            "level",
            "airfoil",
            "reynolds",
            "k",
            "a_eff_deg",
            "steps_per_cycle",
            "cycles",
            "max_cycles",
            "plunge_outer_correctors",
            "plunge_stationary_tolerance",
        ),
        cases=f"{CFD_DIR}/cases",
    script:
        "../scripts/cfd_plunge.py"


rule cfd_regime_plunge:
    # a plunging case of the regime sweep (cfd.regime): the sweep's settings at another k, A_eff
    input:
        static=f"{CFD_DIR}/static/a{{alpha}}.json",
        code=CODE["cfd_plunge"],
    output:
        summary=f"{CFD_DIR}/regime/a{{alpha}}_k{{k}}_aeff{{aeff}}.json",
        vorticity=f"{CFD_DIR}/regime/a{{alpha}}_k{{k}}_aeff{{aeff}}_vorticity.npz",
    log:
        f"{CFD_DIR}/logs/regime_a{{alpha}}_k{{k}}_aeff{{aeff}}.log",
    wildcard_constraints:
        alpha=r"-?[0-9.]+",
        k=r"[0-9.]+",
        aeff=r"[0-9.]+",
    conda:
        "../envs/rom.yaml"
    threads: CFD["processes"]
    resources:
        runtime=180,
        mem_mb=3000,
    params:
        cfd=lambda w: {
            **cfd_keys(
                "level",
                "airfoil",
                "reynolds",
                "steps_per_cycle",
                "cycles",
                "max_cycles",
                "plunge_outer_correctors",
                "plunge_stationary_tolerance",
            ),
            "k": float(w.k),
            "a_eff_deg": float(w.aeff),
        },
        cases=f"{CFD_DIR}/cases",
    script:
        "../scripts/cfd_plunge.py"


rule regime_validation:
    input:
        polar=regime_polar(),
        plunge=validation_plunges(),
        regime=regime_plunges(),
        derived=f"{R}/derived/derived.json",
        code=CODE["regime_validation"],
    output:
        table=report(
            f"{VALIDATION_DIR}/regime/regime_validation.csv",
            caption="../report/regime_validation.rst",
            category="URANS validation",
        ),
        ranking=report(
            f"{VALIDATION_DIR}/regime/model_ranking_by_regime.csv",
            caption="../report/model_ranking_by_regime.rst",
            category="URANS validation",
        ),
    log:
        f"{VALIDATION_DIR}/logs/regime_validation.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        # what plunge_validation reads: the models' ROM constants (no bands here)
        config=config_subset({"rom": ALL}),
    script:
        "../scripts/regime_validation.py"


rule regime_figures:
    input:
        table=f"{VALIDATION_DIR}/regime/regime_validation.csv",
        ranking=f"{VALIDATION_DIR}/regime/model_ranking_by_regime.csv",
        code=CODE["regime_figures"],
    output:
        lift=report(
            f"{VALIDATION_DIR}/figures/regime_lift_change.png",
            caption="../report/cfd_figures.rst",
            category="URANS validation",
        ),
        error=report(
            f"{VALIDATION_DIR}/figures/regime_error_map.png",
            caption="../report/cfd_figures.rst",
            category="URANS validation",
        ),
    log:
        f"{VALIDATION_DIR}/logs/regime_figures.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=500,
    script:
        "../scripts/regime_figures.py"


rule cfd_mesh_study:
    input:
        base=mesh_study_inputs(CFD["level"]),
        study=mesh_study_inputs(MESH_STUDY["level"] if MESH_STUDY else None),
        code=CODE["cfd_mesh_study"],
    output:
        table=f"{CFD_DIR}/mesh_study.csv",
        provenance=f"{CFD_DIR}/mesh_study_provenance.json",
    log:
        f"{CFD_DIR}/logs/mesh_study.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=500,
    script:
        "../scripts/cfd_mesh_study.py"


rule mesh_sensitivity_figure:
    input:
        table=f"{CFD_SOURCE}/mesh_study.csv",
        provenance=f"{CFD_SOURCE}/mesh_study_provenance.json",
        code=CODE["mesh_sensitivity_figure"],
    output:
        report(
            f"{VALIDATION_DIR}/figures/mesh_sensitivity.png",
            caption="../report/mesh_sensitivity.rst",
            category="URANS validation",
        ),
    log:
        f"{VALIDATION_DIR}/logs/mesh_sensitivity.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=500,
    script:
        "../scripts/mesh_sensitivity_figure.py"


rule plunge_validation:
    input:
        polar=f"{CFD_SOURCE}/polar.csv",
        plunge=validation_plunges(),
        static=validation_statics(),
        vorticity=list(validation_vorticity().values()),
        observations=validation_observations(),
        derived=f"{R}/derived/derived.json",
        code=CODE["validation"],
    output:
        table=report(
            f"{VALIDATION_DIR}/plunge_validation.csv",
            caption="../report/plunge_validation.rst",
            category="URANS validation",
        ),
        comparison=report(
            f"{VALIDATION_DIR}/paper_comparison.csv",
            caption="../report/paper_comparison.rst",
            category="URANS validation",
        ),
        ranking=report(
            f"{VALIDATION_DIR}/model_ranking.csv",
            caption="../report/model_ranking.rst",
            category="URANS validation",
        ),
        model_cost=report(
            f"{VALIDATION_DIR}/model_cost.csv",
            caption="../report/model_cost.rst",
            category="URANS validation",
        ),
        cost=report(
            f"{VALIDATION_DIR}/campaign_cost.csv",
            caption="../report/campaign_cost.rst",
            category="URANS validation",
        ),
        figs=report(
            expand(f"{VALIDATION_DIR}/figures/{{fig}}.png", fig=validation_figures()),
            caption="../report/cfd_figures.rst",
            category="URANS validation",
        ),
    log:
        f"{VALIDATION_DIR}/logs/plunge_validation.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        # the theory's ROM constants and grid, the URANS kinematics of the theory curve, LESP,
        # the ensemble of fits behind the bands
        config=config_subset(
            {
                "rom": ALL,
                "alpha_grid": ALL,
                "cfd": ("k", "a_eff_deg"),
                "lesp": ("critical",),
                "uncertainty": ALL,
            }
        ),
    script:
        "../scripts/plunge_validation.py"


rule plunge_convergence:
    input:
        manifest=f"{CFD_CONVERGENCE}/cases.json",
        summaries=convergence_summaries(),
        code=CODE["convergence"],
    output:
        table=report(
            f"{R}/cfd_reference/convergence/plunge_convergence.csv",
            caption="../report/plunge_convergence.rst",
            category="URANS validation",
        ),
        gci=f"{R}/cfd_reference/convergence/gci.json",
        gci_table=report(
            f"{R}/cfd_reference/convergence/grid_convergence_index.csv",
            caption="../report/grid_convergence_index.rst",
            category="URANS validation",
        ),
        # the paper's lift claims against the most refined case at each angle
        comparison=f"{R}/cfd_reference/convergence/paper_comparison_refined.csv",
    log:
        f"{R}/cfd_reference/convergence/logs/plunge_convergence.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=2,
        mem_mb=500,
    script:
        "../scripts/plunge_convergence.py"


rule mesh_validation:
    input:
        unpack(mesh_validation_inputs),
        derived=f"{R}/derived/derived.json",
        code=CODE["mesh_validation"],
    output:
        table=report(
            f"{R}/cfd_reference/meshes/mesh_validation.csv",
            caption="../report/mesh_validation.rst",
            category="URANS validation",
        ),
        ranking=report(
            f"{R}/cfd_reference/meshes/model_ranking_by_mesh.csv",
            caption="../report/model_ranking_by_mesh.rst",
            category="URANS validation",
        ),
        comparison=report(
            f"{R}/cfd_reference/meshes/paper_comparison_by_mesh.csv",
            caption="../report/paper_comparison_by_mesh.rst",
            category="URANS validation",
        ),
        figure=report(
            f"{R}/cfd_reference/meshes/figures/mesh_lift_change.png",
            caption="../report/cfd_figures.rst",
            category="URANS validation",
        ),
        polars=report(
            f"{R}/cfd_reference/meshes/figures/mesh_static_polars.png",
            caption="../report/cfd_figures.rst",
            category="URANS validation",
        ),
    log:
        f"{R}/cfd_reference/meshes/logs/mesh_validation.log",
    conda:
        "../envs/rom.yaml"
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        meshes=list(MESH_REFERENCES),
        # what plunge_validation reads: the models' ROM constants (no bands here)
        config=config_subset({"rom": ALL}),
    script:
        "../scripts/mesh_validation.py"
