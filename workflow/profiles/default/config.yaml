# Local runs (picked up automatically by Snakemake): snakemake --cores 2 results/table6.csv
cores: 2
printshellcmds: true
rerun-incomplete: true
keep-going: true
show-failed-logs: true
