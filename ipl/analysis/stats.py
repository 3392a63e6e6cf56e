"""Per-cell statistics over seeds: the paper's max-of-seed-mean, the final point and an IQM with a bootstrap CI.

A *cell* is a group of runs that differ only by seed. Every statistic is in percent (success x 100).

Conventions (kept in one place so tables and the site agree):

* Only evaluation steps that every seed of the cell reached are used, so a seed that stopped
  early shortens the curve instead of silently changing the number of seeds per step.
* Standard deviations are across seeds with numpy's default ``ddof=0`` (population std), as in the
  official plotter's printed ``Max ... ± ...`` summary and ``tools/parse_sweep.py``.
* Ties for the maximum seed-mean go to the earliest step.
* The IQM's per-seed scores are each seed's success at the step the paper statistic picked, so the
  IQM describes the same checkpoint as the paper-style number.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

DEFAULT_N_RESAMPLES = 10_000
DEFAULT_BOOTSTRAP_SEED = 0
IQM_TRIM = 0.25

CELL_STAT_COLUMNS = (
    "n_seeds",
    "paper_stat_mean",
    "paper_stat_std",
    "paper_stat_step",
    "final_mean",
    "final_std",
    "final_step",
    "iqm",
    "iqm_ci_low",
    "iqm_ci_high",
)


@dataclass(frozen=True)
class PointStatistic:
    """Seed mean and std (both x100) of the success rate at one evaluation step."""

    mean: float
    std: float
    step: int
    n_seeds: int


@dataclass(frozen=True)
class IQMResult:
    iqm: float
    ci_low: float
    ci_high: float


def success_matrix(curves: pd.DataFrame) -> pd.DataFrame:
    """Success rate as a (step x seed) table, restricted to steps every seed evaluated."""
    missing = [c for c in ("seed", "step", "success_rate") if c not in curves.columns]
    if missing:
        raise ValueError(f"curves lack column(s) {missing}")
    if curves.empty:
        raise ValueError("cell has no curve rows")
    duplicated = curves.duplicated(subset=["seed", "step"])
    if duplicated.any():
        example = curves.loc[duplicated, ["seed", "step"]].iloc[0].to_dict()
        raise ValueError(
            f"cell has more than one row for seed/step {example}: the group mixes runs that differ "
            "by more than the seed"
        )
    matrix = curves.pivot(index="step", columns="seed", values="success_rate").sort_index()
    matrix = matrix.dropna(axis="index", how="any")
    if matrix.empty:
        raise ValueError("the seeds of this cell share no evaluation step")
    return matrix


def paper_statistic(curves: pd.DataFrame) -> PointStatistic:
    """Max over steps of the seed-mean success, with the seed std at that step (Appendix C, Table 2).

    ``curves`` holds one cell: columns ``seed``, ``step``, ``success_rate``.
    """
    matrix = success_matrix(curves)
    seed_mean = matrix.mean(axis="columns").to_numpy()
    best = int(np.argmax(seed_mean))  # argmax returns the first maximum, i.e. the earliest step
    at_best = matrix.iloc[best].to_numpy(dtype=float)
    return PointStatistic(
        mean=float(np.mean(at_best) * 100.0),
        std=float(np.std(at_best) * 100.0),
        step=int(matrix.index[best]),
        n_seeds=int(matrix.shape[1]),
    )


def final_statistic(curves: pd.DataFrame) -> PointStatistic:
    """Seed mean and std of the success at the last evaluation step all seeds reached."""
    matrix = success_matrix(curves)
    last = matrix.iloc[-1].to_numpy(dtype=float)
    return PointStatistic(
        mean=float(np.mean(last) * 100.0),
        std=float(np.std(last) * 100.0),
        step=int(matrix.index[-1]),
        n_seeds=int(matrix.shape[1]),
    )


def seed_scores_at(curves: pd.DataFrame, step: int) -> np.ndarray:
    """Each seed's success (x100) at ``step``, ordered by seed."""
    matrix = success_matrix(curves)
    if step not in matrix.index:
        raise ValueError(f"step {step} is not an evaluation step shared by all seeds")
    return matrix.loc[step].to_numpy(dtype=float) * 100.0


def _trimmed_mean(sample, axis=-1):
    return scipy_stats.trim_mean(sample, IQM_TRIM, axis=axis)


def iqm_with_ci(
    values: Sequence[float],
    confidence: float = 0.95,
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> IQMResult:
    """Interquartile mean of ``values`` with a percentile bootstrap CI (``scipy.stats.bootstrap``).

    The percentile method is the one rliable (Agarwal et al., 2021) uses for IQM intervals; BCa's
    jackknife acceleration is unstable with five seeds. One value, or all values equal, gives a
    zero-width CI at the point estimate, since resampling cannot produce any spread.
    """
    sample = np.asarray(values, dtype=float).ravel()
    if sample.size == 0:
        raise ValueError("iqm_with_ci needs at least one value")
    if not np.all(np.isfinite(sample)):
        raise ValueError(f"iqm_with_ci got non-finite values: {sample.tolist()}")
    point = float(_trimmed_mean(sample))
    if sample.size == 1 or np.all(sample == sample[0]):
        return IQMResult(point, point, point)

    with warnings.catch_warnings():
        # Few distinct values can make scipy warn about a near-degenerate bootstrap distribution;
        # the interval is still the right percentile interval, so keep the warning out of logs.
        warnings.simplefilter("ignore", category=scipy_stats.DegenerateDataWarning)
        result = scipy_stats.bootstrap(
            (sample,),
            _trimmed_mean,
            n_resamples=n_resamples,
            confidence_level=confidence,
            method="percentile",
            vectorized=True,
            rng=np.random.default_rng(seed),
        )
    low, high = float(result.confidence_interval.low), float(result.confidence_interval.high)
    if not (np.isfinite(low) and np.isfinite(high)):
        low = high = point
    return IQMResult(point, low, high)


def cell_statistics(
    curves: pd.DataFrame,
    confidence: float = 0.95,
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> dict:
    """All statistics of one cell as a dict keyed by ``CELL_STAT_COLUMNS``."""
    peak = paper_statistic(curves)
    final = final_statistic(curves)
    iqm = iqm_with_ci(seed_scores_at(curves, peak.step), confidence, n_resamples, seed)
    return {
        "n_seeds": peak.n_seeds,
        "paper_stat_mean": peak.mean,
        "paper_stat_std": peak.std,
        "paper_stat_step": peak.step,
        "final_mean": final.mean,
        "final_std": final.std,
        "final_step": final.step,
        "iqm": iqm.iqm,
        "iqm_ci_low": iqm.ci_low,
        "iqm_ci_high": iqm.ci_high,
    }


def cell_table(
    df: pd.DataFrame,
    by: Sequence[str],
    confidence: float = 0.95,
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> pd.DataFrame:
    """One row per group of ``by`` (a cell), sorted by the keys, with ``CELL_STAT_COLUMNS``.

    Missing key values (e.g. no ``lam`` outside the ablation) form their own group rather than
    being dropped. The bootstrap seed is fixed, so the table is deterministic.
    """
    by = list(by)
    missing = [c for c in by if c not in df.columns]
    if missing:
        raise ValueError(f"cannot group by missing column(s) {missing}")
    rows = []
    for keys, cell in df.groupby(by, dropna=False, sort=True):
        keys = keys if isinstance(keys, tuple) else (keys,)
        key_values = dict(zip(by, keys))
        try:
            stats_row = cell_statistics(cell, confidence, n_resamples, seed)
        except ValueError as exc:
            raise ValueError(f"cell {key_values}: {exc}") from exc
        rows.append({**key_values, **stats_row})
    table = pd.DataFrame(rows, columns=by + list(CELL_STAT_COLUMNS))
    for col in ("n_seeds", "paper_stat_step", "final_step"):
        table[col] = table[col].astype("Int64")
    return table
