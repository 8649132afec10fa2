"""Rule polar: the static polar of a polar set (file, XFOIL or NeuralFoil) as project CSV."""

from pathlib import Path

from common import logged

from rom.polars import write_csv
from rom.polars.sources import make_polar

with logged(snakemake.log[0]):
    spec = snakemake.params.spec
    log_path = Path(snakemake.log[0]).with_name(f"{spec['source']}.log")
    if spec["source"] == "openfoam":  # built by the CFD rules
        spec = {**spec, "source": "file", "path": snakemake.input.polar[0]}
    polar = make_polar(spec, Path("."), log=log_path)
    write_csv(polar, Path(snakemake.output[0]))
    print(f"{polar.source}: {polar.alpha_deg.size} angles; notes: {list(polar.notes)}")
