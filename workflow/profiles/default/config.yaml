# Local execution (Snakemake loads this workflow profile by default).
cores: 2
printshellcmds: true
rerun-triggers: [mtime, params, input, code]
