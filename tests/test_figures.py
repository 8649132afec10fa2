"""The figure registry (rom.figures) is the one list of figures: every figure it names is drawn
by a function that exists and takes what the registry gives it, has a caption, and is a target
of the workflow; every caption is of a registered figure."""

import importlib
import inspect
from pathlib import Path

import pytest
import yaml

from rom.figures import THEORY_FIGURES, URANS_FIGURES, theory_figure, theory_ids

ROOT = Path(__file__).resolve().parents[1]
CAPTIONS = yaml.safe_load((ROOT / "workflow/report/captions.yaml").read_text())


def test_every_registered_figure_has_a_caption_and_every_caption_a_figure():
    assert list(CAPTIONS["theory"]) == theory_ids()
    assert set(CAPTIONS["urans"]) == {f.id for f in URANS_FIGURES}
    for group in ("theory", "urans"):
        for fig, caption in CAPTIONS[group].items():
            assert caption["title"] and caption["caption"], (group, fig)


@pytest.mark.parametrize("spec", THEORY_FIGURES + URANS_FIGURES, ids=lambda s: s.id)
def test_each_figure_is_drawn_by_a_function_that_exists(spec):
    module, function = spec.draw.split(":")
    draw = getattr(importlib.import_module(f"rom.plots.{module}"), function)
    if spec.job == "figure":  # called with the registry's arguments by workflow/scripts/figure.py
        params = inspect.signature(draw).parameters.values()
        required = [p for p in params if p.default is inspect.Parameter.empty]
        assert len(required) <= len(spec.args) <= len(params), (spec.id, list(params))


def test_a_theory_figure_reads_the_files_and_keys_it_draws():
    assert theory_figure("fig12").inputs == ["lesp"]
    assert theory_figure("fig12").config_keys == {"lesp": ("critical",)}
    assert theory_figure("fig5b").inputs == ["fit", "plunge"]  # the title is the fit's airfoil
    assert theory_figure("fig4").inputs == ["fit"] and theory_figure("fig4").config_keys == {}
    with pytest.raises(ValueError, match="no theory figure 'fig99'.*fig4"):
        theory_figure("fig99")
