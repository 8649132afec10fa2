# Local execution (Snakemake loads this workflow profile by default).
cores: 2
printshellcmds: true
rerun-triggers: [mtime, params, input, code]
# after a crash, redo the outputs a killed job left incomplete instead of stopping on them
rerun-incomplete: true
