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
  cfd_branch:  # one job of all the branch's angles (cfd.branches.alpha_deg: 12) in turn
    runtime: 2160
    mem_mb: 3000
