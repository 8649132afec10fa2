"""Writing OpenFOAM cases: a static airfoil (steady simpleFoam or transient pimpleFoam URANS) and a
rigidly plunging airfoil (pimpleFoam on a moving mesh), k-ω SST, with force coefficients.

Units: chord c = 1, free stream U = 1 (so ν = 1/Re), half chord b = 1/2.  The angle of attack is
set by the direction of the free stream, not by rotating the mesh; lift and drag directions of
``forceCoeffs`` follow it.  The plunge (3.1) is h(t) = H b cos(ωt + φ) with h positive
downward, normal to the free stream, so the mesh moves by −(h(t) − h(0)) along
(−sin α*, cos α*); it starts at rest (for φ ≠ 0 the amplitude ramps up over the first cycle)
because an impulsive start diverged on this machine.  Transient runs adapt the time step to a
Courant limit (never above the nominal step), so force histories are not uniformly sampled.
"""

from __future__ import annotations

import json
import math
import shutil
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .foam import Raw, time_directories, write_foam_file
from .geometry import naca4
from .mesh import LEVELS, MeshLevel, write_block_mesh

__all__ = ["Flow", "StaticCase", "PlungeCase", "write_case", "CaseError", "MANIFEST"]

MANIFEST = "case.json"
OPENFOAM_VERSION = "v1912 (Debian openfoam 1912.200626)"


class CaseError(ValueError):
    """A case that cannot be written as asked, with the value at fault and the fix."""


@dataclass(frozen=True)
class Flow:
    """Free stream and turbulence (k-ω SST) of a case."""

    airfoil: str = "NACA 0012"
    reynolds: float = 5e5
    alpha_deg: float = 0.0
    turbulence_intensity: float = 0.001
    viscosity_ratio: float = 1.0

    def __post_init__(self) -> None:
        naca4(self.airfoil, 5)  # refuses what the mesh generator cannot make
        if not math.isfinite(self.reynolds) or self.reynolds <= 0:
            raise CaseError(f"Reynolds number {self.reynolds} must be positive")
        if not -30.0 <= self.alpha_deg <= 30.0:
            raise CaseError(
                f"angle of attack {self.alpha_deg} deg: the C-grid serves |α| <= 30 deg "
                "(the free stream must leave through the outlet side)"
            )

    @property
    def nu(self) -> float:
        return 1.0 / self.reynolds

    @property
    def k_inf(self) -> float:
        return 1.5 * self.turbulence_intensity**2

    @property
    def omega_inf(self) -> float:
        return self.k_inf / (self.viscosity_ratio * self.nu)


def _check_transient(outer_correctors: int, courant_limit: float) -> None:
    if outer_correctors < 1:
        raise CaseError(f"outer_correctors = {outer_correctors}: need at least 1 PIMPLE iteration")
    if not math.isfinite(courant_limit) or courant_limit <= 0:
        raise CaseError(f"courant_limit = {courant_limit} must be a positive number")


def _check_scheme(time_scheme: str) -> None:
    if time_scheme not in ("Euler", "backward"):
        raise CaseError(f"time_scheme {time_scheme!r}: choose Euler or backward")


@dataclass(frozen=True)
class StaticCase:
    """A static angle of attack: ``steady`` (simpleFoam iterations) or transient (pimpleFoam)."""

    flow: Flow
    mesh: str | MeshLevel = "coarse"
    steady: bool = True
    iterations: int = 2000
    end_time: float = 40.0  # transient: convective units c/U
    delta_t: float = 0.005
    write_every: float = 5.0
    processes: int = 1
    outer_correctors: int = 2
    courant_limit: float = 30.0
    time_scheme: str = "backward"
    kind: str = field(default="static", init=False)

    def __post_init__(self) -> None:
        _check_transient(self.outer_correctors, self.courant_limit)
        _check_scheme(self.time_scheme)


@dataclass(frozen=True)
class PlungeCase:
    """Rigid plunging h(t) = H b cos(ωt + φ) at reduced frequency k = ωb/U (3.1)."""

    flow: Flow
    k: float = 0.5
    H: float = 0.1745
    phase_deg: float = 0.0
    mesh: str | MeshLevel = "coarse"
    steps_per_cycle: int = 430
    cycles: int = 8
    snapshots_per_cycle: int = 8
    processes: int = 1
    # 4 unconverged PIMPLE iterations at Courant ~30 let a spurious suction burst (C_L down to
    # -8..-16 for ~0.05 c/U) through every 2nd or 3rd cycle past stall (15-17 deg); rerun from
    # the same state, 10 iterations matched 30 residual-controlled ones (min C_L 0.08 vs 0.10,
    # no burst) at ~2.3x the cost of 4
    outer_correctors: int = 10
    courant_limit: float = 30.0
    # backward (2nd order) at Courant ~30 in the wake-cut cells grew a step-to-step lift
    # oscillation and diverged in the 2nd cycle at α* = 15°; Euler at the same step was stable
    # and within 0.03 in C_L of backward at a Courant limit of 10 (3.3x the cost)
    time_scheme: str = "Euler"
    kind: str = field(default="plunge", init=False)

    def __post_init__(self) -> None:
        _check_transient(self.outer_correctors, self.courant_limit)
        _check_scheme(self.time_scheme)
        if not math.isfinite(self.k) or self.k <= 0 or self.k > 10:
            raise CaseError(f"reduced frequency k = {self.k} must lie in (0, 10]")
        if not math.isfinite(self.H) or self.H <= 0 or self.H * 0.5 > 2.0:
            raise CaseError(
                f"plunge amplitude H = {self.H} (per half chord) must be positive and the "
                "displacement H b at most 2 chords"
            )
        if math.degrees(math.atan(self.H * self.k)) > 30:
            raise CaseError(
                f"arctan(Hk) = {math.degrees(math.atan(self.H * self.k)):.1f} deg: the "
                "effective-angle amplitude must stay below 30 deg"
            )
        if self.steps_per_cycle < 20 or self.cycles < 1:
            raise CaseError("need at least 20 steps per cycle and 1 cycle")

    @property
    def period(self) -> float:
        """T = 2π/ω with ω = kU/b, U = 1, b = 1/2."""
        return 2 * math.pi * 0.5 / self.k

    @property
    def delta_t(self) -> float:
        return self.period / self.steps_per_cycle

    def displacement(self, t: np.ndarray) -> np.ndarray:
        """Mesh displacement −(h(t) − h(0)) normal to the free stream (up positive) for
        h(t) = H b cos(ωt + φ), h down positive."""
        w = 2 * math.pi / self.period
        phi = math.radians(self.phase_deg)
        hb = self.H * 0.5
        if abs(math.sin(phi)) < 1e-12:
            return -hb * (np.cos(w * t + phi) - math.cos(phi))
        # start at rest: ramp s(t) = (1 − cos(π t/T))/2 over the first cycle
        s = np.where(t < self.period, 0.5 * (1 - np.cos(np.pi * t / self.period)), 1.0)
        return -hb * s * (np.cos(w * t + phi) - math.cos(phi))


def _level(mesh: str | MeshLevel) -> MeshLevel:
    if isinstance(mesh, MeshLevel):
        return mesh
    try:
        return LEVELS[mesh]
    except KeyError:
        raise CaseError(f"mesh level {mesh!r}: choose one of {sorted(LEVELS)}") from None


_TRANSIENT_KEYS = ("outer_correctors", "courant_limit", "time_scheme")


def _manifest(spec: StaticCase | PlungeCase) -> dict:
    d = asdict(spec)
    if isinstance(spec, StaticCase) and spec.steady:
        for key in _TRANSIENT_KEYS:  # no meaning for SIMPLE iterations
            d.pop(key, None)
    if isinstance(spec, StaticCase) and spec.time_scheme == "backward":
        d.pop("time_scheme", None)  # static cases written before the key existed used backward
    d["mesh"] = asdict(_level(spec.mesh))
    d["openfoam"] = OPENFOAM_VERSION
    return d


def _vec(v) -> Raw:
    return Raw("(" + " ".join(f"{x:.10g}" for x in v) + ")")


def _fields(case: Path, flow: Flow, moving: bool) -> None:
    a = math.radians(flow.alpha_deg)
    u_inf = (math.cos(a), math.sin(a), 0.0)
    wall_u = (
        {"type": "movingWallVelocity", "value": Raw("uniform (0 0 0)")}
        if moving
        else {"type": "noSlip"}
    )
    empty = {"type": "empty"}
    specs = {
        "U": (
            "volVectorField",
            "[0 1 -1 0 0 0 0]",
            Raw(f"uniform {_vec(u_inf)}"),
            {
                "airfoil": wall_u,
                "farfield": {
                    "type": "freestreamVelocity",
                    "freestreamValue": Raw(f"uniform {_vec(u_inf)}"),
                },
            },
        ),
        "p": (
            "volScalarField",
            "[0 2 -2 0 0 0 0]",
            Raw("uniform 0"),
            {
                "airfoil": {"type": "zeroGradient"},
                "farfield": {"type": "freestreamPressure", "freestreamValue": Raw("uniform 0")},
            },
        ),
        "k": (
            "volScalarField",
            "[0 2 -2 0 0 0 0]",
            Raw(f"uniform {flow.k_inf:.6g}"),
            {
                "airfoil": {"type": "kqRWallFunction", "value": Raw(f"uniform {flow.k_inf:.6g}")},
                "farfield": {
                    "type": "inletOutlet",
                    "inletValue": Raw(f"uniform {flow.k_inf:.6g}"),
                    "value": Raw(f"uniform {flow.k_inf:.6g}"),
                },
            },
        ),
        "omega": (
            "volScalarField",
            "[0 0 -1 0 0 0 0]",
            Raw(f"uniform {flow.omega_inf:.6g}"),
            {
                "airfoil": {
                    "type": "omegaWallFunction",
                    "value": Raw(f"uniform {flow.omega_inf:.6g}"),
                },
                "farfield": {
                    "type": "inletOutlet",
                    "inletValue": Raw(f"uniform {flow.omega_inf:.6g}"),
                    "value": Raw(f"uniform {flow.omega_inf:.6g}"),
                },
            },
        ),
        "nut": (
            "volScalarField",
            "[0 2 -1 0 0 0 0]",
            Raw("uniform 0"),
            {
                "airfoil": {"type": "nutUSpaldingWallFunction", "value": Raw("uniform 0")},
                "farfield": {"type": "calculated", "value": Raw("uniform 0")},
            },
        ),
    }
    for name, (cls, dims, internal, bcs) in specs.items():
        write_foam_file(
            case / "0" / name,
            {
                "dimensions": Raw(dims),
                "internalField": internal,
                "boundaryField": {**bcs, "frontAndBack": empty},
            },
            cls=cls,
            location="0",
        )


def _schemes(case: Path, steady: bool, time_scheme: str = "backward") -> None:
    write_foam_file(
        case / "system" / "fvSchemes",
        {
            "ddtSchemes": {"default": "steadyState" if steady else time_scheme},
            "gradSchemes": {
                "default": Raw("Gauss linear"),
                "grad(U)": Raw("cellLimited Gauss linear 1"),
            },
            "divSchemes": {
                "default": "none",
                "div(phi,U)": Raw(
                    "bounded Gauss linearUpwind grad(U)" if steady else "Gauss linearUpwind grad(U)"
                ),
                "div(phi,k)": Raw("bounded Gauss upwind" if steady else "Gauss upwind"),
                "div(phi,omega)": Raw("bounded Gauss upwind" if steady else "Gauss upwind"),
                "div((nuEff*dev2(T(grad(U)))))": Raw("Gauss linear"),
            },
            "laplacianSchemes": {"default": Raw("Gauss linear limited corrected 0.5")},
            "interpolationSchemes": {"default": "linear"},
            "snGradSchemes": {"default": Raw("limited corrected 0.5")},
            "wallDist": {"method": "meshWave"},
        },
        location="system",
    )


def _solution(case: Path, steady: bool, moving: bool, outer_correctors: int = 1) -> None:
    smooth = {
        "solver": "smoothSolver",
        "smoother": "symGaussSeidel",
        "tolerance": 1e-8,
        "relTol": 0.1,
    }
    # pressure: GAMG for SIMPLE iterations; for time steps DIC-preconditioned CG, which on the
    # ~14k-cell C-grid took a quarter of GAMG's time per step (GAMG needed ~200 sweeps for
    # relTol 0.01 on the high-aspect-ratio wall cells)
    p_solver = (
        {"solver": "GAMG", "smoother": "GaussSeidel"}
        if steady
        else {"solver": "PCG", "preconditioner": "DIC"}
    )
    solvers = {
        "p": {**p_solver, "tolerance": 1e-7, "relTol": 0.05},
        "pFinal": {**p_solver, "tolerance": 1e-7, "relTol": 0.01},
        "(U|k|omega)": smooth,
        "(U|k|omega)Final": {**smooth, "relTol": 0.0},
    }
    if moving:
        solvers["cellDisplacement"] = {
            "solver": "PCG",
            "preconditioner": "DIC",
            "tolerance": 1e-8,
            "relTol": 0,
        }
    entries: dict = {"solvers": solvers}
    if steady:
        # plain SIMPLE with under-relaxation: SIMPLEC (consistent, U 0.9) diverged on the
        # y+ ~ 1 C-grid within 200 iterations even at 5 deg
        entries["SIMPLE"] = {
            "nNonOrthogonalCorrectors": 1,
            "consistent": False,
            "residualControl": {"p": 1e-6, "U": 1e-7, "(k|omega)": 1e-7},
        }
        entries["relaxationFactors"] = {
            "fields": {"p": 0.3},
            "equations": {"U": 0.7, "(k|omega)": 0.5},
        }
    else:
        # a plunging case needs several under-relaxed outer iterations per step (the paper used
        # 20): two unrelaxed ones let it diverge in its second cycle; the final one is unrelaxed
        entries["PIMPLE"] = {
            "nOuterCorrectors": outer_correctors,
            "nCorrectors": 2,
            "nNonOrthogonalCorrectors": 1,
            "momentumPredictor": True,
            # a rigid motion keeps the mesh fluxes exact: correcting phi only cost ~1100 GAMG
            # sweeps of pcorr per step (2/3 of the run time)
            "correctPhi": False,
        }
        if outer_correctors > 1:
            entries["relaxationFactors"] = {
                "fields": {"p": 0.5, "pFinal": 1},
                "equations": {"U": 0.7, "(k|omega)": 0.7, "(U|k|omega)Final": 1},
            }
    write_foam_file(case / "system" / "fvSolution", entries, location="system")


def _control(
    case: Path,
    application: str,
    delta_t: float,
    end_time: float,
    write_interval: float,
    flow: Flow,
    span: float,
    purge: int = 0,
    courant_limit: float | None = None,
) -> None:
    a = math.radians(flow.alpha_deg)
    steps: dict = {"deltaT": delta_t, "writeControl": "timeStep"}
    if courant_limit is not None:
        # the wake-cut cells behind the trailing edge are thin (first-cell height) and a
        # separated wake crosses them: where the Courant number would pass the limit the step
        # shrinks (never above delta_t), which kept plunging cases at T/430 from diverging
        steps = {
            "deltaT": delta_t,
            "adjustTimeStep": True,
            "maxCo": courant_limit,
            "maxDeltaT": delta_t,
            "writeControl": "adjustableRunTime",
        }
    write_foam_file(
        case / "system" / "controlDict",
        {
            "application": application,
            "startFrom": "latestTime",  # an interrupted run resumes where it stopped
            "startTime": 0,
            "stopAt": "endTime",
            "endTime": end_time,
            **steps,
            "writeInterval": write_interval,
            "purgeWrite": purge,
            "writeFormat": "ascii",
            "writePrecision": 10,
            "writeCompression": "off",
            "timeFormat": "general",
            "timePrecision": 10,
            "runTimeModifiable": False,
            "functions": {
                "forceCoeffs1": {
                    "type": "forceCoeffs",
                    "libs": Raw('("libforces.so")'),
                    "writeControl": "timeStep",
                    "writeInterval": 1,
                    "patches": Raw("(airfoil)"),
                    "rho": "rhoInf",
                    "rhoInf": 1,
                    "liftDir": _vec((-math.sin(a), math.cos(a), 0)),
                    "dragDir": _vec((math.cos(a), math.sin(a), 0)),
                    "CofR": _vec((0.25, 0, 0)),
                    "pitchAxis": _vec((0, 0, 1)),
                    "magUInf": 1,
                    "lRef": 1,
                    "Aref": span,
                },
            },
        },
        location="system",
    )


def _common(case: Path, flow: Flow, level: MeshLevel, processes: int) -> dict:
    facts = write_block_mesh(case / "system" / "blockMeshDict", flow.airfoil, level)
    write_foam_file(
        case / "constant" / "transportProperties",
        {"transportModel": "Newtonian", "nu": flow.nu},
        location="constant",
    )
    write_foam_file(
        case / "constant" / "turbulenceProperties",
        {
            "simulationType": "RAS",
            "RAS": {"RASModel": "kOmegaSST", "turbulence": "on", "printCoeffs": "on"},
        },
        location="constant",
    )
    write_foam_file(
        case / "system" / "decomposeParDict",
        {
            "numberOfSubdomains": processes,
            "method": "hierarchical",  # scotch/metis/kahip are stubs in Debian's v1912 build
            "coeffs": {"n": _vec((processes, 1, 1)), "order": "xyz"},
        },
        location="system",
    )
    return facts


def _write(spec: StaticCase | PlungeCase, case: Path) -> dict:
    level = _level(spec.mesh)
    facts = _common(case, spec.flow, level, spec.processes)
    if isinstance(spec, StaticCase):
        _fields(case, spec.flow, moving=False)
        _schemes(case, spec.steady, time_scheme=spec.time_scheme)
        _solution(case, spec.steady, moving=False, outer_correctors=spec.outer_correctors)
        if spec.steady:
            _control(
                case,
                "simpleFoam",
                1,
                spec.iterations,
                max(spec.iterations // 4, 1),
                spec.flow,
                level.span,
            )
        else:
            _control(
                case,
                "pimpleFoam",
                spec.delta_t,
                spec.end_time,
                spec.write_every,
                spec.flow,
                level.span,
                courant_limit=spec.courant_limit,
            )
        return facts
    _fields(case, spec.flow, moving=True)
    _schemes(case, steady=False, time_scheme=spec.time_scheme)
    _solution(case, steady=False, moving=True, outer_correctors=spec.outer_correctors)
    T = spec.period
    _control(
        case,
        "pimpleFoam",
        spec.delta_t,
        spec.cycles * T,
        T / spec.snapshots_per_cycle,
        spec.flow,
        level.span,
        purge=spec.snapshots_per_cycle + 1,
        courant_limit=spec.courant_limit,
    )
    write_foam_file(
        case / "constant" / "dynamicMeshDict",
        {
            "dynamicFvMesh": "dynamicMotionSolverFvMesh",
            "motionSolverLibs": Raw('("libfvMotionSolvers.so")'),
            "motionSolver": "solidBody",
            "solidBodyMotionFunction": "tabulated6DoFMotion",
            "CofG": _vec((0.25, 0, 0)),
            "timeDataFileName": Raw('"<constant>/6DoF.dat"'),
        },
        location="constant",
    )
    t = np.linspace(0.0, spec.cycles * T + 2 * spec.delta_t, spec.cycles * spec.steps_per_cycle + 3)
    y = spec.displacement(t)
    # h is normal to the free stream (α_eff = α* + arctan(ḣ/U), §4): the free stream is turned
    # by α* in this mesh, so the plunge direction is (−sin α*, cos α*), not the chord normal
    a = math.radians(spec.flow.alpha_deg)
    nx, ny = -math.sin(a), math.cos(a)
    lines = (
        [f"{len(t)}", "("]
        + [
            f"({ti:.12g} (({nx * yi:.12g} {ny * yi:.12g} 0) (0 0 0)))"
            for ti, yi in zip(t, y, strict=True)
        ]
        + [")"]
    )
    (case / "constant" / "6DoF.dat").write_text("\n".join(lines) + "\n")
    facts.update({"period": T, "delta_t": spec.delta_t})
    return facts


_LENGTH_KEYS = ("iterations", "end_time", "cycles")  # how long a run is, not what it is


def _strip_length(manifest: dict) -> dict:
    return {k: v for k, v in manifest.items() if k not in _LENGTH_KEYS}


def _extend(spec: StaticCase | PlungeCase, case: Path, manifest: dict) -> None:
    """Let an existing case run longer: new end time (and motion table), same everything else."""
    with tempfile.TemporaryDirectory() as tmp:
        _write(spec, Path(tmp))
        shutil.copy2(Path(tmp) / "system" / "controlDict", case / "system" / "controlDict")
        table = Path(tmp) / "constant" / "6DoF.dat"
        if table.exists():
            shutil.copy2(table, case / "constant" / "6DoF.dat")
    (case / MANIFEST).write_text(json.dumps(manifest, indent=1))


def write_case(spec: StaticCase | PlungeCase, case: Path | str) -> Path:
    """Write a case directory, atomically; refuse to reuse a directory of another run.

    An existing directory written for the same specification (``case.json``) is kept as is, so
    the run resumes from its latest time; one that differs only in its length (iterations, end
    time, cycles) is extended; a directory without a manifest, or of another run, is refused.
    """
    case = Path(case)
    manifest = _manifest(spec)
    if case.exists():
        old = case / MANIFEST
        if not old.exists():
            raise CaseError(
                f"{case} exists but holds no {MANIFEST}: a half-written or foreign case; remove "
                "it or choose another directory"
            )
        previous = json.loads(old.read_text())
        facts = previous.pop("facts", None)
        if previous == manifest:
            return case
        if _strip_length(previous) == _strip_length(manifest):
            _extend(spec, case, {**manifest, "facts": facts})  # same run, run longer
            return case
        raise CaseError(
            f"{case} holds a case of another run (its {MANIFEST} differs); remove it or "
            "choose another directory"
        )
    case.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{case.name}.", dir=case.parent))
    try:
        facts = _write(spec, tmp)
        (tmp / MANIFEST).write_text(json.dumps({**manifest, "facts": facts}, indent=1))
        tmp.rename(case)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return case


def initialize_from(case: Path | str, source: Path | str) -> float:
    """Start ``case`` from the latest solution of ``source`` (same mesh): copy the internal fields
    of U, p, k, omega, nut into ``case/0`` keeping ``case``'s boundary conditions.  Returns the
    source time used."""
    from foamlib import FoamFieldFile

    case, source = Path(case), Path(source)
    t, latest = time_directories(source)[-1]
    if t == 0:
        raise CaseError(f"{source} has no solution beyond time 0; run it first")
    for name in ("U", "p", "k", "omega", "nut"):
        src = FoamFieldFile(latest / name)
        dst = FoamFieldFile(case / "0" / name)
        dst.internal_field = src.internal_field
    return t
