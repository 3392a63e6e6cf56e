# One MetaWorld dataset per task (and data profile), generated once and shared by every run.


rule make_dataset:
    output:
        "results/data/{profile}/{task}-seed{seed}.h5",
    log:
        "results/logs/data/{profile}/{task}-seed{seed}.log",
    benchmark:
        "results/benchmarks/data/{profile}/{task}-seed{seed}.tsv"
    wildcard_constraints:
        task=r"[a-z\-]+-v3",
        seed=r"\d+",
    params:
        data=lambda wc: next(s["data"] for s in config["scales"].values() if s["data"]["profile"] == wc.profile),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        "{PYTHON} -m ipl make-data --task {wildcards.task} --seed {wildcards.seed} --out {output}"
        " --episodes-per-block {params.data[episodes_per_block]} --episode-length {params.data[episode_length]}"
        " --pool-size {params.data[pool_size]} --no-progress > {log} 2>&1"


# A dataset whose content differs from the one its finished runs recorded (common.smk, job_inputs):
# this stamp is what makes Snakemake retrain them.
rule dataset_changed:
    input:
        "results/data/{profile}/{name}.h5",
    output:
        temp("results/data/{profile}/{name}.h5.changed-{digest}"),
    wildcard_constraints:
        digest=r"[0-9a-f]{16}",
    localrule: True
    shell:
        "echo 'content changed since the runs that read it; they retrain' > {output}"


# What the Table 6 and Table 2 datasets hold: per block, success and return; per query size, label
# balance and how many segments contain a success (ipl/data/report.py). The first check for a task
# whose results differ from the paper.
#   snakemake --cores 2 results/paper/data_blocks.csv --config scale=paper
DATA_REPORT_TASKS = sorted({t for name in ("table6", "table2") if name in config["experiments"]
                            for t in config["experiments"][name]["tasks"]})
DATA_REPORT_QUERY_SIZES = sorted({q for name in ("table6", "table2") if name in config["experiments"]
                                  for q in config["experiments"][name]["query_sizes"]})


rule data_report:
    input:
        [dataset_path(config, SCALE, task) for task in DATA_REPORT_TASKS],
    output:
        blocks=f"{OUT}/data_blocks.csv",
        labels=f"{OUT}/data_labels.csv",
    params:
        query_sizes=DATA_REPORT_QUERY_SIZES,
    log:
        f"{LOGS}/aggregate/data_report.log",
    script:
        "../scripts/data_report.py"
