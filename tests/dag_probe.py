"""Which jobs a configuration change plans: dry runs of the workflow against a built results
directory (tests/test_dag.py; ``python tests/dag_probe.py`` prints the table of the closing
note).  A job is ``rule`` or ``rule[wildcard values]``."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml
from project_copy import ROOT, environment

SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
TEST_CONFIG = ROOT / ".test/config/config.yaml"
POLAR_SET = "naca0015_re7e5_sheldahl"  # the .test configuration's polar set

# every leaf of the config schema, with a changed value that the .test configuration accepts
CHANGES: dict[str, object] = {
    f"polar_sets.{POLAR_SET}.airfoil": "NACA 0015 (renamed)",
    f"polar_sets.{POLAR_SET}.reynolds": 710000,
    f"polar_sets.{POLAR_SET}.mach": 0.1,
    f"polar_sets.{POLAR_SET}.n_crit": 7.0,
    f"polar_sets.{POLAR_SET}.alpha_deg": [0.0, 26.0, 1.0],
    f"polar_sets.{POLAR_SET}.fit_range_deg": [-29.0, 29.0],
    f"polar_sets.{POLAR_SET}.smoothing": 1e-4,
    f"polar_sets.{POLAR_SET}.cd_friction": 0.006,
    f"polar_sets.{POLAR_SET}.fit": "weighted",
    f"polar_sets.{POLAR_SET}.alpha_grid": {"start_deg": 1.0, "stop_deg": 20.0},
    "kinematics.k": 0.3,
    "kinematics.a_eff_deg": 4.0,
    "kinematics.pitch_amplitude_deg": 2.0,
    "kinematics.pitch_k": [1.0],
    "kinematics.pitch_axes_a": [-0.5],
    "kinematics.added_mass_k": [1.0],
    "kinematics.phase_deg": 45.0,
    "rom.k_hf": 0.4,
    "rom.lift_dynamics": "convective",
    "rom.hinge_a": -0.4,
    "rom.k_alphadot": 3.0,
    "rom.mu_v": 0.9,
    "rom.tau_v_hat": 0.5,
    "rom.tau1_hat": 3.0,
    "rom.tau2_hat": 0.1,
    "rom.stall_model": "kirchhoff",
    "alpha_grid.start_deg": 1.0,
    "alpha_grid.stop_deg": 20.0,
    "alpha_grid.step_deg": 0.5,
    "lesp.critical": 0.3,
    "lesp.alpha_star_deg": [16.0],
    "uncertainty.bootstrap": 3,
    "uncertainty.level": 0.8,
    "uncertainty.seed": 1,
    "verification.quick": False,
    "cfd.convergence": None,  # the study dropped
    "cfd.regime": None,  # the regime sweep dropped
    "cfd.mesh_references.medium": None,  # the medium mesh left out of the ranking per mesh
    "cfd.branches.up_from_deg": 12.0,
    "cfd.k": 0.4,
    "cfd.a_eff_deg": 4.0,
    "cfd.airfoil": "NACA 0012 (renamed)",
    "cfd.reynolds": 600000,
    "cfd.iterations": 1000,
    "cfd.urans_time": 30.0,
    "cfd.urans_dt": 0.01,
    "cfd.urans_mean_uncertainty": 0.01,
    "cfd.urans_max_time": 300.0,
    "cfd.urans_from_deg": 16.0,
    "cfd.steps_per_cycle": 400,
    "cfd.cycles": 6,
    "cfd.max_cycles": 14,
    "cfd.plunge_outer_correctors": 8,
    "cfd.plunge_stationary_tolerance": 0.05,
    "cfd.processes": 2,
}


SECOND_SET = "copied_polar"  # a second polar set, from a copy of a shipped polar file
SHIPPED_POLAR = ROOT / "resources/polars/naca0012_re700000_sheldahl1981.csv"


def base_config(results: Path, second_polar: Path | None = None) -> dict:
    """The .test configuration writing to ``results``, with the committed URANS reference (so
    that the validation jobs are part of the DAG) and, given ``second_polar`` (a polar file
    outside the repository), a second polar set on it with a short α* grid of its own."""
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["results_dir"] = str(results)
    cfg["cfd"]["reference"] = "cfd_cases/reference/coarse"
    if second_polar is not None:
        cfg["polar_sets"][SECOND_SET] = {
            **cfg["polar_sets"][POLAR_SET],
            "path": str(second_polar),
            "airfoil": "NACA 0012",
            "alpha_grid": {"start_deg": 0.0, "stop_deg": 10.0},
        }
        cfg["active_polar_sets"] = [POLAR_SET, SECOND_SET]
    return cfg


def set_key(cfg: dict, dotted: str, value) -> dict:
    *path, last = dotted.split(".")
    node = cfg
    for p in path:
        node = node.setdefault(p, {})  # a key the .test config leaves to config/config.yaml
    node[last] = value
    return cfg


def write_config(cfg: dict, path: Path) -> Path:
    path.write_text(yaml.safe_dump(cfg))
    return path


def build(config: Path, cores: int = 2, project: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run(
        [SNAKEMAKE, "--cores", str(cores), "--quiet", "rules", "--configfiles", str(config)],
        cwd=project,
        env=environment(project),
        capture_output=True,
        text=True,
    )


_JOB = re.compile(r"^(?:local)?rule (\w+):\n((?:[ \t]+.*\n)*)", re.M)
DRY_RUNS = Path(__file__).with_name("dry_runs.py")


def _jobs(dry_run_output: str) -> set[str]:
    jobs = set()
    for m in _JOB.finditer(dry_run_output + "\n"):
        rule, body = m.groups()
        if rule == "all":
            continue
        w = re.search(r"^\s+wildcards: (.*)$", body, re.M)
        jobs.add(f"{rule}[{w.group(1)}]" if w else rule)
    return jobs


def planned_each(configs: list[Path], project: Path = ROOT, workers: int = 3) -> list[set[str]]:
    """The jobs a dry run of each of ``configs`` plans (``--configfiles`` replaces the default
    file) in ``project`` (the checkout, or a copy of it: tests/project_copy.py); the dry runs
    are forks of one process that imported Snakemake once (tests/dry_runs.py)."""
    proc = subprocess.run(
        [sys.executable, str(DRY_RUNS), str(workers), *map(str, configs)],
        cwd=project,
        env=environment(project),
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        raise RuntimeError(f"the dry runs did not run:\n{proc.stdout[-3000:]}{proc.stderr[-3000:]}")
    status = json.loads(proc.stdout.splitlines()[-1])
    each = []
    for config in configs:
        out, err = (Path(f"{config}{suffix}").read_text() for suffix in (".out", ".err"))
        if status[str(config)] != 0:
            raise RuntimeError(f"dry run of {config} failed:\n{out[-3000:]}{err[-3000:]}")
        each.append(_jobs(out))
    return each


def planned(config: Path, project: Path = ROOT) -> set[str]:
    """The jobs a dry run of ``config`` plans in ``project`` (see :func:`planned_each`)."""
    return planned_each([config], project)[0]


def plans(
    base: dict, workdir: Path, changes: dict[str, object], workers: int = 3, project: Path = ROOT
) -> dict[str, set[str]]:
    """Key -> planned jobs after changing that key alone in ``base`` (a built config)."""
    import copy

    configs = []
    for key in changes:
        cfg = set_key(copy.deepcopy(base), key, changes[key])
        configs.append(write_config(cfg, workdir / f"{key.replace('.', '_')}.yaml"))
    return dict(zip(changes, planned_each(configs, project, workers), strict=True))


def main() -> int:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        polar = tmp / SHIPPED_POLAR.name
        shutil.copy2(SHIPPED_POLAR, polar)
        cfg = base_config(tmp / "results", polar)
        base = write_config(cfg, tmp / "base.yaml")
        proc = build(base)
        if proc.returncode != 0:
            print(proc.stdout[-3000:], proc.stderr[-3000:])
            return 1
        assert planned(base) == set(), "a built workflow plans nothing"
        for key, jobs in plans(cfg, tmp, CHANGES).items():
            rules = sorted({j.split("[")[0] for j in jobs})
            print(f"| `{key}` | {len(jobs)} | {', '.join(rules) or '—'} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
