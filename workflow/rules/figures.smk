# Figures from the long-format curves (seaborn, mean ± 1 std over seeds).
# Figures 3, 4 and the full Figure 6 need the D4RL / RoboMimic files (config `benchmark:`), which the
# DAG fetches into the resources folder first; Figure 6's MetaWorld panels alone need none of them.
import functools
import hashlib
from pathlib import Path


rule fig3:
    input:
        f"{OUT}/curves/fig3.csv",
    output:
        png=f"{OUT}/fig3.png",
        pdf=f"{OUT}/fig3.pdf",
    log:
        f"{LOGS}/figures/fig3.log",
    script:
        "../scripts/make_figure.py"


rule fig4:
    input:
        f"{OUT}/curves/fig4.csv",
    output:
        png=f"{OUT}/fig4.png",
        pdf=f"{OUT}/fig4.pdf",
    log:
        f"{LOGS}/figures/fig4.log",
    script:
        "../scripts/make_figure.py"


rule fig5:
    input:
        f"{OUT}/curves/table2.csv",
    output:
        png=f"{OUT}/fig5.png",
        pdf=f"{OUT}/fig5.pdf",
    log:
        f"{LOGS}/figures/fig5.log",
    script:
        "../scripts/make_figure.py"


rule fig6:
    input:
        f"{OUT}/curves/fig6_lambda.csv",
        f"{OUT}/curves/fig6_reward_steps.csv",
        f"{OUT}/curves/fig6_d4rl_lambda.csv",
        f"{OUT}/curves/fig6_d4rl_reward_steps.csv",
    output:
        png=f"{OUT}/fig6.png",
        pdf=f"{OUT}/fig6.pdf",
    log:
        f"{LOGS}/figures/fig6.log",
    script:
        "../scripts/make_figure.py"


rule fig6_metaworld:
    input:
        f"{OUT}/curves/fig6_lambda.csv",
        f"{OUT}/curves/fig6_reward_steps.csv",
    output:
        png=f"{OUT}/fig6_metaworld.png",
        pdf=f"{OUT}/fig6_metaworld.pdf",
    log:
        f"{LOGS}/figures/fig6_metaworld.log",
    script:
        "../scripts/make_figure.py"


# ------------------------------------------------------------------------------------------------
# Pictures for the site, drawn from whatever results exist at this scale:
#   snakemake --cores 2 pictures --config scale=quick       (or one: results/quick/table6_curves.png)
# Like the site, a picture declares no result as an input: a declared curve file drags its training
# jobs into the DAG, which rerun when their code or params changed. The files are read and their
# contents fingerprinted, so a picture is redrawn when its data change, and drawing never trains.
# Each picture: the result files it is drawn from (those that exist are used) ...
PICTURE_SOURCES = {
    "table6_curves": ["curves/table6.csv", "table6.csv"],
    "table2_curves": ["curves/table2.csv", "table2.csv"],
    "controls_curves": ["curves/controls.csv"],
    "precision_curves": ["curves/precision_check.csv"],
    "paper_vs_ours": ["table6.csv", "table2.csv", "table1.csv", "table1_d4rl.csv", "table1_robomimic.csv"],
}
# ... or, for a figure drawn from the runs that exist, the experiments whose finished runs it reads
# (their curve.csv files, so a campaign in pieces shows its pieces before any curves file exists).
PICTURE_RUNS = {
    "fig5_available": ["table2"],
    "fig6_metaworld_available": ["fig6_lambda", "fig6_reward_steps"],
    "fig6_available": ["fig6_lambda", "fig6_reward_steps", "fig6_d4rl_lambda", "fig6_d4rl_reward_steps"],
}
PICTURE_NAMES = [*PICTURE_SOURCES, *PICTURE_RUNS]
from ipl.site.artifacts import PICTURES  # the site shows each picture on its artifact's page

if set(PICTURE_NAMES) != {p.id for p in PICTURES}:
    raise ValueError("workflow/rules/figures.smk pictures and ipl.site.artifacts.PICTURES disagree")
# A table's curves must exist for its picture; the chart needs Table 6.
PICTURE_NEEDS_FIRST = ("table6_curves", "table2_curves", "controls_curves", "precision_curves", "paper_vs_ours")


@functools.lru_cache(maxsize=None)
def finished_records(experiment):
    """The experiment's runs at this scale that finished (curve.csv and meta.json written)."""
    done = lambda r: os.path.exists(r["path"]) and os.path.exists(os.path.join(os.path.dirname(r["path"]), "meta.json"))  # noqa: E731
    return tuple(r for r in experiment_records(config, experiment, SCALE) if done(r))


def picture_records(picture):
    return [r for experiment in PICTURE_RUNS.get(picture, ()) for r in finished_records(experiment)]


def picture_sources(picture):
    if picture in PICTURE_RUNS:
        return [r["path"] for r in picture_records(picture)]
    return [f"{OUT}/{name}" for name in PICTURE_SOURCES[picture] if os.path.exists(f"{OUT}/{name}")]


def picture_possible(picture):
    """Whether `pictures` draws it: its data exist, and for a figure from the runs that exist, the
    full figure does not (the site shows the full one then)."""
    if picture in PICTURE_RUNS and os.path.exists(f"{OUT}/{picture.removesuffix('_available')}.png"):
        return False
    sources = picture_sources(picture)
    if picture in PICTURE_NEEDS_FIRST:
        return f"{OUT}/{PICTURE_SOURCES[picture][0]}" in sources
    return bool(sources)


def fingerprint(paths):
    """Content hash of files read but not declared, so a rule still reruns when they change."""
    digest = hashlib.sha256()
    for path in sorted(paths):
        digest.update(path.encode() + b"\0" + Path(path).read_bytes())
    return digest.hexdigest()


def planned_runs(picture):
    """Experiment -> number of runs the config plans at this scale (a partial figure names the gap)."""
    return json.dumps({e: len(experiment_records(config, e, SCALE)) for e in PICTURE_RUNS.get(picture, ())})


rule picture:
    output:
        f"{OUT}/{{picture}}.png",
    wildcard_constraints:
        picture="|".join(PICTURE_NAMES),
    params:
        sources=lambda wc: picture_sources(wc.picture),
        contents=lambda wc: fingerprint(picture_sources(wc.picture)),
        planned=lambda wc: planned_runs(wc.picture),
        records=lambda wc: json.dumps(picture_records(wc.picture)),
        scale=SCALE,
        folder=OUT,
    log:
        f"{LOGS}/figures/{{picture}}.log",
    localrule: True
    script:
        "../scripts/make_picture.py"


rule pictures:
    input:
        lambda wc: [f"{OUT}/{p}.png" for p in PICTURE_NAMES if picture_possible(p)],
