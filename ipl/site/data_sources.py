"""Regenerated data beside the IPL authors' released files, cell by cell, for the Table 6 and Table 2 pages.

``data_source: official`` writes its tables to ``results/<scale>/official-data/`` (``SETTING`` in
workflow/rules/common.smk). When such a table exists at the scale a page shows, the page puts each cell's
regenerated and official-data means side by side and compares them with the verdict test the suite uses
for paper versus ours (``ipl.analysis.stats.compare_means``), so a data source is judged like the paper.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from ipl.analysis.stats import (
    AGREE_TOLERANCE,
    AGREES,
    DIFFERS,
    INCONCLUSIVE,
    MAX_HALF_WIDTH,
    VERDICT_CONFIDENCE,
    Comparison,
    compare_means,
    is_missing,
    mean_interval,
)
from ipl.config import ConfigError
from ipl.data.official_metaworld import PAIRS, RESOURCE_FOLDER, release_task

from .artifacts import at_scale
from .format import method_label

OFFICIAL_FOLDER = "official-data"  # results/<scale>/official-data/, as SETTING in workflow/rules/common.smk
TABLES = ("table6", "table2")  # the MetaWorld tables that data_source: official can train
CELL_KEYS = ("task", "method", "arch", "query_size")

SAME = "same within seed noise"
NO_OFFICIAL = "no official-data runs"
NO_REGENERATED = "no regenerated runs"
OUTCOMES = (SAME, INCONCLUSIVE, DIFFERS, NO_OFFICIAL, NO_REGENERATED)
_WORDING = {AGREES: SAME, INCONCLUSIVE: INCONCLUSIVE, DIFFERS: DIFFERS}

COMPARISON_RULE = (
    "Each side is the paper's statistic of its own runs (the best checkpoint's mean over seeds, with the std over "
    "seeds there, ddof = 0), so each has a standard error std / √(n − 1). The same Welch t-test that compares "
    "ours with the paper compares the two data sources, with d = official data − regenerated: "
    f"*differs* when its {VERDICT_CONFIDENCE:.0%} interval of d excludes 0; "
    f"*same within seed noise* when it does not, |d| is at most {AGREE_TOLERANCE:g} points and each side's own "
    f"{VERDICT_CONFIDENCE:.0%} t-interval is at most ±{MAX_HALF_WIDTH:g} points wide; *inconclusive* otherwise "
    "(too few or too spread seeds to tell, or a large gap that is not significant). A side with fewer than 2 seeds "
    "is inconclusive. A cell with runs in only one source is listed as missing in the other, never compared."
)


def official_table_path(table: str, scale: str) -> str:
    """results/<scale>/official-data/<table>.csv."""
    return at_scale(f"results/{OFFICIAL_FOLDER}/{table}.csv", scale)


def official_data_files(config: dict) -> list[str]:
    """Every official-data table the pages may read, at every configured scale (for the site's fingerprint)."""
    return [official_table_path(table, scale) for scale in config["scales"] for table in TABLES]


# ------------------------------------------------------------------------------------------------
# Rows (pure: two tables in, one row per cell out)


def _cell_key(record: dict) -> tuple:
    # A CSV column with a missing value reads as float: 500.0 and 500 are the same query size.
    query_size = record.get("query_size")
    query_size = None if is_missing(query_size) else int(query_size)
    return (str(record["task"]), str(record["method"]), str(record["arch"]), query_size)


def _cells_with_runs(table: pd.DataFrame | None) -> dict[tuple, dict]:
    """Cell key -> its record, for cells whose runs gave a value (the tables keep a row for every
    paper cell, with no value where nothing was trained)."""
    if table is None:
        return {}
    cells = {}
    for record in table.to_dict("records"):
        if not is_missing(record.get("paper_stat_mean")) and not is_missing(record.get("n_seeds")) \
                and int(record["n_seeds"]) > 0:
            cells[_cell_key(record)] = record
    return cells


def _finite_or_none(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _side(record: dict | None) -> dict | None:
    """One source's value of a cell: mean, std, seeds and its 95% t-interval (None when unbounded: one seed)."""
    if record is None:
        return None
    mean, std, n = float(record["paper_stat_mean"]), record.get("paper_stat_std"), int(record["n_seeds"])
    std = None if is_missing(std) else float(std)
    low, high = mean_interval(mean, 0.0 if std is None else std, n)  # the interval compare_means uses
    return {"mean": mean, "std": std, "n_seeds": n, "low": _finite_or_none(low), "high": _finite_or_none(high)}


def compare_sources(regenerated: dict, official: dict) -> tuple[str, Comparison]:
    """The outcome of one cell present in both sources, and the ``Comparison`` it came from.

    ``compare_means`` is written for paper versus ours and checks only our side's seeds and interval
    width; here both sides are our runs, so the regenerated side (in the paper's slot, with its own
    seed count) must pass the same width check before the cell counts as the same."""
    comparison = compare_means(regenerated["paper_stat_mean"], regenerated.get("paper_stat_std"),
                               official["paper_stat_mean"], official.get("paper_stat_std"), int(official["n_seeds"]),
                               paper_seeds=int(regenerated["n_seeds"]))
    outcome = _WORDING[comparison.verdict]
    half_width = (comparison.paper_high - comparison.paper_low) / 2  # infinite for one seed
    if outcome == SAME and half_width > MAX_HALF_WIDTH + 1e-9:  # the slack compare_means allows at a limit
        outcome = INCONCLUSIVE
    return outcome, comparison


def side_by_side_rows(regenerated: pd.DataFrame | None, official: pd.DataFrame | None) -> list[dict]:
    """One row per cell with runs in either table: both sources' values, the paper's, and their comparison.

    Rows follow the regenerated table's order, then the cells only the official-data table has. A side
    without runs is None (the page shows it as missing); only cells in both are compared."""
    by_regenerated, by_official = _cells_with_runs(regenerated), _cells_with_runs(official)
    rows = []
    for key in [*by_regenerated, *(k for k in by_official if k not in by_regenerated)]:
        regen, released = by_regenerated.get(key), by_official.get(key)
        either = regen if regen is not None else released  # both carry the same paper value
        row = {**dict(zip(CELL_KEYS, key)), "method_label": method_label(key[1]),
               "cell_id": "|".join("" if k is None else str(k) for k in key),
               "paper_mean": either.get("paper_mean"), "paper_std": either.get("paper_std"),
               "regenerated": _side(regen), "official": _side(released),
               "diff": None, "diff_ci_low": None, "diff_ci_high": None}
        if regen is None or released is None:
            row["comparison"] = NO_OFFICIAL if released is None else NO_REGENERATED
        else:
            outcome, c = compare_sources(regen, released)
            row.update(comparison=outcome, diff=c.diff,
                       diff_ci_low=_finite_or_none(c.diff_low), diff_ci_high=_finite_or_none(c.diff_high))
        rows.append(row)
    return rows


def outcome_counts(rows: list[dict]) -> dict[str, int]:
    """Outcome -> number of cells, in ``OUTCOMES`` order, outcomes with no cell left out."""
    counts = {outcome: sum(r["comparison"] == outcome for r in rows) for outcome in OUTCOMES}
    return {k: n for k, n in counts.items() if n}


# ------------------------------------------------------------------------------------------------
# The page's section


def fetch_command(tasks, resources: str = "resources") -> str:
    """The command that fetches the released files of ``tasks`` (v3 names; those without a file are left
    out) into the resources folder."""
    names = []
    for task in dict.fromkeys(tasks):
        try:
            names.append(release_task(task).removesuffix("-v2"))
        except ConfigError:  # no released file for this task: its cells stay missing in the official data
            continue
    files = names[0] if len(names) == 1 else "{" + ",".join(names) + "}"  # bash expands braces of 2 or more
    folder = "" if str(resources) == "resources" else f" --resources {resources}"  # the fetch's own default
    return f"python -m ipl fetch --allow-unpinned {RESOURCE_FOLDER}/{files}-v2_{PAIRS}.npz{folder}"


def data_source_section(root: Path, config: dict, table: str, scale: str | None, experiments) -> dict | None:
    """The side-by-side section of a table page, or None when there is no official-data table at ``scale``."""
    if table not in TABLES or scale is None:
        return None
    root = Path(root)
    official_path, regenerated_path = official_table_path(table, scale), at_scale(f"results/{table}.csv", scale)
    if not (root / official_path).is_file():
        return None
    regenerated = pd.read_csv(root / regenerated_path) if (root / regenerated_path).is_file() else None
    rows = side_by_side_rows(regenerated, pd.read_csv(root / official_path))
    tasks = [t for e in experiments for t in config["experiments"][e]["tasks"]]
    resources = (config.get("benchmark") or {}).get("resources", "resources")
    return {
        "rows": rows, "counts": outcome_counts(rows), "rule": COMPARISON_RULE,
        "regenerated_file": regenerated_path, "official_file": official_path,
        "regenerated_exists": regenerated is not None,
        "release_files": f"{resources}/{RESOURCE_FOLDER}/<task>-v2_{PAIRS}.npz",
        "fetch_command": fetch_command(tasks, resources),
        "command": f"snakemake --cores 2 results/{table}.csv --config scale={scale} data_source=official",
    }
