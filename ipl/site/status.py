"""One status-matrix row per artifact: at which scale it exists, how many of its runs finished,
when, from which revision, at what cost, and its state (reproduced / <scale> scale / partial / not yet).
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pandas as pd

from ipl.analysis.figures import counts_text, verdict_counts
from ipl.config import ConfigError, load_hparams
from ipl.data.official_metaworld import SITE_NOTE as OFFICIAL_DATA_NOTE
from ipl.plan import scale_schedule, suite_of

from .artifacts import PICTURES_OF, SUITE_LABELS, Artifact, at_scale, scale_order
from .evidence import (
    Evidence,
    artifact_cost,
    curves_meta,
    distinct_values,
    missing_data,
    read_table,
    run_datasets,
)
from .format import method_label


def scales_with_results(root: Path, config: dict, artifact: Artifact) -> list[str]:
    """The scales (best first, ``scale_order``) at which any of the artifact's result files or curves exists."""
    files = [*artifact.outputs, *artifact.parts, *(f"results/curves/{e}.csv" for e in artifact.experiments)]
    return [s for s in scale_order(config) if any((root / at_scale(f, s)).is_file() for f in files)]


def artifact_scale(root: Path, config: dict, artifact: Artifact, evidence: Evidence | None = None) -> str | None:
    """The scale whose results the artifact's page shows: the best scale whose runs are all finished,
    else the best at which any of its files exists (a campaign in progress at the paper's scale does
    not hide a complete quick table; its pictures are shown beside it); None when there are none."""
    found = scales_with_results(root, config, artifact)
    if evidence is not None:
        variant = config.get("variant", "paper")
        for scale in found:
            runs = evidence.runs(artifact.experiments, scale, variant) if scale in config["scales"] else []
            if runs and all(r["done"] for r in runs):
                return scale
    return found[0] if found else None


def scale_description(config: dict, scale: str, suites=("metaworld",)) -> dict:
    """What a scale means for the given suites, and how it departs from the paper's protocol.

    MetaWorld uses the scale's own schedule and regenerated datasets; D4RL and RoboMimic use
    ``scales.<scale>.suites.<suite>`` (``ipl.plan.scale_schedule``) on the external datasets."""
    spec = config["scales"].get(scale)
    if spec is None:
        return {"name": scale, "level": "warning", "summary": f"scale '{scale}' is not in config/config.yaml",
                "departures": []}
    suites = list(dict.fromkeys(suites)) or ["metaworld"]
    several = len(suites) > 1
    summaries, departures = [], []
    for suite in suites:
        summary, departed = _suite_scale(config, scale, suite)
        prefix = f"{SUITE_LABELS.get(suite, suite)}: " if several else ""
        summaries.append(prefix + summary)
        departures += [prefix + d for d in departed]
    level = {"paper": "success", "smoke": "danger"}.get(scale, "warning")
    return {"name": scale, "level": level, "summary": "; ".join(summaries), "departures": departures}


def _suite_scale(config: dict, scale: str, suite: str) -> tuple[str, list[str]]:
    spec = scale_schedule(config, scale, suite)
    horizon = f"up to {spec['max_episode_steps']} steps" if spec.get("max_episode_steps") \
        else "up to the environment's own horizon"
    summary = (f"{spec['steps']:,} gradient steps per run, seeds {', '.join(map(str, spec['seeds']))}, "
               f"evaluation every {spec['eval_every']:,} steps with {spec['eval_episodes']} episodes of {horizon}")
    benchmark = suite != "metaworld"
    if benchmark:
        summary += ", on the published datasets with Preference Transformer's human labels"
    else:
        data = config["scales"][scale]["data"]
        summary += (f"; datasets of 4 × {data['episodes_per_block']} episodes × {data['episode_length']} steps "
                    f"with a {data['pool_size']:,}-pair pool (profile '{data['profile']}')")
    departures = []
    if "paper" in config["scales"] and scale != "paper":
        paper = scale_schedule(config, "paper", suite)
        for key, label in (("steps", "steps"), ("eval_episodes", "evaluation episodes"),
                           ("max_episode_steps", "episode length")):
            if spec.get(key) != paper.get(key):
                show = lambda v: f"{v:,}" if isinstance(v, int) else "the environment's horizon"  # noqa: E731
                departures.append(f"{label} {show(spec.get(key))} (paper: {show(paper.get(key))})")
        if len(spec["seeds"]) != len(paper["seeds"]):
            departures.append(f"{len(spec['seeds'])} seeds (paper: {len(paper['seeds'])})")
        if spec.get("batch_pairs", paper.get("batch_pairs")) != paper.get("batch_pairs"):
            tables = paper.get("batch_pairs") or load_hparams(suite)["common"]["data"]["batch_pairs"]
            departures.append(f"batches of {spec['batch_pairs']} preference pairs (paper: {tables})")
        if not benchmark:
            if config["scales"][scale]["data"] != config["scales"]["paper"]["data"]:
                departures.append("smaller datasets than the paper's")
            # D4RL has no success to stop at, and a RoboMimic episode ends at its success anyway.
            if spec.get("stop_on_success", False) != paper.get("stop_on_success", False):
                departures.append("evaluation episodes end at the first success" if spec.get("stop_on_success")
                                  else "evaluation episodes run their full length")
    return summary, departures


def artifact_suites(config: dict, artifact: Artifact) -> list[str]:
    suites = []
    for experiment in artifact.experiments:
        try:
            suite = suite_of(config["experiments"][experiment]["hparams"])
        except (KeyError, ConfigError, OSError):
            continue
        if suite not in suites:
            suites.append(suite)
    return suites


def _command(artifact: Artifact, scale: str | None, variant: str | None) -> str:
    settings = []
    if scale:
        settings.append(f"scale={scale}")
    if variant and variant != "paper":
        settings.append(f"variant={variant}")
    return f"snakemake --cores 2 {artifact.target}" + (f" --config {' '.join(settings)}" if settings else "")


def artifact_status(root: Path, config: dict, evidence: Evidence, artifact: Artifact,
                    registry: dict | None = None) -> dict:
    """Every field of one status-matrix row, and the run details its page shows."""
    root = Path(root)
    located = artifact_scale(root, config, artifact, evidence) if artifact.kind != "hyperparameters" else None
    info = {"artifact": artifact, "id": artifact.id, "title": artifact.title, "what": artifact.what,
            "page": artifact.page, "exists": all((root / at_scale(o, located)).is_file() for o in artifact.outputs),
            "files": [at_scale(o, located) for o in artifact.outputs],
            "scale": None, "variant": None, "runs": [], "done": 0, "planned": 0, "finished": None,
            "revisions": [], "cost": None, "datasets": [], "jobs": [], "verdicts": None, "note": None,
            "scale_info": None, "data": {"files": [], "missing": [], "resources": None}, "parts": [],
            "verdict_counts": None, "pictures": [],
            # Other scales with results (not smoke), shown beside the main one: e.g. the paper-scale
            # campaign's pictures while it is in progress.
            "other_scales": [s for s in (scales_with_results(root, config, artifact)
                                         if artifact.kind != "hyperparameters" else []) if s not in (located, "smoke")]}
    if artifact.not_yet:
        info.update(state="not yet", reason=artifact.not_yet, command=_command(artifact, None, None))
        return info
    if artifact.kind == "hyperparameters":
        info.update(state="rendered" if info["exists"] else "not yet",
                    reason=None if info["exists"] else "not rendered yet",
                    command=_command(artifact, None, None),
                    note="rendered from the hyperparameter files the jobs read (ipl/configs/*.yaml)")
        return info

    data = missing_data(root, config, artifact.experiments, registry)
    info["data"] = data
    parts = [at_scale(p, located) for p in artifact.parts if (root / at_scale(p, located)).is_file()]
    info["parts"] = parts
    curves = curves_meta(root, artifact.experiments[0], located)
    table = None
    if artifact.target.endswith(".csv"):
        table = read_table(root, Path(artifact.target).stem, located)
        if table is None and parts:
            table = pd.concat([pd.read_csv(root / p) for p in parts], ignore_index=True)
    # Nothing at any scale yet: the page describes what the configured scale would run.
    scale = located or config["scale"]
    variant = evidence.pick_variant(artifact.experiments, scale, curves.get("variant")) \
        if scale in config["scales"] else config.get("variant", "paper")
    runs = evidence.runs(artifact.experiments, scale, variant) if scale in config["scales"] else []
    done = [r for r in runs if r["done"]]
    jobs = evidence.jobs_of(done, scale, variant) if done else []
    datasets = run_datasets(root, done)
    finished = sorted(str(v) for v in distinct_values(runs, lambda r: r["meta"]["finished_utc"]) if v)
    revisions = Counter(r["meta"].get("git_revision") for r in done)
    info.update(scale=scale, variant=variant, runs=runs, done=len(done), planned=len(runs),
                finished=finished[-1] if finished else None, first_finished=finished[0] if finished else None,
                revisions=revisions.most_common(), jobs=jobs, datasets=datasets,
                cost=artifact_cost(jobs, datasets), command=_command(artifact, scale, variant),
                scale_info=scale_description(config, scale, artifact_suites(config, artifact))
                if scale in config["scales"] else None)
    if info["scale_info"] and curves.get("data_source") == "official":  # trained on the authors' v2 files
        info["scale_info"]["summary"] += OFFICIAL_DATA_NOTE
    if table is not None and "verdict" in table and artifact.in_paper:  # the precision check's verdicts are not the paper's
        info["verdicts"] = dict(Counter(table["verdict"].astype(str)))
        info["verdict_counts"] = verdict_counts(table["verdict"].astype(str))
    info["pictures"] = [p for p in PICTURES_OF.get(artifact.id, []) if (root / p.path(scale)).is_file()]
    info.update(_state(info, artifact, parts, len(done), len(runs), _no_data_reason(data)))
    return info


def jobs_at_other_scales(evidence: Evidence, config: dict, status: dict) -> list[dict]:
    """The training jobs of an artifact's finished runs at the scales its page does not show (the
    precision check's page shows the quick scale; its paper-scale jobs were measured too), each scale as
    a status-like ``{"id", "scale", "jobs"}`` for the cost-by-CPU table and jobs.csv."""
    found = []
    for scale in status["other_scales"]:
        if scale not in config["scales"]:
            continue
        variant = evidence.pick_variant(status["artifact"].experiments, scale)
        done = [r for r in evidence.runs(status["artifact"].experiments, scale, variant) if r["done"]]
        if done:
            found.append({"id": status["id"], "scale": scale, "jobs": evidence.jobs_of(done, scale, variant)})
    return found


def _state(info: dict, artifact: Artifact, parts: list[str], done: int, planned: int, no_data: str | None) -> dict:
    """The status-matrix state and its reason. "reproduced" only at the paper's protocol, with every
    run finished and, for a table compared with the paper, every compared cell agreeing."""
    drawn = [p for p in info["pictures"] if p.id.endswith("_available")]
    if not info["exists"] and parts:
        return {"state": "partial", "reason": f"only {', '.join(f'`{p}`' for p in parts)} so far"
                + (f"; {no_data}" if no_data else "")}
    if not info["exists"] and drawn:
        return {"state": "partial", "reason": f"drawn from the {done} of {planned} runs that exist"
                f" (`{drawn[0].path(info['scale'])}`)" + (f"; {no_data}" if no_data else "")}
    if not info["exists"]:
        return {"state": "not yet", "reason": no_data or "not run yet"}
    if done < planned:
        return {"state": "partial", "reason": f"{planned - done} of {planned} runs are missing"}
    scale = info["scale"]
    if scale != "paper":
        # Complete, but not at the paper's protocol: never called "reproduced" (smoke: numbers mean nothing).
        return {"state": f"{scale} scale", "reason": "smoke run: exercises the code, its numbers mean nothing"
                if scale == "smoke" else f"at the {scale} scale, not the paper's protocol"}
    counts = info.get("verdict_counts") or {}
    if sum(counts.values()) and counts.get("agrees") != sum(counts.values()):
        return {"state": "paper scale", "reason": f"at the paper's protocol; {counts_text(counts)}"}
    return {"state": "reproduced", "reason": None}


def _no_data_reason(data: dict) -> str | None:
    missing = data["missing"]
    if not missing:
        return None
    return (f"data not available to the machine that built this site: {len(missing)} of {len(data['files'])} "
            f"external file{'s' if len(data['files']) != 1 else ''} missing from `{data['resources']}/`")


def run_protocol(runs: list[dict]) -> dict:
    """What the finished runs actually did, from their meta.json and config.yaml."""
    done = [r for r in runs if r["done"]]
    join = lambda values: ", ".join(str(v) for v in values) if values else "—"
    return {
        "tasks": join(distinct_values(done, lambda r: r["task"])),
        "methods": join(distinct_values(done, lambda r: f"{method_label(r['method'])} {r['arch']}")),
        "query_sizes": join(sorted(distinct_values(done, lambda r: int(r["query_size"])))),
        "seeds": join(sorted(distinct_values(done, lambda r: int(r["seed"])))),
        "steps": join([f"{int(v):,}" for v in distinct_values(done, lambda r: r["meta"]["steps"]) if v is not None]),
        "eval_every": join([f"{int(v):,}" for v in distinct_values(done, lambda r: r["config"]["schedule"]["eval_every"])
                            if v is not None]),
        "eval_episodes": join(distinct_values(done, lambda r: r["config"]["schedule"]["eval_episodes"])),
        "episode_steps": join(distinct_values(done, lambda r: r["config"]["eval"]["max_episode_steps"])),
        "stop_on_success": any(r["meta"].get("eval_stop_on_success") for r in done),
        "n_runs": len(done),
        "ensemble_members": join(sorted(distinct_values(done, lambda r: r["meta"].get("ensemble_members")),
                                        key=lambda v: (v is None, v))),
    }

