# The performance benchmark (bench/run.py): ensemble vs naive updates, FLOP rate, evaluation
# speed, projected paper-scale CPU-hours, peak memory. Run it on an otherwise idle machine:
#   snakemake --cores 2 results/bench/bench.json
BENCH_JSON = "results/bench/bench.json"
BENCH_SUMMARY = "results/bench/summary.json"


rule bench:
    input:
        "bench/run.py",
    output:
        BENCH_JSON,
        BENCH_SUMMARY,
    log:
        "results/logs/bench.log",
    threads: 2  # one thread measures; the other core is kept free so the numbers are not contended
    shell:
        "{PYTHON} bench/run.py --out results/bench > {log} 2>&1"
