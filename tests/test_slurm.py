"""The cluster path for real (issue 17 item 6): a one-node Slurm on this machine (Debian's
slurm-wlm 22.05: munged, slurmctld and slurmd on localhost) runs part of the .test workflow
through ``--profile workflow/profiles/slurm`` and snakemake-executor-plugin-slurm.

What Debian's Slurm needs from the plugin, found here:

* no accounting database (slurmdbd and MariaDB are not part of a one-node Slurm), so ``sacct``
  answers "Slurm accounting storage is disabled": the plugin's job status comes from
  ``squeue`` instead (``--slurm-status-command squeue``, reliable with ``MinJobAge`` a day) and
  no account is guessed (``--slurm-no-account``);
* the plugin clears every ``SLURM_*`` variable inside a job before it calls ``srun``, the
  ``SLURM_CONF`` of a configuration elsewhere with them: the configuration must sit at Slurm's
  default path, ``/etc/slurm/slurm.conf``.  The fixture writes one there only if there is none
  (and removes it afterwards); a machine with a Slurm of its own skips this test.
"""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from project_copy import environment, project_copy

SLURM_CONF = Path("/etc/slurm/slurm.conf")
MARKER = "# rom-local: a one-node test cluster of tests/test_slurm.py"
DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo")
HAVE_SLURM = all(shutil.which(d) or Path(f"/usr/sbin/{d}").exists() for d in DAEMONS)
POLAR_SET = "naca0015_re7e5_sheldahl"

if os.environ.get("CI") == "true" and not HAVE_SLURM:
    raise RuntimeError("CI needs Slurm: `make test` installs Debian's slurm-wlm and munge as root")


def _tool(name: str) -> str:
    return shutil.which(name) or f"/usr/sbin/{name}"


def _memory_mb() -> int:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return int(line.split()[1]) // 1024
    return 4000


@pytest.fixture(scope="module")
def local_slurm(tmp_path_factory):
    if not HAVE_SLURM:
        pytest.skip("Slurm not installed (apt-get install slurm-wlm munge)")
    if os.geteuid() != 0:
        pytest.skip("starting a Slurm cluster needs root")
    if SLURM_CONF.exists() and MARKER not in SLURM_CONF.read_text():
        pytest.skip(f"{SLURM_CONF} belongs to a Slurm of this machine; not touching it")
    d = tmp_path_factory.mktemp("slurm")
    for sub in ("munge", "state", "spool", "log"):
        (d / sub).mkdir()
    key = d / "munge.key"
    key.write_bytes(os.urandom(1024))
    key.chmod(0o600)
    sock = d / "munge/munge.socket"
    subprocess.run(
        [
            _tool("munged"),
            f"--key-file={key}",
            f"--socket={sock}",
            f"--pid-file={d / 'munge/munged.pid'}",
            f"--log-file={d / 'munge/munged.log'}",
            f"--seed-file={d / 'munge/munged.seed'}",
            "--force",
        ],
        check=True,
    )
    host = socket.gethostname().split(".")[0]
    SLURM_CONF.parent.mkdir(parents=True, exist_ok=True)
    SLURM_CONF.write_text(
        f"""{MARKER}
ClusterName=rom-local
SlurmctldHost={host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={sock}
StateSaveLocation={d / "state"}
SlurmdSpoolDir={d / "spool"}
SlurmctldPidFile={d / "slurmctld.pid"}
SlurmdPidFile={d / "slurmd.pid"}
SlurmctldLogFile={d / "log/slurmctld.log"}
SlurmdLogFile={d / "log/slurmd.log"}
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=86400
NodeName={host} CPUs={os.cpu_count()} RealMemory={_memory_mb() // 2} State=UNKNOWN
PartitionName=compute Nodes=ALL Default=YES MaxTime=INFINITE State=UP
"""
    )
    try:
        subprocess.run([_tool("slurmctld")], check=True)
        subprocess.run([_tool("slurmd")], check=True)
        for _ in range(60):
            state = subprocess.run(
                ["sinfo", "--noheader", "--format=%t"], capture_output=True, text=True
            ).stdout.strip()
            if state == "idle":
                break
            time.sleep(1)
        else:
            pytest.fail(f"the one-node Slurm did not come up: sinfo says {state!r}")
        yield d
    finally:
        for pid_file in ("slurmd.pid", "slurmctld.pid", "munge/munged.pid"):
            pid = d / pid_file
            if pid.exists():
                try:
                    os.kill(int(pid.read_text().split()[0]), 15)
                except (ProcessLookupError, ValueError):
                    pass
        SLURM_CONF.unlink(missing_ok=True)


def test_the_slurm_profile_runs_the_test_workflow_on_a_real_slurm(local_slurm, tmp_path):
    """The polar and its fit of the .test configuration, each a Slurm job submitted by the
    plugin through the project's profile; every job completes in Slurm's own record, and the
    fit the cluster made is the fit this process makes from the same polar, to the bit."""
    from rom.polars.fits import load_fit, read_fit

    project = project_copy(tmp_path / "project")
    results = Path(".test/results") / POLAR_SET  # targets as the workflow names them
    targets = [str(results / "fit.npz")]
    cmd = [
        str(project / ".venv/bin/snakemake"),
        "--profile",
        "workflow/profiles/slurm",
        "--configfile",
        ".test/config/config.yaml",
        # Debian's one-node Slurm has no accounting database (see the module's docstring)
        "--slurm-status-command",
        "squeue",
        "--slurm-no-account",
        "--slurm-init-seconds-before-status-checks",
        "2",
        "--seconds-between-status-checks",
        "2",
        "--jobs",
        "2",
        *targets,
    ]
    run = subprocess.run(
        cmd, cwd=project, env=environment(project), capture_output=True, text=True, timeout=300
    )
    log = run.stdout + run.stderr
    assert run.returncode == 0, log[-4000:]
    submitted = re.findall(r"submitted with SLURM jobid (\d+)", log)
    assert len(submitted) == 2, log[-4000:]  # the polar and the fit: one Slurm job each
    record = subprocess.run(
        ["squeue", "--states=all", "--noheader", "--format=%i|%T"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    states = dict(line.split("|") for line in record.split())
    assert all(states.get(j) == "COMPLETED" for j in submitted), (submitted, record)
    assert all((project / t).is_file() for t in targets)
    spec = {"mirror": True, "fit_range_deg": [-30.0, 30.0], "smoothing": None}
    here = load_fit(
        project / "resources/polars/naca0015_re700000_sheldahl1981.csv",
        {
            **spec,
            "cd_friction": None,
        },
    )
    there = read_fit(project / results / "fit.npz")
    for name in ("cl_spline", "ks_spline"):
        np.testing.assert_array_equal(getattr(there, name).c, getattr(here, name).c)
