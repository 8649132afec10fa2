# SLURM cluster execution: `snakemake --profile workflow/profiles/slurm`
# (needs `pip install snakemake-executor-plugin-slurm`). Resources per rule below; the rules'
# own `resources:` give the defaults. The CFD rules take their threads (and OpenFOAM's
# numberOfSubdomains) from the single config key cfd.processes.
# A Slurm with an accounting database (slurmdbd): give your account, `slurm_account: NAME`
# under default-resources (the plugin's guess of it fails in 2.8.0). A Slurm without one (a
# plain Debian slurm-wlm): add `--slurm-status-command squeue --slurm-no-account`.
# tests/test_slurm.py runs both on a one-node Slurm.
executor: slurm
jobs: 50
latency-wait: 60
rerun-incomplete: true  # a job killed by the scheduler is redone, not refused
default-resources:
  slurm_partition: "compute"
  runtime: 30
  mem_mb: 2000
set-resources:
  verification:
    runtime: 20
    mem_mb: 4000
  derive:
    runtime: 15
    mem_mb: 4000
  # from the committed campaign's wall times (campaign_cost.csv): the slowest static angle
  # (18 deg, URANS with 10 PIMPLE iterations) took 104 min, the slowest plunging case 42 min
  # for 8 cycles (a run-on to max_cycles doubles it); 1.5 times that, tested
  cfd_static:
    runtime: 180
    mem_mb: 3000
  cfd_plunge:
    runtime: 180
    mem_mb: 3000
  # one job of all the branch's angles (cfd.branches.alpha_deg: 12) in turn. Started from
  # its neighbour's shedding state, an angle past 15 deg can need the 10-iteration retry: the
  # up branch's 16 deg took 169 min of wall time (cfd_cases/reference/coarse/branches/), so 12
  # such angles with the margin of 1.5 need 51 h; 72 h, tested. Where the cluster allows less,
  # a serial job (cfd.processes: 1) stopped at its limit has its solver write first (SLURM's
  # SIGTERM), and the rerun resumes at the first angle without a summary, from where that one
  # stopped; under mpirun the ranks die with mpirun, and the angle resumes from its last
  # scheduled write (5 c/U back at most).
  cfd_branch:
    runtime: 4320
    mem_mb: 3000
