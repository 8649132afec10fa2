"""The ε → 0 verification figure: errors of the averaged formulas against simulation."""

from __future__ import annotations

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ..analysis.verification import CASE_GROUP

__all__ = ["verification_figure"]


def verification_figure(table: pd.DataFrame) -> plt.Figure:
    """|simulated − predicted| cycle-mean change vs ε, derived and printed, with slopes 2 and 3."""
    outputs = ["lift", "drag", "separation"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), sharey=True)
    eps = np.array(sorted(table["eps"].unique()))
    for ax, out in zip(axes, outputs, strict=True):
        sub = table[table["output"] == out]
        for _, g in sub.groupby(CASE_GROUP):
            g = g.sort_values("eps")
            d = g["err_derived"].abs().to_numpy()
            if np.all(d > 0):
                ax.loglog(g["eps"], d, color="tab:blue", alpha=0.15, lw=0.8)
            disc = (g["derived_over_eps2"] - g["printed_over_eps2"]).abs().max()
            if disc > 1e-9:
                ax.loglog(g["eps"], g["err_printed"].abs(), color="tab:red", alpha=0.15, lw=0.8)
        ref = 1e-3 * (eps / eps[-1]) ** 2
        ax.loglog(eps, ref, "k--", lw=1.2, label="slope 2")
        ax.loglog(eps, 1e-5 * (eps / eps[-1]) ** 3, "k:", lw=1.5, label="slope 3")
        ax.plot([], [], color="tab:blue", label="derived (this engine)")
        ax.plot([], [], color="tab:red", label="printed (paper), where it differs")
        ax.set_xticks(eps)
        ax.set_xticklabels([f"{e:g}" for e in eps])
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
        ax.set_title(f"mean {out}")
        ax.set_xlabel(r"$\epsilon$")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel(r"|simulated $-$ predicted| change of the cycle mean")
    axes[-1].legend(loc="lower right", fontsize=8)
    fig.suptitle(
        "Averaged formulas against brute-force simulation of the ROM (4.17), scaling (5.2)"
    )
    return fig
