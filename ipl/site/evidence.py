"""What the pipeline left under ``results/``: run folders, training jobs and their benchmark files,
result tables and curves, and the benchmark track's external files. Reads only; never trains.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import pandas as pd
import yaml

from ipl.config import ConfigError, load_hparams
from ipl.plan import experiment_external_files, experiment_records, missing_external_files, plan_jobs

from .artifacts import at_scale, scale_order


EXTERNAL_REGISTRY = "ipl/data/external_files.yaml"


def load_external_registry(root: Path) -> dict[str, dict]:
    """``ipl/data/external_files.yaml`` -> {relative path: {url, sha256, source}}; {} if absent or unreadable.

    Read from the results root first (the checkout that built the results), else from the package."""
    for path in (Path(root) / EXTERNAL_REGISTRY, Path(__file__).resolve().parents[1] / "data" / "external_files.yaml"):
        if path.is_file():
            registry = read_yaml(path)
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


def read_json(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def read_yaml(path: Path) -> dict | None:
    try:
        return yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError):
        return None


def read_benchmark(path: Path) -> dict | None:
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
            meta = read_json(folder / "meta.json")
            done = meta is not None and (folder / "curve.csv").is_file()
            self._runs[run_dir] = {**record, "run_dir": run_dir, "done": done, "meta": meta or {},
                                   "config": read_yaml(folder / "config.yaml") or {}}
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

    def _job_index(self, scale: str, variant: str, group_size: int | None) -> dict[str, object]:
        """run folder -> its planned job, at the configured grouping (None) or ``group_size`` runs per job."""
        key = (scale, variant, group_size)
        if key not in self._jobs:
            config = self._config_for(variant)
            if group_size is not None:
                config["group_size"] = group_size
            self._jobs[key] = {run.run_dir: job for job in plan_jobs(config, scale) for run in job.runs}
        return self._jobs[key]

    def job_of(self, run: dict, scale: str, variant: str):
        """The job that trained a run: the configured grouping's, unless the run's meta.json says it
        trained in an ensemble of another size (e.g. Figure 6 with ``--config group_size=1``); then the
        job of that grouping, whose benchmark file is the one its training wrote."""
        planned = self._job_index(scale, variant, None).get(run["run_dir"])
        members = (run.get("meta") or {}).get("ensemble_members")
        if planned is not None and members and len(planned.runs) != int(members):
            trained = self._job_index(scale, variant, int(members)).get(run["run_dir"])
            if trained is not None and len(trained.runs) == int(members):
                return trained
        return planned

    def jobs_of(self, runs: list[dict], scale: str, variant: str) -> list[dict]:
        jobs = {}
        for run in runs:
            job = self.job_of(run, scale, variant)
            if job is None:
                continue
            if job.name not in jobs:
                bench_path = f"results/benchmarks/{scale}/train/{job.name}.tsv"
                first = job.runs[0]
                jobs[job.name] = {"name": job.name, "runs": len(job.runs), "benchmark": bench_path,
                                  "cost": read_benchmark(self.root / bench_path), "task": first.task,
                                  "method": first.method, "arch": first.arch, "variant": first.variant,
                                  "precision": first.precision, **_machine_of(None)}
            if run["done"] and jobs[job.name]["cpu_model"] is None:
                jobs[job.name].update(_machine_of(run["meta"]))
        return list(jobs.values())


def _machine_of(meta: dict | None) -> dict:
    """Where and how a job trained, from one of its finished runs' meta.json (the runs of one job
    train in one process, so any of them tells): the CPU, torch threads, and the step it resumed from
    (its benchmark file times only that last attempt)."""
    meta = meta or {}
    machine = meta.get("machine") or {}
    return {"cpu_model": machine.get("cpu_model"), "cpu_family": machine.get("cpu_family"),
            "cpu_model_number": machine.get("cpu_model_number"), "cpu_vector": machine.get("cpu_vector"),
            "threads": meta.get("threads"), "steps": meta.get("steps"),
            "resumed_from_step": meta.get("resumed_from_step")}


def artifact_cost(jobs: list[dict], datasets: list[dict]) -> dict:
    measured = [j for j in jobs if j["cost"]]
    data_measured = [d for d in datasets if d["cost"]]
    return {
        "jobs": len(jobs), "jobs_measured": len(measured),
        "cpu_seconds": sum(j["cost"]["cpu_seconds"] for j in measured),
        "wall_seconds": sum(j["cost"]["seconds"] for j in measured),
        "datasets": len(datasets), "datasets_measured": len(data_measured),
        "data_cpu_seconds": sum(d["cost"]["cpu_seconds"] for d in data_measured),
    }


def run_datasets(root: Path, runs: list[dict]) -> list[dict]:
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
        entry["cost"] = read_benchmark(root / entry["benchmark"])
    return sorted(found.values(), key=lambda d: d["path"])


def distinct_values(runs: list[dict], getter) -> list:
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


def read_table(root: Path, name: str, scale: str | None = None) -> pd.DataFrame | None:
    path = root / at_scale(f"results/{name}.csv", scale)
    return pd.read_csv(path) if path.is_file() else None


def best_located(root: Path, config: dict, path: str) -> Path:
    """``path`` at the best scale (``scale_order``) where it exists (else at the first scale)."""
    candidates = [root / at_scale(path, scale) for scale in scale_order(config)]
    return next((c for c in candidates if c.is_file()), candidates[0])


def curves_meta(root: Path, experiment: str, scale: str | None = None) -> dict:
    """Scale and variant recorded in results/<scale>/curves/<experiment>.csv (if it exists)."""
    path = root / at_scale(f"results/curves/{experiment}.csv", scale)
    if not path.is_file():
        return {}
    columns = [c for c in ("scale", "variant", "data_source") if c in pd.read_csv(path, nrows=0).columns]
    if not columns:
        return {}
    frame = pd.read_csv(path, usecols=columns)
    return {c: ",".join(sorted(frame[c].dropna().astype(str).unique())) or None for c in columns}

