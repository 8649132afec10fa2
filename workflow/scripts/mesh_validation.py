"""Rule mesh_validation: every model against each mesh's URANS plunges, scored against that
mesh's own static polar, ranked per mesh (rom.analysis.meshes), with the paper's claims per
mesh, the figure of ΔC̄_L per mesh and that of each mesh's static polar."""

import json
from pathlib import Path

from common import logged

from rom.analysis.formulas import read_derived
from rom.analysis.meshes import mesh_validation, paper_comparison_by_mesh
from rom.analysis.ranking import reproducible
from rom.plots.common import save
from rom.plots.meshes import mesh_lift_change, mesh_static_polars
from rom.polars import read_polar
from rom.records import PlungeResult

with logged(snakemake.log[0]):
    meshes = {
        mesh: (
            snakemake.input[f"polar_{mesh}"],
            [PlungeResult.from_json(p) for p in snakemake.input[f"plunge_{mesh}"]],
        )
        for mesh in snakemake.params.meshes
    }
    table, ranking = mesh_validation(
        meshes, snakemake.params.config, read_derived(snakemake.input.derived)
    )
    reproducible(table).to_csv(snakemake.output.table, index=False)
    ranking.to_csv(snakemake.output.ranking, index=False)
    lev = {  # the leading-edge vortex judged from a mesh's snapshots, where it has them
        mesh: {float(a): v for a, v in json.loads(Path(path).read_text())["lev"].items()}
        for mesh in snakemake.params.meshes
        for path in snakemake.input.get(f"observations_{mesh}", [])
    }
    comparison = paper_comparison_by_mesh(table, lev)
    comparison.to_csv(snakemake.output.comparison, index=False)
    save(mesh_lift_change(table), Path(snakemake.output.figure).with_suffix(""))
    polars = {
        mesh: read_polar(snakemake.input[f"polar_{mesh}"]) for mesh in snakemake.params.meshes
    }
    upward = {  # a mesh's upward sweep past stall, where its reference has one
        mesh: read_polar(snakemake.input[f"upward_{mesh}"][0])
        for mesh in snakemake.params.meshes
        if snakemake.input.get(f"upward_{mesh}")
    }
    save(mesh_static_polars(polars, upward), Path(snakemake.output.polars).with_suffix(""))
    print(comparison[["mesh", "claim", "ours", "verdict", "urans"]].to_string())
    print(ranking[["mesh", "cases_scored", "column", "cases", "rms_dCL"]].to_string())
