"""The results site: everything under results/ turned into mkdocs-material page sources.

``render_site`` reads the tables, figures, curves, run folders (``meta.json``, ``config.yaml``) and
Snakemake benchmark files that the pipeline wrote, and renders the jinja2 templates in
``workflow/templates`` into a docs folder; ``mkdocs build --strict`` then turns that into HTML.
It never trains or aggregates: a missing result is shown as "not yet" with the command that makes it,
and, for the benchmark track (D4RL / RoboMimic), with the external files that were not on the machine
that built the site and where they come from (``ipl/data/external_files.yaml``).
"""

from __future__ import annotations

import copy
import json
import math
import platform
import shutil
from collections import Counter
from dataclasses import dataclass
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

import jinja2
import pandas as pd
import yaml

from ipl.analysis.figures import METHOD_LABELS
from ipl.analysis.stats import DEFAULT_BOOTSTRAP_SEED, DEFAULT_N_RESAMPLES
from ipl.analysis.tables import BENCHMARK_LABELS, TABLE1_EXPERIMENTS, format_hyperparameter
from ipl.config import ConfigError, load_hparams, method_hparams
from ipl.plan import (
    experiment_external_files,
    experiment_records,
    missing_external_files,
    plan_jobs,
    scale_schedule,
    suite_of,
)

PAPER_URL = "https://arxiv.org/abs/2305.15363"
MISSING = "missing"
# Where every external file comes from (url, sha256, source per path relative to the resources folder).
EXTERNAL_REGISTRY = "ipl/data/external_files.yaml"
SUITE_LABELS = {"metaworld": "MetaWorld", **BENCHMARK_LABELS}


@dataclass(frozen=True)
class Artifact:
    id: str
    title: str
    what: str
    kind: str  # table | table1 | hyperparameters | figure | planned (not implemented, no page)
    page: str | None = None  # path of the page inside the docs folder
    outputs: tuple[str, ...] = ()  # result files the artifact is (the first is the Snakemake target)
    experiments: tuple[str, ...] = ()  # experiments whose runs produced it
    not_yet: str | None = None  # set when the suite cannot produce it yet
    in_paper: bool = True
    parts: tuple[str, ...] = ()  # result files that each hold part of it (Table 1 per benchmark)

    @property
    def target(self) -> str:
        return self.outputs[0]


FIG6_METAWORLD = ("fig6_lambda", "fig6_reward_steps")
FIG6_D4RL = ("fig6_d4rl_lambda", "fig6_d4rl_reward_steps")
ARTIFACTS = (
    Artifact("table1", "Table 1", "D4RL and RoboMimic with human preferences: IPL vs MR (oracle IQL as a reference)",
             "table1", "tables/table1.md", ("results/table1.csv",), ("fig3", "fig4"),
             parts=("results/table1_d4rl.csv", "results/table1_robomimic.csv")),
    Artifact("table2", "Table 2", "MetaWorld data scaling: MR vs IPL, 5 tasks × 4 query sizes", "table",
             "tables/table2.md", ("results/table2.csv",), ("table2",)),
    Artifact("table4", "Table 4", "Hyperparameters of the D4RL and RoboMimic benchmarks", "hyperparameters",
             "hyperparameters/table4.md", ("results/table4.csv",)),
    Artifact("table5", "Table 5", "Hyperparameters of the MetaWorld experiments", "hyperparameters",
             "hyperparameters/table5.md", ("results/table5.csv",)),
    Artifact("table6", "Table 6", "Parameter efficiency: MR (2×35, 2×64) vs IPL-AWAC (2×64)", "table",
             "tables/table6.md", ("results/table6.csv",), ("table6",)),
    Artifact("fig3", "Figure 3", "D4RL locomotion learning curves (human preferences)", "figure",
             "figures/fig3.md", ("results/fig3.png", "results/fig3.pdf"), ("fig3",)),
    Artifact("fig4", "Figure 4", "RoboMimic learning curves (human preferences)", "figure",
             "figures/fig4.md", ("results/fig4.png", "results/fig4.pdf"), ("fig4",)),
    Artifact("fig5", "Figure 5", "MetaWorld data-scaling learning curves", "figure",
             "figures/fig5.md", ("results/fig5.png", "results/fig5.pdf"), ("table2",)),
    Artifact("fig6", "Figure 6", "Ablations: IPL's λ and MR's reward steps (MetaWorld and D4RL panels)", "figure",
             "figures/fig6.md", ("results/fig6.png", "results/fig6.pdf"), FIG6_METAWORLD + FIG6_D4RL),
    Artifact("fig6_metaworld", "Figure 6, MetaWorld panels", "Ablations on MetaWorld Drawer Open only (no external data)",
             "figure", "figures/fig6_metaworld.md", ("results/fig6_metaworld.png", "results/fig6_metaworld.pdf"),
             FIG6_METAWORLD),
    Artifact("controls", "Controls", "Oracle-reward and zero-reward IQL (not a paper artifact)", "table",
             "tables/controls.md", ("results/controls.csv",), ("controls",), in_paper=False),
)
ARTIFACT_BY_ID = {a.id: a for a in ARTIFACTS}

# Every result file the site reads (the Snakemake rule declares the existing ones as inputs).
RESULT_TABLES = ("table1", "table1_d4rl", "table1_robomimic", "table2", "table4", "table5", "table6", "controls",
                 "fig6_lambda", "fig6_reward_steps", "fig6_d4rl_lambda", "fig6_d4rl_reward_steps")
FIGURES = tuple(a.id for a in ARTIFACTS if a.kind == "figure")
# The curves each figure is drawn from (as in workflow/rules/figures.smk).
FIGURE_CURVES = {a.id: a.experiments for a in ARTIFACTS if a.kind == "figure"}
# The ablation tables of the Figure 6 pages: (experiment = table name, swept key, row label).
ABLATIONS = {
    "fig6_lambda": ("lam", "IPL: λ (MetaWorld)"),
    "fig6_reward_steps": ("reward_steps", "MR: reward steps (MetaWorld)"),
    "fig6_d4rl_lambda": ("lam", "IPL: λ (D4RL)"),
    "fig6_d4rl_reward_steps": ("reward_steps", "MR: reward steps (D4RL)"),
}


# Rendered from the configs, not from runs: the same at every scale, so at the top of results/.
SCALE_FREE = ("results/table4.csv", "results/table5.csv")


def scale_order(config: dict) -> list[str]:
    """The scales an artifact is looked for in, best evidence first: the paper's protocol, then the
    other configured scales in config order, smoke last (it only exercises the code)."""
    names = list(config["scales"])
    return sorted(names, key=lambda s: (s != "paper", s == "smoke", names.index(s)))


def at_scale(path: str, scale: str | None) -> str:
    """results/<name> -> results/<scale>/<name>, where the pipeline writes each scale's results
    (workflow/rules/aggregate.smk); Tables 4 and 5 have no scale."""
    if path in SCALE_FREE or scale is None:
        return path
    return f"results/{scale}/" + path.removeprefix("results/")


def result_files(config: dict) -> list[str]:
    """Every result file the site may read, at every configured scale."""
    names = [f"{name}.csv" for name in RESULT_TABLES if f"results/{name}.csv" not in SCALE_FREE]
    names += [f"{fig}.{ext}" for fig in FIGURES for ext in ("png", "pdf")]
    names += [f"curves/{experiment}.csv" for experiment in config["experiments"]]
    return list(SCALE_FREE) + [f"results/{scale}/{name}" for scale in config["scales"] for name in names]


# ------------------------------------------------------------------------------------------------
# External files (the benchmark track's datasets and preference labels)


def load_external_registry(root: Path) -> dict[str, dict]:
    """``ipl/data/external_files.yaml`` -> {relative path: {url, sha256, source}}; {} if absent or unreadable.

    Read from the results root first (the checkout that built the results), else from the package."""
    for path in (Path(root) / EXTERNAL_REGISTRY, Path(__file__).resolve().parents[1] / "data" / "external_files.yaml"):
        if path.is_file():
            registry = _read_yaml(path)
            break
    else:
        return {}
    if isinstance(registry, dict) and isinstance(registry.get("files"), dict):
        registry = registry["files"]
    if not isinstance(registry, dict):
        return {}
    return {str(k): v for k, v in registry.items() if isinstance(v, dict)}


def resources_dir(root: Path, config: dict) -> Path | None:
    """The resources folder (``benchmark.resources``), relative paths taken from the results root."""
    folder = (config.get("benchmark") or {}).get("resources")
    if not folder:
        return None
    folder = Path(folder)
    return folder if folder.is_absolute() else Path(root) / folder


def missing_data(root: Path, config: dict, experiments, registry: dict | None = None) -> dict:
    """The external files the experiments train on, and those missing from the resources folder
    (``ipl.plan.missing_external_files``, with a relative folder taken from ``root``)."""
    folder = resources_dir(root, config)
    if folder is None:
        return {"files": [], "missing": [], "resources": None}
    located = copy.deepcopy(config)
    located["benchmark"]["resources"] = str(folder)
    registry = load_external_registry(root) if registry is None else registry
    files, missing = [], []
    try:
        for experiment in experiments:
            files += [f for f in experiment_external_files(located, experiment) if f not in files]
            missing += [f for f in missing_external_files(located, experiment) if f not in missing]
    except (ConfigError, KeyError):
        return {"files": [], "missing": [], "resources": config["benchmark"]["resources"]}
    describe = lambda f: {"path": f, "url": (registry.get(f) or {}).get("url"),  # noqa: E731
                          "sha256": (registry.get(f) or {}).get("sha256"),
                          "source": (registry.get(f) or {}).get("source"), "present": f not in missing}
    return {"files": [describe(f) for f in files], "missing": [describe(f) for f in missing],
            "resources": config["benchmark"]["resources"]}


def _missing(value) -> bool:
    if value is None or value is pd.NA:
        return True
    try:
        return math.isnan(float(value))
    except (TypeError, ValueError):
        return False


def fmt(value, digits: int = 1) -> str:
    return MISSING if _missing(value) else f"{float(value):.{digits}f}"


def fmt_pm(mean, std, digits: int = 1) -> str:
    if _missing(mean):
        return MISSING
    return fmt(mean, digits) if _missing(std) else f"{float(mean):.{digits}f} ± {float(std):.{digits}f}"


def fmt_signed(value, digits: int = 1) -> str:
    return "—" if _missing(value) else f"{float(value):+.{digits}f}"


def fmt_steps(value) -> str:
    if _missing(value):
        return "—"
    value = int(value)
    return f"{value / 1000:g}k" if value >= 1000 else str(value)


def fmt_when(value) -> str:
    """ISO timestamp -> "2026-01-31 12:34" (UTC as recorded)."""
    if not value:
        return "—"
    try:
        return datetime.fromisoformat(str(value)).astimezone(timezone.utc).strftime("%Y-%m-%d %H:%M")
    except ValueError:
        return str(value)


def fmt_general(value) -> str:
    return MISSING if _missing(value) else f"{float(value):g}"


def fmt_int(value) -> str:
    return "—" if _missing(value) else f"{int(value):,}"


def fmt_hours(seconds) -> str:
    if _missing(seconds):
        return "—"
    hours = float(seconds) / 3600
    if hours == 0:
        return "0"
    return f"{hours:.3f}" if hours < 0.1 else f"{hours:.2f}" if hours < 10 else f"{hours:.1f}"


def method_label(method: str) -> str:
    return METHOD_LABELS.get(method, method)


def short_rev(revision) -> str:
    if not revision:
        return "unknown"
    base, dirty = (revision[:-6], "-dirty") if revision.endswith("-dirty") else (revision, "")
    return base[:10] + dirty


# ------------------------------------------------------------------------------------------------
# Runs, jobs and costs


def _read_json(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def _read_yaml(path: Path) -> dict | None:
    try:
        return yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError):
        return None


def _benchmark(path: Path) -> dict | None:
    """One Snakemake benchmark TSV -> {seconds, cpu_seconds, max_rss_mb} (summed over repeats)."""
    try:
        table = pd.read_csv(path, sep="\t")
    except (OSError, ValueError, pd.errors.EmptyDataError):
        return None
    number = lambda col: float(pd.to_numeric(table[col], errors="coerce").fillna(0).sum()) if col in table else math.nan
    rss = pd.to_numeric(table.get("max_rss", pd.Series(dtype=float)), errors="coerce")
    return {"seconds": number("s"), "cpu_seconds": number("cpu_time"),
            "max_rss_mb": float(rss.max()) if len(rss) and rss.notna().any() else math.nan}


def data_benchmark_path(dataset: str) -> str:
    """results/data/<profile>/<task>-seed<k>.h5 -> its benchmark file (see workflow/rules/data.smk)."""
    path = Path(dataset)
    return str(Path("results/benchmarks/data") / path.parent.name / f"{path.stem}.tsv")


class Evidence:
    """Runs, jobs and benchmark files under one results root, looked up by (scale, variant)."""

    def __init__(self, root: Path, config: dict):
        self.root = Path(root)
        self.config = config
        self._jobs: dict[tuple, dict[str, object]] = {}
        self._runs: dict[str, dict] = {}
        self._records: dict[tuple, list[dict]] = {}

    def records(self, experiment: str, scale: str, variant: str) -> list[dict]:
        """``experiment_records`` of one experiment, computed once per (scale, variant)."""
        key = (experiment, scale, variant)
        if key not in self._records:
            self._records[key] = experiment_records(self._config_for(variant), experiment, scale)
        return self._records[key]

    def variants(self) -> list[str]:
        if not hasattr(self, "_variants"):
            names = ["paper"]
            for hparams in dict.fromkeys(e["hparams"] for e in self.config["experiments"].values()):
                names += [v for v in (load_hparams(hparams).get("variants") or {}) if v not in names]
            self._variants = names
        return list(self._variants)

    def _config_for(self, variant: str) -> dict:
        config = copy.deepcopy(self.config)
        config["variant"] = variant
        return config

    def run(self, record: dict) -> dict:
        run_dir = record["path"].rsplit("/", 1)[0]
        if run_dir not in self._runs:
            folder = self.root / run_dir
            meta = _read_json(folder / "meta.json")
            done = meta is not None and (folder / "curve.csv").is_file()
            self._runs[run_dir] = {**record, "run_dir": run_dir, "done": done, "meta": meta or {},
                                   "config": _read_yaml(folder / "config.yaml") or {}}
        else:  # a run shared by two experiments: keep the swept value whichever record names it
            cached = self._runs[run_dir]
            cached.update({k: v for k, v in record.items() if cached.get(k) is None and v is not None})
        return self._runs[run_dir]

    def runs(self, experiments, scale: str, variant: str) -> list[dict]:
        seen, runs = set(), []
        for experiment in experiments:
            for record in self.records(experiment, scale, variant):
                run = self.run(record)
                if run["run_dir"] not in seen:
                    seen.add(run["run_dir"])
                    runs.append(run)
        return runs

    def pick_variant(self, experiments, scale: str, hint: str | None = None) -> str:
        """The variant whose runs exist (the curves CSV's ``variant`` column wins when present)."""
        if hint in self.variants():  # a mixed or unknown hint ("paper,official") is ignored
            return hint
        preferred = self.config.get("variant", "paper")
        if preferred in self.variants() and any(r["done"] for r in self.runs(experiments, scale, preferred)):
            return preferred  # without expanding the other variants' plans
        counts = {v: sum(r["done"] for r in self.runs(experiments, scale, v)) for v in self.variants()}
        return max(counts, key=lambda v: (counts[v], v == preferred))

    def jobs_of(self, runs: list[dict], scale: str, variant: str) -> list[dict]:
        key = (scale, variant)
        if key not in self._jobs:
            index = {}
            for job in plan_jobs(self._config_for(variant), scale):
                for run in job.runs:
                    index[run.run_dir] = job
            self._jobs[key] = index
        jobs = {}
        for run in runs:
            job = self._jobs[key].get(run["run_dir"])
            if job is not None and job.name not in jobs:
                bench_path = f"results/benchmarks/{scale}/train/{job.name}.tsv"
                jobs[job.name] = {"name": job.name, "runs": len(job.runs), "benchmark": bench_path,
                                  "cost": _benchmark(self.root / bench_path)}
        return list(jobs.values())


def _cost(jobs: list[dict], datasets: list[dict]) -> dict:
    measured = [j for j in jobs if j["cost"]]
    data_measured = [d for d in datasets if d["cost"]]
    return {
        "jobs": len(jobs), "jobs_measured": len(measured),
        "cpu_seconds": sum(j["cost"]["cpu_seconds"] for j in measured),
        "wall_seconds": sum(j["cost"]["seconds"] for j in measured),
        "datasets": len(datasets), "datasets_measured": len(data_measured),
        "data_cpu_seconds": sum(d["cost"]["cpu_seconds"] for d in data_measured),
    }


def _datasets(root: Path, runs: list[dict]) -> list[dict]:
    found = {}
    for run in runs:
        meta = run["meta"]
        if not meta.get("dataset"):
            continue
        entry = found.setdefault(meta["dataset"], {
            "path": meta["dataset"], "task": meta.get("task"), "seed": meta.get("dataset_seed"),
            "sha256": set(), "runs": 0, "benchmark": data_benchmark_path(meta["dataset"]),
        })
        entry["runs"] += 1
        if meta.get("dataset_sha256"):
            entry["sha256"].add(meta["dataset_sha256"])
    for entry in found.values():
        entry["sha256"] = sorted(entry["sha256"])
        entry["cost"] = _benchmark(root / entry["benchmark"])
    return sorted(found.values(), key=lambda d: d["path"])


def _values(runs: list[dict], getter) -> list:
    """Distinct values over the finished runs, in first-seen order."""
    values = []
    for run in runs:
        if run["done"]:
            try:
                value = getter(run)
            except (KeyError, TypeError):
                value = None
            if value not in values:
                values.append(value)
    return values


# ------------------------------------------------------------------------------------------------
# Artifacts: status and what was run


def _table(root: Path, name: str, scale: str | None = None) -> pd.DataFrame | None:
    path = root / at_scale(f"results/{name}.csv", scale)
    return pd.read_csv(path) if path.is_file() else None


def best_located(root: Path, config: dict, path: str) -> Path:
    """``path`` at the best scale (``scale_order``) where it exists (else at the first scale)."""
    candidates = [root / at_scale(path, scale) for scale in scale_order(config)]
    return next((c for c in candidates if c.is_file()), candidates[0])


def artifact_scale(root: Path, config: dict, artifact: Artifact) -> str | None:
    """The scale whose results the artifact's page shows: the best (``scale_order``) at which any of
    its result files or curves exists; None when there are none at any scale."""
    for scale in scale_order(config):
        files = [*artifact.outputs, *artifact.parts, *(f"results/curves/{e}.csv" for e in artifact.experiments)]
        if any((root / at_scale(f, scale)).is_file() for f in files):
            return scale
    return None


def _curves_meta(root: Path, experiment: str, scale: str | None = None) -> dict:
    """Scale and variant recorded in results/<scale>/curves/<experiment>.csv (if it exists)."""
    path = root / at_scale(f"results/curves/{experiment}.csv", scale)
    if not path.is_file():
        return {}
    columns = [c for c in ("scale", "variant") if c in pd.read_csv(path, nrows=0).columns]
    if not columns:
        return {}
    frame = pd.read_csv(path, usecols=columns)
    return {c: ",".join(sorted(frame[c].dropna().astype(str).unique())) or None for c in columns}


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
    located = artifact_scale(root, config, artifact) if artifact.kind != "hyperparameters" else None
    info = {"artifact": artifact, "id": artifact.id, "title": artifact.title, "what": artifact.what,
            "page": artifact.page, "exists": all((root / at_scale(o, located)).is_file() for o in artifact.outputs),
            "files": [at_scale(o, located) for o in artifact.outputs],
            "scale": None, "variant": None, "runs": [], "done": 0, "planned": 0, "finished": None,
            "revisions": [], "cost": None, "datasets": [], "jobs": [], "verdicts": None, "note": None,
            "scale_info": None, "data": {"files": [], "missing": [], "resources": None}, "parts": []}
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
    curves = _curves_meta(root, artifact.experiments[0], located)
    table = None
    if artifact.target.endswith(".csv"):
        table = _table(root, Path(artifact.target).stem, located)
        if table is None and parts:
            table = pd.concat([pd.read_csv(root / p) for p in parts], ignore_index=True)
    # Nothing at any scale yet: the page describes what the configured scale would run.
    scale = located or config["scale"]
    variant = evidence.pick_variant(artifact.experiments, scale, curves.get("variant")) \
        if scale in config["scales"] else config.get("variant", "paper")
    runs = evidence.runs(artifact.experiments, scale, variant) if scale in config["scales"] else []
    done = [r for r in runs if r["done"]]
    jobs = evidence.jobs_of(done, scale, variant) if done else []
    datasets = _datasets(root, done)
    finished = sorted(str(v) for v in _values(runs, lambda r: r["meta"]["finished_utc"]) if v)
    revisions = Counter(r["meta"].get("git_revision") for r in done)
    info.update(scale=scale, variant=variant, runs=runs, done=len(done), planned=len(runs),
                finished=finished[-1] if finished else None, first_finished=finished[0] if finished else None,
                revisions=revisions.most_common(), jobs=jobs, datasets=datasets,
                cost=_cost(jobs, datasets), command=_command(artifact, scale, variant),
                scale_info=scale_description(config, scale, artifact_suites(config, artifact))
                if scale in config["scales"] else None)
    if table is not None and "verdict" in table:
        info["verdicts"] = dict(Counter(table["verdict"].astype(str)))
    no_data = _no_data_reason(data)
    if not info["exists"] and parts:
        info.update(state="partial", reason=f"only {', '.join(f'`{p}`' for p in parts)} so far"
                    + (f"; {no_data}" if no_data else ""))
    elif not info["exists"]:
        info.update(state="not yet", reason=no_data or "not run yet")
    elif len(done) < len(runs):
        info.update(state="partial", reason=f"{len(runs) - len(done)} of {len(runs)} runs are missing")
    elif scale == "paper":
        info.update(state="reproduced", reason=None)
    else:
        # Complete, but not at the paper's protocol: never called "reproduced" (smoke: numbers mean nothing).
        info.update(state=f"{scale} scale", reason="smoke run: exercises the code, its numbers mean nothing"
                    if scale == "smoke" else f"at the {scale} scale, not the paper's protocol")
    return info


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
        "tasks": join(_values(done, lambda r: r["task"])),
        "methods": join(_values(done, lambda r: f"{method_label(r['method'])} {r['arch']}")),
        "query_sizes": join(sorted(_values(done, lambda r: int(r["query_size"])))),
        "seeds": join(sorted(_values(done, lambda r: int(r["seed"])))),
        "steps": join([f"{int(v):,}" for v in _values(done, lambda r: r["meta"]["steps"]) if v is not None]),
        "eval_every": join([f"{int(v):,}" for v in _values(done, lambda r: r["config"]["schedule"]["eval_every"])
                            if v is not None]),
        "eval_episodes": join(_values(done, lambda r: r["config"]["schedule"]["eval_episodes"])),
        "episode_steps": join(_values(done, lambda r: r["config"]["eval"]["max_episode_steps"])),
        "stop_on_success": any(r["meta"].get("eval_stop_on_success") for r in done),
        "n_runs": len(done),
        "ensemble_members": join(sorted(_values(done, lambda r: r["meta"].get("ensemble_members")),
                                        key=lambda v: (v is None, v))),
    }


# ------------------------------------------------------------------------------------------------
# Page contexts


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


def official_code_context(root: Path, discrepancies_file: Path, statuses: list[dict]) -> dict:
    spec = yaml.safe_load(Path(discrepancies_file).read_text())["discrepancies"]
    hparams = load_hparams("metaworld")
    entries, covered = [], set()
    for item in spec:
        values = []
        for ref in item.get("config") or []:
            method = ref.get("method")
            probe = method or next(iter(hparams["methods"]))  # a common key: any method shows it
            values.append({"method": method_label(method) if method else "all methods", "key": ref["key"],
                           "paper": _dig(method_hparams(hparams, probe, "paper"), ref["key"]),
                           "official": _dig(method_hparams(hparams, probe, "official"), ref["key"])})
            covered.update((m, ref["key"]) for m in ([method] if method else hparams["methods"]))
        entries.append({**item, "values": values})
    # A key the official variant changes that no entry explains is still listed, so none goes unseen.
    unexplained = []
    variant = (hparams.get("variants") or {}).get("official") or {}
    for method in hparams["methods"]:
        paper = method_hparams(hparams, method, "paper")
        official = method_hparams(hparams, method, "official")
        for key in sorted(_flat(official)):
            if _dig(paper, key) != _dig(official, key) and (method, key) not in covered:
                unexplained.append({"method": method_label(method), "key": key,
                                    "paper": _dig(paper, key), "official": _dig(official, key)})
    ran = [{"title": s["title"], "page": s["page"], "variant": s["variant"], "done": s["done"]}
           for s in statuses if s["done"]]
    return {"entries": entries, "unexplained": unexplained, "ran": ran,
            "variant_description": (variant.get("description") or "").strip()}


def _dig(values: dict, dotted: str):
    for part in dotted.split("."):
        if not isinstance(values, dict) or part not in values:
            return None
        values = values[part]
    return values


def _flat(values: dict, prefix: str = "") -> list[str]:
    keys = []
    for key, value in values.items():
        if isinstance(value, dict) and value:
            keys += _flat(value, f"{prefix}{key}.")
        else:
            keys.append(f"{prefix}{key}")
    return keys


def _versions(statuses: list[dict]) -> dict:
    """Package versions and machines of the training runs, and of this site build."""
    runs = {r["run_dir"]: r for s in statuses for r in s["runs"] if r["done"]}.values()
    version_sets = Counter(json.dumps(r["meta"].get("versions") or {}, sort_keys=True) for r in runs)
    machines = Counter(json.dumps({"host": r["meta"].get("host"), "threads": r["meta"].get("threads"),
                                   **(r["meta"].get("machine") or {})}, sort_keys=True) for r in runs)
    build = {"python": platform.python_version()}
    for name in ("ipl-repro", "snakemake", "pandas", "numpy", "scipy", "matplotlib", "seaborn", "jinja2",
                 "mkdocs", "mkdocs-material"):
        try:
            build[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            build[name] = None
    return {
        "training": [(json.loads(v), n) for v, n in version_sets.most_common()],
        "machines": [(json.loads(m), n) for m, n in machines.most_common()],
        "build": build,
        "build_machine": {"platform": platform.platform(), "processor": platform.processor() or platform.machine()},
    }


def _write_run_index(path: Path, statuses: list[dict]) -> int:
    rows = {}
    for status in statuses:
        for run in status["runs"]:
            if not run["done"]:
                continue
            meta = run["meta"]
            row = rows.setdefault(run["run_dir"], {
                "run_dir": run["run_dir"], "artifacts": [], "task": run["task"], "method": run["method"],
                "arch": run["arch"], "variant": meta.get("variant"), "query_size": run["query_size"],
                "seed": run["seed"], "lam": run.get("lam"), "reward_steps": run.get("reward_steps"),
                "steps": meta.get("steps"), "dataset": meta.get("dataset"), "dataset_seed": meta.get("dataset_seed"),
                "dataset_sha256": meta.get("dataset_sha256"), "eval_stop_on_success": meta.get("eval_stop_on_success"),
                "ensemble_members": meta.get("ensemble_members"), "train_seconds": meta.get("train_seconds"),
                "eval_seconds": meta.get("eval_seconds"), "parameters_per_run": meta.get("parameters_per_run"),
                "finished_utc": meta.get("finished_utc"), "git_revision": meta.get("git_revision"),
                "host": meta.get("host"),
            })
            row["artifacts"].append(status["id"])
    frame = pd.DataFrame(list(rows.values()))
    if not frame.empty:
        frame["artifacts"] = frame["artifacts"].map(" ".join)
    frame.to_csv(path, index=False)
    return len(frame)


def _write_job_index(path: Path, statuses: list[dict]) -> None:
    rows = {}
    for status in statuses:
        for job in status["jobs"]:
            cost = job["cost"] or {}
            row = rows.setdefault(job["name"], {
                "job": job["name"], "scale": status["scale"], "artifacts": [], "runs": job["runs"],
                "benchmark": job["benchmark"], "wall_seconds": cost.get("seconds"),
                "cpu_seconds": cost.get("cpu_seconds"), "max_rss_mb": cost.get("max_rss_mb"),
            })
            row["artifacts"].append(status["id"])
    frame = pd.DataFrame(list(rows.values()),
                         columns=["job", "scale", "artifacts", "runs", "benchmark", "wall_seconds", "cpu_seconds",
                                  "max_rss_mb"])
    frame["artifacts"] = frame["artifacts"].map(lambda a: " ".join(a) if isinstance(a, list) else a)
    frame.to_csv(path, index=False)


# ------------------------------------------------------------------------------------------------
# Rendering


def environment(templates: Path) -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates)), undefined=jinja2.StrictUndefined,
                             keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True,
                             autoescape=False)
    env.filters.update(num=fmt, pm=fmt_pm, signed=fmt_signed, steps=fmt_steps, int=fmt_int, hours=fmt_hours,
                       method=method_label, rev=short_rev, missing=_missing, g=fmt_general, when=fmt_when)
    env.tests["missing"] = _missing
    env.globals.update(paper_url=PAPER_URL, MISSING=MISSING)
    return env


def _relative(page: str, target: str) -> str:
    """Link from one docs page to another docs path, relative (mkdocs checks these in --strict)."""
    depth = page.count("/")
    return "../" * depth + target


def render_site(root: Path, config: dict, templates: Path, out_dir: Path, discrepancies: Path,
                built_utc: str | None = None) -> list[str]:
    """Render every page into ``out_dir`` (the mkdocs docs folder); returns the pages written."""
    root, out_dir = Path(root), Path(out_dir)
    if out_dir.exists():
        shutil.rmtree(out_dir)
    (out_dir / "assets" / "figures").mkdir(parents=True)
    (out_dir / "assets" / "downloads").mkdir(parents=True)
    shutil.copy(Path(templates) / "extra.css", out_dir / "assets" / "extra.css")
    env = environment(Path(templates))
    evidence = Evidence(root, config)
    registry = load_external_registry(root)
    statuses = [artifact_status(root, config, evidence, a, registry) for a in ARTIFACTS]
    by_id = {s["id"]: s for s in statuses}
    built_utc = built_utc or datetime.now(timezone.utc).isoformat(timespec="seconds")

    # Downloads: every results CSV, the paper's numbers, and indexes of runs and jobs.
    downloads = []
    # Each file at the best scale it exists at (the one its page shows, see ``artifact_scale``).
    sources = [best_located(root, config, f"results/{name}.csv") for name in RESULT_TABLES]
    sources += [best_located(root, config, f"results/curves/{e}.csv") for e in config["experiments"]]
    for source in sources:
        if source.is_file():
            name = source.name if source.parent.name != "curves" else f"curves-{source.name}"
            shutil.copy(source, out_dir / "assets" / "downloads" / name)
            downloads.append({"name": name, "source": str(source.relative_to(root)), "bytes": source.stat().st_size})
    paper_csv = root / "workflow" / "resources" / "paper_results.csv"
    shutil.copy(paper_csv, out_dir / "assets" / "downloads" / "paper_results.csv")
    downloads.append({"name": "paper_results.csv", "source": "workflow/resources/paper_results.csv",
                      "bytes": paper_csv.stat().st_size})
    bench_json = root / "results" / "bench" / "bench.json"
    if bench_json.is_file():
        shutil.copy(bench_json, out_dir / "assets" / "downloads" / "bench.json")
        downloads.append({"name": "bench.json", "source": "results/bench/bench.json", "bytes": bench_json.stat().st_size})
    n_runs = _write_run_index(out_dir / "assets" / "downloads" / "runs.csv", statuses)
    _write_job_index(out_dir / "assets" / "downloads" / "jobs.csv", statuses)
    downloads.append({"name": "runs.csv", "source": f"generated: one row per finished run ({n_runs})", "bytes": None})
    downloads.append({"name": "jobs.csv", "source": "generated: one row per training job, with its benchmark",
                      "bytes": None})

    figures = {}
    for fig in FIGURES:
        files = {ext: root / at_scale(f"results/{fig}.{ext}", by_id[fig]["scale"]) for ext in ("png", "pdf")}
        if all(f.is_file() for f in files.values()):
            for ext, source in files.items():
                shutil.copy(source, out_dir / "assets" / "figures" / f"{fig}.{ext}")
            figures[fig] = True

    common = {"statuses": statuses, "by_id": by_id, "built_utc": built_utc, "config": config,
              "scales": {name: scale_description(config, name) for name in config["scales"]},
              "bootstrap": {"seed": DEFAULT_BOOTSTRAP_SEED, "n_resamples": DEFAULT_N_RESAMPLES},
              "scales_text": "; ".join(f"{s['title']}: `{s['scale']}`" for s in statuses if s["done"]),
              "registry_found": bool(registry), "registry_path": EXTERNAL_REGISTRY}
    written = []

    def write(page: str, template: str, **context):
        link = lambda target: _relative(page, target)
        text = env.get_template(template).render(**common, **context, page=page, link=link)
        path = out_dir / page
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        written.append(page)

    write("index.md", "index.md.j2")

    for table_id in ("table6", "table2", "controls"):
        status = by_id[table_id]
        table = _table(root, table_id, status["scale"])
        rows = _cell_rows(table) if table is not None else []
        write(status["page"], "table.md.j2", status=status, rows=rows, groups=_group_by_task(rows),
              protocol=run_protocol(status["runs"]), has_paper=table_id != "controls",
              download=f"{table_id}.csv")

    for table_id in ("table4", "table5"):
        status = by_id[table_id]
        table = _table(root, table_id)
        write(status["page"], f"{table_id}.md.j2", status=status,
              rows=table.fillna("").to_dict("records") if table is not None else [],
              columns=list(table.columns) if table is not None else [], download=f"{table_id}.csv",
              hparams=_hparam_sources(), official=_official_changes() if table_id == "table5" else {})

    status = by_id["table1"]
    table = _table(root, "table1", status["scale"])
    if table is None and status["parts"]:
        table = pd.concat([pd.read_csv(root / p) for p in status["parts"]], ignore_index=True)
    rows = _cell_rows(table) if table is not None else []
    write(status["page"], "table1.md.j2", status=status, rows=rows, benchmarks=_table1_sections(rows),
          protocol=run_protocol(status["runs"]), environments=_environment_notes(discrepancies, "table1"),
          downloads=[Path(p).name for p in (["results/table1.csv"] if status["exists"] else status["parts"])])

    for fig in FIGURES:
        status = by_id[fig]
        ablations = []
        for name in FIGURE_CURVES[fig] if fig.startswith("fig6") else ():
            param, label = ABLATIONS[name]
            table = _table(root, name, status["scale"])
            ablations.append({"name": name, "param": param, "label": label,
                              "metric": _metric_label(table),
                              "rows": _cell_rows(table, (param,)) if table is not None else []})
        write(status["page"], "figure.md.j2", status=status, figure=figures.get(fig, False),
              protocol=run_protocol(status["runs"]), ablations=ablations,
              environments=_environment_notes(discrepancies, fig))

    write("official-code.md", "official_code.md.j2",
          **official_code_context(root, discrepancies, statuses))
    unique_runs = list({r["run_dir"]: r for s in statuses for r in s["runs"] if r["done"]}.values())
    datasets = _datasets(root, unique_runs)
    for dataset in datasets:
        dataset["artifacts"] = [s["title"] for s in statuses if any(d["path"] == dataset["path"] for d in s["datasets"])]
    write("provenance.md", "provenance.md.j2", versions=_versions(statuses), downloads=downloads,
          datasets=datasets, external=_external_files(statuses),
          seeds={s["id"]: _values(s["runs"], lambda r: int(r["seed"])) for s in statuses if s["done"]},
          data_seed=config["data_seed"], n_runs=n_runs,
          bench=_read_json(root / "results" / "bench" / "bench.json"))
    return written


def _metric_label(table: pd.DataFrame | None) -> str:
    metric = table["metric"].dropna().iloc[0] if table is not None and "metric" in table and table["metric"].notna().any() \
        else "success_rate"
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
    spec = _read_yaml(Path(discrepancies_file)) or {}
    return [item for item in spec.get("discrepancies") or [] if page_id in (item.get("pages") or [])]


def _external_files(statuses: list[dict]) -> list[dict]:
    """Every external file of the benchmark artifacts once, with the artifacts that need it."""
    files: dict[str, dict] = {}
    for status in statuses:
        for entry in status["data"]["files"]:
            row = files.setdefault(entry["path"], {**entry, "artifacts": []})
            row["artifacts"].append(status["title"])
    return sorted(files.values(), key=lambda f: f["path"])


def _official_changes(name: str = "metaworld") -> dict[str, str]:
    """Config key -> what the ``official`` variant sets instead, per method ("3.0 (all)" if uniform)."""
    hparams = load_hparams(name)
    if "official" not in (hparams.get("variants") or {}):
        return {}
    changes: dict[str, dict[str, str]] = {}
    for method in hparams["methods"]:
        paper = method_hparams(hparams, method, "paper")
        official = method_hparams(hparams, method, "official")
        for key in _flat(official):
            if _dig(paper, key) != _dig(official, key):
                changes.setdefault(key, {})[method] = format_hyperparameter(key, _dig(official, key))
    out = {}
    for key, per_method in changes.items():
        values = set(per_method.values())
        if len(values) == 1 and len(per_method) == len(hparams["methods"]):
            out[key] = f"{values.pop()} (all)"
        else:
            out[key] = "; ".join(f"{method_label(m)} {v}" for m, v in per_method.items())
    return out


def _hparam_sources() -> dict:
    out = {}
    for name in ("metaworld", "d4rl", "robomimic"):
        try:
            hparams = load_hparams(name)
        except Exception:  # a missing file is shown as missing, not a failed build
            continue
        out[name] = {"title": hparams.get("title", name), "source": hparams.get("source", "")}
    return out
