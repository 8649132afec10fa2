"""The figures the workflow builds, in one registry: what each draws from, which function draws
it, where the report shows it.  The workflow's rules (which figure jobs exist and their inputs),
the figure script (which function, with what), the URANS validation (which vorticity snapshot
is which figure) and the report's front page (sections and order) all read it; each figure's
title and caption are ``workflow/report/captions.yaml``'s, under the same id (a test holds the
two together).

Standard library only: the workflow reads it when it parses, and a figure job imports only the
plotting module its figure needs.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "FigureSpec",
    "THEORY_FIGURES",
    "URANS_FIGURES",
    "theory_figure",
    "theory_ids",
    "vorticity_figures",
    "validation_figures",
]


@dataclass(frozen=True)
class FigureSpec:
    """One figure.

    Parameters
    ----------
    id
        The paper's number (``fig9a``) or, for a figure of this project's own, its name.
    section
        Where the report's front page shows it: ``model`` (§4), ``averaged`` (§5), ``urans`` (§6).
    draw
        ``module:function`` under ``rom.plots``.
    args
        What the draw function takes, in order: ``fit`` (the polar set's fit), ``title`` (the
        polar set's airfoil, for a title), a prediction table (``plunge``, ``pitch``,
        ``separation``, ``added_mass``), ``lesp`` (the LESP table), or a config key
        (``lesp.critical``).  The files among them are the figure job's inputs.
    job
        The workflow's rule that draws it: ``figure`` (one job per polar set and figure) or
        the URANS job whose tables it draws.
    alpha_star_deg
        A vorticity figure's mean angle: the snapshots of the plunge at this α* draw it.
    """

    id: str
    section: str
    draw: str
    args: tuple[str, ...] = ()
    job: str = "figure"
    alpha_star_deg: float | None = None

    @property
    def inputs(self) -> list[str]:
        """The files a theory figure's job reads (the fit first: the title comes from it)."""
        files = ["fit"] if {"fit", "title"} & set(self.args) else []
        return files + [a for a in self.args if a not in ("fit", "title") and "." not in a]

    @property
    def config_keys(self) -> dict[str, tuple[str, ...]]:
        """The config keys it reads (``{"lesp": ("critical",)}``): its job's params."""
        keys: dict[str, tuple[str, ...]] = {}
        for a in self.args:
            if "." in a:
                block, key = a.split(".", 1)
                keys[block] = (*keys.get(block, ()), key)
        return keys


# Drawn for each polar set by the rule `figure`, in the report's order.
THEORY_FIGURES = (
    FigureSpec("fig4", "model", "theory:fig4_curvature", ("fit",)),
    FigureSpec("fig5a", "model", "theory:fig5a_static", ("fit", "plunge")),
    FigureSpec("fig5b", "averaged", "theory:fig5b_thrust", ("plunge", "title")),
    FigureSpec("fig6", "averaged", "theory:fig6_pitch_thrust", ("pitch", "title")),
    FigureSpec("fig7", "averaged", "theory:fig7_separation", ("separation", "fit")),
    FigureSpec("fig8", "averaged", "theory:fig8_added_mass", ("added_mass", "title")),
    FigureSpec("fig9a", "averaged", "theory:fig9a_mean_lift", ("fit", "plunge")),
    FigureSpec("fig12", "averaged", "theory:fig12_lesp", ("lesp", "lesp.critical")),
)

# Drawn by the URANS validation jobs from the campaign's (or the committed) summaries, in the
# report's order; the figures of this project's own studies follow the paper's.
URANS_FIGURES = (
    FigureSpec("fig9a", "urans", "theory:fig9a_mean_lift", job="plunge_validation"),
    FigureSpec("fig9b", "urans", "urans:fig9b_lift_change", job="plunge_validation"),
    FigureSpec("fig10", "urans", "urans:fig10_cycle", job="plunge_validation"),
    FigureSpec(
        "fig11", "urans", "urans:fig_vorticity", job="plunge_validation", alpha_star_deg=20.0
    ),
    FigureSpec("fig12", "urans", "urans:fig12_lesp_cfd", job="plunge_validation"),
    FigureSpec(
        "fig13", "urans", "urans:fig_vorticity", job="plunge_validation", alpha_star_deg=15.0
    ),
    FigureSpec("fig14", "urans", "urans:fig14_thrust", job="plunge_validation"),
    FigureSpec("fig15", "urans", "urans:fig15_spectrum", job="plunge_validation"),
    FigureSpec(
        "mesh_sensitivity", "urans", "meshes:fig_mesh_sensitivity", job="mesh_sensitivity_figure"
    ),
    FigureSpec(
        "static_hysteresis", "urans", "urans:fig_static_hysteresis", job="static_hysteresis_figure"
    ),
    FigureSpec("regime_lift_change", "urans", "urans:regime_lift_change", job="regime_figures"),
    FigureSpec("regime_error_map", "urans", "urans:regime_error_map", job="regime_figures"),
    FigureSpec("mesh_static_polars", "urans", "meshes:mesh_static_polars", job="mesh_validation"),
    FigureSpec("mesh_lift_change", "urans", "meshes:mesh_lift_change", job="mesh_validation"),
)


def theory_ids(section: str | None = None) -> list[str]:
    """The theory figures' ids, in order (of one report section if given)."""
    return [f.id for f in THEORY_FIGURES if section in (None, f.section)]


def theory_figure(fig_id: str) -> FigureSpec:
    for f in THEORY_FIGURES:
        if f.id == fig_id:
            return f
    raise ValueError(f"no theory figure {fig_id!r}: the figures are {', '.join(theory_ids())}")


def vorticity_figures() -> dict[str, float]:
    """The vorticity figures and the α* of the plunge whose snapshots draw each (Figs 11, 13)."""
    return {f.id: f.alpha_star_deg for f in URANS_FIGURES if f.alpha_star_deg is not None}


def validation_figures() -> list[str]:
    """The figures the URANS validation job draws besides the vorticity ones, in order."""
    return [
        f.id for f in URANS_FIGURES if f.job == "plunge_validation" and f.alpha_star_deg is None
    ]
