# ipl-repro: the IPL paper's experiments as one DAG.
#   snakemake --cores 2 results/table6.csv                    (paper scale, the default)
#   snakemake --cores 2 results/table6.csv --config scale=quick
#   snakemake --cores 2 results/fig5.png
#   snakemake --cores 2 results/fig3.png                      (D4RL: fetches its files into resources/ first)
#   snakemake --cores 2 site                                  (the results site, into site_html/)
# Experiments, scales and resources: config/config.yaml.  Profiles: profiles/ (default: used automatically; slurm).

from pathlib import Path

from snakemake.utils import min_version, validate

min_version("9.0")

configfile: "config/config.yaml"

validate(config, "workflow/schemas/config.schema.yaml")

include: "workflow/rules/common.smk"
include: "workflow/rules/data.smk"
include: "workflow/rules/benchmark.smk"
include: "workflow/rules/train.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/current_scale.smk"
include: "workflow/rules/bench.smk"
include: "workflow/rules/site.smk"


onstart:
    # The projected cost of the training jobs about to run (ipl/cost.py; `python -m ipl cost <target>` before).
    from ipl.cost import describe, project

    by_name = {job.name: job for job in TRAIN_JOBS}
    pending = [by_name[j.rule.name] for j in workflow.dag.needrun_jobs() if j.rule.name in by_name]
    if pending:
        print(describe(project(config, pending, Path.cwd()), [workflow.cores or 1], "this invocation"), flush=True)


rule all:
    default_target: True
    input:
        "results/table2.csv",
        "results/table4.csv",
        "results/table5.csv",
        "results/table6.csv",
        "results/controls.csv",
        "results/fig5.png",
        "results/fig6_metaworld.png",


# The D4RL / RoboMimic track: needs the external files (fetched into resources/ first).
rule benchmark_track:
    input:
        "results/table1.csv",
        "results/fig3.png",
        "results/fig4.png",
        "results/fig6.png",
