# SLURM through snakemake-executor-plugin-slurm:
#   snakemake --workflow-profile profiles/slurm results/table6.csv
# Set your account/partition below (or with --default-resources on the command line).
executor: slurm
jobs: 200
latency-wait: 60
rerun-incomplete: true
# Not 'input': a finished run's dataset is declared only while it exists (a fresh clone has none), so
# its input set may change without its data changing; content is checked instead (rules/common.smk).
rerun-triggers: [mtime, params, software-env, code]
keep-going: true
printshellcmds: true
default-resources:
  slurm_partition: "cpu"
  slurm_account: ""
  mem_mb: 2000
  runtime: 60
  # no cpus_per_task: the plugin then asks for each job's threads (1; --config threads=N for training)
set-threads:
  make_dataset: 1
set-resources:
  make_dataset:
    mem_mb: 2000
    runtime: 30
# Training jobs take threads (`threads`), mem_mb and runtime (`resources`) from config/config.yaml, per scale:
# the paper budgets one core and 8 GB per seed; one of our jobs stays under 2 GB.
