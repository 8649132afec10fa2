# Run the URANS campaign on top of config/config.yaml:
#   snakemake --cores 2 --configfile config/cfd_campaign.yaml
# Several hours on 2 cores; resumes where it stopped. On a cluster add
#   --profile workflow/profiles/slurm
cfd:
  enabled: true
