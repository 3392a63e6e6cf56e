# Local runs (picked up automatically by Snakemake): snakemake --cores 2 results/table6.csv
cores: 2
printshellcmds: true
rerun-incomplete: true
# Not 'input': a finished run's dataset is declared only while it exists (a fresh clone has none), so
# its input set may change without its data changing; content is checked instead (rules/common.smk).
rerun-triggers: [mtime, params, software-env, code]
keep-going: true
show-failed-logs: true
