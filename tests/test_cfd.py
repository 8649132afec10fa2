"""OpenFOAM coupling: case writing and refusal of bad input, forceCoeffs reading, and a smoke test
of real OpenFOAM runs on a tiny mesh (blockMesh, checkMesh, steady and plunging steps)."""

import json
import math
import os
import re
import shutil
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cfd_cases.acceptance import (
    NotPeriodic,
    NotSettled,
    UnresolvedLift,
    check_step_resolution,
    static_summary,
)
from cfd_cases.directories import START_FIELDS, initialize_from, write_case
from cfd_cases.foam import time_directories
from cfd_cases.forces import ForceError, mesh_displacement, read_force_coefficients, solver_times
from cfd_cases.geometry import GeometryError, naca4
from cfd_cases.guards import CaseDiverged
from cfd_cases.mesh import LEVELS, cell_count
from cfd_cases.periodicity import plunge_summary
from cfd_cases.resume import complete_time, latest_resumable_time
from cfd_cases.run import CaseInterrupted, openfoam_available, run_case
from cfd_cases.specs import CaseError, Flow, PlungeCase, StaticCase
from cfd_cases.wall import WallResolution, wall_y_plus

HAVE_OF = openfoam_available()
if not HAVE_OF and os.environ.get("CI") == "true":
    raise RuntimeError("CI needs OpenFOAM: `make test` installs Debian's openfoam as root")
needs_of = pytest.mark.skipif(
    not HAVE_OF, reason="OpenFOAM not installed (apt-get install openfoam)"
)


def _patch(monkeypatch, name, value):
    """Replace ``name`` in every module of the campaign that uses it (static, branch, plunge)."""
    from cfd_cases import branch, campaign, plunge, static

    found = [m for m in (campaign, static, branch, plunge) if hasattr(m, name)]
    assert found, name
    for module in found:
        monkeypatch.setattr(module, name, value)


def test_naca_geometry():
    up, lo = naca4("NACA 0012", 101)
    # maximum thickness 12 % of the chord near 30 % chord (NACA 4-digit definition)
    t = up[:, 1] - lo[:, 1]
    assert t.max() == pytest.approx(0.12, abs=2e-3)
    assert 0.25 < up[np.argmax(t), 0] < 0.35
    up, lo = naca4("2412")
    assert up[:, 1].max() > -lo[:, 1].max()  # camber lifts the upper side
    with pytest.raises(GeometryError, match="4-digit"):
        naca4("clark-y")


@pytest.mark.parametrize(
    "make,needle",
    [
        (lambda: Flow(airfoil="NACA 23012"), "4-digit"),
        (lambda: Flow(reynolds=-1.0), "Reynolds"),
        (lambda: Flow(alpha_deg=40.0), "40"),
        (lambda: PlungeCase(Flow(), k=0.0), "reduced frequency"),
        (lambda: PlungeCase(Flow(), H=10.0), "displacement"),
        (lambda: PlungeCase(Flow(), k=5.0, H=1.0), "arctan"),
        (lambda: PlungeCase(Flow(), time_scheme="CrankNicolson 2"), "0 <= ψ <= 1"),
        (lambda: PlungeCase(Flow(), time_scheme="Euler 0.5"), "choose Euler"),
        (lambda: PlungeCase(Flow(), processes=0), "processes = 0"),
        (lambda: PlungeCase(Flow(), snapshots_per_cycle=0), "snapshots_per_cycle = 0"),
        (lambda: StaticCase(Flow(), processes=0), "processes = 0"),
        (lambda: StaticCase(Flow(), iterations=-3), "iterations = -3"),
        (lambda: StaticCase(Flow(), steady=False, delta_t=0.0), "delta_t = 0.0"),
        (lambda: StaticCase(Flow(), steady=False, end_time=-5.0), "end_time = -5.0"),
        (lambda: StaticCase(Flow(), steady=False, end_time=1.0, delta_t=2.0), "longer than"),
        (lambda: StaticCase(Flow(), write_every=float("nan")), "write_every = nan"),
    ],
)
def test_bad_case_input_is_refused(make, needle):
    with pytest.raises((CaseError, GeometryError), match=needle):
        make()


def test_an_off_centred_crank_nicolson_step_is_written_as_openfoam_reads_it(tmp_path):
    spec = PlungeCase(Flow(), mesh="tiny", time_scheme="CrankNicolson 0.9")
    text = (write_case(spec, tmp_path / "cn") / "system" / "fvSchemes").read_text()
    assert re.search(r"ddtSchemes\s*\{\s*default\s+CrankNicolson 0\.9;", text), text


def test_case_directories_are_never_reused_across_runs(tmp_path):
    flow = Flow(alpha_deg=4.0)
    c = write_case(StaticCase(flow, mesh="tiny"), tmp_path / "a")
    assert json.loads((c / "case.json").read_text())["facts"]["cells"] == cell_count(LEVELS["tiny"])
    assert write_case(StaticCase(flow, mesh="tiny"), tmp_path / "a") == c  # same run: resume
    with pytest.raises(CaseError, match="another run"):
        write_case(StaticCase(Flow(alpha_deg=6.0), mesh="tiny"), tmp_path / "a")
    # the same run made longer is extended in place, keeping what it computed
    write_case(StaticCase(flow, mesh="tiny", iterations=4000), tmp_path / "a")
    assert "endTime 4000;" in (c / "system" / "controlDict").read_text()
    assert json.loads((c / "case.json").read_text())["iterations"] == 4000
    (tmp_path / "b").mkdir()
    with pytest.raises(CaseError, match="half-written or foreign"):
        write_case(StaticCase(flow, mesh="tiny"), tmp_path / "b")


@pytest.mark.parametrize(
    "spec",
    [
        StaticCase(Flow(alpha_deg=4.0), mesh="tiny"),
        StaticCase(Flow(alpha_deg=18.0), mesh="tiny", steady=False, outer_correctors=10),
        PlungeCase(Flow(alpha_deg=12.0), k=0.25, mesh="tiny", cycles=3),
    ],
    ids=["steady", "transient", "plunge"],
)
def test_a_case_is_written_again_from_its_manifest_alone(tmp_path, spec):
    """What a start state restored from a checkpoint keeps of its case is the manifest
    (``case.json``): the specification read back from it (:func:`spec_of`) writes every
    dictionary of the case to the same text, so its mesh and its time are the case's own."""
    from cfd_cases.directories import MANIFEST, restore_dictionaries, spec_of

    case = write_case(spec, tmp_path / "case")
    manifest = json.loads((case / MANIFEST).read_text())
    assert spec_of(manifest).kind == spec.kind
    bare = tmp_path / "restored"
    bare.mkdir()
    shutil.copy2(case / MANIFEST, bare / MANIFEST)
    assert restore_dictionaries(bare) and not restore_dictionaries(bare)  # once
    assert not (bare / "0").exists()  # its times are its own: none written
    for sub in ("system", "constant"):
        ours = {p.relative_to(case): p.read_bytes() for p in (case / sub).rglob("*") if p.is_file()}
        back = {p.relative_to(bare): p.read_bytes() for p in (bare / sub).rglob("*") if p.is_file()}
        assert ours and back == ours


def _written_time(time_dir: Path, fields=None) -> None:
    """A time directory as OpenFOAM leaves one it finished writing: each of ``fields`` (by
    default every field a resume reads) ending with OpenFOAM's closing line."""
    from cfd_cases.resume import _FOOTER, RESUME_FIELDS

    for name in RESUME_FIELDS if fields is None else fields:
        (time_dir / name).parent.mkdir(parents=True, exist_ok=True)
        (time_dir / name).write_text("FoamFile {}\n" + _FOOTER.decode() + "\n")


def _coeff_file(path, cols, times, values):
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = ["# Force coefficients", "#", "# " + "\t".join(cols)]
    lines += ["\t".join(f"{v:.6g}" for v in row) for row in zip(times, *values, strict=False)]
    path.write_text("\n".join(lines) + "\n")


def test_force_coefficients_by_header_names_and_restarts(tmp_path):
    base = tmp_path / "postProcessing" / "forceCoeffs1"
    t = np.arange(1, 11, dtype=float)
    # columns in an unusual order: the reader must go by name
    _coeff_file(
        base / "0" / "coefficient.dat",
        ["Time", "Cl", "CmPitch", "Cd"],
        t,
        [np.full(10, 0.5), np.zeros(10), np.full(10, 0.02)],
    )
    t2 = np.arange(6, 16, dtype=float)  # restart from t = 5 rewrites 6..10
    _coeff_file(
        base / "5" / "coefficient.dat",
        ["Time", "Cd", "Cl"],
        t2,
        [np.full(10, 0.03), np.full(10, 0.6)],
    )
    df = read_force_coefficients(tmp_path)
    assert list(df["Time"]) == list(np.arange(1, 16, dtype=float))
    assert (df.loc[df["Time"] <= 5, "Cl"] == 0.5).all() and (
        df.loc[df["Time"] > 5, "Cl"] == 0.6
    ).all()
    _coeff_file(
        tmp_path / "bad" / "postProcessing" / "forceCoeffs1" / "0" / "coefficient.dat",
        ["Time", "Cs"],
        t,
        [np.zeros(10)],
    )
    with pytest.raises(ForceError, match="Cd, Cl missing"):
        read_force_coefficients(tmp_path / "bad")


def test_a_second_run_from_the_same_time_is_read_and_a_record_short_of_the_solution_refused(
    tmp_path,
):
    """A case killed twice before its next write restarts twice from the same time: OpenFOAM
    writes the second run's forces to ``coefficient_<time>.dat`` beside the first's
    ``coefficient.dat``.  Reading only the plain name once averaged 250 of 2500 iterations (the
    medium static 0°).  The later run must win after its start time, and a record that ends
    before the latest solution the case wrote must be refused, not averaged."""
    base = tmp_path / "postProcessing" / "forceCoeffs1"
    cols = ["Time", "Cd", "Cl"]
    t = np.arange(1, 6, dtype=float)
    _coeff_file(base / "0" / "coefficient.dat", cols, t, [np.full(5, 0.01), np.full(5, 0.1)])
    t = np.arange(6, 10, dtype=float)  # first run from 5, killed at 9 before writing 10
    _coeff_file(base / "5" / "coefficient.dat", cols, t, [np.full(4, 0.02), np.full(4, 0.2)])
    (tmp_path / "5").mkdir()
    (tmp_path / "15").mkdir()  # the second run from 5 went on to 15 and wrote it
    with pytest.raises(ForceError, match=r"ends at t = 9, before .* latest solution at t = 15"):
        read_force_coefficients(tmp_path)
    t = np.arange(6, 16, dtype=float)
    _coeff_file(base / "5" / "coefficient_5.dat", cols, t, [np.full(10, 0.03), np.full(10, 0.3)])
    df = read_force_coefficients(tmp_path)
    assert list(df["Time"]) == list(np.arange(1, 16, dtype=float))
    assert list(df["Cl"]) == [0.1] * 5 + [0.3] * 10  # the first run's 6..9 replaced
    # a running case's record may lag its last written time: read as far as it goes
    shutil.rmtree(base / "5")
    assert read_force_coefficients(tmp_path, to_latest_time=False)["Time"].iloc[-1] == 5


def test_assess_says_whether_a_running_case_would_be_accepted_and_why_not(tmp_path, capsys):
    """``python -m cfd_cases assess`` runs nothing: it applies the run's own acceptance test to
    the record so far.  An aperiodic plunge of 9 cycles is refused (too few after the start-up
    cut) and one of 16 accepted as stationary, with the summary ``plunge_summary`` gives; a
    settled steady record is accepted; a directory that is not a case is an error."""
    from cfd_cases import __main__ as cli

    rng = np.random.default_rng(11)
    history, period = _aperiodic_history(rng, 16)
    case = tmp_path / "plunge_a20"
    case.mkdir()
    (case / "case.json").write_text(json.dumps({"kind": "plunge", "facts": {"period": period}}))

    def record(cycles):
        d = history[history["Time"] <= cycles * period + 1e-9]
        _coeff_file(
            case / "postProcessing" / "forceCoeffs1" / "0" / "coefficient.dat",
            ["Time", "Cd", "Cl"],
            d["Time"],
            [d["Cd"], d["Cl"]],
        )

    argv = ["assess", "--case", str(case), "--stationary-tolerance", "0.05"]
    record(9)
    assert cli.main(argv) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["accepted"] is False and out["summary"] is None
    assert "needs 8 after the 2 start-up cycles" in out["reason"]
    assert out["cycles_complete"] == 9 and len(out["cycle_means"]["CL"]) == 9
    record(16)
    assert cli.main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    s = plunge_summary(read_force_coefficients(case), period, stationary_tol=0.05)
    assert out["accepted"] and out["summary"]["response"] == "stationary"
    assert out["summary"]["CL_mean"] == s.CL_mean and out["summary"]["CL_mean_se"] == s.CL_mean_se
    assert out["summary"]["averaged_from_cycle"] == s.averaged_from_cycle == 5
    assert cli.main(argv[:3]) == 1  # without a stationary tolerance it is refused, as the run's
    assert "still change" in json.loads(capsys.readouterr().out)["reason"]
    steady = tmp_path / "steady_a5"
    steady.mkdir()
    (steady / "case.json").write_text(json.dumps({"kind": "static", "steady": True}))
    n = np.arange(1, 401, dtype=float)
    _coeff_file(
        steady / "postProcessing" / "forceCoeffs1" / "0" / "coefficient.dat",
        ["Time", "Cd", "Cl"],
        n,
        [0.014 + 0.01 * np.exp(-n / 20), 0.5 - 0.2 * np.exp(-n / 20)],
    )
    assert cli.main(["assess", "--case", str(steady)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["summary"]["CL"] == pytest.approx(0.5, abs=1e-6)  # the settled last quarter
    assert cli.main(["assess", "--case", str(tmp_path)]) == 2
    assert "no case.json" in capsys.readouterr().err


def test_a_stopped_command_says_so_and_how_to_resume(tmp_path, monkeypatch, capsys):
    """A scheduler's SIGTERM reaches the command as KeyboardInterrupt (cfd_cases.run, after the
    solver wrote its state): the command ends with a sentence, not a traceback, and the exit
    status of an interrupted program (130), which no finished run gives."""
    import cfd_cases.__main__ as cli

    def stopped(*args, **kwargs):
        raise KeyboardInterrupt("signal 15")

    monkeypatch.setattr(cli, "run_static", stopped)
    assert cli.main(["static", "--alpha-deg", "20", "--root", str(tmp_path)]) == 130
    err = capsys.readouterr().err
    assert "stopped (signal 15)" in err and "rerun the same command to resume" in err


def test_a_force_table_cut_at_its_end_is_read_and_one_cut_inside_is_refused(tmp_path):
    """A run stopped mid-write leaves its last row short: that row is dropped.  A short or
    non-number row anywhere else is not a record to trust: refused, naming the file and row."""
    path = tmp_path / "postProcessing" / "forceCoeffs1" / "0" / "coefficient.dat"
    t = np.arange(1, 6, dtype=float)
    _coeff_file(path, ["Time", "Cd", "Cl"], t, [np.full(5, 0.02), np.full(5, 0.5)])
    path.write_text(path.read_text() + "6\t0.0")  # cut in the middle of its row
    df = read_force_coefficients(tmp_path)
    assert list(df["Time"]) == list(t) and (df["Cl"] == 0.5).all()
    lines = path.read_text().splitlines()
    lines[4] = "2\t0.02\tnan"  # the second data row
    path.write_text("\n".join(lines[:-1]) + "\n")
    with pytest.raises(ForceError, match=r"coefficient.dat: data row 2 .*non-number"):
        read_force_coefficients(tmp_path)


def test_settling_and_periodicity_tests():
    t = np.linspace(0, 100, 2001)
    df = pd.DataFrame({"Time": t, "Cl": 0.5 + 0.1 * np.exp(-t / 5), "Cd": 0.01 + 0 * t})
    assert static_summary(df).CL == pytest.approx(0.5, abs=1e-6)
    drifting = df.assign(Cl=0.5 + 0.002 * t)
    with pytest.raises(Exception, match="still change"):
        static_summary(drifting)
    # a slow, steady oscillation (post-stall URANS): settled over whole periods only
    t = np.linspace(0, 120, 12001)
    osc = pd.DataFrame(
        {"Time": t, "Cl": 1.07 + 0.06 * np.sin(2 * np.pi * t / 25), "Cd": 0.06 + 0 * t}
    )
    with pytest.raises(Exception, match="still change"):
        static_summary(osc, 0.5)
    assert static_summary(osc, 0.5, oscillating=True).CL == pytest.approx(1.07, abs=2e-3)
    T = 2 * math.pi
    t = np.linspace(0, 6 * T, 6 * 200 + 1)[1:]
    per = pd.DataFrame({"Time": t, "Cl": 0.5 + 0.3 * np.sin(t), "Cd": 0.02 + 0.01 * np.cos(t) ** 2})
    s = plunge_summary(per, T)
    assert s.CL_mean == pytest.approx(0.5, abs=1e-9) and s.CD_mean == pytest.approx(0.025, abs=1e-9)
    with pytest.raises(NotPeriodic, match="still change"):
        plunge_summary(per.assign(Cl=per["Cl"] + 0.01 * per["Time"]), T)
    # allowed to be stationary, a periodic response is still periodic, with the same mean
    s = plunge_summary(per, T, stationary_tol=0.05)
    assert s.response == "periodic" and s.CL_mean == pytest.approx(0.5, abs=1e-9)


def test_means_weight_samples_by_their_time_step():
    """Adaptive steps crowd samples where the flow is fast: means must weight by step length.

    With C_L = 1 + sin t sampled finely on the rising half-cycle and coarsely on the other, the
    plain sample mean is biased by O(1); each sample closing its step (a rectangle rule) is off
    by at most ½ max(Δt) max|C_L'| = ½ · 0.1 · 1.
    """
    T = 2 * math.pi
    per_cycle = np.concatenate([np.linspace(0, T / 2, 1001)[1:], np.linspace(T / 2, T, 32)[1:]])
    t = np.concatenate([c * T + per_cycle for c in range(4)])
    assert np.diff(t).max() <= 0.11
    df = pd.DataFrame({"Time": t, "Cl": 1 + np.sin(t), "Cd": 0.02 + 0 * t})
    assert abs(df["Cl"].mean() - 1) > 0.3  # the bias the weighting removes
    s = plunge_summary(df, T)
    assert s.CL_mean == pytest.approx(1.0, abs=0.5 * 0.11)
    # and static windows: halves in time, weighted means
    st = static_summary(df, window_fraction=0.5, tol=0.06)
    assert st.CL == pytest.approx(1.0, abs=0.5 * 0.11)


def test_a_subharmonic_response_is_averaged_over_whole_superperiods():
    """Every third cycle different (a period-3 lock-in): no two successive cycles agree, but
    3-cycle blocks do; the mean is over whole superperiods, and a drifting one is refused."""
    T = 2 * math.pi
    t = np.linspace(0, 9 * T, 9 * 300 + 1)[1:]
    burst = np.where(np.floor(t / T + 1e-9) % 3 == 2, -0.3, 0.0)  # every third cycle lower
    df = pd.DataFrame({"Time": t, "Cl": 1.1 + 0.3 * np.sin(t) + burst, "Cd": 0.1 + 0 * t})
    s = plunge_summary(df, T)
    assert s.response_period == 3 and s.cycles_averaged == 6
    assert s.CL_mean == pytest.approx(1.0, abs=1e-9)  # 1.1 − 0.3/3
    assert s.last_cycle["t_over_T"].max() == pytest.approx(3.0)
    with pytest.raises(NotPeriodic, match="period in cycles"):
        plunge_summary(df.assign(Cl=df["Cl"] + 0.002 * df["Time"]), T)


def test_plunge_is_normal_to_the_free_stream(tmp_path):
    """α_eff = α* + arctan(ḣ/U) (§4) needs h normal to U, which this mesh turns by α*."""
    spec = PlungeCase(Flow(alpha_deg=15.0), k=0.5, H=0.1745, mesh="tiny", cycles=1)
    case = write_case(spec, tmp_path / "p15")
    text = (case / "constant" / "6DoF.dat").read_text()
    rows = re.findall(r"\(([-\d.e+]+) \(\(([-\d.e+]+) ([-\d.e+]+) 0\)", text)
    t, dx, dy = (np.array([float(r[i]) for r in rows]) for i in range(3))
    a = math.radians(15.0)
    assert np.allclose(dx * math.cos(a) + dy * math.sin(a), 0, atol=1e-12)  # ⟂ to U
    assert np.allclose(np.hypot(dx, dy), np.abs(spec.displacement(t)), atol=1e-11)
    assert np.hypot(dx, dy).max() == pytest.approx(2 * spec.H * 0.5, rel=1e-3)


@needs_of
def test_openfoam_smoke_static_and_plunging(tmp_path):
    flow = Flow(alpha_deg=5.0)
    static = write_case(StaticCase(flow, mesh="tiny", iterations=60), tmp_path / "static")
    r = run_case(static)
    assert r.end_time == 60
    df = read_force_coefficients(static)
    assert np.isfinite(df[["Cl", "Cd"]].to_numpy()).all()
    assert 0.2 < df["Cl"].iloc[-1] < 0.8  # 2π sin 5° = 0.55: attached flow, coarse mesh
    # the wall resolution, on a copy: y⁺ ≈ (Δy/2) Re √(C_f/2) with the turbulent flat plate's
    # mean C_f = 0.074 Re^-0.2 (Schlichting); an airfoil's average over a stagnation point
    # (y⁺ → 0), a suction peak and 60 iterations from uniform flow: within a factor of 5
    before = sorted(p.name for p in (static / "60").iterdir())
    y = wall_y_plus(static)
    assert y.time == 60 and 0 < y.min <= y.average <= y.max
    re_c = flow.reynolds
    flat_plate = LEVELS["tiny"].first_cell / 2 * re_c * math.sqrt(0.074 * re_c**-0.2 / 2)
    assert flat_plate / 5 < y.average < 5 * flat_plate
    assert sorted(p.name for p in (static / "60").iterdir()) == before  # nothing written
    with pytest.raises(ValueError, match="no time 61"):
        wall_y_plus(static, time=61)
    spec = PlungeCase(
        flow, k=0.5, H=math.tan(math.radians(5)) / 0.5, mesh="tiny", steps_per_cycle=40, cycles=1
    )
    plunge = write_case(spec, tmp_path / "plunge")
    initialize_from(plunge, static)
    run_case(plunge)
    dfp = read_force_coefficients(plunge)
    assert len(dfp) == 40 and np.isfinite(dfp[["Cl", "Cd"]].to_numpy()).all()
    assert mesh_displacement(plunge) == pytest.approx(2 * spec.H * 0.5, rel=0.05)  # it moved
    with pytest.raises(NotPeriodic, match="complete cycle"):
        plunge_summary(dfp, spec.period)  # one cycle cannot show periodicity: refused
    # the last cycle's snapshots as gridded vorticity (Figs 11, 13): 8 per cycle, NaN only inside
    from cfd_cases.fields import vorticity_snapshots

    snap = vorticity_snapshots(plunge, spec.period, 5.0)
    assert np.allclose(snap["t_over_T"], np.arange(1, 9) / 8)
    w = snap["omega"].astype(float)
    inside = np.isnan(w[0])
    assert 0 < inside.mean() < 0.05 and np.isnan(w).sum() == len(w) * inside.sum()
    assert w[~np.isnan(w)].min() < 0 < w[~np.isnan(w)].max()
    # a Courant bound the run exceeds stops it and refuses it
    strict = write_case(spec, tmp_path / "plunge_strict")
    initialize_from(strict, static)
    with pytest.raises(CaseDiverged, match="Courant number"):
        run_case(strict, max_courant=1e-3)
    # the divergence is recorded: a rerun with the same guards refuses at once, with the same
    # reason, instead of running from the last written time to diverge there again
    # (and touches nothing: a time the killed run may have left half-written stays for a look;
    # setting it aside once wrote to the log here when the guard's kill caught a write)
    log = strict / "logs" / "pimpleFoam.log"
    size = log.stat().st_size
    (strict / "7").mkdir()  # half-written, as a kill during a write leaves one
    with pytest.raises(CaseDiverged, match=r"Courant number .*recorded by an earlier run"):
        run_case(strict, max_courant=1e-3)
    assert log.stat().st_size == size  # the solver did not start
    assert (strict / "7").is_dir() and not list(strict.glob("*.incomplete*"))
    from cfd_cases.guards import DIVERGED, recorded_divergence

    record = json.loads((strict / DIVERGED).read_text())
    assert record["guards"]["max_courant"] == 1e-3
    recorded_divergence(strict, {**record["guards"], "max_courant": 200.0})  # other guards: run


def _solver_in(case: Path, after_writes: int, timeout: float = 300.0) -> int:
    """The pid of the solver running in ``case`` once it has written ``after_writes`` times."""
    from cfd_cases.solvers import solver_processes

    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        pids = solver_processes(case)
        if pids and len([t for t, _ in time_directories(case) if t > 0]) >= after_writes:
            return pids[0]
        time.sleep(0.02)
    raise AssertionError(f"no solver in {case} wrote {after_writes} times")


def _kill_solver_in(case, after_writes: int, timeout: float = 300.0) -> threading.Thread:
    """A thread that SIGKILLs the solver running in ``case`` once it has written
    ``after_writes`` times (as a power cut or an out-of-memory kill would stop it)."""

    def watch():
        os.kill(_solver_in(case, after_writes, timeout), signal.SIGKILL)

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


def _tiny_plunge(tmp_path: Path, cycles: int, *names: str):
    """Plunging cases on the tiny mesh (k = 0.5, a 5° plunge-induced angle, 40 steps a cycle,
    written every 5), one under ``tmp_path / name`` for each name, all started from the same
    steady 5° case.  Returns the spec and the cases."""
    flow = Flow(alpha_deg=5.0)
    static = write_case(StaticCase(flow, mesh="tiny", iterations=60), tmp_path / "static")
    run_case(static)
    spec = PlungeCase(
        flow,
        k=0.5,
        H=math.tan(math.radians(5)) / 0.5,
        mesh="tiny",
        steps_per_cycle=40,
        cycles=cycles,
    )
    cases = [write_case(spec, tmp_path / name) for name in names]
    for case in cases:
        initialize_from(case, static)
        _solved_exactly(case)
    return spec, cases


# each linear solve of a step to this absolute residual, none stopped early by a relative one
EXACT_SOLVES = 1e-12


def _solved_exactly(case: Path) -> None:
    """Every linear solve of ``case`` to :data:`EXACT_SOLVES` with no relative tolerance.

    The product's solves stop at 1 % (pFinal) to 10 % (U, k, ω) of a step's initial residual:
    a state that differs in its 10th digit can take one iteration more or fewer and land up
    to 1e-4 away in a coefficient, and a resume's state is such a state.  Solved exactly, a
    step is a function of the state it starts from, which a resume restores to 10 digits."""
    from foamlib import FoamFile

    solution = FoamFile(case / "system" / "fvSolution")
    for name in list(solution["solvers"]):
        solution["solvers", name, "tolerance"] = EXACT_SOLVES
        solution["solvers", name, "relTol"] = 0


def _same_forces_as(whole: Path, cut: Path) -> None:
    """Assert that a run stopped and resumed ends with the forces of a run never stopped.

    Each step solved exactly (:func:`_solved_exactly`), a resumed run is a deterministic
    function of the time it resumes from: on the tiny plunge it stays within 5e-7 of the run
    never stopped in either coefficient, the same with fields written to 10 digits or to 16
    (so not their rounding: what a restart rebuilds rather than reads; the first step after
    it differs by 3e-8).  A resume that loses a field it reads is off by more (without ``Uf``,
    1.6e-4, measured); 1e-5 lies between, 20× above the one and 16× below the other.
    """
    a, b = read_force_coefficients(whole), read_force_coefficients(cut)
    assert np.allclose(a["Time"], b["Time"], rtol=0, atol=1e-9)
    for c in ("Cl", "Cd"):
        diff = np.abs(a[c].to_numpy() - b[c].to_numpy())
        assert diff.max() < 1e-5, c


def test_a_time_the_force_record_does_not_reach_is_set_aside_for_the_resume(tmp_path):
    """A solver writes a step's fields before it records the step's forces (at the top of the
    next step): killed in between, it leaves a complete time beyond the record.  Resumed from
    there, the merged record would lack that step (a record of 39 steps against 40); the time is
    set aside (kept), and the resume starts from the last time the record reaches, which is
    also the time a checkpoint packs (packing time 2 alone, the resume would find nothing)."""
    from cfd_cases.checkpoint import pack
    from cfd_cases.resume import set_aside_incomplete_times

    for t in ("0", "1", "2"):
        _written_time(tmp_path / t)
    (tmp_path / "case.json").write_text("{}")
    record = tmp_path / "postProcessing" / "forceCoeffs1" / "0" / "coefficient.dat"
    steps = np.arange(1, 8) * 0.25  # to t = 1.75: time 2's step was not recorded
    _coeff_file(record, ["Time", "Cd", "Cl"], steps, [0.1 + 0 * steps, 0.5 + 0 * steps])
    packed = pack([tmp_path], tmp_path.parent / "packed.tar.xz", base=tmp_path.parent)
    assert packed["cases"] == [{"case": tmp_path.name, "time": 1.0, "as": "resumable"}]
    assert set_aside_incomplete_times(tmp_path) == [tmp_path / "2.incomplete"]
    assert [t for t, _ in time_directories(tmp_path)] == [0, 1]
    _coeff_file(record, ["Time", "Cd", "Cl"], [*steps, 2.0], [[0.1] * 8, [0.5] * 8])
    (tmp_path / "2.incomplete").rename(tmp_path / "2")
    assert set_aside_incomplete_times(tmp_path) == []  # recorded to its latest time: kept


@needs_of
def test_a_killed_case_resumes_from_its_last_complete_time_with_the_same_result(tmp_path):
    """A plunging case killed mid-way (SIGKILL, and a time directory left half-written)
    resumes from its last complete written time and ends with the forces of a run that was
    never stopped."""
    _, (whole, cut) = _tiny_plunge(tmp_path, 1, "whole", "cut")
    run_case(whole)
    killer = _kill_solver_in(cut, after_writes=4)  # written every 5 of the 40 steps
    with pytest.raises(CaseInterrupted, match="stopped by signal 9.*rerun the same command"):
        run_case(cut)
    killer.join()
    written = [d for t, d in time_directories(cut) if t > 0]
    assert 4 <= len(written) < 8, "killed mid-way"
    # killed as the 4th time appeared, the solver was writing it; were it complete, make it a
    # time cut short as a kill in the middle of a file leaves it
    u = written[-1] / "U"
    if u.is_file():
        u.write_bytes(u.read_bytes()[: u.stat().st_size // 2])
    run_case(cut)  # resumes
    assert (cut / f"{written[-1].name}.incomplete").is_dir()  # set aside, not deleted
    assert "set aside" in (cut / "logs/pimpleFoam.log").read_text()
    _same_forces_as(whole, cut)


@needs_of
def test_a_case_packed_mid_way_resumes_on_another_machine_with_the_same_result(tmp_path, capsys):
    """A branch runs for days, a machine is replaced between sessions.  A case killed
    mid-way, packed with ``checkpoint`` (no mesh, its latest complete time only, its logs as
    digests) and restored under another directory, remeshes, resumes from that time and ends
    with the forces of a run never stopped; the CPU time of its runs before is carried over.
    A second restore onto it is refused: it would overwrite the newer state."""
    from cfd_cases.__main__ import main
    from cfd_cases.progress import end_time

    _, (whole, cut) = _tiny_plunge(tmp_path, 1, "whole", "cut")
    run_case(whole)
    killer = _kill_solver_in(cut, after_writes=4)  # written every 5 of the 40 steps
    with pytest.raises(CaseInterrupted):
        run_case(cut)
    killer.join()
    latest = latest_resumable_time(cut)  # what the resume starts from, and so what is packed
    assert 0 < latest < end_time(cut), "killed mid-way"
    before = solver_times(cut)
    (tmp_path / "branch").mkdir()
    (tmp_path / "branch" / "a5.json").write_text('{"alpha_deg": 5}')
    archive = tmp_path / "carried" / "state.tar.xz"
    argv = ["checkpoint", "--to", str(archive), "--base", str(tmp_path), str(cut)]
    argv += [str(tmp_path / "branch"), "--start-state", str(whole)]  # finished: a next start
    assert main(argv) == 0
    packed = json.loads(capsys.readouterr().out)
    assert packed["cases"] == [
        {"case": "cut", "time": latest, "as": "resumable"},
        {"case": "whole", "time": end_time(whole), "as": "start state"},
    ]
    machine = tmp_path / "next_machine"
    assert main(["restore", str(archive), "--into", str(machine)]) == 0
    moved = machine / "cut"
    assert not (moved / "constant" / "polyMesh").exists()  # blockMesh makes it again
    assert [t for t, _ in time_directories(moved)] == [latest]  # what a resume reads
    assert solver_times(moved) == before  # the digest keeps each run's closing report
    assert (machine / "branch" / "a5.json").read_text() == '{"alpha_deg": 5}'
    # the finished case: what a case started from it reads, and nothing else
    started = machine / "whole"
    assert [t for t, _ in time_directories(started)] == [end_time(whole)]
    assert sorted(p.name for p in time_directories(started)[0][1].iterdir()) == sorted(START_FIELDS)
    for name in START_FIELDS:
        here, there = (time_directories(c)[-1][1] / name for c in (whole, started))
        assert here.read_bytes() == there.read_bytes()
    run_case(moved)  # resumes from the packed time
    assert min(t for t in read_force_coefficients(moved)["Time"]) < latest  # its record kept
    _same_forces_as(whole, moved)
    assert solver_times(moved)[0] > before[0]
    capsys.readouterr()
    assert main(["restore", str(archive), "--into", str(machine)]) == 2
    err = capsys.readouterr().err
    assert "exists" in err and "move those aside" in err


def test_a_checkpoint_packs_what_a_resume_reads_and_refuses_what_it_would_lose(tmp_path):
    """What ``checkpoint`` keeps of a case: a diverged attempt keeps no fields (its record
    refuses a rerun at once, and nothing starts it), a solver log keeps each run's command and
    closing report (the CPU time of the result), a decomposed case and a path outside the base
    are refused rather than packed in part; a restored start state packs again."""
    import tarfile

    from cfd_cases.checkpoint import pack

    case = tmp_path / "urans_a16"
    for d in ("0", "5", "system", "logs"):
        (case / d).mkdir(parents=True)
    (case / "case.json").write_text("{}")
    (case / "diverged.json").write_text('{"message": "force coefficient 53.5 beyond 50"}')
    (case / "0" / "U").write_text("fields")
    (case / "system" / "controlDict").write_text("endTime 120;")
    log = "\n# pimpleFoam\nTime = 1\nExecutionTime = 1 s  ClockTime = 2 s\n"
    log += "Time = 2\nExecutionTime = 9.5 s  ClockTime = 10 s\n\n# mpirun -np 2 pimpleFoam\n"
    log += "ExecutionTime = 3 s  ClockTime = 3 s\n"
    (case / "logs" / "pimpleFoam.log").write_text(log)
    (case / "logs" / "blockMesh.log").write_text("made again with the mesh")
    before = solver_times(case)
    out = pack([case], tmp_path / "c.tar.xz", base=tmp_path)
    with tarfile.open(tmp_path / "c.tar.xz") as tar:
        names = set(tar.getnames())
        digest = tar.extractfile("urans_a16/logs/pimpleFoam.log").read().decode()
        tar.extractall(tmp_path / "back", filter="data")
    assert names == {
        "urans_a16/case.json",
        "urans_a16/diverged.json",
        "urans_a16/system/controlDict",
        "urans_a16/logs/pimpleFoam.log",
    }
    assert out["cases"] == [{"case": "urans_a16", "time": 0.0, "as": "resumable"}]
    assert "\nTime = 1\n" not in digest and "# mpirun -np 2 pimpleFoam" in digest
    assert solver_times(tmp_path / "back" / "urans_a16") == before == (9.5 + 2 * 3, 10 + 3)
    with pytest.raises(ValueError, match="not under"):
        pack([case], tmp_path / "c2.tar.xz", base=case / "system")
    # a parallel run: packed once its latest time is reconstructed, refused before
    running = tmp_path / "urans_a17"
    for d in ("0", "processor0/0", "processor0/3", "processor1/3"):
        (running / d).mkdir(parents=True)
    (running / "case.json").write_text("{}")
    with pytest.raises(CaseError, match=r"latest time \(3\) in processor\* only.*reconstructPar"):
        pack([running], tmp_path / "c3.tar.xz", base=tmp_path)
    assert not (tmp_path / "c3.tar.xz").exists() and not (tmp_path / "c3.tar.xz.part").exists()
    _written_time(running / "3")  # reconstructed: the time complete in the case directory
    out = pack([running], tmp_path / "c3.tar.xz", base=tmp_path)
    assert out["cases"] == [{"case": "urans_a17", "time": 3.0, "as": "resumable"}]
    with tarfile.open(tmp_path / "c3.tar.xz") as tar:
        assert not [n for n in tar.getnames() if "processor" in n]  # decomposed again there
    # a start state restored from a checkpoint holds only the fields a next case reads: packed
    # again as one (its branch carried on to a third machine), not refused for lacking the rest
    start = tmp_path / "urans_it10_a16"
    _written_time(start / "120", START_FIELDS)
    (start / "case.json").write_text("{}")
    out = pack([], tmp_path / "c4.tar.xz", base=tmp_path, start_states=[start])
    assert out["cases"] == [{"case": "urans_it10_a16", "time": 120.0, "as": "start state"}]


@needs_of
def test_a_stopped_solver_writes_where_it_stopped_and_resumes_onto_the_schedule(tmp_path):
    """``save`` makes a running solver write its state and run on; SIGTERM (a
    scheduler, Snakemake, ``kill``) makes it write and stop.  Resumed from a time written on a
    signal, off the write schedule, the case writes at its scheduled times again (a plunge's
    snapshots at their phases, its end time) and ends with the forces of a run never stopped."""
    from cfd_cases.resume import next_scheduled_write
    from cfd_cases.solvers import running_cases, save_case

    _, (whole, cut) = _tiny_plunge(tmp_path, 2, "whole", "cut")
    run_case(whole)
    scheduled = [t for t, _ in time_directories(whole)]  # every 5 of the 40 steps of a cycle
    saved, seen = [], {}

    def save_then_stop():
        _solver_in(cut, after_writes=2)
        seen["running"] = running_cases(tmp_path)  # this one only: not the static case beside it
        # a save lands on a scheduled write 1 time in 5: save until one does not
        while not saved or next_scheduled_write(cut, saved[-1]["time"]) is None:
            assert len(saved) < 8, "every save landed on a scheduled write"
            saved.append(save_case(cut, timeout=60, poll=0.02))
        seen["latest"] = max(t for t, _ in time_directories(cut))
        os.kill(_solver_in(cut, after_writes=1), signal.SIGTERM)

    thread = threading.Thread(target=save_then_stop, daemon=True)
    thread.start()
    with pytest.raises(CaseInterrupted, match=r"signal 15 at t = (\S+), its state written") as e:
        run_case(cut)
    thread.join()
    assert seen["running"] == [cut.resolve()]
    log = (cut / "logs" / "pimpleFoam.log").read_text()
    # saved: a new whole time each, the run going on past them
    assert log.count("sigWriteNow : setting up write") == len(saved)
    assert all(s["before"] < s["time"] in [t for t, _ in time_directories(cut)] for s in saved)
    # stopped: its last time is where it stopped, after the last one written before the signal
    latest = max(t for t, _ in time_directories(cut))
    stop_at = float(re.search(r"t = (\S+), its state", str(e.value)).group(1))
    assert stop_at == pytest.approx(latest, rel=1e-5)  # to the 6 digits it is printed with
    assert latest > seen["latest"] and "sigStopAtWriteNow : setting up write and stop" in log
    # killed right after the last save (a power cut): resumed from that time, off the schedule
    resume = saved[-1]["time"]
    for t, d in time_directories(cut):
        if t > resume:
            shutil.rmtree(d)
    run_case(cut)  # a leg back onto the schedule, then the rest
    written = [t for t, _ in time_directories(cut) if t > resume]
    assert all(next_scheduled_write(cut, t) is None for t in written)  # each on the schedule
    kept = [t for t in scheduled if t > resume]  # the runs keep their latest 9 (purgeWrite)
    assert np.allclose(written[-len(kept) :], kept, rtol=0, atol=1e-9)  # to the end time
    assert "off the write schedule, a leg to" in (cut / "logs" / "pimpleFoam.log").read_text()
    assert "cfd_cases: a leg" not in (cut / "system" / "controlDict").read_text()  # removed
    _same_forces_as(whole, cut)


@needs_of
def test_a_stopped_job_has_its_solver_write_before_it_stops(tmp_path):
    """Snakemake or a scheduler stops a job with SIGTERM to the job's process (the run_case
    watcher): the solver is asked to write and stop, and does, with nothing left running."""
    import subprocess
    import sys

    from cfd_cases.solvers import solver_processes

    spec, (case,) = _tiny_plunge(tmp_path, 4, "job")
    job = subprocess.Popen(
        [sys.executable, "-c", f"from cfd_cases.run import run_case; run_case({str(case)!r})"],
        stderr=subprocess.PIPE,
        text=True,
    )
    _solver_in(case, after_writes=2)
    before = max(t for t, _ in time_directories(case))
    job.send_signal(signal.SIGTERM)  # to the job's process only, as a scheduler's first signal
    _, err = job.communicate(timeout=120)
    assert job.returncode != 0 and "KeyboardInterrupt" in err  # the job stopped, not finished
    assert solver_processes(case) == []  # no orphan solver
    log = (case / "logs" / "pimpleFoam.log").read_text()
    assert "sigStopAtWriteNow : setting up write and stop" in log
    latest, d = time_directories(case)[-1]
    assert latest > before and complete_time(d)  # it wrote where it had got to
    assert latest < spec.cycles * spec.period - 1e-9  # stopped before its end


def test_a_leg_back_onto_the_write_schedule_of_a_steady_and_a_plunging_case(tmp_path):
    """The next scheduled write after a time written on a signal: in iterations for a steady
    case (every 625 of 2500), in time for a plunge (every T/8); the leg's controlDict ends
    there and is undone to the byte."""
    import warnings

    from foamlib import FoamFile

    from cfd_cases.resume import begin_leg, end_leg, next_scheduled_write

    flow = Flow(alpha_deg=5.0)
    steady = write_case(StaticCase(flow, mesh="tiny", iterations=2500), tmp_path / "steady")
    assert next_scheduled_write(steady, 1234) == 1250
    assert next_scheduled_write(steady, 1250) is None and next_scheduled_write(steady, 2500) is None
    spec = PlungeCase(flow, k=0.5, H=0.2, mesh="tiny", steps_per_cycle=40, cycles=2)
    plunge = write_case(spec, tmp_path / "plunge")
    T = spec.period
    assert next_scheduled_write(plunge, 0.3 * T) == pytest.approx(3 * T / 8, rel=1e-12)
    assert next_scheduled_write(plunge, 3 * T / 8) is None
    assert next_scheduled_write(plunge, 1.99 * T) == pytest.approx(2 * T, rel=1e-12)  # the end
    for case, start, to, interval in ((steady, 1234, 1250, 16), (plunge, 0.3 * T, 3 * T / 8, None)):
        path = case / "system" / "controlDict"
        before = path.read_bytes()
        begin_leg(case, start, to)
        with warnings.catch_warnings():  # foamlib notes the repeated entries: the last counts
            warnings.simplefilter("ignore", UserWarning)
            d = FoamFile(path)
            assert float(d["endTime"]) == pytest.approx(to, rel=1e-12)
            assert float(d["writeInterval"]) == pytest.approx(interval or to - start, rel=1e-12)
        end_leg(case)
        assert path.read_bytes() == before


def test_save_refuses_a_case_with_no_solver_running(tmp_path):
    from cfd_cases.solvers import save_case, save_cases

    case = write_case(StaticCase(Flow(alpha_deg=5.0), mesh="tiny", iterations=20), tmp_path / "c")
    with pytest.raises(ValueError, match=r"no OpenFOAM solver is running in it.*latest written"):
        save_case(case)
    # under a directory: nothing running there, nothing to save (and no other run touched)
    assert save_cases(tmp_path) == {"root": str(tmp_path), "saved": [], "not_saved": []}


def test_status_lists_the_running_cases_under_a_directory_and_a_stopped_one(
    tmp_path, monkeypatch, capsys
):
    """`status --under`: each running case's status line, and a solver stopped with SIGSTOP (a
    pause for a CI run, never continued) flagged with exit status 1. The processes are real
    (``sleep``, stopped and continued); which one counts as a case's solver is patched."""
    import subprocess

    from cfd_cases import solvers
    from cfd_cases.__main__ import main
    from cfd_cases.progress import STATUS_FILE

    inside, outside = tmp_path / "under" / "a" / "urans_a19", tmp_path / "elsewhere"
    for d in (inside, outside):
        d.mkdir(parents=True)
    (inside / STATUS_FILE).write_text("pimpleFoam t = 11.8 of 120 (10 %)\n")
    solver = subprocess.Popen(["sleep", "60"])
    other = subprocess.Popen(["sleep", "60"])
    monkeypatch.setattr(solvers, "_solvers", lambda: [(solver.pid, inside), (other.pid, outside)])
    try:
        assert main(["status", "--under", str(tmp_path / "under")]) == 0
        listed = json.loads(capsys.readouterr().out)["running"]
        assert listed == [
            {"case": str(inside), "pid": solver.pid, "stopped": False,
             "status": "pimpleFoam t = 11.8 of 120 (10 %)"}
        ]  # fmt: skip
        solver.send_signal(signal.SIGSTOP)
        for _ in range(100):  # the state changes when the kernel has stopped it
            if solvers.running_status(tmp_path / "under")["running"][0]["stopped"]:
                break
            time.sleep(0.05)
        assert main(["status", "--under", str(tmp_path / "under")]) == 1
        assert json.loads(capsys.readouterr().out)["running"][0]["stopped"] is True
        solver.send_signal(signal.SIGCONT)
        for _ in range(100):
            if not solvers.running_status(tmp_path / "under")["running"][0]["stopped"]:
                break
            time.sleep(0.05)
        assert main(["status", "--under", str(tmp_path / "under")]) == 0
        (inside / STATUS_FILE).unlink()  # before its first step: no line yet
        assert solvers.running_status(tmp_path / "under")["running"][0]["status"] is None
    finally:
        for p in (solver, other):
            p.kill()
            p.wait()


@needs_of
def test_a_broken_case_is_refused(tmp_path):
    case = write_case(StaticCase(Flow(alpha_deg=5.0), mesh="tiny", iterations=20), tmp_path / "c")
    u = case / "0" / "U"
    u.write_text(u.read_text().replace("internalField uniform", "internalField uniform nan"))
    with pytest.raises(CaseDiverged, match="stopped|diverged|not finite"):
        run_case(case)
    shutil.rmtree(case)


def test_solver_times_add_up_restarts(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "pimpleFoam.log").write_text(
        "\n# pimpleFoam\nExecutionTime = 1.5 s  ClockTime = 2 s\n"
        "ExecutionTime = 10.25 s  ClockTime = 11 s\n"
        "\n# pimpleFoam\nExecutionTime = 3 s  ClockTime = 4 s\n"
    )
    (logs / "simpleFoam.log").write_text("\n# simpleFoam\nExecutionTime = 7 s  ClockTime = 8 s\n")
    (logs / "checkMesh.log").write_text("ExecutionTime = 100 s  ClockTime = 100 s\n")
    assert solver_times(tmp_path) == (10.25 + 3 + 7, 11 + 4 + 8)
    # a parallel run reports one process's CPU time: both processes count
    (logs / "pimpleFoam.log").write_text(
        "\n# mpirun -np 2 pimpleFoam -parallel\nExecutionTime = 5 s  ClockTime = 6 s\n"
    )
    assert solver_times(tmp_path) == (2 * 5 + 7, 6 + 8)


def test_live_guards_catch_what_an_adaptive_step_hides():
    """A Courant-limited run keeps its Courant number in bounds while diverging: its step
    collapses and its coefficients run away instead; each trips a guard."""
    from cfd_cases.guards import Guards

    g = Guards(max_courant=200, min_delta_t=0.0146 / 100, max_coefficient=50)
    healthy = (
        "Courant Number mean: 0.07 max: 29.9\ndeltaT = 0.0146\nTime = 1\n        Cl       : 1.2\n"
    )
    assert g.check(healthy) is None
    assert "time step" in g.check(healthy + "Courant Number mean: 0.07 max: 30\ndeltaT = 3e-09\n")
    assert "force coefficient" in g.check(healthy + "        Cl       : -55.3\n")
    assert "Courant" in g.check("Courant Number mean: 0.07 max: 1e65\n")
    assert "Courant" in g.check("Courant Number mean: nan max: nan\n")


def test_a_diverged_steady_angle_starts_from_the_nearest_finished_urans(tmp_path):
    from cfd_cases.static import _nearest_urans

    def case(name, solved):
        c = tmp_path / name
        (c / "logs").mkdir(parents=True)
        (c / "logs" / "pimpleFoam.log").write_text("")
        (c / "0").mkdir()
        if solved:
            (c / "55.5").mkdir()
        return c

    case("urans_a25", solved=False)  # nearest, but never produced a solution
    near = case("urans_a23", solved=True)
    case("urans_euler_a20", solved=True)
    case("urans_a24", solved=True)  # the angle itself is no start
    assert _nearest_urans(tmp_path, 24.0) == near
    assert _nearest_urans(tmp_path, 21.0) == tmp_path / "urans_euler_a20"
    assert _nearest_urans(tmp_path / "urans_a25", 24.0) is None


def _aperiodic_history(rng, cycles, rho=0.3, spread=0.08, drift=0.0, samples=24):
    """A plunging C_L, C_D with no period: each cycle's mean is 1.2 (0.4) plus an AR(1)
    sequence (lag-1 correlation ``rho``, standard deviation ``spread``; C_D's a quarter of
    C_L's) plus a start-up decay and a ``drift`` per cycle, under the forcing's sine."""
    T = 2 * math.pi
    e = np.empty(cycles)
    e[0] = rng.normal(0, spread)
    for c in range(1, cycles):
        e[c] = rho * e[c - 1] + rng.normal(0, spread * math.sqrt(1 - rho**2))
    c = np.arange(1, cycles + 1)
    offset = e + 0.3 * 0.4**c + drift * c
    t = (np.arange(cycles * samples) + 1) * T / samples
    cycle = np.ceil(t / T - 1e-9).astype(int) - 1
    cl = 1.2 + offset[cycle] + 0.5 * np.sin(t)
    cd = 0.4 + offset[cycle] / 4 + 0.1 * np.cos(t) ** 2 - 0.05
    return pd.DataFrame({"Time": t, "Cl": cl, "Cd": cd}), T


def test_a_stationary_response_with_no_period_is_a_mean_with_its_standard_error():
    """Cycle means that scatter (an AR(1) sequence, ρ = 0.3, σ = 0.08) never repeat within the
    periodicity tolerance: refused by default, accepted as stationary when asked.

    Over 300 histories of 16 cycles (12 kept): the kept mean's z-score (mean − 1.2)/SE is
    within 2 in at least 85 % of them, since a t-statistic on 12 samples is within 2 with
    probability 0.93 and 300 draws put 3 binomial standard deviations (0.05) under it; and a
    stationary history is refused as drifting in at most 10 % (a 3σ trend test on 12 samples
    whose AR(1) correction is itself estimated: the conservative error, "run more cycles").
    A trend of 0.05 a cycle (0.55 over the kept cycles, ≈ 7 of its standard errors) is refused.
    """
    rng = np.random.default_rng(7)
    df, T = _aperiodic_history(rng, 16)
    with pytest.raises(NotPeriodic, match="still change"):
        plunge_summary(df, T)
    s = plunge_summary(df, T, stationary_tol=0.05)
    assert s.response == "stationary" and s.averaged_from_cycle == 5  # a quarter of 16 cut
    assert s.cycles_averaged == 12
    kept = s.cycle_means["CL"].to_numpy()[4:]
    assert s.CL_mean == pytest.approx(kept.mean(), abs=1e-12)  # cycles of equal length
    assert s.CL_mean_se <= 0.05 and s.CD_mean_se == pytest.approx(s.CL_mean_se / 4, rel=1e-9)
    z, refused, periodic = [], 0, 0
    for _ in range(300):
        df, T = _aperiodic_history(rng, 16)
        try:
            s = plunge_summary(df, T, stationary_tol=1.0)
        except NotPeriodic as why:
            assert "drifts by" in str(why)
            refused += 1
            continue
        if s.response == "periodic":  # three successive cycles agree within 5e-3 by chance
            periodic += 1
            continue
        z.append((s.CL_mean - 1.2) / s.CL_mean_se)
    assert np.mean(np.abs(z) <= 2) >= 0.85 and refused <= 30
    # two successive cycle means within 5e-3 happen with probability ≈ 0.04 (their difference
    # has σ ≈ 0.095), three in a row ≈ 0.002, for each of the periods 1, 2, 3 tried: ≈ 2 of 300
    # expected, and more than 6 has Poisson probability < 0.001 (with one repeat: ≈ 25 of 300)
    assert periodic <= 6
    # too few cycles, a standard error over the tolerance, and a drift are each refused
    with pytest.raises(NotPeriodic, match="needs 8 after the 2 start-up cycles"):
        plunge_summary(_aperiodic_history(rng, 9)[0], T, stationary_tol=0.05)
    with pytest.raises(NotPeriodic, match=r"standard error [\d.]+ \(> 0.001\)"):
        plunge_summary(_aperiodic_history(rng, 16)[0], T, stationary_tol=1e-3)
    with pytest.raises(NotPeriodic, match="drifts by"):
        plunge_summary(_aperiodic_history(rng, 16, drift=0.05)[0], T, stationary_tol=0.5)


def test_a_plunge_not_yet_periodic_runs_on_up_to_max_cycles(tmp_path, monkeypatch):
    """The run-on loop of ``run_plunge``, with the solver replaced by a force history whose
    cycle means converge geometrically: C_L mean of cycle c is 1 + 0.2·0.6^c, so successive
    cycles differ by 0.08·0.6^(c-1), below the 5e-3 tolerance from cycle 7 on."""
    from cfd_cases import plunge

    (tmp_path / "1").mkdir()  # tmp_path is the static case: it has a solved time

    def fake_run(case):
        end = float(
            re.search(
                r"endTime\s+([\d.eE+-]+);", (case / "system" / "controlDict").read_text()
            ).group(1)
        )
        ran.append(round(end / period))
        (case / "logs").mkdir(exist_ok=True)
        (case / "1").mkdir(exist_ok=True)  # a solution time: the case counts as started

    def fake_forces(case):
        n = ran[-1] * 40
        t = (np.arange(n) + 1) * period / 40
        c = np.ceil(t / period - 1e-9)
        cl = 1 + 0.2 * 0.6**c + 0.3 * np.sin(2 * np.pi * t / period)
        return pd.DataFrame({"Time": t, "Cl": cl, "Cd": 0.05 + 0 * t})

    _patch(monkeypatch, "run_case", fake_run)
    _patch(monkeypatch, "read_force_coefficients", fake_forces)
    _patch(monkeypatch, "start_from_solution", lambda case, source: 0.0)
    _patch(monkeypatch, "mesh_displacement", lambda case: 1.0)
    period = 2 * math.pi * 0.5 / 0.5
    kw = dict(level="tiny", steps_per_cycle=40, tol=5e-3)
    ran = []
    with pytest.raises(NotPeriodic):  # 4, then 6 cycles: still 6.2e-3 apart, and no more allowed
        plunge.run_plunge(12.0, tmp_path, tmp_path / "a", cycles=4, max_cycles=6, **kw)
    assert ran == [4, 6]
    ran = []
    out = plunge.run_plunge(12.0, tmp_path, tmp_path / "b", cycles=4, max_cycles=10, **kw)
    assert ran == [4, 6, 8] and out["cycles_run"] == 8  # periodic from cycle 7
    ran = []
    plunge.run_plunge(12.0, tmp_path, tmp_path / "b", cycles=4, max_cycles=10, **kw)
    assert ran == [8]  # resuming keeps the run-on length: a run never shrinks
    with pytest.raises(ValueError, match="max_cycles"):
        plunge.run_plunge(12.0, tmp_path, tmp_path / "c", cycles=8, max_cycles=4, **kw)


def test_a_stationary_plunge_is_run_on_until_its_mean_is_known_then_summarised(
    tmp_path, monkeypatch
):
    """``run_plunge`` with ``stationary_tol`` runs on (8, 12, 16 cycles) until the summary of
    the history so far accepts it: at 8 cycles too few remain after the start-up cut (6 of
    8), and it stops at the first length that ``plunge_summary`` takes as stationary; its
    summary says so, with the mean over the kept cycles and its standard errors."""
    from cfd_cases import plunge

    (tmp_path / "1").mkdir()
    rng = np.random.default_rng(3)
    history, period = _aperiodic_history(rng, 16)
    ran = []

    def fake_run(case):
        text = (case / "system" / "controlDict").read_text()
        end = float(re.search(r"endTime\s+([\d.eE+-]+);", text).group(1))
        ran.append(round(end / period))
        (case / "1").mkdir(exist_ok=True)

    _patch(monkeypatch, "run_case", fake_run)
    _patch(
        monkeypatch,
        "read_force_coefficients",
        lambda case: history[history["Time"] <= ran[-1] * period + 1e-9],
    )
    _patch(monkeypatch, "start_from_solution", lambda case, source: 0.0)
    _patch(monkeypatch, "mesh_displacement", lambda case: 1.0)
    _patch(monkeypatch, "plunge_amplitude", lambda k, a: 2.0 * math.tan(0.1))
    kw = dict(level="tiny", steps_per_cycle=24, tol=5e-3, k=0.5, a_eff_deg=5.0)
    with pytest.raises(NotPeriodic, match="still change"):
        plunge.run_plunge(12.0, tmp_path, tmp_path / "a", cycles=8, max_cycles=16, **kw)
    ran.clear()
    out = plunge.run_plunge(
        12.0, tmp_path, tmp_path / "b", cycles=8, max_cycles=16, stationary_tol=0.05, **kw
    )
    accepted = []
    for n in (8, 12, 16):
        try:
            plunge_summary(
                history[history["Time"] <= n * period + 1e-9], period, tol=5e-3, stationary_tol=0.05
            )
            accepted.append(n)
        except NotPeriodic as why:
            assert n > 8 or "needs 8 after the 2 start-up cycles" in str(why)
    n = accepted[0]
    assert ran == [c for c in (8, 12, 16) if c <= n] and out["cycles_run"] == n
    first = n // 4 + 1  # the first quarter cut
    assert (out["response"], out["averaged_from_cycle"], out["cycles_averaged"]) == (
        "stationary",
        first,
        n - first + 1,
    )
    means = history.groupby(np.ceil(history["Time"] / period - 1e-9))["Cl"].mean()
    assert out["CL_mean"] == pytest.approx(means.loc[first:n].mean(), abs=1e-12)
    assert 0 < out["CL_mean_se"] <= 0.05 and out["stationary_tolerance"] == 0.05


def test_the_command_line_passes_every_option_on(monkeypatch, tmp_path):
    """`--urans-time`, `--urans-dt` were once parsed and dropped: each option must reach the run."""
    from cfd_cases import __main__ as cli

    seen = {}
    monkeypatch.setattr(cli, "run_static", lambda *a, **kw: seen.update(a=a, kw=kw) or {})
    monkeypatch.setattr(cli, "run_plunge", lambda *a, **kw: seen.update(a=a, kw=kw) or {})
    argv = ["static", "--alpha-deg", "17", "--root", str(tmp_path), "--urans-time", "60"]
    assert cli.main([*argv, "--urans-dt", "0.02", "--urans"]) == 0
    assert seen["a"][6:8] == (60.0, 0.02) and seen["kw"]["urans"] is True
    assert seen["kw"]["outer_correctors"] == 2  # the static default
    assert cli.main([*argv, "--outer-correctors", "10"]) == 0
    assert seen["kw"]["outer_correctors"] == 10
    argv = ["plunge", "--alpha-deg", "16", "--static-case", str(tmp_path), "--root", str(tmp_path)]
    assert cli.main([*argv, "--cycles", "8", "--max-cycles", "12", "--outer-correctors", "6"]) == 0
    assert (seen["kw"]["cycles"], seen["kw"]["max_cycles"]) == (8, 12)
    assert seen["kw"]["outer_correctors"] == 6
    assert cli.main([*argv, "--time-scheme", "CrankNicolson 0.9"]) == 0
    assert seen["kw"]["time_scheme"] == "CrankNicolson 0.9"
    assert seen["kw"]["stationary_tol"] is None  # by default a response with no period is refused
    assert cli.main([*argv, "--stationary-tolerance", "0.02"]) == 0
    assert seen["kw"]["stationary_tol"] == 0.02
    monkeypatch.setattr(cli, "run_sweep", lambda *a, **kw: seen.update(a=a, kw=kw) or [])
    argv = ["sweep", "--alphas-deg", "25", "24", "--start", str(tmp_path), "--root", str(tmp_path)]
    assert cli.main([*argv, "--urans-time", "80", "--summaries", str(tmp_path / "s")]) == 0
    assert seen["a"][0] == [25.0, 24.0] and seen["kw"]["urans_time"] == 80.0
    assert seen["kw"]["summaries"] == tmp_path / "s"
    monkeypatch.setattr(
        cli, "wall_y_plus", lambda *a: seen.update(a=a) or WallResolution(*a, 1, 2, 3)
    )
    argv = ["y-plus", "--case", str(tmp_path), "--time", "60", "--patch", "wing"]
    assert cli.main(argv) == 0 and seen["a"] == (tmp_path, 60.0, "wing")


def _shedding_record(t, level, rng, segment=5.0, spread=0.01):
    """A post-stall URANS-like C_L: shedding at 0.5 c/U⁻¹ on a mean that wanders randomly from
    one ``segment`` (c/U) to the next with standard deviation ``spread``."""
    wander = rng.normal(0.0, spread, int(t[-1] / segment) + 1)[(t // segment).astype(int)]
    return level + wander + 0.06 * np.sin(2 * np.pi * 0.5 * t)


def _change(t, end, size=0.26, length=10.0):
    """A change of state by ``size`` over ``length`` c/U ending at ``end``, as a flow changes
    (18° took ≈ 40 c/U); one made within a solver step is a burst, refused on its own."""
    return size * np.clip((end - t) / length, 0.0, 1.0)


@pytest.mark.parametrize("seed", range(5))
def test_a_fluctuating_post_stall_mean_is_judged_against_its_own_noise(seed):
    """Halves of 60 c/U hold 12 independent segments each, so their means differ with standard
    error 0.01·√(2/12) ≈ 4e-3, twice the fixed 2e-3. The noise allowance (three standard errors
    from the block means) accepts such records with their mean; a drift of 0.25 over the window
    and a jump between states inside every trailing window are refused, and a jump early
    enough is cut off by a shorter window. (A drift is a statistical call: over the shortest
    window, 48 c/U, a drift of 0.25 per 120 c/U moves the half means by 0.05, about 7 standard
    errors; none of 100 such records passed. At 0.15 per 120 c/U, 8 in 100 did.)"""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 240.0, 0.01) + 0.01
    frame = lambda cl: pd.DataFrame({"Time": t, "Cl": cl, "Cd": 0.4 + 0 * t})  # noqa: E731
    s = static_summary(frame(_shedding_record(t, 0.89, rng)), 0.5, oscillating=True)
    se = 0.01 / np.sqrt((s.window[1] - s.window[0]) / 5)  # of a mean over the window's segments
    assert s.CL == pytest.approx(0.89, abs=4 * se) and s.settling_tolerance > 2e-3
    drift = frame(_shedding_record(t, 0.89, rng) + 0.25 * (t - 120) / 120)
    with pytest.raises(NotSettled):
        static_summary(drift, 0.5, oscillating=True)
    jump = frame(_shedding_record(t, 0.89, rng) - _change(t, 160))  # 0.63 -> 0.89 by 160 c/U
    s = static_summary(jump, 0.5, oscillating=True)
    se = 0.01 / np.sqrt((s.window[1] - s.window[0]) / 5)
    assert s.window[0] >= 160 and s.CL == pytest.approx(0.89, abs=4 * se)
    late = frame(_shedding_record(t, 0.89, rng) - _change(t, 200))  # too late to cut off
    with pytest.raises(NotSettled):
        static_summary(late, 0.5, oscillating=True)


def test_a_static_urans_run_longer_by_hand_keeps_its_length(tmp_path, monkeypatch):
    """`python -m cfd_cases static --urans-time 240` on a case the workflow runs for 120 c/U:
    the workflow must resume it at 240, not cut its end time back (runs grow, never shrink)."""
    from cfd_cases import static

    ends = []

    def fake_run(case):
        text = (case / "system" / "controlDict").read_text()
        ends.append(float(re.search(r"endTime\s+([\d.eE+-]+);", text).group(1)))
        (case / "1").mkdir(exist_ok=True)

    t = np.arange(0.0, 240.0, 0.01) + 0.01
    steady = pd.DataFrame({"Time": t, "Cl": 0.9 + 0.05 * np.sin(t), "Cd": 0.4 + 0 * t})
    _patch(monkeypatch, "run_case", fake_run)
    _patch(monkeypatch, "read_force_coefficients", lambda case: steady)
    args = (Flow(alpha_deg=20.0), "tiny", tmp_path)
    static._static_urans(
        *args, static.UransWindow(240.0, 480.0), 0.02, 1, 2e-3, "backward", 2, None
    )
    static._static_urans(
        *args, static.UransWindow(120.0, 240.0), 0.02, 1, 2e-3, "backward", 2, None
    )
    assert ends == [240.0, 240.0]


def test_a_static_urans_window_ends_by_the_mean_s_own_standard_error(tmp_path, monkeypatch):
    """With ``mean_uncertainty`` a static URANS runs its shortest length, then on by half its length
    at a time (ending on the write schedule) while its mean's standard error is above the target or
    its window spans too few correlation times for that error to be trusted, and stops at the first
    length where neither holds; one that cannot get there by the longest is refused, naming the
    case, the value and the fix. Without a target: the shortest length, settled. The lift is
    shedding plus red noise of correlation time τ = 2 c/U and standard deviation 0.03, whose mean
    over a window W has the standard error 0.03 √(2τ/W): 0.005 needs W ≥ 144 c/U."""
    from cfd_cases import static

    t = np.arange(1, 96001) * 0.01
    rng = np.random.default_rng(7)
    red, e = np.zeros(len(t)), rng.standard_normal(len(t))
    for i in range(1, len(t)):  # AR(1): e^(-dt/τ) with τ = 2 c/U
        red[i] = 0.995 * red[i - 1] + np.sqrt(1 - 0.995**2) * e[i]
    cl = 0.9 + 0.05 * np.sin(3.3 * t) + 0.03 * red
    history = pd.DataFrame({"Time": t, "Cl": cl, "Cd": 0.4 + 0 * t})
    ends = []

    def fake_run(case):
        text = (case / "system" / "controlDict").read_text()
        ends.append(float(re.search(r"endTime\s+([\d.eE+-]+);", text).group(1)))
        (case / "1").mkdir(exist_ok=True)

    _patch(monkeypatch, "run_case", fake_run)
    _patch(monkeypatch, "read_force_coefficients", lambda case: history[history.Time <= ends[-1]])

    def run(root, window):
        case, df, summary = static._static_urans(
            Flow(alpha_deg=20.0), "tiny", root, window, 0.01, 1, 2e-3, "backward", 2, None
        )
        return df, summary

    window = static.UransWindow(40.0, 960.0, 0.005)
    df, summary = run(tmp_path / "a", window)
    # on by half, each end rounded up to the 5 c/U write interval (a written time to start from)
    assert ends[0] == 40.0 and len(ends) > 4  # past 135, where half again is off the schedule
    assert all(end % 5.0 == 0.0 for end in ends)
    assert all(1.5 * a <= b < 1.5 * a + 5.0 for a, b in zip(ends[:-1], ends[1:], strict=True))
    assert window.open(df, summary) is None  # reached
    # the window it stopped at holds the 144 c/U the error needs, to the scatter of an error
    # estimated from one record (± 40 %: a factor 2 in W) and the run-on's step of 1.5
    assert 144 / 2 <= summary.window[1] - summary.window[0] <= 144 * 2 * 1.5
    shorter = history[history.Time <= ends[-2]]
    assert window.open(shorter, static.urans_static_summary(shorter, 2e-3)) is not None
    record = window.recorded({"CL": summary.CL})
    assert record == {"CL": summary.CL, "mean_uncertainty_target": 0.005}
    ends.clear()
    with pytest.raises(
        NotSettled,
        match=r"urans_a20: after 90 c/U the .* asked for "
        r"\(--mean-uncertainty\); fix: a longer --urans-max-time",
    ):
        run(tmp_path / "b", static.UransWindow(40.0, 90.0, 1e-3))  # fmt: skip
    assert ends == [40.0, 60.0, 90.0]
    ends.clear()
    run(tmp_path / "c", static.UransWindow(40.0, 80.0))  # no target: settled is enough
    assert ends == [40.0]
    # a nearly steady lift (spread 1e-3, correlated over 2 c/U as above): a window too short
    # for its error estimate is taken at once, its spread bounding its mean's error
    ends.clear()
    history["Cl"] = 0.9 + 1e-3 * red
    run(tmp_path / "e", static.UransWindow(40.0, 960.0, 0.005))
    assert ends == [40.0]
    assert static.UransWindow(40.0, 80.0).recorded({"CL": 1.0}) == {"CL": 1.0}
    with pytest.raises(ValueError, match=r"--urans-max-time 30 is below --urans-time 40"):
        static.run_static(20.0, tmp_path / "d", "tiny", urans_time=40.0, urans_max_time=30.0)
    # inputs no run could satisfy (or the solver would crash on) are refused before one starts
    for given, needle in [
        ({"urans_time": -5.0}, r"--urans-time -5 \(cfd.urans_time\).*positive"),
        ({"mean_uncertainty": 0.0}, r"--mean-uncertainty 0 .*--urans-max-time .*fix: a positive"),
        ({"mean_uncertainty": -1.0}, r"--mean-uncertainty -1 "),
        ({"urans_dt": 0.0}, r"delta_t = 0.0 \(c/U\) must be a positive number"),
        ({"processes": 0}, r"processes = 0"),
        ({"iterations": -3}, r"iterations = -3"),
    ]:
        with pytest.raises((ValueError, CaseError), match=needle):
            static.run_static(20.0, tmp_path / "f", "tiny", **given)
    assert not (tmp_path / "f").exists()


def _frame(t, cl):
    return pd.DataFrame({"Time": t, "Cl": cl, "Cd": 0.3 + 0 * t})


def test_a_lift_that_jumps_at_the_solver_step_scale_is_refused():
    """A sinusoid of N steps per period moves by at most 2√2·sin(π/N) standard deviations in a
    step: 1.41 at N = 6, within the limit of 2, however coarse. A burst of unconverged PIMPLE
    iterations (C_L −8 for 0.05 c/U, as at 15° with 4 iterations) and noise at the step scale
    (|ΔC_L| up to ≈ 2√(2 ln n) ≈ 6 standard deviations) are refused, unless the fluctuation is
    below the settling tolerance and cannot move the mean."""
    n = np.arange(6000)
    coarse = np.sin(2 * np.pi * n / 6 + 0.3)
    check_step_resolution(_frame(0.01 * n, 1 + 0.3 * coarse), 2e-3)
    t = 0.01 * (n + 1)
    cl = 0.9 + 0.06 * np.sin(2 * np.pi * 0.5 * t)
    burst = cl.copy()
    burst[4999:5004] = -8.0  # t = 50.00 .. 50.04
    with pytest.raises(UnresolvedLift, match=r"first at t = 50 c/U.*outer correctors"):
        check_step_resolution(_frame(t, burst), 2e-3, case="urans_a18")
    noise = np.random.default_rng(1).normal(0.9, 0.01, len(t))
    with pytest.raises(UnresolvedLift):
        check_step_resolution(_frame(t, noise), 2e-3)
    check_step_resolution(_frame(t, 0.9 + 1e-3 * (noise - 0.9) / 0.01), 2e-3)  # std 1e-3 < tol
    # both summaries apply it: a static URANS mean and a plunging cycle mean with a burst
    with pytest.raises(UnresolvedLift):
        static_summary(_frame(t, burst), 0.5, oscillating=True)
    T = 2 * math.pi
    tp = np.linspace(0, 6 * T, 6 * 400 + 1)[1:]
    clp = 0.5 + 0.3 * np.sin(tp)
    clp[(tp > 5.5 * T) & (tp < 5.5 * T + 0.05)] = -8.0
    with pytest.raises(UnresolvedLift):
        plunge_summary(_frame(tp, clp), T)


def test_an_unresolved_static_urans_is_rerun_with_more_pimple_iterations(
    tmp_path, monkeypatch, capsys
):
    """The solver replaced by records that depend on the iterations the case was written with:
    bursts with 2 PIMPLE iterations, a resolved shedding with 10. The angle is rerun in a case of
    its own, the method says why, and both attempts count in the CPU time."""
    from cfd_cases import static

    def outer(case):
        text = (case / "system" / "fvSolution").read_text()
        m = re.search(r"nOuterCorrectors\s+(\d+);", text)
        return int(m.group(1)) if m else 1

    t = np.arange(0.0, 120.0, 0.01) + 0.01
    shedding = 0.9 + 0.06 * np.sin(2 * np.pi * 0.5 * t)
    bursts = np.where(np.sin(2 * np.pi * 0.5 * t) > 0.9995, -8.0, shedding)

    def fake_run(case):
        (case / "1").mkdir(exist_ok=True)

    def fake_forces(case):
        return _frame(t, bursts if outer(case) == 2 else shedding)

    _patch(monkeypatch, "run_case", fake_run)
    _patch(monkeypatch, "read_force_coefficients", fake_forces)
    _patch(monkeypatch, "start_from_solution", lambda case, source: 0.0)
    _patch(monkeypatch, "solver_times", lambda case: (1.0, 1.0))
    out = static.run_static(18.0, tmp_path, "tiny", urans=True, urans_time=120.0, urans_dt=0.01)
    assert out["CL"] == pytest.approx(0.9, abs=1e-3)
    assert "10 PIMPLE iterations (2 PIMPLE iterations: lift not resolved)" in out["method"]
    log = capsys.readouterr().err  # the log says why the angle ran again, and how
    assert "urans_a18: the lift jumps" in log
    assert "retrying with backward, 10 PIMPLE iterations" in log
    assert outer(tmp_path / "urans_a18") == 2 and outer(tmp_path / "urans_it10_a18") == 10
    assert out["provenance"]["cpu_time_s"] == 3.0  # steady + both URANS attempts
    # a plunge at 18° starts from the case the mean came from; older summaries name none
    assert static.static_solution(tmp_path, out) == tmp_path / "urans_it10_a18"
    legacy = {k: v for k, v in out.items() if k != "case"}
    assert static.static_solution(tmp_path, legacy) == tmp_path / "urans_a18"
    assert static.static_solution(tmp_path, {"alpha_deg": 3.0}) == tmp_path / "steady_a3"
    # asked for 10 at once: the same 10-iteration case, without the 2-iteration attempt
    fresh = tmp_path / "fresh"
    out = static.run_static(
        18.0, fresh, "tiny", urans=True, urans_time=120.0, urans_dt=0.01, outer_correctors=10
    )
    assert out["CL"] == pytest.approx(0.9, abs=1e-3) and out["case"] == "urans_it10_a18"
    assert "10 PIMPLE iterations (asked for)" in out["method"]
    assert not (fresh / "urans_a18").exists() and out["provenance"]["cpu_time_s"] == 2.0


def test_a_static_urans_that_diverges_in_both_schemes_is_rerun_with_more_iterations(
    tmp_path, monkeypatch
):
    """The solver replaced by one that diverges with 2 PIMPLE iterations whatever the scheme
    (the up branch's 16° from the attached 15° state) and sheds with 10: backward, then Euler,
    then backward at 10 iterations, each a case of its own; the method says why. Diverging at
    10 iterations too, the angle is refused with the solver's reason."""
    from cfd_cases import static

    def outer(case):
        m = re.search(r"nOuterCorrectors\s+(\d+);", (case / "system" / "fvSolution").read_text())
        return int(m.group(1)) if m else 1

    t = np.arange(0.0, 120.0, 0.01) + 0.01
    shedding = 0.9 + 0.06 * np.sin(2 * np.pi * 0.5 * t)
    limit = {"outer": 2}

    def fake_run(case):
        (case / "1").mkdir(exist_ok=True)
        if outer(case) <= limit["outer"]:
            raise CaseDiverged(f"{case}: force coefficient 53.5 beyond ±50 near t = 22.2")

    _patch(monkeypatch, "run_case", fake_run)
    _patch(monkeypatch, "read_force_coefficients", lambda case: _frame(t, shedding))
    _patch(monkeypatch, "start_from_solution", lambda case, source: 0.0)
    _patch(monkeypatch, "solver_times", lambda case: (1.0, 1.0))
    out = static.run_static(16.0, tmp_path, "tiny", urans=True, urans_time=120.0, urans_dt=0.01)
    assert out["CL"] == pytest.approx(0.9, abs=1e-3) and out["case"] == "urans_it10_a16"
    assert (
        "10 PIMPLE iterations (2 PIMPLE iterations: backward and Euler diverged)" in out["method"]
    )
    # what stopped each failed attempt is kept in the summary, not only in the lost stderr
    for scheme in ("backward", "Euler"):
        assert (
            f"{scheme}, 2 PIMPLE iterations, diverged: force coefficient 53.5 beyond ±50 "
            "near t = 22.2" in out["method"]
        )
    assert {p.name for p in tmp_path.iterdir() if p.name.startswith("urans")} == {
        "urans_a16",
        "urans_euler_a16",
        "urans_it10_a16",
    }
    assert out["provenance"]["cpu_time_s"] == 4.0  # steady + the three URANS attempts
    limit["outer"] = 10
    with pytest.raises(CaseDiverged, match="beyond ±50"):
        static.run_static(16.0, tmp_path / "b", "tiny", urans=True, urans_time=120.0)


def test_a_plunge_without_its_static_solution_is_refused_before_anything_is_written(tmp_path):
    """A static summary can outlive its case directory (copied reference data): the plunge must
    say which static case is missing and how to get it, not fail inside a file copy."""
    from cfd_cases import plunge

    missing = tmp_path / "steady_a12"
    with pytest.raises(ValueError, match=r"steady_a12: no static solution .* fix: run that static"):
        plunge.run_plunge(12.0, missing, tmp_path, "tiny")
    missing.mkdir()  # a directory with no solved time is no better
    with pytest.raises(ValueError, match="no static solution"):
        plunge.run_plunge(12.0, missing, tmp_path, "tiny")
    assert not plunge.plunge_case_dir(tmp_path, 12.0, 0.5, 5.0).exists()


def test_a_urans_start_without_a_solution_is_refused_before_anything_is_written(tmp_path):
    """--start-from names the case a diverging steady angle's URANS starts from: one without a
    solved time is refused up front, naming it and the fix, and no case is written."""
    from cfd_cases import static

    missing = tmp_path / "steady_a10"
    with pytest.raises(ValueError, match=r"steady_a10: no solution to start the URANS .* fix"):
        static.run_static(20.0, tmp_path, "tiny", start_from=missing)
    missing.mkdir()
    with pytest.raises(ValueError, match="no solution to start the URANS"):
        static.run_static(20.0, tmp_path, "tiny", start_from=missing)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["steady_a10"]


def test_a_sweep_starts_each_angle_from_the_one_before_and_resumes(tmp_path, monkeypatch):
    """A branch of the static polar: no steady iterations, each angle's URANS from the
    previous angle's final state (the first from the given case), summaries written as angles
    finish, and a rerun skipping them."""
    from cfd_cases import branch, static

    ran, started = [], []

    def fake_run(case):
        ran.append(case.name)
        (case / "1").mkdir(exist_ok=True)

    t = np.arange(0.0, 120.0, 0.01) + 0.01
    settled = pd.DataFrame({"Time": t, "Cl": 0.9 + 0.05 * np.sin(t), "Cd": 0.4 + 0 * t})
    _patch(monkeypatch, "run_case", fake_run)
    _patch(monkeypatch, "read_force_coefficients", lambda case: settled)
    _patch(monkeypatch, "start_from_solution", lambda case, src: started.append(src.name))
    _patch(monkeypatch, "solver_times", lambda case: (1.0, 1.0))
    first = write_case(StaticCase(Flow(alpha_deg=13.0), "tiny", False), tmp_path / "start")
    (first / "5").mkdir(parents=True)
    root, out = tmp_path / "up", tmp_path / "summaries"
    summaries = branch.run_sweep([14.0, 15.0, 16.0], root, first, "tiny", summaries=out)
    assert ran == ["urans_a14", "urans_a15", "urans_a16"]  # no steady_a* case
    assert started == ["start", "urans_a14", "urans_a15"]
    assert [s["alpha_deg"] for s in summaries] == [14.0, 15.0, 16.0]
    assert "branch from up/urans_a15" in summaries[2]["method"]
    assert sorted(p.name for p in out.iterdir()) == ["a14.json", "a15.json", "a16.json"]
    (out / "a16.json").unlink()  # stopped before the last angle finished
    ran.clear()
    again = branch.run_sweep([14.0, 15.0, 16.0], root, first, "tiny", summaries=out)
    assert ran == ["urans_a16"] and again[2]["alpha_deg"] == 16.0
    # a kept summary from other settings is stale: refused with the fix, never reused
    with pytest.raises(ValueError, match=r"a14.json: .*'urans_time': 60.0.*fix: delete"):
        branch.run_sweep([14.0, 15.0, 16.0], root, first, "tiny", summaries=out, urans_time=60.0)
    assert sorted(p.name for p in out.iterdir()) == ["a14.json", "a15.json", "a16.json"]
    with pytest.raises(ValueError, match="--branch-from"):
        static.run_static(17.0, root, "tiny", branch_from=tmp_path / "missing")


def test_the_campaign_config_and_command_line_share_one_set_of_defaults(monkeypatch):
    """The CFD settings had three disagreeing copies (config 2500/120/0.01, run_static
    1500/40/0.005, the command line); the shipped config, the functions and the command line
    now take theirs from the campaign and the case specs."""
    import inspect

    import yaml

    from cfd_cases import __main__ as cli
    from cfd_cases import plunge, static

    cfd = yaml.safe_load((Path(__file__).parents[1] / "config/config.yaml").read_text())["cfd"]
    static = inspect.signature(static.run_static).parameters
    plunge = inspect.signature(plunge.run_plunge).parameters
    assert (cfd["iterations"], cfd["urans_time"], cfd["urans_dt"]) == tuple(
        static[k].default for k in ("iterations", "urans_time", "urans_dt")
    )
    assert (cfd["steps_per_cycle"], cfd["cycles"], cfd["plunge_outer_correctors"]) == (
        plunge["steps_per_cycle"].default,
        plunge["cycles"].default,
        PlungeCase.outer_correctors,
    )
    seen = {}
    for name in ("run_static", "run_plunge"):
        monkeypatch.setattr(cli, name, lambda *a, **kw: seen.update(a=a, kw=kw) or {})
    cli.main(["static", "--alpha-deg", "5", "--root", "x"])
    assert seen["a"][5:8] == (cfd["iterations"], cfd["urans_time"], cfd["urans_dt"])
    cli.main(["plunge", "--alpha-deg", "5", "--static-case", "x", "--root", "x"])
    assert seen["kw"]["steps_per_cycle"] == cfd["steps_per_cycle"]
    assert seen["kw"]["cycles"] == cfd["cycles"]
    assert seen["kw"]["outer_correctors"] == cfd["plunge_outer_correctors"]


def test_a_running_case_reports_time_cycle_courant_and_an_eta(tmp_path, capsys):
    """The status line of a plunging case half-way through its run: what the log says."""
    from cfd_cases.progress import STATUS_FILE, Progress, end_time

    (tmp_path / "system").mkdir()
    (tmp_path / "system/controlDict").write_text("startTime 0;\nendTime   12.566;\n")
    assert end_time(tmp_path) == 12.566
    progress = Progress(tmp_path, "pimpleFoam", 0.0, end_time(tmp_path), period=6.283, every=0)
    progress._wall0 -= 100.0  # 100 s of wall time so far
    log = "".join(
        f"Courant Number mean: 0.01 max: {co}\ndeltaT = 0.0146\nTime = {t}\n"
        for t, co in ((6.268, 27.5), (6.283, 29.8))
    )
    line = progress.update(log)
    assert line == (tmp_path / STATUS_FILE).read_text().strip()
    assert line.startswith("pimpleFoam t = 6.283 of 12.57 (50 %), cycle 1.00 of 2")
    assert "Courant max 29.8, Δt 0.0146, 50.00 s/step, ETA 2m (" in line  # as long again
    assert line in capsys.readouterr().err
    assert progress.update("no step in this piece\n") is None
    # a run resumed at 6 c/U: the share of the whole run, not of what is left
    resumed = Progress(tmp_path, "pimpleFoam", 6.0, end_time(tmp_path), period=6.283, every=0)
    assert "t = 6.283 of 12.57 (50 %)" in resumed.update(log)


def test_the_eta_follows_the_last_ten_minutes_not_a_pause(tmp_path, monkeypatch):
    """A job paused for 1000 s (SIGSTOP, a shared machine) and resumed at its old speed: from
    its second step after the pause its speed and ETA are those of the run again, not of an
    average that carries the pause (which once gave an ETA of 10084 h for ten minutes)."""
    from cfd_cases import progress as mod

    clock = [0.0]
    monkeypatch.setattr(mod.time, "monotonic", lambda: clock[0])
    run = mod.Progress(tmp_path, "pimpleFoam", 0.0, 100.0, every=1e9)
    run._wall0 = 0.0  # started at the fake clock's 0

    def steps(t0, t1):  # one c/U a step, 10 s a step: 0.1 c/U a second
        for t in range(t0, t1):
            clock[0] += 10.0
            line = run.update(f"deltaT = 1\nTime = {t + 1}\n")
        return line

    assert "10.00 s/step, ETA 15m" in steps(0, 10)  # 90 c/U left at 0.1 c/U a second
    clock[0] += 1000.0  # paused
    line = steps(10, 11)
    assert "t = 11 of 100" in line and "s/step" not in line and "ETA" not in line  # not known
    assert "10.00 s/step, ETA 15m" in steps(11, 12)  # 88 c/U left at 0.1 c/U a second
    line = steps(12, 80)  # 680 s later
    assert "10.00 s/step, ETA 3m" in line  # 20 c/U left at 0.1 c/U a second: 200 s


def test_a_slow_run_is_not_taken_for_a_paused_one(tmp_path, monkeypatch):
    """Steps longer than the window (a big case on one core) are the run's speed, not pauses."""
    from cfd_cases import progress as mod

    clock = [0.0]
    monkeypatch.setattr(mod.time, "monotonic", lambda: clock[0])
    run = mod.Progress(tmp_path, "pimpleFoam", 0.0, 10.0, every=1e9)
    run._wall0 = 0.0
    for t in range(1, 4):  # 700 s a step, one c/U each
        clock[0] += 700.0
        line = run.update(f"Time = {t}\n")
    assert "700.00 s/step, ETA 1h22m" in line  # 7 c/U left at 700 s each: 4900 s


def test_a_stopped_steady_run_is_not_taken_for_a_diverged_one(tmp_path, monkeypatch):
    """A steady solver killed from outside (a scheduler, a shut-down machine) once fell back to a
    transient URANS from uniform flow, as a diverged steady run does: the kill must stop the
    angle instead, so that a rerun resumes the steady iterations."""
    from cfd_cases import static

    ran = []

    def killed(case):
        ran.append(case.name)
        raise CaseInterrupted(f"{case}: simpleFoam was stopped by signal 15")

    _patch(monkeypatch, "run_case", killed)
    with pytest.raises(CaseInterrupted, match="signal 15"):
        static.run_static(3.0, tmp_path, "tiny")
    assert ran == ["steady_a3"]  # no URANS attempted
    assert not (tmp_path / "urans_a3").exists()


def test_mpirun_inside_a_slurm_job_may_use_the_cpus_of_its_one_task(monkeypatch):
    """Snakemake submits a job of N threads as one Slurm task of N CPUs; Open MPI counts that
    allocation as one slot and refuses ``mpirun -np N``.  Inside such a job (and only where the
    task holds N CPUs) the ranks are let share them; outside Slurm nothing changes."""
    from cfd_cases.run import _slurm_slots

    for name in ("SLURM_JOB_ID", "SLURM_CPUS_PER_TASK"):
        monkeypatch.delenv(name, raising=False)
    assert _slurm_slots(2) == []
    monkeypatch.setenv("SLURM_JOB_ID", "7")
    monkeypatch.setenv("SLURM_CPUS_PER_TASK", "2")
    assert _slurm_slots(2) == ["--oversubscribe"]
    assert _slurm_slots(4) == []  # fewer CPUs than ranks: Open MPI's refusal stands


@needs_of
def test_a_case_starts_from_a_solution_on_another_level_of_its_domain_mapped(tmp_path):
    """Mesh sequencing: a tiny-level solution mapped by mapFields onto a level of the same
    domain with 1.5× its cells each way. The mapped fields cover the new mesh, within the
    source's range (an interpolation makes no new extremes), the case keeps its own boundary
    conditions and fields, and its first step's lift is the source's state, not a start's: much
    closer to the source's converged lift than the same case's first step from uniform flow.
    A level of another domain is refused before anything runs."""
    from dataclasses import replace

    from foamlib import FoamFieldFile

    from cfd_cases.mapping import start_from_solution
    from cfd_cases.static import run_static

    flow = Flow(alpha_deg=5.0)
    source = write_case(StaticCase(flow, mesh="tiny", iterations=60), tmp_path / "tiny")
    run_case(source)
    cl_source = read_force_coefficients(source)["Cl"].iloc[-1]
    t = LEVELS["tiny"]
    refined = replace(t, name="tiny_x1.5", n_front=18, n_aft=24, n_wake=21, n_radial=30)
    spec = StaticCase(flow, mesh=refined, iterations=1)
    fresh = write_case(spec, tmp_path / "uniform")
    mapped = write_case(spec, tmp_path / "mapped")
    own = {f.name: (mapped / "0" / f.name).read_text() for f in (mapped / "0").iterdir()}
    assert start_from_solution(mapped, source) == 60
    assert sorted(f.name for f in (mapped / "0").iterdir()) == sorted(own)
    u_src = np.asarray(FoamFieldFile(source / "60" / "U").internal_field)
    u_map = np.asarray(FoamFieldFile(mapped / "0" / "U").internal_field)
    assert u_map.shape == (cell_count(refined), 3)
    lo, hi = u_src[:, 0].min() - 1e-9, u_src[:, 0].max() + 1e-9
    assert lo <= u_map[:, 0].min() <= u_map[:, 0].max() <= hi
    far = FoamFieldFile(mapped / "0" / "U")["boundaryField"]["farfield"]
    written = FoamFieldFile(fresh / "0" / "U")["boundaryField"]["farfield"]
    assert far["type"] == written["type"]
    assert np.allclose(far["freestreamValue"], written["freestreamValue"])
    run_case(fresh)
    run_case(mapped)
    cl_fresh, cl_mapped = (read_force_coefficients(c)["Cl"].iloc[0] for c in (fresh, mapped))
    assert abs(cl_mapped - cl_source) < abs(cl_fresh - cl_source) / 5
    # another domain: the coarse level's far field is at 16 chords, the tiny one's at 8
    with pytest.raises(CaseError, match=r"another domain \(radius 8.0 against 16.0"):
        start_from_solution(write_case(StaticCase(flow, mesh="coarse"), tmp_path / "c"), source)
    with pytest.raises(CaseError, match="another domain"):
        run_static(20.0, tmp_path / "runs", "coarse", branch_from=source)
    assert not (tmp_path / "runs").exists()  # refused before anything was written


@pytest.mark.parametrize(
    "given,needle",
    [
        ({"max_cycles": 3}, r"max_cycles = 3 is below cycles = 8; fix: --max-cycles"),
        ({"stationary_tol": 0.0}, r"--stationary-tolerance 0 .*run on to --max-cycles .*fix"),
        ({"stationary_tol": -1.0}, r"--stationary-tolerance -1 "),
    ],
)
def test_a_plunge_no_run_could_finish_is_refused_before_it_starts(tmp_path, given, needle):
    """A plunge whose run-on limit is below its first run, or whose stationary tolerance no
    standard error can meet (it would run its hours to --max-cycles and then be refused), is
    refused naming the flag, the config key and the fix, before a case is written."""
    from cfd_cases.plunge import run_plunge

    with pytest.raises((ValueError, CaseError), match=needle):
        run_plunge(12.0, tmp_path / "static", tmp_path / "runs", "tiny", **given)
    assert not (tmp_path / "runs").exists()


@needs_of
def test_a_case_that_cannot_be_meshed_or_decomposed_is_a_setup_fault_not_a_divergence(tmp_path):
    """A mesh blockMesh cannot make, or a decomposition decomposePar cannot do, is the case's
    setup: refused (:class:`CaseError`, naming the case, the log and the fix), not a
    :class:`CaseDiverged` that the static URANS would answer by retrying another time scheme
    and more PIMPLE iterations on the same setup."""
    flow = Flow(alpha_deg=4.0)
    meshless = write_case(StaticCase(flow, mesh="tiny", iterations=5), tmp_path / "m")
    (meshless / "system" / "blockMeshDict").write_text("FoamFile {}\n")
    with pytest.raises(CaseError, match=rf"{meshless}: blockMesh failed .*; fix: "):
        run_case(meshless)
    split = write_case(StaticCase(flow, mesh="tiny", iterations=5, processes=2), tmp_path / "d")
    (split / "system" / "decomposeParDict").write_text("FoamFile {}\n")
    with pytest.raises(CaseError, match=rf"{split}: decomposePar failed; .*fix: a --processes"):
        run_case(split)


@needs_of
def test_a_solver_that_crashes_is_a_divergence_not_a_stop(tmp_path):
    """A solver that dies of its own signal (OpenFOAM's floating-point trap re-raises SIGFPE;
    here a zero time step, which the case specification refuses, written into a case by hand)
    failed: the run is refused as diverged, recorded, and a rerun refuses at once, where a
    stop from outside (SIGTERM, SIGKILL) would say "rerun to resume" and repeat the crash."""
    from cfd_cases.guards import DIVERGED

    case = write_case(
        StaticCase(Flow(alpha_deg=4.0), mesh="tiny", steady=False, end_time=0.05, delta_t=0.01),
        tmp_path / "c",
    )
    control = case / "system" / "controlDict"
    control.write_text(re.sub(r"deltaT\s+[^;]+;", "deltaT 0;", control.read_text()))
    with pytest.raises(CaseDiverged, match=r"pimpleFoam crashed with SIGFPE .*floating-point"):
        run_case(case)
    assert (case / DIVERGED).is_file()
    with pytest.raises(CaseDiverged):
        run_case(case)


@needs_of
def test_a_start_state_restored_from_a_checkpoint_maps_onto_another_level(tmp_path):
    """A start state packed by ``checkpoint --start-state`` holds only its manifest and the
    fields a next case reads; on a new machine a case on another level of its domain maps from
    it as from the case it was packed from (its dictionaries and mesh made again from its
    manifest): the same mapped fields, to the last digit."""
    from dataclasses import replace

    from cfd_cases.checkpoint import pack, restore
    from cfd_cases.mapping import start_from_solution

    flow = Flow(alpha_deg=5.0)
    source = write_case(StaticCase(flow, mesh="tiny", iterations=30), tmp_path / "a" / "src")
    run_case(source)
    pack([], tmp_path / "s.tar.xz", base=tmp_path / "a", start_states=[source])
    restore(tmp_path / "s.tar.xz", tmp_path / "b")
    restored = tmp_path / "b" / "src"
    assert not (restored / "system").exists()  # what a start state keeps: no dictionaries
    refined = replace(LEVELS["tiny"], name="tiny_x1.5", n_front=18, n_aft=24, n_wake=21)
    spec = StaticCase(flow, mesh=refined, iterations=1)
    cases = [write_case(spec, tmp_path / name) for name in ("from_case", "from_restored")]
    latest = time_directories(source)[-1][0]
    assert latest > 0
    times = [start_from_solution(c, s) for c, s in zip(cases, (source, restored), strict=True)]
    assert times == [latest, latest]
    for name in START_FIELDS:
        assert (cases[0] / "0" / name).read_text() == (cases[1] / "0" / name).read_text()


@pytest.mark.parametrize("level", ["tiny", "tiny_x1.5"], ids=["copied", "mapped"])
def test_a_start_from_a_case_that_has_not_run_is_refused(tmp_path, level):
    """A source with only its time 0 (written, never run) holds initial conditions, not a
    solution: a case started from it, on its own level (fields copied) or on another level of
    its domain (mapped), is refused naming the source, before a mesh is made or a field
    written."""
    from dataclasses import replace

    from cfd_cases.mapping import start_from_solution

    flow = Flow(alpha_deg=5.0)
    source = write_case(StaticCase(flow, mesh="tiny", iterations=60), tmp_path / "source")
    t = LEVELS["tiny"]
    mesh = t if level == "tiny" else replace(t, name=level, n_front=18, n_aft=24, n_wake=21)
    case = write_case(StaticCase(flow, mesh=mesh, iterations=1), tmp_path / "case")
    before = {f.name: f.read_text() for f in (case / "0").iterdir()}
    with pytest.raises(CaseError, match=rf"{source} has no solution beyond time 0; run it first"):
        start_from_solution(case, source)
    assert {f.name: f.read_text() for f in (case / "0").iterdir()} == before
    assert not (case / "constant" / "polyMesh" / "points").exists()
