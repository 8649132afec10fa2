"""The cluster path for real: a one-node Slurm on this machine (Debian's
slurm-wlm 22.05: munged, slurmctld and slurmd on localhost) runs part of the .test workflow
through ``--profile workflow/profiles/slurm`` and snakemake-executor-plugin-slurm, twice:

* **without an accounting database** (a plain slurm-wlm): ``sacct`` answers "Slurm accounting
  storage is disabled", so the plugin's job status comes from ``squeue``
  (``--slurm-status-command squeue``, reliable with ``MinJobAge`` a day) and no account is
  guessed (``--slurm-no-account``);
* **with one** (Debian's slurmdbd on a MariaDB of the test's own, on localhost): the profile as
  it is, the plugin's defaults: job states from ``sacct``, the account from ``sacctmgr``.  The
  cluster, an account and root's association are registered first; slurmctld needs the
  database up before it starts (it takes the cluster's TRES from it), and the clients reach
  slurmdbd through the munge socket named by ``AccountingStoragePass``.

Either way, the plugin clears every ``SLURM_*`` variable inside a job before it calls ``srun``,
the ``SLURM_CONF`` of a configuration elsewhere with them: the configuration must sit at Slurm's
default path, ``/etc/slurm/slurm.conf`` (and slurmdbd's beside it).  The fixture writes them
there only if there are none (and removes them afterwards); a machine with a Slurm of its own
skips this test.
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

ROOT = Path(__file__).resolve().parents[1]
SLURM_CONF = Path("/etc/slurm/slurm.conf")
SLURMDBD_CONF = SLURM_CONF.with_name("slurmdbd.conf")  # slurmdbd reads it beside slurm.conf
MARKER = "# rom-local: a one-node test cluster of tests/test_slurm.py"
DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo")
# the accounting database: Debian's slurmdbd on MariaDB
ACCOUNTING = ("slurmdbd", "sacct", "sacctmgr", "mariadbd", "mariadb-install-db", "mariadb")
HAVE_SLURM = all(shutil.which(d) or Path(f"/usr/sbin/{d}").exists() for d in DAEMONS)
HAVE_ACCOUNTING = all(shutil.which(d) or Path(f"/usr/sbin/{d}").exists() for d in ACCOUNTING)
POLAR_SET = "naca0015_re7e5_sheldahl"
PORTS = {"slurmctld": 16817, "slurmd": 16818, "slurmdbd": 16819, "mariadb": 16830}
NO_ACCOUNTING = ("--slurm-status-command", "squeue", "--slurm-no-account")

if os.environ.get("CI") == "true" and not (HAVE_SLURM and HAVE_ACCOUNTING):
    raise RuntimeError(
        "CI needs Slurm with accounting: `make test` installs Debian's slurm-wlm, munge, slurmdbd "
        "and mariadb-server as root"
    )


def _tool(name: str) -> str:
    return shutil.which(name) or f"/usr/sbin/{name}"


def _memory_mb() -> int:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return int(line.split()[1]) // 1024
    return 4000


def _wait(check, what: str, log: Path | None = None, seconds: int = 60) -> None:
    for _ in range(seconds):
        if check():
            return
        time.sleep(1)
    tail = log.read_text()[-2000:] if log is not None and log.exists() else ""
    pytest.fail(f"{what} did not come up in {seconds} s\n{tail}")


def _start_accounting(d: Path, sock: Path) -> None:
    """A MariaDB of its own (a data directory under ``d``, TCP on localhost only) with the
    accounting database's user, and slurmdbd on it, sharing the cluster's munge socket."""
    db = d / "mariadb"
    subprocess.run(
        [_tool("mariadb-install-db"), f"--datadir={db}", "--user=root", "--skip-test-db"],
        check=True,
        capture_output=True,
    )
    subprocess.Popen(
        [
            _tool("mariadbd"),
            f"--datadir={db}",
            "--user=root",
            f"--socket={d / 'mariadb.sock'}",
            f"--port={PORTS['mariadb']}",
            "--bind-address=127.0.0.1",
            f"--pid-file={d / 'mariadb.pid'}",
            f"--log-error={d / 'log/mariadb.log'}",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    client = [_tool("mariadb"), f"--socket={d / 'mariadb.sock'}"]
    _wait(
        lambda: subprocess.run([*client, "-e", "SELECT 1"], capture_output=True).returncode == 0,
        "MariaDB",
        d / "log/mariadb.log",
    )
    grants = " ".join(
        f"CREATE USER 'slurm'@'{h}' IDENTIFIED BY 'rom-local';"
        f"GRANT ALL ON slurm_acct_db.* TO 'slurm'@'{h}';"
        for h in ("localhost", "127.0.0.1")
    )
    subprocess.run([*client, "-e", grants], check=True)
    SLURMDBD_CONF.write_text(
        f"""{MARKER}
AuthType=auth/munge
AuthInfo=socket={sock}
DbdHost=localhost
DbdPort={PORTS["slurmdbd"]}
SlurmUser=root
LogFile={d / "log/slurmdbd.log"}
PidFile={d / "slurmdbd.pid"}
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort={PORTS["mariadb"]}
StorageUser=slurm
StoragePass=rom-local
StorageLoc=slurm_acct_db
"""
    )
    SLURMDBD_CONF.chmod(0o600)  # slurmdbd refuses a configuration others can read
    subprocess.run([_tool("slurmdbd")], check=True)


def _register(cluster: str) -> None:
    """The cluster, an account and root's association in the accounting database: what the
    plugin's account lookup (``sacctmgr show user … withassoc``) finds."""
    sacctmgr = [_tool("sacctmgr"), "-i"]
    _wait(
        lambda: (
            subprocess.run([*sacctmgr, "add", "cluster", cluster], capture_output=True).returncode
            in (0, 1)
            and subprocess.run(
                [_tool("sacctmgr"), "-n", "show", "cluster", cluster],
                capture_output=True,
                text=True,
            ).stdout.strip()
            != ""
        ),
        "slurmdbd",
    )
    subprocess.run(
        [*sacctmgr, "add", "account", "rom-test", f"Cluster={cluster}", "Description=tests"],
        check=True,
        capture_output=True,
    )
    subprocess.run(
        [*sacctmgr, "add", "user", "root", "Account=rom-test"], check=True, capture_output=True
    )


@pytest.fixture(scope="module", params=["no accounting", "accounting"])
def local_slurm(request, tmp_path_factory):
    """A one-node Slurm, without an accounting database (Debian's plain slurm-wlm: job states
    from squeue) and with one (slurmdbd on MariaDB: the plugin's default, sacct); yields the
    mode.  pytest runs each mode's tests before it starts the next (a module fixture's
    parameters are grouped), so the two never share the ports or /etc/slurm."""
    accounting = request.param == "accounting"
    if not HAVE_SLURM:
        pytest.skip("Slurm not installed (apt-get install slurm-wlm munge)")
    if accounting and not HAVE_ACCOUNTING:
        pytest.skip("no accounting database (apt-get install slurmdbd mariadb-server)")
    if os.geteuid() != 0:
        pytest.skip("starting a Slurm cluster needs root")
    for conf in (SLURM_CONF, SLURMDBD_CONF):
        if conf.exists() and MARKER not in conf.read_text():
            pytest.skip(f"{conf} belongs to a Slurm of this machine; not touching it")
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
    if accounting:
        # the client's munge socket for slurmdbd is AccountingStoragePass, not AuthInfo
        accounting_conf = f"""JobAcctGatherType=jobacct_gather/linux
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStoragePort={PORTS["slurmdbd"]}
AccountingStoragePass={sock}"""
    else:
        accounting_conf = """JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none"""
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
SlurmctldPort={PORTS["slurmctld"]}
SlurmdPort={PORTS["slurmd"]}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
{accounting_conf}
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=86400
NodeName={host} CPUs={os.cpu_count()} RealMemory={_memory_mb() // 2} State=UNKNOWN
PartitionName=compute Nodes=ALL Default=YES MaxTime=INFINITE State=UP
"""
    )
    try:
        if accounting:  # the database first: slurmctld asks it for the cluster's TRES
            _start_accounting(d, sock)
            _register("rom-local")
        subprocess.run([_tool("slurmctld")], check=True)
        subprocess.run([_tool("slurmd")], check=True)

        def idle() -> bool:
            state = subprocess.run(
                ["sinfo", "--noheader", "--format=%t"], capture_output=True, text=True
            ).stdout.strip()
            return state == "idle"

        _wait(idle, "the one-node Slurm", d / "log/slurmctld.log")
        yield request.param
    finally:
        pids = ("slurmd.pid", "slurmctld.pid", "slurmdbd.pid", "mariadb.pid", "munge/munged.pid")
        for pid_file in pids:
            pid = d / pid_file
            if pid.exists():
                try:
                    os.kill(int(pid.read_text().split()[0]), 15)
                except (ProcessLookupError, ValueError):
                    pass
        time.sleep(2)  # the daemons let go of their ports before the next mode starts them
        SLURM_CONF.unlink(missing_ok=True)
        SLURMDBD_CONF.unlink(missing_ok=True)


def _with_account(account: str) -> list[str]:
    """``--default-resources`` with the profile's own defaults and ``slurm_account``: how a
    user of an accounted cluster names their account (the option replaces the profile's list).
    Given, not guessed: plugin 2.8.0 guesses by ``sacct -nu USER -o Account%256 | tail -1``
    split into arguments without a shell, which sacct refuses ("invalid option -- '1'"), so
    the guess never finds one."""
    import yaml

    profile = yaml.safe_load((ROOT / "workflow/profiles/slurm/config.yaml").read_text())
    defaults = {**profile["default-resources"], "slurm_account": account}
    return ["--default-resources", *(f"{k}={v}" for k, v in defaults.items())]


def test_the_slurm_profile_runs_the_test_workflow_on_a_real_slurm(local_slurm, tmp_path):
    """The polar and its fit of the .test configuration, each a Slurm job submitted by the
    plugin through the project's profile; every job completes in Slurm's own record (squeue's
    without accounting, sacct's with it), and the fit the cluster made is the fit this process
    makes from the same polar, to the bit.  With accounting the plugin runs as the profile
    leaves it: job states from sacct, the account looked up by sacctmgr."""
    from rom.polars.fit_file import read_fit
    from rom.polars.fits import load_fit

    project = project_copy(tmp_path / "project")
    results = Path(".test/results") / POLAR_SET  # targets as the workflow names them
    targets = [str(results / "fit.npz")]
    cmd = [
        str(project / ".venv/bin/snakemake"),
        "--profile",
        "workflow/profiles/slurm",
        "--configfile",
        ".test/config/config.yaml",
        # without an accounting database (see the module's docstring): squeue, no account;
        # with one, the account given as a user gives theirs (the profile's defaults kept)
        *(_with_account("rom-test") if local_slurm == "accounting" else NO_ACCOUNTING),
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
    if local_slurm == "accounting":  # job states from sacct, not a fallback to squeue
        assert "using 'squeue' for status queries" not in log, log[-4000:]
    if local_slurm == "accounting":  # sacct's record: state, and the account charged
        jobs = ",".join(submitted)
        ask = [_tool("sacct"), "-X", "-n", "-P", "--format=JobIDRaw,State,Account", "-j", jobs]
    else:
        ask = ["squeue", "--states=all", "--noheader", "--format=%i|%T|"]
    record = subprocess.run(ask, capture_output=True, text=True, check=True).stdout
    rows = [line.split("|") for line in record.split()]
    states = {job: state for job, state, _ in rows}
    if local_slurm == "accounting":
        assert {account for *_, account in rows} == {"rom-test"}, record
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


def test_the_slurm_profile_runs_a_tiny_urans_campaign_under_mpi(local_slurm, tmp_path):
    """The expensive part on the cluster: a static angle and the plunging case started from it
    (the .test tiny campaign's 2°), each a Slurm job of 2 CPUs in which OpenFOAM runs
    decomposed under ``mpirun -np 2`` (``cfd.processes: 2``); sacct records each job completed
    with the 2 CPUs asked for, and the summaries equal those of the same targets run on this
    machine serially, to what the decomposition may change (below)."""
    if local_slurm != "accounting":
        pytest.skip("the jobs' CPUs are read from sacct: run with the accounting database")
    import json

    project = project_copy(tmp_path / "project")
    (project / ".test/config/mpi.yaml").write_text("cfd:\n  processes: 2\n")
    configs = [".test/config/config.yaml", ".test/config/cfd.yaml"]
    targets = ["cfd/tiny/static/a2.json", "cfd/tiny/plunge/a2.json"]
    snakemake = str(project / ".venv/bin/snakemake")
    local = subprocess.run(  # the targets first: --config takes every value after it
        [snakemake, *(f".test/serial/{t}" for t in targets), "--cores", "2", "--configfile",
         *configs, "--config", "results_dir=.test/serial"],
        cwd=project, env=environment(project), capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert local.returncode == 0, (local.stdout + local.stderr)[-4000:]
    cmd = [snakemake, "--profile", "workflow/profiles/slurm", "--configfile", *configs,
           ".test/config/mpi.yaml", *_with_account("rom-test"),
           "--slurm-init-seconds-before-status-checks", "2", "--seconds-between-status-checks",
           "2", "--jobs", "2", *(f".test/results/{t}" for t in targets)]  # fmt: skip
    run = subprocess.run(
        cmd, cwd=project, env=environment(project), capture_output=True, text=True, timeout=900
    )
    log = run.stdout + run.stderr
    assert run.returncode == 0, log[-4000:]
    submitted = re.findall(r"submitted with SLURM jobid (\d+)", log)
    assert len(submitted) == 2, log[-4000:]
    ask = [_tool("sacct"), "-X", "-n", "-P", "--format=JobIDRaw,State,AllocCPUS"]
    record = subprocess.run(
        [*ask, "-j", ",".join(submitted)], capture_output=True, text=True, check=True
    ).stdout
    rows = {job: (state, cpus) for job, state, cpus in (r.split("|") for r in record.split())}
    assert all(rows.get(j) == ("COMPLETED", "2") for j in submitted), (submitted, record)
    cases = project / ".test/results/cfd/tiny/cases"
    for solver_log in ("steady_a2/logs/simpleFoam.log", "plunge_a2_k0.5_aeff3/logs/pimpleFoam.log"):
        text = (cases / solver_log).read_text()
        assert "# mpirun -np 2" in text and "nProcs : 2" in text, solver_log  # decomposed
    mpi, serial = (
        [json.loads((project / d / t).read_text()) for t in targets]
        for d in (".test/results", ".test/serial")
    )
    # the decomposition changes only the linear solvers' path (each processor's own
    # preconditioner), which every converged step forgets: the steady angle agrees to its
    # settling tolerance (2e-3, the change its summary allows), the cycle means to the
    # plunge's periodicity tolerance (5e-3)
    assert abs(mpi[0]["CL"] - serial[0]["CL"]) < 2e-3 and abs(mpi[0]["CD"] - serial[0]["CD"]) < 2e-3
    for key in ("CL_mean", "CD_mean"):
        assert abs(mpi[1][key] - serial[1][key]) < 5e-3, (key, mpi[1][key], serial[1][key])
