"""The provenance page's data: package versions and machines of the runs, the external files, and
the run and job indexes offered as downloads."""

from __future__ import annotations

import json
import platform
import shutil
from collections import Counter
from importlib import metadata
from pathlib import Path

import pandas as pd

from ipl.utils import machine_info

from .artifacts import RESULT_TABLES
from .evidence import best_located


def versions(statuses: list[dict]) -> dict:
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
        "build_machine": machine_info(),
    }


def write_run_index(path: Path, statuses: list[dict]) -> int:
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
                "host": meta.get("host"), "precision": meta.get("precision", "fp32"),
                # Anyone can check this number: retrain the run from its own config and compare (ipl/replay.py).
                "replay": f"python -m ipl replay {run['run_dir']} --out replay/{run['run_dir'].removeprefix('results/runs/')}",
            })
            row["artifacts"].append(status["id"])
    frame = pd.DataFrame(list(rows.values()))
    if not frame.empty:
        frame["artifacts"] = frame["artifacts"].map(" ".join)
    frame.to_csv(path, index=False)
    return len(frame)


# Microarchitectures of the (family, model) pairs /proc/cpuinfo reports on the CPUs this suite has
# trained on or is likely to meet; a cloud "AMD EPYC" or "Intel Xeon Processor" name hides which.
CPU_GENERATIONS = {("6", "85"): "Skylake/Cascade Lake server", ("6", "106"): "Ice Lake server",
                   ("6", "143"): "Sapphire Rapids", ("6", "207"): "Emerald Rapids", ("23", "1"): "Zen 1",
                   ("23", "49"): "Zen 2", ("25", "1"): "Zen 3", ("25", "17"): "Zen 4", ("26", "2"): "Zen 5"}


def cpu_label(job: dict) -> str:
    """"AMD EPYC (Zen 4), family 25 model 17, avx512" from a job's CPU columns."""
    generation = CPU_GENERATIONS.get((str(job["cpu_family"]), str(job["cpu_model_number"])))
    return (f"{job['cpu_model']}{f' ({generation})' if generation else ''}, family {job['cpu_family']} "
            f"model {job['cpu_model_number']}, {job['cpu_vector'] or 'no AVX'}")


JOB_MACHINE_COLUMNS = ["task", "method", "arch", "variant", "precision", "steps", "threads", "resumed_from_step",
                       "cpu_model", "cpu_family", "cpu_model_number", "cpu_vector"]


def cost_by_cpu(statuses: list[dict]) -> list[dict]:
    """The measured training jobs grouped by what sets their speed (scale, method, network, precision,
    runs per job, torch threads) and the CPU they ran on, so a user can see what one job of a kind
    costs on a CPU like theirs. Jobs without a recorded CPU (trained before meta.json had one) or
    without a benchmark file are left out. A resumed job's benchmark times only its last attempt, so
    wall-clock and CPU ranges are of the whole (never resumed) jobs; the training rate (steps per
    second of each run) counts every job, over the steps its last attempt trained."""
    jobs = {}
    for status in statuses:
        for job in status["jobs"]:
            if job.get("cpu_model") and job["cost"] and job["cost"]["seconds"] > 0 and job.get("steps"):
                jobs[job["name"]] = {**job, "scale": status["scale"]}
    groups: dict[tuple, list[dict]] = {}
    for job in jobs.values():
        cpu = cpu_label(job)
        key = (job["scale"], job["method"], job["arch"], job["precision"], job["runs"], job["threads"], cpu)
        groups.setdefault(key, []).append(job)
    rows = []
    for (scale, method, arch, precision, runs, threads, cpu), members in sorted(groups.items(), key=str):
        whole = [j for j in members if not j.get("resumed_from_step")]
        rates = [(j["steps"] - (j.get("resumed_from_step") or 0)) / j["cost"]["seconds"] for j in members]
        span = lambda values: (min(values), max(values)) if values else None
        rows.append({"scale": scale, "method": method, "arch": arch, "precision": precision, "runs": runs,
                     "threads": threads, "cpu": cpu, "jobs": len(members), "whole": len(whole),
                     "wall_seconds": span([j["cost"]["seconds"] for j in whole]),
                     "cpu_seconds": span([j["cost"]["cpu_seconds"] for j in whole]),
                     "steps_per_second": span(rates)})
    return rows


def write_job_index(path: Path, statuses: list[dict]) -> None:
    rows = {}
    for status in statuses:
        for job in status["jobs"]:
            cost = job["cost"] or {}
            row = rows.setdefault(job["name"], {
                "job": job["name"], "scale": status["scale"], "artifacts": [], "runs": job["runs"],
                "benchmark": job["benchmark"], "wall_seconds": cost.get("seconds"),
                "cpu_seconds": cost.get("cpu_seconds"), "max_rss_mb": cost.get("max_rss_mb"),
                **{k: job.get(k) for k in JOB_MACHINE_COLUMNS},
            })
            row["artifacts"].append(status["id"])
    frame = pd.DataFrame(list(rows.values()),
                         columns=["job", "scale", "artifacts", "runs", "benchmark", "wall_seconds", "cpu_seconds",
                                  "max_rss_mb", *JOB_MACHINE_COLUMNS])
    frame["artifacts"] = frame["artifacts"].map(lambda a: " ".join(a) if isinstance(a, list) else a)
    frame.to_csv(path, index=False)


def external_files(statuses: list[dict]) -> list[dict]:
    """Every external file of the benchmark artifacts once, with the artifacts that need it."""
    files: dict[str, dict] = {}
    for status in statuses:
        for entry in status["data"]["files"]:
            row = files.setdefault(entry["path"], {**entry, "artifacts": []})
            row["artifacts"].append(status["title"])
    return sorted(files.values(), key=lambda f: f["path"])



def copy_downloads(root: Path, config: dict, statuses: list[dict], folder: Path,
                   job_statuses: list[dict] | None = None) -> tuple[list[dict], int]:
    """Every results CSV (at the scale its page shows), the paper's numbers, bench.json, and the run
    and job indexes, into ``folder``; returns the rows of the Downloads table and the number of runs.
    ``job_statuses`` (default ``statuses``) may add the jobs of scales the pages do not show."""
    downloads = []

    def offer(source: Path, name: str, shown: str):
        shutil.copy(source, folder / name)
        downloads.append({"name": name, "source": shown, "bytes": source.stat().st_size})

    # Each file at the best scale it exists at (the one its page shows, see ``artifact_scale``).
    sources = [best_located(root, config, f"results/{name}.csv") for name in RESULT_TABLES]
    sources += [best_located(root, config, f"results/curves/{e}.csv") for e in config["experiments"]]
    for source in sources:
        if source.is_file():
            offer(source, source.name if source.parent.name != "curves" else f"curves-{source.name}",
                  str(source.relative_to(root)))
    offer(root / "workflow" / "resources" / "paper_results.csv", "paper_results.csv",
          "workflow/resources/paper_results.csv")
    bench_json = root / "results" / "bench" / "bench.json"
    if bench_json.is_file():
        offer(bench_json, "bench.json", "results/bench/bench.json")
    n_runs = write_run_index(folder / "runs.csv", statuses)
    write_job_index(folder / "jobs.csv", statuses if job_statuses is None else job_statuses)
    downloads.append({"name": "runs.csv", "source": f"generated: one row per finished run ({n_runs})", "bytes": None})
    downloads.append({"name": "jobs.csv", "bytes": None,
                      "source": "generated: one row per training job, with its benchmark and the CPU it ran on"})
    return downloads, n_runs
