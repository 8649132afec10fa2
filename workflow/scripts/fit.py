"""Rule fit: smoothing spline of C_L,s, k_S(α), Kirchhoff x0(α): the fit itself (fit.npz, read
by every later job), its curves on a grid and its metadata."""

import json

from common import logged

from rom.polars.fit_file import fit_table, save_fit
from rom.polars.fits import load_fit

with logged(snakemake.log[0]):
    fit = load_fit(snakemake.input.polar, snakemake.params.spec)
    save_fit(fit, snakemake.output.npz)
    table, meta = fit_table(fit)
    table.to_csv(snakemake.output.csv, index=False)
    with open(snakemake.output.json, "w") as f:
        json.dump(meta, f, indent=1)
    print(json.dumps(meta, indent=1))
