# The results site: results/ -> jinja2 pages in site/ (mkdocs sources) -> `mkdocs build --strict`
# into site_html/.   snakemake --cores 2 site
import hashlib
import os
from pathlib import Path

from ipl.site.data_sources import official_data_files
from ipl.site.render import ARTIFACTS, EXTERNAL_REGISTRY, missing_data, result_files

SITE_TEMPLATES = "workflow/templates"
ALWAYS = ["results/table4.csv", "results/table5.csv"]  # rendered from the configs: cheap, never trains


def _external_state():
    """Which external files are missing from the resources folder, per benchmark artifact: the pages
    say so, so a fetched (or deleted) file re-renders the site. Never fetches anything."""
    return ";".join(
        f"{a.id}:" + ",".join(f["path"] for f in missing_data(Path.cwd(), config, a.experiments, {})["missing"])
        for a in ARTIFACTS if a.experiments
    )


def _site_results():
    """Every existing result file, at every scale (results/<scale>/...).

    None is declared as an input of the site (only Tables 4 and 5, rendered from the configs): a
    declared result drags its producing jobs into the DAG, and Snakemake reruns them when their
    params or code changed since the result was made (e.g. after a code update), which means
    retraining. The pages read the files and the site rule fingerprints their contents, so it
    rebuilds when a result changes and never trains. A missing file's page says "not yet"."""
    files = result_files(config) + official_data_files(config)  # the Table 6 / 2 pages show both data sources
    return [p for p in files if p not in ALWAYS and os.path.exists(p)]


rule site_pages:
    input:
        results=ALWAYS,
        templates=sorted(str(p) for p in Path(SITE_TEMPLATES).iterdir()),
        renderer=sorted(str(p) for p in Path("ipl/site").glob("*.py")),
        paper="workflow/resources/paper_results.csv",
        discrepancies="workflow/resources/discrepancies.yaml",
        findings="workflow/resources/findings.yaml",  # "what we found" sections (their data: results/diagnostics/)
        hparams=["ipl/configs/metaworld.yaml", "ipl/configs/d4rl.yaml", "ipl/configs/robomimic.yaml"],
        # Where the external files come from (written by the data track; read when present).
        registry=lambda wc: [EXTERNAL_REGISTRY] if os.path.exists(EXTERNAL_REGISTRY) else [],
    output:
        docs=directory("site"),
    params:
        templates=SITE_TEMPLATES,
        results=lambda wc: fingerprint(_site_results()),  # figures.smk
        # The benchmark is shown when it has been run, fingerprinted, not declared: as an input it made
        # Snakemake rerun bench/run.py (minutes, on a busy machine) whenever that script changed.
        bench=lambda wc: fingerprint([p for p in (BENCH_JSON, BENCH_SUMMARY) if os.path.exists(p)]),
        diagnostics=lambda wc: fingerprint(sorted(str(p) for p in Path("results/diagnostics").glob("*/summary.csv"))),
        external=lambda wc: hashlib.sha256(_external_state().encode()).hexdigest(),
    log:
        "results/logs/site/pages.log",
    script:
        "../scripts/render_site.py"


rule site:
    input:
        docs="site",
        mkdocs="mkdocs.yml",
    output:
        directory("site_html"),
    log:
        "results/logs/site/mkdocs.log",
    shell:
        "NO_MKDOCS_2_WARNING=1 {PYTHON} -m mkdocs build --strict --config-file {input.mkdocs}"
        " --site-dir {output} > {log} 2>&1"
