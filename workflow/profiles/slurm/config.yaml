# SLURM cluster execution: `snakemake --profile workflow/profiles/slurm`
# (needs `pip install snakemake-executor-plugin-slurm`). Resources per rule below; the rules'
# own `resources:` give the defaults. The CFD rules take their threads (and OpenFOAM's
# numberOfSubdomains) from the single config key cfd.processes.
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
  cfd_static:
    runtime: 60
    mem_mb: 3000
  cfd_plunge:
    runtime: 180
    mem_mb: 3000
