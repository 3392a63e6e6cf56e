"""Rendering: the jinja2 templates in ``workflow/templates`` filled from the statuses, tables and
pictures, into the mkdocs docs folder. Each page's data path is one function below: what it reads
(``evidence``), how its artifact stands (``status``), and what it shows."""

from __future__ import annotations

import shutil
from datetime import datetime, timezone
from pathlib import Path

import jinja2
import pandas as pd

from ipl.analysis.figures import counts_text, verdict_counts
from ipl.analysis.stats import (AGREE_TOLERANCE, DEFAULT_BOOTSTRAP_SEED, DEFAULT_N_RESAMPLES, LATE_STAT_COLUMNS,
                                MAX_HALF_WIDTH, VERDICT_RULE)
from ipl.analysis.tables import (ABOVE, BELOW, CLAIM_RULE, LEVEL, PRECISION_RULE, claim_summary, claim_table,
                                 precision_verdicts)
from ipl.cost import measured_against_projection

from .artifacts import ABLATIONS, ARTIFACTS, FIGURE_CURVES, FIGURES, PICTURES_OF, SUITE_LABELS, at_scale
from .data_sources import data_source_section
from .evidence import (
    EXTERNAL_REGISTRY,
    Evidence,
    distinct_values,
    load_external_registry,
    read_json,
    read_table,
    read_yaml,
    run_datasets,
)
from .findings import load_findings
from .format import (
    MISSING,
    fmt,
    fmt_duration,
    fmt_general,
    fmt_hours,
    fmt_int,
    fmt_pm,
    fmt_signed,
    fmt_steps,
    fmt_when,
    is_missing,
    method_label,
    short_rev,
)
from .hyperparameters import hparam_sources, official_changes, official_code_context
from .provenance import copy_downloads, cost_by_cpu, cpu_label, external_files, versions
from .status import artifact_status, jobs_at_other_scales, run_protocol, scale_description

PAPER_URL = "https://arxiv.org/abs/2305.15363"
FIGURE_ASSETS = "assets/figures"


def environment(templates: Path) -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates)), undefined=jinja2.StrictUndefined,
                             keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True,
                             autoescape=False)
    env.filters.update(num=fmt, pm=fmt_pm, signed=fmt_signed, steps=fmt_steps, int=fmt_int, hours=fmt_hours,
                       duration=fmt_duration, method=method_label, rev=short_rev, missing=is_missing, g=fmt_general, when=fmt_when)
    env.tests["missing"] = is_missing
    env.globals.update(paper_url=PAPER_URL, MISSING=MISSING)
    return env


def _relative(page: str, target: str) -> str:
    """Link from one docs page to another docs path, relative (mkdocs checks these in --strict)."""
    depth = page.count("/")
    return "../" * depth + target


class Pages:
    """Writes pages into the docs folder, each with the context every page shares."""

    def __init__(self, env: jinja2.Environment, out_dir: Path, common: dict):
        self.env, self.out_dir, self.common = env, out_dir, common
        self.written: list[str] = []

    def write(self, page: str, template: str, **context) -> None:
        link = lambda target: _relative(page, target)  # noqa: E731
        text = self.env.get_template(template).render(**self.common, **context, page=page, link=link)
        path = self.out_dir / page
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        self.written.append(page)


def render_site(root: Path, config: dict, templates: Path, out_dir: Path, discrepancies: Path,
                built_utc: str | None = None) -> list[str]:
    """Render every page into ``out_dir`` (the mkdocs docs folder); returns the pages written."""
    root, out_dir, templates = Path(root), Path(out_dir), Path(templates)
    _fresh_docs_folder(out_dir, templates)
    registry = load_external_registry(root)
    evidence = Evidence(root, config)
    statuses = [artifact_status(root, config, evidence, a, registry) for a in ARTIFACTS]
    by_id = {s["id"]: s for s in statuses}
    for status in statuses:
        status["images"] = _copy_images(root, status, out_dir / FIGURE_ASSETS)
        status["other_scale_cells"] = _other_scale_cells(root, status) if status["id"] in ("table6", "table2", "controls") else []
    # Jobs measured at every scale, not only at the one each page shows: what costs what on which CPU.
    measured = statuses + [other for s in statuses for other in jobs_at_other_scales(evidence, config, s)]
    downloads, n_runs = copy_downloads(root, config, statuses, out_dir / "assets" / "downloads", measured)
    pages = Pages(environment(templates), out_dir, _common_context(config, statuses, by_id, registry, built_utc))

    pages.write("index.md", "index.md.j2", verdict_summary=_verdict_summary(statuses),
                campaigns=_campaign_summary(root, statuses))
    for table_id in ("table6", "table2", "controls"):
        _table_page(pages, root, by_id[table_id])
    for table_id in ("table4", "table5"):
        _hyperparameter_page(pages, root, by_id[table_id])
    _precision_page(pages, root, by_id["precision"])
    _table1_page(pages, root, by_id["table1"], discrepancies)
    for fig in FIGURES:
        _figure_page(pages, root, by_id[fig], discrepancies)
    pages.write("official-code.md", "official_code.md.j2", **official_code_context(root, discrepancies, statuses))
    _provenance_page(pages, root, config, statuses, downloads, n_runs, measured)
    return pages.written


def _fresh_docs_folder(out_dir: Path, templates: Path) -> None:
    if out_dir.exists():
        shutil.rmtree(out_dir)
    (out_dir / FIGURE_ASSETS).mkdir(parents=True)
    (out_dir / "assets" / "downloads").mkdir(parents=True)
    shutil.copy(templates / "extra.css", out_dir / "assets" / "extra.css")


def _common_context(config: dict, statuses: list[dict], by_id: dict, registry: dict, built_utc: str | None) -> dict:
    return {"statuses": statuses, "by_id": by_id, "config": config,
            "built_utc": built_utc or datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "scales": {name: scale_description(config, name) for name in config["scales"]},
            "bootstrap": {"seed": DEFAULT_BOOTSTRAP_SEED, "n_resamples": DEFAULT_N_RESAMPLES},
            "verdict_rule": VERDICT_RULE, "tolerance": AGREE_TOLERANCE, "max_half_width": MAX_HALF_WIDTH,
            "scales_text": "; ".join(f"{s['title']}: `{s['scale']}`" for s in statuses if s["done"]),
            "registry_found": bool(registry), "registry_path": EXTERNAL_REGISTRY}


# ------------------------------------------------------------------------------------------------
# Images: the pipeline's figures and pictures, copied at the scale the page shows


def _copy_images(root: Path, status: dict, folder: Path) -> list[dict]:
    """The artifact's figure (PNG + PDF) and pictures that exist at its scale, copied into ``folder``;
    each with its alt text and the command that regenerates it. The figure comes first; a figure
    drawn from the runs that exist is shown only when the full figure is not there."""
    images, scale = [], status["scale"]
    artifact = status["artifact"]
    status["figure"] = False
    if artifact.kind == "figure" and status["exists"]:
        for ext in ("png", "pdf"):
            shutil.copy(root / at_scale(f"results/{artifact.id}.{ext}", scale), folder / f"{artifact.id}.{ext}")
        status["figure"] = True
        images.append({"id": artifact.id, "src": f"{FIGURE_ASSETS}/{artifact.id}.png", "command": status["command"],
                       "file": at_scale(artifact.target, scale), "partial": False,
                       "alt": f"{status['title']}: {status['what']} ({scale} scale)"})
    for picture in status["pictures"]:
        if status["figure"] and picture.id.endswith("_available"):
            continue
        shutil.copy(root / picture.path(scale), folder / f"{picture.id}.png")
        images.append({"id": picture.id, "src": f"{FIGURE_ASSETS}/{picture.id}.png", "alt": picture.alt,
                       "command": picture.command(scale), "file": picture.path(scale),
                       "partial": picture.id.endswith("_available")})
    for other in status.get("other_scales", []):  # e.g. the paper-scale campaign, while it is in progress
        for picture in PICTURES_OF.get(artifact.id, []):
            source = root / picture.path(other)
            if not source.is_file():
                continue
            name = f"{picture.id}-{other}"
            shutil.copy(source, folder / f"{name}.png")
            images.append({"id": name, "src": f"{FIGURE_ASSETS}/{name}.png", "command": picture.command(other),
                           "alt": f"{picture.alt} (at the {other} scale: the runs finished so far)",
                           "file": str(source.relative_to(root)), "partial": True})
    return images


def _campaign_summary(root: Path, statuses: list[dict]) -> list[dict]:
    """Per table with a campaign in progress at another scale (its cells finished so far): how many
    cells have runs, their verdicts, and for Table 6 whether the paper's claim holds in them."""
    found = []
    for status in statuses:
        if status["id"] not in ("table6", "table2"):
            continue
        for at in status["other_scale_cells"]:
            claims = []
            if status["id"] == "table6":
                cells = claim_table(read_table(root, "table6", at["scale"]))
                per_task = claim_summary(cells) if len(cells) else []
                claims = [{"relation": r, "n": sum(task[f"ours_{r}"] for task in per_task)} for r in (ABOVE, LEVEL, BELOW)]
                claims = claims if any(c["n"] for c in claims) else []
            found.append({"title": status["title"], "page": status["page"], "scale": at["scale"],
                          "n_cells": at["n_cells"], "of": at["of"], "counts_text": at["counts_text"],
                          "tasks": [task for task, _ in at["groups"]], "claims": claims})
    return found


def _verdict_summary(statuses: list[dict]) -> list[dict]:
    """Per table compared with the paper: its scale and verdict counts ("quick: 3 agree, …")."""
    return [{"title": s["title"], "page": s["page"], "scale": s["scale"], "counts": s["verdict_counts"],
             "text": f"{s['scale']}: {counts_text(s['verdict_counts'])}"}
            for s in statuses if s.get("verdict_counts") and sum(s["verdict_counts"].values())]


# ------------------------------------------------------------------------------------------------
# Pages


def _table_page(pages: Pages, root: Path, status: dict) -> None:
    """Table 6, Table 2, controls: results/<scale>/<id>.csv, cell by cell, grouped by task."""
    table = read_table(root, status["id"], status["scale"])
    rows = _cell_rows(table) if table is not None else []
    # Table 6 and Table 2 also trained on the authors' released files: both sources side by side.
    data_sources = data_source_section(root, pages.common["config"], status["id"], status["scale"],
                                       status["artifact"].experiments)
    claims = _claims(root, status) if status["id"] == "table6" else []
    costs = _costs(root, pages.common["config"], status)
    datasets = _dataset_report(root, pages.common["config"], status) if status["id"] in ("table6", "table2") else None
    pages.write(status["page"], "table.md.j2", status=status, rows=rows, groups=_group_by_task(rows),
                claims=claims, claim_rule=CLAIM_RULE, costs=costs, dataset_report=datasets,
                protocol=run_protocol(status["runs"]), has_paper=status["id"] != "controls",
                download=f"{status['id']}.csv", findings=load_findings(root, status["id"]),
                data_sources=data_sources, other_scale_cells=status["other_scale_cells"])


def _other_scale_cells(root: Path, status: dict) -> list[dict]:
    """At each other scale with a table (the paper-scale campaign while it runs): its cells that have
    finished runs, grouped by task, with their verdict counts."""
    found = []
    for scale in status["other_scales"]:
        table = read_table(root, status["id"], scale)
        if table is None or "n_seeds" not in table:
            continue
        done = table[table["n_seeds"].fillna(0) > 0]
        if len(done):
            rows = _cell_rows(done)
            # Per task too: the campaign goes task by task, and each task's verdicts are reported when it is done.
            of_task = table.groupby("task").size()
            task_counts = {str(task): f"{len(cells)} of {of_task[task]} cells: "
                           f"{counts_text(verdict_counts(cells['verdict'].astype(str)))}"
                           for task, cells in done.groupby("task")}
            found.append({"scale": scale, "groups": _group_by_task(rows), "n_cells": len(done), "of": len(table),
                          "counts_text": counts_text(verdict_counts(done["verdict"].astype(str))),
                          "task_counts": task_counts})
    return found


def _claims(root: Path, status: dict) -> list[dict]:
    """Table 6's claim checked at the page's scale and at each other scale with a table (the paper-scale
    campaign while it runs): per scale, the per-task summary and the cells."""
    found = []
    for scale in [status["scale"], *status["other_scales"]]:
        table = read_table(root, "table6", scale)
        claims = claim_table(table) if table is not None else None
        if claims is not None and len(claims):
            found.append({"scale": scale, "summary": claim_summary(claims), "cells": claims.to_dict("records")})
    return found


def _costs(root: Path, config: dict, status: dict) -> list[dict]:
    """Per scale the table has runs at: its finished jobs' measured CPU time against bench.json's projection."""
    found = []
    for scale in [status["scale"], *status["other_scales"]]:
        if scale not in config["scales"]:
            continue
        rows = measured_against_projection(config, scale, root, status["artifact"].experiments[0])
        for row in rows:
            row["method_label"] = method_label(row["method"])
        if rows:
            found.append({"scale": scale, "rows": rows})
    return found


def _dataset_report(root: Path, config: dict, status: dict) -> dict | None:
    """results/<scale>/data_blocks.csv and data_labels.csv (rule data_report) for the page's tasks, at
    the page's scale or else another with the files (the scales share the paper-scale datasets)."""
    tasks = config["experiments"][status["artifact"].experiments[0]]["tasks"]
    for scale in [status["scale"], *status["other_scales"]]:
        blocks, labels = read_table(root, "data_blocks", scale), read_table(root, "data_labels", scale)
        if blocks is not None and labels is not None:
            return {"scale": scale, "blocks": blocks[blocks["task"].isin(tasks)].to_dict("records"),
                    "labels": labels[labels["task"].isin(tasks)].to_dict("records")}
    return None


def _precision_page(pages: Pages, root: Path, status: dict) -> None:
    """The precision check: results/<scale>/precision_check.csv, fp32 beside bf16, per method the
    decision it supports, and bf16's measured speed (results/bench/bench.json)."""
    table = read_table(root, "precision_check", status["scale"])
    rows = _cell_rows(table) if table is not None else []
    decisions = precision_verdicts(table).to_dict("records") if table is not None and len(table) else []
    speed = {(u["method"], u["arch"]): u for u in (read_json(root / "results" / "bench" / "bench.json") or {}).get("updates", [])}
    for decision in decisions:
        bench = speed.get((decision["method"], decision["arch"]), {})
        decision["bf16_speedup"] = bench.get("bf16_speedup_vs_fp32_ensemble")
        decision["method_label"] = method_label(str(decision["method"]))
    pages.write(status["page"], "precision.md.j2", status=status, rows=rows, groups=_group_by_task(rows),
                decisions=decisions, protocol=run_protocol(status["runs"]), download="precision_check.csv",
                rule=PRECISION_RULE.format(tolerance=AGREE_TOLERANCE, half=MAX_HALF_WIDTH),
                verdict_counts=verdict_counts(table["verdict"].astype(str)) if table is not None else {})


def _hyperparameter_page(pages: Pages, root: Path, status: dict) -> None:
    """Tables 4 and 5: rendered from the hyperparameter files (results/table4.csv, table5.csv)."""
    table = read_table(root, status["id"])
    pages.write(status["page"], f"{status['id']}.md.j2", status=status,
                rows=table.fillna("").to_dict("records") if table is not None else [],
                columns=list(table.columns) if table is not None else [], download=f"{status['id']}.csv",
                hparams=hparam_sources(), official=official_changes() if status["id"] == "table5" else {})


def _table1_page(pages: Pages, root: Path, status: dict, discrepancies: Path) -> None:
    """Table 1: results/<scale>/table1.csv, or its per-benchmark parts when only those exist."""
    table = read_table(root, "table1", status["scale"])
    if table is None and status["parts"]:
        table = pd.concat([pd.read_csv(root / p) for p in status["parts"]], ignore_index=True)
    rows = _cell_rows(table) if table is not None else []
    pages.write(status["page"], "table1.md.j2", status=status, rows=rows, benchmarks=_table1_sections(rows),
                protocol=run_protocol(status["runs"]), environments=_environment_notes(discrepancies, "table1"),
                downloads=[Path(p).name for p in (["results/table1.csv"] if status["exists"] else status["parts"])])


def _figure_page(pages: Pages, root: Path, status: dict, discrepancies: Path) -> None:
    """Figures 3–6: the figure (or the one drawn from the runs that exist), and for Figure 6 the
    ablation tables results/<scale>/fig6_*.csv."""
    ablations = []
    for name in FIGURE_CURVES[status["id"]] if status["id"].startswith("fig6") else ():
        param, label = ABLATIONS[name]
        table = read_table(root, name, status["scale"])
        if table is not None:  # a table made before it had the last-quarter columns shows them as missing
            table = table.reindex(columns=[*table.columns, *(c for c in LATE_STAT_COLUMNS if c not in table)])
        ablations.append({"name": name, "param": param, "label": label, "metric": _metric_label(table),
                          "rows": _cell_rows(table, (param,)) if table is not None else []})
    pages.write(status["page"], "figure.md.j2", status=status, figure=status["figure"],
                protocol=run_protocol(status["runs"]), ablations=ablations,
                environments=_environment_notes(discrepancies, status["id"]),
                findings=load_findings(root, status["id"]))


def _provenance_page(pages: Pages, root: Path, config: dict, statuses: list[dict], downloads: list[dict],
                     n_runs: int, measured: list[dict]) -> None:
    """Versions, machines, seeds, datasets, external files, cost, downloads and the benchmark."""
    unique_runs = list({r["run_dir"]: r for s in statuses for r in s["runs"] if r["done"]}.values())
    datasets = run_datasets(root, unique_runs)
    for dataset in datasets:
        dataset["artifacts"] = [s["title"] for s in statuses if any(d["path"] == dataset["path"] for d in s["datasets"])]
    bench = read_json(root / "results" / "bench" / "bench.json")
    pages.write("provenance.md", "provenance.md.j2", versions=versions(statuses), downloads=downloads,
                cost_by_cpu=cost_by_cpu(measured),
                datasets=datasets, external=external_files(statuses),
                seeds={s["id"]: distinct_values(s["runs"], lambda r: int(r["seed"])) for s in statuses if s["done"]},
                data_seed=config["data_seed"], n_runs=n_runs,
                bench=bench, bench_cpu=cpu_label(bench["machine"]) if (bench or {}).get("machine", {}).get("cpu_family") else None)


# ------------------------------------------------------------------------------------------------
# Rows of the tables on the pages


def _cell_rows(table: pd.DataFrame, extra_keys=()) -> list[dict]:
    rows = []
    for record in table.to_dict("records"):
        key = [str(record.get(k)) for k in ("task", "method", "arch", "query_size", *extra_keys)]
        record["cell_id"] = "|".join(k if k not in ("nan", "<NA>", "None") else "" for k in key)
        record["method_label"] = method_label(str(record.get("method")))
        rows.append(record)
    return rows


def _group_by_task(rows: list[dict]) -> list[tuple[str, list[dict]]]:
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault(str(row["task"]), []).append(row)
    return list(groups.items())


def _metric_label(table: pd.DataFrame | None) -> str:
    has_metric = table is not None and "metric" in table and table["metric"].notna().any()
    metric = table["metric"].dropna().iloc[0] if has_metric else "success_rate"
    return {"normalised_score": "D4RL normalised score", "success_rate": "success rate (%)"}.get(metric, str(metric))


def _table1_sections(rows: list[dict]) -> list[dict]:
    """Table 1 rows grouped by benchmark, then by dataset (in the table's order)."""
    sections: dict[str, dict] = {}
    for row in rows:
        bench = str(row.get("benchmark"))
        section = sections.setdefault(bench, {"id": bench, "label": SUITE_LABELS.get(bench, bench),
                                              "metric": row.get("metric"), "datasets": {}})
        section["datasets"].setdefault(str(row["task"]), []).append(row)
    return [{**s, "datasets": list(s["datasets"].items())} for s in sections.values()]


def _environment_notes(discrepancies_file: Path, page_id: str) -> list[dict]:
    """Entries of discrepancies.yaml that name this page under ``pages`` (e.g. the evaluation envs)."""
    spec = read_yaml(Path(discrepancies_file)) or {}
    return [item for item in spec.get("discrepancies") or [] if page_id in (item.get("pages") or [])]
