# SLURM through snakemake-executor-plugin-slurm:
#   snakemake --workflow-profile workflow/profiles/slurm results/table6.csv
# Set your account/partition below (or with --default-resources on the command line).
executor: slurm
jobs: 200
latency-wait: 60
rerun-incomplete: true
keep-going: true
printshellcmds: true
default-resources:
  slurm_partition: "cpu"
  slurm_account: ""
  mem_mb: 2000
  runtime: 60
  cpus_per_task: 1
set-threads:
  make_dataset: 1
set-resources:
  make_dataset:
    mem_mb: 2000
    runtime: 30
# Training jobs take threads, mem_mb and runtime from config/config.yaml (`resources`), per scale:
# the paper budgets one core and 8 GB per seed; one of our jobs stays under 2 GB.
