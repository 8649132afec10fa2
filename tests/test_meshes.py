"""The ranking per mesh (rom.analysis.meshes): each mesh's cases against its own mesh's
polar, a case off its polar listed unscored, and the α* every mesh has ranked apart."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from rom.analysis.meshes import (
    COMMON_CASES,
    EVERY_CASE,
    MOST_REFINED,
    mesh_validation,
    paper_comparison_by_mesh,
)
from rom.records import PlungeResult

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "cfd_cases/reference/coarse"
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def _plunges(*alphas):
    return [PlungeResult.from_json(REFERENCE / f"plunge/a{a:g}.json") for a in alphas]


def _scaled_polar(tmp_path: Path, scale: float, top_deg: float) -> Path:
    """The coarse polar with its lift and drag scaled by ``scale``, cut at ``top_deg``: another
    mesh's static lift, as far as the bookkeeping can tell."""
    lines = (REFERENCE / "polar.csv").read_text().splitlines()
    header = [line for line in lines if line.startswith("#")]
    frame = pd.read_csv(REFERENCE / "polar.csv", comment="#")
    frame = frame[frame["alpha_deg"] <= top_deg].assign(
        cl=lambda f: f["cl"] * scale, cd=lambda f: f["cd"] * scale
    )
    path = tmp_path / "polar.csv"
    path.write_text("\n".join(header) + "\n" + frame.to_csv(index=False))
    return path


@pytest.fixture(scope="module")
def validated(tmp_path_factory):
    other = _scaled_polar(tmp_path_factory.mktemp("medium"), 1.03, 19.0)
    meshes = {
        "coarse": (REFERENCE / "polar.csv", _plunges(0, 14, 16)),
        "medium": (other, _plunges(0, 14, 16)),  # 16 ± 5 leaves the cut polar
    }
    return mesh_validation(meshes, {"rom": CONFIG["rom"]})


def test_each_mesh_is_scored_against_its_own_polar(validated):
    table, ranking = validated
    coarse = table[table["mesh"] == "coarse"].set_index("alpha_star_deg")
    medium = table[table["mesh"] == "medium"].set_index("alpha_star_deg")
    assert coarse["scored"].all()
    assert list(medium.index[~medium["scored"].astype(bool)]) == [16.0]
    assert "leaves the polar (-19..19 deg)" in medium.loc[16.0, "not_scored_because"]
    # unscored, but its URANS change against the medium's own static lift at 16° stands
    expected = medium.loc[16.0, "CL_mean_cfd"] - 1.03 * coarse.loc[16.0, "CL_s_cfd"]
    assert medium.loc[16.0, "dCL_cfd"] == pytest.approx(expected, rel=1e-7, abs=1e-9)
    # the same URANS means, the other static lift: ΔC̄_L from the scaled C_L,s(α*)
    for a in (0.0, 14.0):
        cl_s = coarse.loc[a, "CL_s_cfd"]
        assert medium.loc[a, "CL_s_cfd"] == pytest.approx(1.03 * cl_s, rel=1e-7, abs=1e-9)
        assert medium.loc[a, "dCL_cfd"] == pytest.approx(
            coarse.loc[a, "CL_mean_cfd"] - 1.03 * cl_s, rel=1e-7, abs=1e-9
        )
    # every case of each mesh, and the α* both have (0 and 14: 16 is coarse's alone)
    views = ranking.groupby(["mesh", "cases_scored"])["alpha_star_deg"].first().to_dict()
    assert views == {
        ("coarse", EVERY_CASE): "0 14 16",
        ("coarse", COMMON_CASES): "0 14",
        ("medium", EVERY_CASE): "0 14",
        ("medium", COMMON_CASES): "0 14",
    }
    # the common view of coarse is the ranking of its rows at 0 and 14 alone
    row = ranking[
        (ranking["mesh"] == "coarse")
        & (ranking["cases_scored"] == COMMON_CASES)
        & (ranking["column"] == "dCL_theory")
    ].iloc[0]
    err = coarse.loc[[0.0, 14.0], "dCL_theory"] - coarse.loc[[0.0, 14.0], "dCL_cfd"]
    assert row["rms_dCL"] == pytest.approx(float(np.sqrt(np.mean(err**2))), rel=1e-12)
    assert set(ranking["cells"]) == {14300}


def test_a_mesh_with_no_case_within_its_polar_is_refused_with_the_fix(tmp_path):
    short = _scaled_polar(tmp_path, 1.0, 14.0)
    with pytest.raises(ValueError, match="run the static angles"):
        mesh_validation({"medium": (short, _plunges(16))}, {"rom": CONFIG["rom"]})


def test_the_paper_is_compared_per_mesh_and_on_the_most_refined_case_of_each_angle(validated):
    table = validated[0].copy()
    table.loc[table["mesh"] == "medium", "cells"] = 34000  # the finer mesh, where it has α*
    comparison = paper_comparison_by_mesh(table).set_index(["mesh", "claim"])
    assert set(comparison.index.get_level_values("mesh")) == {"coarse", "medium", MOST_REFINED}
    # the thrust claim "up to 14°": the most refined χ_T at 0 and 14 are the medium's (the
    # same URANS drag against the medium's own, higher static drag), not the coarse's
    refined = comparison.loc[(MOST_REFINED, "thrust_pre_stall"), "ours"]
    assert refined == comparison.loc[("medium", "thrust_pre_stall"), "ours"]
    assert refined != comparison.loc[("coarse", "thrust_pre_stall"), "ours"]
    # and the lift claim at 0° takes the largest |ΔC̄_L| of the others, 16° (coarse) among them
    assert "not run" not in comparison.loc[(MOST_REFINED, "lift_0"), "ours"]
    # no mesh here has 15 and 20: the lift claims are "not run", never agreeing
    for mesh in ("coarse", "medium", MOST_REFINED):
        assert comparison.loc[(mesh, "lift_20"), "verdict"] == "not run"
