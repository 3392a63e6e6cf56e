# External files of the D4RL / RoboMimic track (and, with data_source: official, the IPL authors'
# MetaWorld preference files): each is an output fetched from its public source
# (ipl/data/external_files.yaml) into the resources folder, then checked against its SHA-256 before
# any job reads it. Fetching runs on the machine that runs Snakemake (a cluster's login node has the
# network its compute nodes may lack) and before training (priority), so a file that is absent and
# cannot be fetched stops the DAG with a message naming it, its URL and where to put it.
#
# A download the project holds no SHA-256 for is refused unless `benchmark.allow_unpinned` is set. A
# file the user put into the resources folder by hand is theirs: if the project has no SHA-256 for
# it, its digest is pinned in resources/SHA256SUMS.local on first use (with a warning) and every
# later run checks it against that; a file the project does have a SHA-256 for must match it.
RESOURCES = config["benchmark"]["resources"].rstrip("/")
ALLOW_UNPINNED = "--allow-unpinned" if config["benchmark"].get("allow_unpinned") else ""
EXTERNAL = r"(d4rl|robomimic|preference_transformer|metaworld_official)/.+"

localrules:
    fetch_external,
    verify_external,


rule fetch_external:
    output:
        f"{RESOURCES}/{{relpath}}",
    wildcard_constraints:
        relpath=EXTERNAL,
    priority: 100
    log:
        "results/logs/fetch/{relpath}.log",
    shell:
        "{PYTHON} -m ipl fetch {wildcards.relpath:q} --resources {RESOURCES:q} {ALLOW_UNPINNED} 2>&1 | tee {log:q}"


rule verify_external:
    input:
        f"{RESOURCES}/{{relpath}}",
    output:
        "results/data/verified/{relpath}.sha256",
    wildcard_constraints:
        relpath=EXTERNAL,
    priority: 100
    log:
        "results/logs/verify/{relpath}.log",
    shell:
        "{PYTHON} -m ipl fetch {wildcards.relpath:q} --resources {RESOURCES:q} --allow-unpinned --no-download"
        " --record {output:q} 2>&1 | tee {log:q}"
