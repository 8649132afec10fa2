"""The OpenFOAM dictionaries of a case: fields, schemes, solution, control, mesh and motion."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rom.records import WRITE_PRECISION

from .foam import DimensionSet, digits, words, write_foam_file
from .mesh import MeshLevel, write_block_mesh
from .specs import Flow, PlungeCase, StaticCase, mesh_level


def _vec(v) -> list[float]:
    return [digits(x, ".10g") for x in v]


def _fields(case: Path, flow: Flow, moving: bool) -> None:
    a = math.radians(flow.alpha_deg)
    u_inf = (math.cos(a), math.sin(a), 0.0)
    wall_u = (
        {"type": "movingWallVelocity", "value": [0.0, 0.0, 0.0]} if moving else {"type": "noSlip"}
    )
    empty = {"type": "empty"}
    k_inf, omega_inf = digits(flow.k_inf, ".6g"), digits(flow.omega_inf, ".6g")
    specs = {
        "U": (
            "volVectorField",
            DimensionSet(length=1, time=-1),
            _vec(u_inf),
            {
                "airfoil": wall_u,
                "farfield": {
                    "type": "freestreamVelocity",
                    "freestreamValue": _vec(u_inf),
                },
            },
        ),
        "p": (
            "volScalarField",
            DimensionSet(length=2, time=-2),
            0.0,
            {
                "airfoil": {"type": "zeroGradient"},
                "farfield": {"type": "freestreamPressure", "freestreamValue": 0.0},
            },
        ),
        "k": (
            "volScalarField",
            DimensionSet(length=2, time=-2),
            k_inf,
            {
                "airfoil": {"type": "kqRWallFunction", "value": k_inf},
                "farfield": {
                    "type": "inletOutlet",
                    "inletValue": k_inf,
                    "value": k_inf,
                },
            },
        ),
        "omega": (
            "volScalarField",
            DimensionSet(time=-1),
            omega_inf,
            {
                "airfoil": {
                    "type": "omegaWallFunction",
                    "value": omega_inf,
                },
                "farfield": {
                    "type": "inletOutlet",
                    "inletValue": omega_inf,
                    "value": omega_inf,
                },
            },
        ),
        "nut": (
            "volScalarField",
            DimensionSet(length=2, time=-1),
            0.0,
            {
                "airfoil": {"type": "nutUSpaldingWallFunction", "value": 0.0},
                "farfield": {"type": "calculated", "value": 0.0},
            },
        ),
    }
    for name, (cls, dims, internal, bcs) in specs.items():
        write_foam_file(
            case / "0" / name,
            {
                "dimensions": dims,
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
            "ddtSchemes": {"default": "steadyState" if steady else words(time_scheme)},
            "gradSchemes": {
                "default": words("Gauss linear"),
                "grad(U)": words("cellLimited Gauss linear 1"),
            },
            "divSchemes": {
                "default": "none",
                "div(phi,U)": words(
                    "bounded Gauss linearUpwind grad(U)" if steady else "Gauss linearUpwind grad(U)"
                ),
                "div(phi,k)": words("bounded Gauss upwind" if steady else "Gauss upwind"),
                "div(phi,omega)": words("bounded Gauss upwind" if steady else "Gauss upwind"),
                "div((nuEff*dev2(T(grad(U)))))": words("Gauss linear"),
            },
            "laplacianSchemes": {"default": words("Gauss linear limited corrected 0.5")},
            "interpolationSchemes": {"default": "linear"},
            "snGradSchemes": {"default": words("limited corrected 0.5")},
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
        # plain SIMPLE with under-relaxation: SIMPLEC diverged on this grid (docs/decisions.md D1)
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
        # several under-relaxed outer iterations per step, the last one unrelaxed (D3)
        entries["PIMPLE"] = {
            "nOuterCorrectors": outer_correctors,
            "nCorrectors": 2,
            "nNonOrthogonalCorrectors": 1,
            "momentumPredictor": True,
            # a rigid motion keeps the mesh fluxes exact; correcting them cost 2/3 of the run (D4)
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
            "writePrecision": WRITE_PRECISION,
            "writeCompression": False,
            "timeFormat": "general",
            "timePrecision": 10,
            "runTimeModifiable": False,
            "functions": {
                "forceCoeffs1": {
                    "type": "forceCoeffs",
                    "libs": ['"libforces.so"'],
                    "writeControl": "timeStep",
                    "writeInterval": 1,
                    "patches": ["airfoil"],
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
            "RAS": {"RASModel": "kOmegaSST", "turbulence": True, "printCoeffs": True},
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


def write_dictionaries(spec: StaticCase | PlungeCase, case: Path) -> dict:
    level = mesh_level(spec.mesh)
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
            "motionSolverLibs": ['"libfvMotionSolvers.so"'],
            "motionSolver": "solidBody",
            "solidBodyMotionFunction": "tabulated6DoFMotion",
            "CofG": _vec((0.25, 0, 0)),
            "timeDataFileName": '"<constant>/6DoF.dat"',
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
