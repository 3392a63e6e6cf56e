"""Result tables (ours beside the paper's numbers) and hyperparameter tables rendered from configs."""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from ipl.config import deep_merge

from .curves import atomic_write_csv
from .stats import (
    BENCHMARK_STAT_COLUMNS,
    CELL_STAT_COLUMNS,
    DEFAULT_BOOTSTRAP_SEED,
    DEFAULT_LAST_K,
    DEFAULT_METRIC,
    DEFAULT_N_RESAMPLES,
    benchmark_cell_table,
    cell_table,
    infer_metric,
    late_table,
)
from .stats import AGREES, DIFFERS, INCONCLUSIVE, NO_PAPER_VALUE, NO_RUNS, compare_means  # noqa: F401
from .stats import LATE_STAT_COLUMNS, PAPER_SEEDS, standard_error, welch_interval

PAPER_RESULTS_CSV = Path(__file__).resolve().parents[2] / "workflow" / "resources" / "paper_results.csv"
PAPER_COLUMNS = ("table", "task", "method", "arch", "query_size", "mean", "std", "source")

CELL_KEYS = ["task", "method", "arch", "query_size"]
ABLATION_EXPERIMENTS = {"lam": "fig6_lambda", "reward_steps": "fig6_reward_steps"}
D4RL_ABLATION_EXPERIMENTS = {"lam": "fig6_d4rl_lambda", "reward_steps": "fig6_d4rl_reward_steps"}

# Table 1: the benchmark track. Each benchmark's runs come from one experiment and have one metric.
TABLE1_EXPERIMENTS = {"d4rl": "fig3", "robomimic": "fig4"}
BENCHMARK_METRICS = {"d4rl": "normalised_score", "robomimic": "success_rate"}
BENCHMARK_LABELS = {"d4rl": "D4RL", "robomimic": "RoboMimic"}
TABLE1_METHOD_ORDER = ("ipl_iql", "mr_iql", "oracle_iql")
_D4RL_TASK = re.compile(r"^(hopper|walker2d|halfcheetah|ant)-")

# Ours versus the paper, per cell (the rule: ipl.analysis.stats.VERDICT_RULE).
COMPARISON_COLUMNS = ("diff", "diff_ci_low", "diff_ci_high", "ours_ci_low", "ours_ci_high",
                      "paper_ci_low", "paper_ci_high", "verdict")


def write_csv_atomic(df: pd.DataFrame, path: str | os.PathLike) -> Path:
    """Write a table as CSV atomically (temp file in the same folder + ``os.replace``)."""
    return atomic_write_csv(df, path)


# --------------------------------------------------------------------------------------------
# Paper numbers


def load_paper_results(paper_csv: str | os.PathLike | pd.DataFrame = PAPER_RESULTS_CSV) -> pd.DataFrame:
    """Read ``paper_results.csv``; empty mean/std cells become NaN (no number available)."""
    paper = paper_csv.copy() if isinstance(paper_csv, pd.DataFrame) else pd.read_csv(paper_csv)
    missing = [c for c in PAPER_COLUMNS if c not in paper.columns]
    if missing:
        raise ValueError(f"paper results lack column(s) {missing}")
    for col in ("table", "task", "method", "arch", "source"):
        paper[col] = paper[col].astype(object).where(paper[col].notna(), "")
        paper[col] = paper[col].astype(str)
    paper["query_size"] = pd.to_numeric(paper["query_size"]).astype("Int64")
    for col in ("mean", "std"):
        paper[col] = pd.to_numeric(paper[col], errors="raise").astype(float)
    duplicated = paper.duplicated(subset=["table"] + CELL_KEYS)
    if duplicated.any():
        raise ValueError(f"paper results repeat cell(s):\n{paper.loc[duplicated, ['table'] + CELL_KEYS]}")
    return paper


def verdict(paper_mean: float, paper_std: float, ours_mean: float, ours_std: float, n_seeds: int) -> str:
    """One cell's verdict: "no paper value" / "no runs" when a side is missing, else
    :func:`ipl.analysis.stats.compare_means` ("agrees", "inconclusive" or "differs")."""
    return compare(paper_mean, paper_std, ours_mean, ours_std, n_seeds)["verdict"]


def compare(paper_mean, paper_std, ours_mean, ours_std, n_seeds) -> dict:
    """The comparison columns of one cell (``COMPARISON_COLUMNS``); NaN intervals when a side is missing."""
    if _missing(paper_mean) or _missing(ours_mean):
        blank = dict.fromkeys(COMPARISON_COLUMNS[:-1], math.nan)
        return {**blank, "verdict": NO_PAPER_VALUE if _missing(paper_mean) else NO_RUNS}
    c = compare_means(paper_mean, paper_std, ours_mean, ours_std, int(n_seeds))
    return {"diff": c.diff, "diff_ci_low": c.diff_low, "diff_ci_high": c.diff_high,
            "ours_ci_low": c.ours_low, "ours_ci_high": c.ours_high,
            "paper_ci_low": c.paper_low, "paper_ci_high": c.paper_high, "verdict": c.verdict}


def _with_comparison(merged: pd.DataFrame, mean: str, std: str) -> pd.DataFrame:
    """Adds ``COMPARISON_COLUMNS``, comparing our ``mean`` ± ``std`` column with the paper's."""
    rows = [compare(r["paper_mean"], r["paper_std"], r[mean], r[std], r["n_seeds"])
            for r in merged.to_dict("records")]
    columns = pd.DataFrame(rows, columns=list(COMPARISON_COLUMNS), index=merged.index)
    return pd.concat([merged.drop(columns=[c for c in COMPARISON_COLUMNS if c in merged]), columns], axis=1)


def _missing(value) -> bool:
    return value is None or value is pd.NA or (isinstance(value, float) and math.isnan(value))


# --------------------------------------------------------------------------------------------
# Result tables


def _select(df: pd.DataFrame, experiment: str | None, scale: str | None) -> tuple[pd.DataFrame, object]:
    """Rows of one experiment and one scale, plus that scale (NA if unknown)."""
    if experiment is not None and "experiment" in df.columns:
        df = df[df["experiment"] == experiment]
    if "scale" not in df.columns:
        return df, pd.NA
    if scale is not None:
        df = df[df["scale"] == scale]
        return df, scale
    scales = sorted(str(s) for s in df["scale"].dropna().unique())
    if len(scales) > 1:
        raise ValueError(f"experiment {experiment!r} has runs at several scales {scales}; pass scale=")
    return df, scales[0] if scales else pd.NA


def _normalise_keys(df: pd.DataFrame, keys: Sequence[str]) -> pd.DataFrame:
    """Plain str / nullable int keys so data and paper frames merge without dtype mismatches."""
    df = df.copy()
    for key in keys:
        if key in ("query_size", "reward_steps", "seed"):
            df[key] = pd.to_numeric(df[key]).astype("Int64")
        elif key == "lam":
            df[key] = pd.to_numeric(df[key]).astype(float)
        else:
            df[key] = df[key].astype(object).where(df[key].notna(), None)
    return df


def _statistics(
    df: pd.DataFrame, keys: Sequence[str], scale, n_resamples: int, seed: int, metric: str = DEFAULT_METRIC
) -> pd.DataFrame:
    keys = list(keys)
    if df.empty:
        table = pd.DataFrame(columns=keys + list(CELL_STAT_COLUMNS))
    else:
        table = cell_table(_normalise_keys(df, keys), keys, n_resamples=n_resamples, seed=seed, metric=metric)
    table = _normalise_keys(table, keys)
    table.insert(len(keys), "scale", scale)
    return table


def _compare_with_paper(
    df_curves: pd.DataFrame,
    paper_csv,
    table_name: str,
    experiment: str,
    scale: str | None,
    n_resamples: int,
    seed: int,
) -> pd.DataFrame:
    data, resolved_scale = _select(df_curves, experiment, scale)
    ours = _statistics(data, CELL_KEYS, resolved_scale, n_resamples, seed)

    paper = load_paper_results(paper_csv)
    paper = paper[paper["table"] == table_name]
    paper = _normalise_keys(paper, CELL_KEYS)[CELL_KEYS + ["mean", "std", "source"]]
    paper = paper.rename(columns={"mean": "paper_mean", "std": "paper_std", "source": "paper_source"})
    paper["_paper_order"] = np.arange(len(paper))

    merged = paper.merge(ours, on=CELL_KEYS, how="outer")
    # Paper grid first in its own order, then any cells we ran that the paper grid lacks.
    merged = merged.sort_values(["_paper_order"] + CELL_KEYS, na_position="last", kind="stable")
    merged = merged.drop(columns="_paper_order").reset_index(drop=True)

    merged["scale"] = resolved_scale
    merged["n_seeds"] = pd.to_numeric(merged["n_seeds"]).fillna(0).astype("Int64")  # object when ours is empty
    merged["paper_source"] = merged["paper_source"].fillna("")
    merged = _with_comparison(merged, "paper_stat_mean", "paper_stat_std")
    columns = CELL_KEYS + ["scale"] + list(CELL_STAT_COLUMNS)
    columns += ["paper_mean", "paper_std", "paper_source", *COMPARISON_COLUMNS]
    return merged[columns]


def table6(
    df_curves: pd.DataFrame,
    paper_csv=PAPER_RESULTS_CSV,
    scale: str | None = None,
    experiment: str = "table6",
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> pd.DataFrame:
    """Parameter-efficiency grid (appendix Table 6): 48 cells, ours beside the paper's mean ± std.

    Cells of the paper grid without runs get ``n_seeds`` 0 and verdict "no runs"; runs outside the
    grid are appended with verdict "no paper value".
    """
    return _compare_with_paper(df_curves, paper_csv, "table6", experiment, scale, n_resamples, seed)


def table2(
    df_curves: pd.DataFrame,
    paper_csv=PAPER_RESULTS_CSV,
    scale: str | None = None,
    experiment: str = "table2",
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> pd.DataFrame:
    """Data-scaling grid (main-text Table 2): 40 cells; the paper's numbers are not available."""
    return _compare_with_paper(df_curves, paper_csv, "table2", experiment, scale, n_resamples, seed)


def controls_table(
    df_curves: pd.DataFrame,
    scale: str | None = None,
    experiment: str = "controls",
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> pd.DataFrame:
    """Statistics of the control runs (e.g. oracle and zero-reward IQL), one row per cell."""
    data, resolved_scale = _select(df_curves, experiment, scale)
    return _statistics(data, CELL_KEYS, resolved_scale, n_resamples, seed)


def ablation_table(
    df_curves: pd.DataFrame,
    param: str,
    scale: str | None = None,
    experiment: str | None = None,
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
    metric: str | None = None,
) -> pd.DataFrame:
    """Sensitivity to ``param`` ("lam" or "reward_steps"): one row per cell and parameter value.

    ``metric`` defaults to the runs' headline metric (the D4RL normalised score for the D4RL
    ablations, the success rate otherwise); the table's ``metric`` column names it. Besides the cell
    statistics, ``late_*`` give the mean over the last quarter of training (:func:`late_statistic`).
    """
    if experiment is None:
        if param not in ABLATION_EXPERIMENTS:
            raise ValueError(f"no default experiment for param {param!r}; pass experiment=")
        experiment = ABLATION_EXPERIMENTS[param]
    if param not in df_curves.columns:
        raise ValueError(f"curves have no column {param!r}")
    data, resolved_scale = _select(df_curves, experiment, scale)
    metric = metric or (infer_metric(data) if not data.empty else DEFAULT_METRIC)
    keys = CELL_KEYS + [param]
    table = _statistics(data, keys, resolved_scale, n_resamples, seed, metric)
    if data.empty:
        for column in LATE_STAT_COLUMNS:
            table[column] = pd.Series(dtype=float)
    else:
        table = table.merge(_normalise_keys(late_table(_normalise_keys(data, keys), keys, metric), keys),
                            on=keys, how="left")
    table["metric"] = metric
    return table


def benchmark_of_task(task: str, benchmark_of: Mapping[str, str] | None = None) -> str:
    """"d4rl" or "robomimic" for a Table 1 dataset: from ``benchmark_of`` (e.g. built from the
    workflow config's ``benchmark.datasets``), else from the D4RL naming (hopper-…, walker2d-…)."""
    if benchmark_of and task in benchmark_of:
        return str(benchmark_of[task])
    return "d4rl" if _D4RL_TASK.match(str(task)) else "robomimic"


def table1(
    df_curves: pd.DataFrame,
    paper_csv=PAPER_RESULTS_CSV,
    scale: str | None = None,
    benchmarks: Sequence[str] = ("d4rl", "robomimic"),
    benchmark_of: Mapping[str, str] | None = None,
    last_k: int = DEFAULT_LAST_K,
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> pd.DataFrame:
    """Benchmark track (main-text Table 1): one row per (benchmark, dataset, method).

    Ours, over seeds (mean ± std with ddof = 0, in percent): the D4RL normalised score (x100) or
    the RoboMimic success rate at the final evaluation (``final_*``), and each seed's mean over the
    last ``last_k`` evaluations (``last_k_*``; ``last_k`` says how many were averaged and
    ``last_k_first_step`` from which step), with the IQM of those per-seed means and its 95%
    percentile-bootstrap CI. ``diff`` and ``verdict`` compare the last-``last_k`` mean (named in
    ``verdict_on``) with the paper's cell. The paper's numbers come from ``paper_csv`` (rows with
    ``table`` = "table1"); where they are empty (as now: the main-text numbers are not available to
    the project) the verdict is "no paper value". Cells of the paper grid without runs get
    ``n_seeds`` 0 (verdict "no runs" once a paper number exists); runs outside the grid (e.g. oracle
    IQL, a reference line) are kept with "no paper value". ``benchmarks`` picks the part of the table
    (``("d4rl",)`` for the D4RL rows only).
    """
    unknown = [b for b in benchmarks if b not in TABLE1_EXPERIMENTS]
    if unknown:
        raise ValueError(f"unknown benchmark(s) {unknown} (allowed: {', '.join(TABLE1_EXPERIMENTS)})")
    experiments = [TABLE1_EXPERIMENTS[b] for b in benchmarks]
    data = df_curves[df_curves["experiment"].isin(experiments)] if "experiment" in df_curves else df_curves
    data, resolved_scale = _select(data, None, scale)

    parts = []
    for bench in benchmarks:
        rows = data[data["experiment"] == TABLE1_EXPERIMENTS[bench]] if "experiment" in data else data
        metric = BENCHMARK_METRICS[bench]
        if rows.empty:
            part = pd.DataFrame(columns=CELL_KEYS + list(BENCHMARK_STAT_COLUMNS))
        else:
            part = benchmark_cell_table(_normalise_keys(rows, CELL_KEYS), CELL_KEYS, metric, last_k,
                                        n_resamples=n_resamples, seed=seed)
        part = _normalise_keys(part, CELL_KEYS)
        part.insert(0, "benchmark", bench)
        parts.append(part)
    ours = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=["benchmark", *CELL_KEYS])
    ours["_run_order"] = np.arange(len(ours))

    paper = load_paper_results(paper_csv)
    paper = paper[paper["table"] == "table1"].copy()
    paper["benchmark"] = [benchmark_of_task(t, benchmark_of) for t in paper["task"]]
    paper = paper[paper["benchmark"].isin(list(benchmarks))]
    paper = _normalise_keys(paper, CELL_KEYS)[["benchmark", *CELL_KEYS, "mean", "std", "source"]]
    paper = paper.rename(columns={"mean": "paper_mean", "std": "paper_std", "source": "paper_source"})

    keys = ["benchmark", *CELL_KEYS]
    merged = paper.merge(ours, on=keys, how="outer")
    # Datasets in the paper grid's order (then any others as they appear in the runs); within a
    # dataset IPL, MR, then the oracle reference.
    dataset_order = list(dict.fromkeys(list(paper["task"]) + list(ours["task"])))
    method_rank = lambda m: TABLE1_METHOD_ORDER.index(m) if m in TABLE1_METHOD_ORDER else len(TABLE1_METHOD_ORDER)  # noqa: E731
    merged["_b"] = merged["benchmark"].map(list(benchmarks).index)
    merged["_t"] = merged["task"].map(dataset_order.index)
    merged["_m"] = merged["method"].map(method_rank)
    merged = merged.sort_values(["_b", "_t", "_m", "method", "arch", "query_size"], kind="stable")
    merged = merged.drop(columns=["_b", "_t", "_m", "_run_order"]).reset_index(drop=True)

    merged["scale"] = resolved_scale
    merged["metric"] = merged["benchmark"].map(BENCHMARK_METRICS)
    merged["n_seeds"] = pd.to_numeric(merged["n_seeds"]).fillna(0).astype("Int64")  # object when ours is empty
    for col in ("final_step", "last_k", "last_k_first_step"):
        merged[col] = pd.to_numeric(merged[col]).astype("Int64")
    merged["paper_source"] = merged["paper_source"].fillna("")
    merged["verdict_on"] = "last_k_mean"
    merged = _with_comparison(merged, "last_k_mean", "last_k_std")
    columns = keys + ["scale", "metric", *BENCHMARK_STAT_COLUMNS]
    columns += ["paper_mean", "paper_std", "paper_source", "verdict_on", *COMPARISON_COLUMNS]
    return merged[columns]


# --------------------------------------------------------------------------------------------
# Hyperparameter tables (appendix Tables 4 and 5)

# Paper wording for known config keys; their order here is the row order of Tables 4/5.
HYPERPARAMETER_LABELS = {
    "network.hidden": "Q, V, π Arch",
    "optim.lr": "Learning Rate",
    "optim.optimizer": "Optimizer",
    "algo.beta": "β",
    "algo.expectile": "τ",
    "data.offline_batch": "D_o Batch Size",
    "data.batch_pairs": "D_p Batch Size",
    "schedule.steps": "Training Steps",
    "data.segment_length": "k",
    "data.window": "Subsample s",
    "algo.discount": "γ",
    "reward.hidden": "r_θ Arch",
    "reward.lr": "r_θ LR",
    "reward.optimizer": "r_θ Optimizer",
    "algo.reward_steps": "r_θ Steps",
    "algo.lam": "λ",
}
_ARCH_LEAVES = ("hidden", "hidden_layers")
_CONFIG_META_KEYS = ("name", "source", "common", "methods")
MISSING_VALUE = "—"


def flatten_config(config: Mapping, prefix: str = "") -> dict[str, object]:
    """Nested dict -> {dotted.key: leaf}; lists are leaves, empty dicts are kept as leaves."""
    flat: dict[str, object] = {}
    for key, value in config.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, Mapping) and value:
            flat.update(flatten_config(value, dotted + "."))
        else:
            flat[dotted] = value
    return flat


def _format_steps(value: int) -> str:
    if value >= 1_000_000 and value % 1_000_000 == 0:
        return f"{value // 1_000_000} Mil"
    if value >= 1_000 and value % 1_000 == 0:
        return f"{value // 1_000}k"
    return str(value)


def _format_scalar(value) -> str:
    if value is None:
        return "None"
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        # Positional (not 3e-04) and shortest round-trip digits, like the paper's "0.0003".
        return np.format_float_positional(float(value), trim="0")
    return str(value)


def format_hyperparameter(key: str, value) -> str:
    """Render one value in the paper's style: ``[256]*3`` -> "3x 256d", 200000 steps -> "200k"."""
    leaf = key.rsplit(".", 1)[-1]
    if isinstance(value, (list, tuple)):
        if leaf in _ARCH_LEAVES and value and all(isinstance(v, (int, np.integer)) for v in value):
            if len(set(value)) == 1:
                return f"{len(value)}x {value[0]}d"
            return ", ".join(f"{v}d" for v in value)
        return ", ".join(format_hyperparameter(key, v) for v in value)
    if leaf.endswith("steps") and isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return _format_steps(int(value))
    if isinstance(value, Mapping):
        return "{}" if not value else str(dict(value))
    return _format_scalar(value)


def _ordered_keys(keys: Sequence[str]) -> list[str]:
    known = [k for k in HYPERPARAMETER_LABELS if k in keys]
    return known + [k for k in keys if k not in HYPERPARAMETER_LABELS]


def _table_from_columns(flat_columns: dict[str, dict[str, object]], common_keys: set[str]) -> pd.DataFrame:
    all_keys = list(dict.fromkeys(k for flat in flat_columns.values() for k in flat))
    rows = []
    for key in _ordered_keys(all_keys):
        holders = [name for name, flat in flat_columns.items() if key in flat]
        row = {
            "parameter": key,
            "label": HYPERPARAMETER_LABELS.get(key, key),
            "section": "common" if key in common_keys else "+".join(holders),
        }
        for name, flat in flat_columns.items():
            row[name] = format_hyperparameter(key, flat[key]) if key in flat else MISSING_VALUE
        rows.append(row)
    return pd.DataFrame(rows, columns=["parameter", "label", "section", *flat_columns])


def _method_columns(hparams: Mapping, columns) -> dict[str, str]:
    methods = list((hparams.get("methods") or {}).keys())
    if columns is None:
        return {m: m for m in methods}
    chosen = dict(columns) if isinstance(columns, Mapping) else {m: m for m in columns}
    unknown = [m for m in chosen if m not in methods]
    if unknown:
        raise ValueError(f"hyperparameter config has no method(s) {unknown}; it has {methods}")
    return chosen


def hyperparameter_table(hparams: Mapping, columns: Sequence[str] | Mapping[str, str] | None = None) -> pd.DataFrame:
    """Render a hyperparameter config as a paper-style table (appendix Tables 4/5).

    ``hparams`` is ``{"name", "source", "common": {...}, "methods": {method: {...}}}``; each method's
    values are ``common`` deep-merged with its own section. Rows are dotted parameter keys with a
    paper label (unknown keys keep their dotted name) and a ``section`` ("common" or the methods
    that set the key); one value column per method. ``columns`` picks and orders methods, or maps
    method -> column header. ``name``, ``source`` and other top-level keys go to ``attrs``.
    """
    common = hparams.get("common") or {}
    methods = hparams.get("methods") or {}
    chosen = _method_columns(hparams, columns)
    if chosen:
        flat_columns = {
            header: flatten_config(deep_merge(common, methods[method] or {})) for method, header in chosen.items()
        }
    else:
        flat_columns = {"value": flatten_config(common)}
    table = _table_from_columns(flat_columns, set(flatten_config(common)))
    _attach_attrs(table, hparams)
    return table


def hyperparameter_table_by_benchmark(configs: Mapping[str, Mapping], method: str) -> pd.DataFrame:
    """One value column per benchmark (e.g. Table 4's Locomotion / Robomimic) for one ``method``.

    ``configs`` maps a column header to a hyperparameter config in the format of
    :func:`hyperparameter_table`. A key is "common" if every benchmark's common section has it.
    """
    flat_columns = {}
    common_sets = []
    for header, config in configs.items():
        methods = config.get("methods") or {}
        if method not in methods:
            raise ValueError(f"config for {header!r} has no method {method!r}; it has {list(methods)}")
        common = config.get("common") or {}
        flat_columns[header] = flatten_config(deep_merge(common, methods[method] or {}))
        common_sets.append(set(flatten_config(common)))
    common_keys = set.intersection(*common_sets) if common_sets else set()
    table = _table_from_columns(flat_columns, common_keys)
    table.attrs["method"] = method
    table.attrs["sources"] = {header: config.get("source") for header, config in configs.items()}
    return table


def _attach_attrs(table: pd.DataFrame, hparams: Mapping) -> None:
    table.attrs["name"] = hparams.get("name")
    table.attrs["source"] = hparams.get("source")
    extra = {k: v for k, v in hparams.items() if k not in _CONFIG_META_KEYS}
    if extra:
        table.attrs["extra"] = extra


# --------------------------------------------------------------------------------------------
# The precision check: bf16 against fp32, cell by cell (not a paper artifact)

PRECISION_EXPERIMENT = "precision_check"
PRECISION_RULE = (
    "Each cell compares the two precisions' runs of the same task, method, network, query size and seeds "
    "with the statistic of the paper's tables (the best seed-mean success over the curve, with the seed std "
    "at that step), by the same Welch rule as paper versus ours, fp32 taking the paper's place: *differs* when "
    "the 95% interval of bf16 − fp32 excludes 0; *agrees* when it does not, the gap is at most "
    "{tolerance:g} points and bf16's own 95% interval is at most ±{half:g}; *inconclusive* otherwise, and "
    "where neither precision ever succeeds (such a cell cannot show a difference)."
)


def precision_table(
    df_curves: pd.DataFrame,
    scale: str | None = None,
    experiment: str = PRECISION_EXPERIMENT,
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> pd.DataFrame:
    """One row per cell: fp32 and bf16 side by side (``fp32_*``, ``bf16_*``: seeds, max-over-curve
    mean and std, its step, the mean's 95% t-interval), bf16 − fp32 with its Welch interval, and the
    verdict of :func:`ipl.analysis.stats.compare_means` with fp32 as the reference. A cell that has
    only one precision's runs gets verdict "no runs" and NaN comparison columns."""
    data, resolved_scale = _select(df_curves, experiment, scale)
    data = data.copy()
    # Curves record a precision only when it is not fp32 (ipl.plan.Run.record).
    data["precision"] = data["precision"].fillna("fp32").astype(str) if "precision" in data else "fp32"
    sides = {}
    for precision in ("fp32", "bf16"):
        stats = _statistics(data[data["precision"] == precision], CELL_KEYS, resolved_scale, n_resamples, seed)
        stats = stats[CELL_KEYS + ["n_seeds", "paper_stat_mean", "paper_stat_std", "paper_stat_step"]]
        sides[precision] = stats.rename(columns={"n_seeds": f"{precision}_n_seeds", "paper_stat_mean": f"{precision}_mean",
                                                 "paper_stat_std": f"{precision}_std", "paper_stat_step": f"{precision}_step"})
    merged = sides["fp32"].merge(sides["bf16"], on=CELL_KEYS, how="outer").sort_values(CELL_KEYS, kind="stable")
    rows = []
    for record in merged.to_dict("records"):
        if _missing(record["fp32_mean"]) or _missing(record["bf16_mean"]):
            rows.append({"fp32_ci_low": math.nan, "fp32_ci_high": math.nan, "bf16_ci_low": math.nan,
                         "bf16_ci_high": math.nan, "diff": math.nan, "diff_ci_low": math.nan,
                         "diff_ci_high": math.nan, "verdict": NO_RUNS})
            continue
        c = compare_means(record["fp32_mean"], record["fp32_std"], record["bf16_mean"], record["bf16_std"],
                          int(record["bf16_n_seeds"]), paper_seeds=int(record["fp32_n_seeds"]))
        # Neither precision ever succeeding says nothing about precision.
        never = record["fp32_mean"] == 0 and record["bf16_mean"] == 0
        rows.append({"fp32_ci_low": c.paper_low, "fp32_ci_high": c.paper_high, "bf16_ci_low": c.ours_low,
                     "bf16_ci_high": c.ours_high, "diff": c.diff, "diff_ci_low": c.diff_low,
                     "diff_ci_high": c.diff_high, "verdict": INCONCLUSIVE if never else c.verdict})
    table = pd.concat([merged.reset_index(drop=True), pd.DataFrame(rows)], axis=1)
    table.insert(len(CELL_KEYS), "scale", resolved_scale)
    for column in ("fp32_n_seeds", "bf16_n_seeds"):
        table[column] = table[column].fillna(0).astype("Int64")
    return table


def precision_verdicts(table: pd.DataFrame) -> pd.DataFrame:
    """Per method and network: the verdicts of its cells and whether bf16 may be its default, which
    the precision check allows only where every task's cell agrees."""
    rows = []
    for (method, arch), cells in table.groupby(["method", "arch"], sort=False):
        verdicts = cells["verdict"].astype(str).tolist()
        rows.append({"method": method, "arch": arch, "cells": len(verdicts),
                     **{v: verdicts.count(v) for v in (AGREES, INCONCLUSIVE, DIFFERS, NO_RUNS)},
                     "bf16_default": bool(verdicts) and all(v == AGREES for v in verdicts)})
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------------------------
# Table 6's claim: IPL-AWAC 2x64 at or above both MR networks

CLAIM_METHOD = ("ipl_awac", "2x64")
CLAIM_BASELINES = (("mr_iql", "2x64"), ("mr_iql", "2x35"))
ABOVE, LEVEL, BELOW = "above", "level", "below"
CLAIM_RULE = (
    "IPL-AWAC 2×64 minus the MR network in the same task and query size, both with the paper's statistic over "
    "their seeds, with the Welch 95% interval of the difference: *above* when the interval is above 0, *below* "
    "when it is below 0, *level* when it contains 0 (the seeds cannot tell the two apart). A *below* cell "
    "contradicts the paper's claim; an *above* one supports it."
)


def _relation(low: float, high: float) -> str:
    return ABOVE if low > 0 else BELOW if high < 0 else LEVEL


def claim_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per task, query size and MR network of a Table 6 result table: IPL-AWAC 2x64 − MR, ours and the
    paper's, each with its Welch interval and relation. Cells without runs on both sides are left out
    of ours (NaN), never guessed."""
    def side(cell, mean, std, n):
        n = 0 if _missing(n) else int(n)
        std = 0.0 if _missing(cell[std]) else float(cell[std])  # a paper mean without a std is taken as exact
        return (float(cell[mean]), std, n) if not _missing(cell[mean]) and n >= 1 else None

    def difference(a, b):
        if a is None or b is None or a[2] < 2 or b[2] < 2:
            return {"diff": math.nan, "low": math.nan, "high": math.nan, "relation": NO_RUNS}
        d = a[0] - b[0]
        low, high = welch_interval(d, standard_error(a[1], a[2]), a[2], standard_error(b[1], b[2]), b[2])
        return {"diff": d, "low": low, "high": high, "relation": _relation(low, high)}

    cells = {(r["task"], r["method"], r["arch"], int(r["query_size"])): r for r in table.to_dict("records")}
    rows = []
    for (task, method, arch, query_size), ipl in cells.items():
        if (method, arch) != CLAIM_METHOD:
            continue
        for base_method, base_arch in CLAIM_BASELINES:
            base = cells.get((task, base_method, base_arch, query_size))
            if base is None:
                continue
            ours = difference(side(ipl, "paper_stat_mean", "paper_stat_std", ipl["n_seeds"]),
                              side(base, "paper_stat_mean", "paper_stat_std", base["n_seeds"]))
            paper = difference(side(ipl, "paper_mean", "paper_std", PAPER_SEEDS),
                               side(base, "paper_mean", "paper_std", PAPER_SEEDS))
            rows.append({"task": task, "query_size": query_size, "base_method": base_method, "base_arch": base_arch,
                         "ipl_mean": ipl["paper_stat_mean"], "base_mean": base["paper_stat_mean"],
                         "ipl_seeds": 0 if _missing(ipl["n_seeds"]) else int(ipl["n_seeds"]),
                         "base_seeds": 0 if _missing(base["n_seeds"]) else int(base["n_seeds"]),
                         **{f"ours_{k}": v for k, v in ours.items()}, **{f"paper_{k}": v for k, v in paper.items()}})
    return pd.DataFrame(rows)


def claim_summary(claims: pd.DataFrame) -> list[dict]:
    """Per task: how many compared cells are above / level / below, ours and the paper's."""
    summary = []
    for task, rows in claims.groupby("task", sort=False):
        compared = rows[rows["ours_relation"] != NO_RUNS]
        summary.append({"task": task, "compared": len(compared), "of": len(rows),
                        **{f"ours_{r}": int((compared["ours_relation"] == r).sum()) for r in (ABOVE, LEVEL, BELOW)},
                        **{f"paper_{r}": int((rows["paper_relation"] == r).sum()) for r in (ABOVE, LEVEL, BELOW)},
                        "contradicted": bool((compared["ours_relation"] == BELOW).any())})
    return summary
