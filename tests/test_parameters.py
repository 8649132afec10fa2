"""One vocabulary for the ROM's constants: the config, its schema, the command line and the
simulation take the same names with the same defaults (the paper's)."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from rom.analysis.predict import ROMSettings
from rom.cli import build_parser
from rom.numerics.problem import ModelParameters
from rom.parameters import (
    FIT_RANGE_DEG,
    ROMConstants,
    plunge_amplitude,
    rotational_circulation,
    tau_v_scaling,
)

ROOT = Path(__file__).resolve().parents[1]


def test_the_shipped_config_and_its_schema_use_the_constants_names_and_defaults():
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    assert ROMConstants.from_config(config["rom"]) == ROMConstants()
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    rom = schema["properties"]["rom"]
    assert set(rom["properties"]) == set(rom["required"]) == set(ROMConstants.names())


def test_the_vocabularies_are_the_engines_and_the_schemas():
    """rom.parameters keeps copies of the engine's choice lists (it sits below the engine): the
    copies, the engine, the config schema and the command line name the same choices."""
    from rom.engine.model import STALL_MODEL_CHOICES
    from rom.engine.scaling import LIFT_DYNAMICS
    from rom.parameters import LIFT_DYNAMICS_CHOICES
    from rom.parameters import STALL_MODEL_CHOICES as STALL_COPY

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    rom = schema["properties"]["rom"]["properties"]
    assert STALL_COPY == STALL_MODEL_CHOICES == tuple(rom["stall_model"]["enum"])
    assert LIFT_DYNAMICS_CHOICES == LIFT_DYNAMICS == tuple(rom["lift_dynamics"]["enum"])
    for command in ("averaged", "simulate"):
        action = next(
            a
            for a in build_parser()._subparsers._group_actions[0].choices[command]._actions
            if a.dest == "stall_model"
        )
        assert tuple(action.choices) == STALL_MODEL_CHOICES and action.default == "none"
    with pytest.raises(ValueError, match="stall_model must be one of"):
        ROMConstants(stall_model="beddoes")


def test_the_command_line_defaults_are_the_constants_defaults():
    argv = ["averaged", "--polar", "p.csv", "--alpha-deg", "5", "--plunge-aeff-deg", "5"]
    args = build_parser().parse_args(argv)
    from rom.cli.commands import _kinematics

    _, settings = _kinematics(args)
    assert settings == ROMSettings()
    assert ROMSettings().constants() == ROMConstants().constants()


def test_the_fit_window_of_the_command_line_is_the_shipped_polar_sets():
    """`rom fit` and the workflow fit the same part of a polar unless told otherwise."""
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    windows = {tuple(s["fit_range_deg"]) for s in config["polar_sets"].values()}
    args = build_parser().parse_args(["fit", "--polar", "p.csv"])
    assert windows == {FIT_RANGE_DEG} == {tuple(args.fit_range_deg)}


def test_the_simulation_takes_the_same_constants():
    curves = {"lift_curve": math.sin, "separation_curve": math.cos}
    p = ModelParameters(**ROMSettings(tau2_hat=0.3).constants(), **curves)
    assert p.tau2_hat == 0.3 and p.constants() == ROMConstants(tau2_hat=0.3).constants()
    assert ModelParameters(**curves).constants() == ROMConstants().constants()
    assert p.transfer.k_hf == p.k_hf  # the transfer function follows k_hf
    with pytest.raises(ValueError, match="high-frequency gain"):
        ModelParameters(**curves, k_hf=0.3, lift_transfer=ModelParameters(**curves).transfer)


def test_derived_quantities_of_the_vocabulary():
    H = plunge_amplitude(0.5, 5.0)
    assert math.degrees(math.atan(H * 0.5)) == pytest.approx(5.0, rel=1e-14)  # A_eff = atan(Hk)
    with pytest.raises(ValueError, match=r"\[0, 90\) deg, got 95"):
        plunge_amplitude(0.5, 95.0)
    assert rotational_circulation(-0.5) == pytest.approx(2 * math.pi)  # quarter chord: 2π
    assert [tau_v_scaling(v) for v in (None, 0.0, 0.7)] == ["finite", "zero", "convective"]
    with pytest.raises(ValueError, match="tau_v_hat must be >= 0"):
        ROMConstants(tau_v_hat=-1.0)
    with pytest.raises(ValueError, match="lift_dynamics must be one of"):
        ROMConstants(lift_dynamics="quasi-steady")


def test_a_negative_physical_magnitude_of_the_rom_is_refused_where_it_is_given():
    """The high-frequency gain, the added mass and the separation delay are magnitudes: the
    constants, the configuration's schema and the command line each refuse a negative one
    (zero is a model: no feed-through, no added mass, no delay) and name it."""
    from rom.cli.parser import build_parser
    from rom.config import schema_problem

    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    flags = {"k_hf": "--khf", "mu_v": "--mu-v", "tau2_hat": "--tau2-hat"}
    for name, flag in flags.items():
        assert ROMConstants(**{name: 0.0}).constants()[name] == 0.0
        with pytest.raises(ValueError, match=rf"{name} must be >= 0 .*got -0.1; fix"):
            ROMConstants(**{name: -0.1})
        bad = {**config, "rom": {**config["rom"], name: -0.1}}
        assert f"rom.{name}" in schema_problem(bad, schema)
        with pytest.raises(SystemExit):
            build_parser().parse_args(
                ["averaged", "--polar", "p.csv", "--alpha-deg", "5", flag, "-0.1"]
            )


def test_the_command_lines_vocabulary_is_the_engines():
    """The copies the parser offers (rom.parameters, so that parsing needs no sympy) are the
    engine's lists, and the suction default is the predictions'."""
    from rom import parameters as copy
    from rom.analysis.predict import ROMSettings
    from rom.engine import corrections, derive, model, scaling

    assert copy.SUCTION_CHOICES == model.SUCTION_CHOICES
    assert copy.MOTIONS == scaling.MOTIONS
    assert copy.TAU_V_SCALINGS == scaling.TAU_V_SCALINGS
    assert copy.OUTPUTS == corrections.OUTPUTS
    assert (copy.ROUTES, copy.TRUNCATIONS) == (derive.ROUTES, derive.TRUNCATIONS)
    assert copy.DEFAULT_SUCTION == ROMSettings().suction


def test_the_motion_has_one_set_of_defaults():
    """k and A_eff default to rom.parameters' values everywhere a user meets them: the config
    schema (kinematics, the URANS sweep), the shipped config, the command lines and the library's
    motion, simulation, verification and URANS case types."""
    import inspect

    from cfd_cases.__main__ import parser as cfd_parser
    from cfd_cases.plunge import run_plunge
    from cfd_cases.specs import Flow, PlungeCase
    from rom.analysis.verification import StudyConfig
    from rom.kinematics import Kinematics
    from rom.numerics.problem import Case
    from rom.parameters import DEFAULT_A_EFF_DEG, DEFAULT_K

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    for block in ("kinematics", "cfd"):
        props = schema["properties"][block]["properties"]
        assert props["k"]["default"] == DEFAULT_K
        assert props["a_eff_deg"]["default"] == DEFAULT_A_EFF_DEG
        assert (config[block]["k"], config[block]["a_eff_deg"]) == (DEFAULT_K, DEFAULT_A_EFF_DEG)
    argv = ["averaged", "--polar", "p.csv", "--alpha-deg", "5", "--plunge-aeff-deg", "5"]
    assert build_parser().parse_args(argv).k in (DEFAULT_K, [DEFAULT_K])  # a grid axis: a list
    plunge = cfd_parser().parse_args(
        ["plunge", "--alpha-deg", "5", "--static-case", "s"] + ["--root", "r"]
    )
    assert (plunge.k, plunge.a_eff_deg) == (DEFAULT_K, DEFAULT_A_EFF_DEG)
    signature = inspect.signature(run_plunge).parameters
    assert (signature["k"].default, signature["a_eff_deg"].default) == (
        DEFAULT_K,
        DEFAULT_A_EFF_DEG,
    )
    assert Kinematics(1.0).k == Case(0.0).k == StudyConfig().k == DEFAULT_K
    case = PlungeCase(Flow())
    assert case.k == DEFAULT_K
    assert case.motion.plunge_a_eff_deg == pytest.approx(DEFAULT_A_EFF_DEG, abs=1e-12)


def test_the_effective_angle_follows_the_papers_sign():
    """h positive downward (§4): at θ = π/2 the plunge moves up fastest (ḣ = −Hbω), so α_eff is
    lowest there, α* − A_eff, and highest at 3π/2; the reference models, the validation's
    quasi-steady means and Fig. 10 take it from here."""
    from rom.kinematics import Kinematics, effective_angle

    kin = Kinematics.plunge(10.0, a_eff_deg=5.0, k=0.5)
    theta = np.array([0.0, np.pi / 2, np.pi, 3 * np.pi / 2])
    got = np.degrees(kin.alpha_eff(theta))
    assert got == pytest.approx([10.0, 5.0, 10.0, 15.0], abs=1e-12)
    pitch = effective_angle(0.1, theta, pitch_amplitude=0.05)
    assert pitch == pytest.approx(0.1 + 0.05 * np.cos(theta), abs=1e-15)
    assert kin.period == pytest.approx(4 * np.pi) and kin.plunge_a_eff_deg == pytest.approx(5.0)
