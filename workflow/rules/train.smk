# One rule per training job of the plan (ipl.plan.plan_jobs): each declares every member run's own
# outputs, so every run stays addressable by its path. Checkpoints are not outputs, so Snakemake never
# deletes them when a job fails; rerunning the same target resumes from them.

for job in TRAIN_JOBS:

    rule:
        name:
            job.name
        input:
            job_inputs(job),
        output:
            curves=job.curves,
            metas=job.metas,
        log:
            f"results/logs/{SCALE}/train/{job.name}.log",
        benchmark:
            f"results/benchmarks/{SCALE}/train/{job.name}.tsv"
        params:
            command=job.command(sys.executable),
        threads: config.get("threads", 1)
        resources:
            mem_mb=config["resources"]["mem_mb"],
            runtime=job_runtime_minutes(job),
        shell:
            "{params.command} --threads {threads} > {log} 2>&1"
