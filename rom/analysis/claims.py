"""Our URANS sweep against the paper's stated URANS results (§6), claim by claim."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from .paper import URANS_CLAIMS
from .urans_cases import response_label

__all__ = ["paper_comparison", "refined_lift_comparison"]


def paper_comparison(table: pd.DataFrame, lev: Mapping[float, bool] | None = None) -> pd.DataFrame:
    """Our URANS sweep against the paper's stated URANS results (§6), claim by claim.

    ``table`` is :func:`plunge_validation`'s; ``lev`` says, per α*, whether a leading-edge vortex
    formed in our run (from the vorticity snapshots).  A claim whose cases were not run is
    reported as such, never as agreeing.  Where the paper states a size (the mean-lift changes),
    ``size_ratio`` is ours over it.
    """
    t = table.set_index("alpha_star_deg")
    lev = dict(lev or {})

    def has(*alphas):
        return all(a in t.index for a in alphas)

    def pct(a):
        return f"{t.loc[a, 'dCL_cfd_percent']:+.1f} % (ΔC̄_L {t.loc[a, 'dCL_cfd']:+.3f})"

    urans = "; ".join(sorted(set(t["urans_case"]))) if "urans_case" in t else ""
    rows = []
    for c in URANS_CLAIMS:
        ours, verdict, size = "not run", "not run", float("nan")
        if c.key in ("lift_20", "lift_15") and has(float(c.key[-2:])):
            a = float(c.key[-2:])
            ours = pct(a)
            size = float(t.loc[a, "dCL_cfd_percent"]) / c.percent
            want = 1 if a == 20 else -1
            verdict = "agrees in sign" if np.sign(t.loc[a, "dCL_cfd"]) == want else "disagrees"
        elif c.key == "lift_0" and has(0.0) and len(t) > 1:
            d = abs(t.loc[0.0, "dCL_cfd"])
            scale = float(t["dCL_cfd"].drop(0.0).abs().max())  # "no change" next to the others
            ours = f"ΔC̄_L {t.loc[0.0, 'dCL_cfd']:+.4f} (largest |ΔC̄_L| elsewhere {scale:.3f})"
            verdict = "agrees" if d <= 0.1 * scale else "disagrees"
        elif c.key == "drag_peak" and has(15.0, 16.0, 17.0, 18.0):  # the peak needs its region
            rise = t["CD_mean_cfd"] - t["CD_s_cfd"]
            a = float(rise.idxmax())
            ours = f"largest rise ΔC̄_D = {rise.max():+.4f} at α* = {a:g}°"
            verdict = "agrees" if a in (16.0, 17.0) else "disagrees"
        elif c.key == "thrust_pre_stall" and has(14.0):  # "up to 14°" needs the 14° case
            pre = t[t.index <= 14]["chi_T_cfd"]
            ours = ", ".join(f"{a:g}°: {v:+.2f}" for a, v in pre.items())
            verdict = "agrees" if (pre > 0).all() else "disagrees"
        elif c.key == "thrust_18" and has(18.0):
            v = t.loc[18.0, "chi_T_cfd"]
            ours = f"χ_T = {v:+.2f}"
            verdict = "agrees" if v > 0 else "disagrees"
        elif c.key == "lev" and 20.0 in lev and 15.0 in lev:
            ours = (
                f"20°: {'LEV' if lev[20.0] else 'no LEV'}; 15°: {'LEV' if lev[15.0] else 'no LEV'}"
            )
            verdict = "agrees" if lev[20.0] and not lev[15.0] else "disagrees"
        rows.append(_row(c, ours, verdict, size, urans))
    return pd.DataFrame(rows)


def _row(claim, ours: str, verdict: str, size: float, urans: str) -> dict:
    """One claim's row of a comparison table."""
    return {
        "claim": claim.key,
        "paper": claim.statement,
        "where": claim.section,
        "ours": ours,
        "verdict": verdict,
        # ours over the paper's stated value (the lift claims): 1 is the same size
        "size_ratio": size,
        # the mesh and step of our numbers
        "urans": urans,
    }


def refined_lift_comparison(convergence: pd.DataFrame) -> pd.DataFrame:
    """The paper's mean-lift claims (lift_20, lift_15) against the most refined URANS case of
    the convergence study at each α* (:func:`rom.analysis.convergence.plunge_convergence`'s
    table): the most cells, then the most steps per cycle, among the cases whose static point
    is on the same mesh (ΔC̄_L finite).  Columns as :func:`paper_comparison`'s; ``urans``
    names the case's mesh, step and scheme (and says when its mean is a stationary response's);
    ``ours`` gives ΔC̄_L with its standard uncertainty.  A claim with no such case is "not
    run"."""
    rows = []
    for c in URANS_CLAIMS:
        if c.percent is None or not c.key.startswith("lift_"):
            continue
        a = float(c.key.removeprefix("lift_"))
        cases = convergence[(convergence["alpha_star_deg"] == a) & np.isfinite(convergence["dCL"])]
        ours, verdict, size, urans = "not run", "not run", float("nan"), ""
        if len(cases):
            best = cases.sort_values(["cells", "steps_per_cycle"]).iloc[-1]
            percent = 100 * best["dCL"] / best["CL_s"]
            # ± the standard uncertainty of the sampling (the means' own), not the mesh's
            u = f" ± {best['dCL_u']:.3f}" if np.isfinite(best.get("dCL_u", np.nan)) else ""
            ours = f"{percent:+.1f} % (ΔC̄_L {best['dCL']:+.3f}{u})"
            size = percent / c.percent
            verdict = "agrees in sign" if np.sign(percent) == np.sign(c.percent) else "disagrees"
            urans = (
                f"{best['level']} mesh ({best['cells']} cells), T/{best['steps_per_cycle']}, "
                f"{best['time_scheme']}"
            )
            if best.get("response") == "stationary":
                urans += f", {response_label(best)}"
        rows.append(_row(c, ours, verdict, size, urans))
    return pd.DataFrame(rows)
