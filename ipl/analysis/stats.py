"""Per-cell statistics over seeds: the paper's max-of-seed-mean, the final point and an IQM with a bootstrap CI.

A *cell* is a group of runs that differ only by seed. Every statistic is in percent: the success
rate x 100 (MetaWorld, RoboMimic) or the D4RL normalised score, which the runs already write x100
(``metric="normalised_score"``; see :data:`METRICS`).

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

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

from .curves import SCORE_SUITES

# Curve column -> factor that puts it in percent.
METRICS = {"success_rate": 100.0, "normalised_score": 1.0}
METRIC_LABELS = {"success_rate": "Success rate (%)", "normalised_score": "D4RL normalised score"}
DEFAULT_METRIC = "success_rate"
# Table 1 also reports the mean of the last few evaluations; the official plotter prints the last three.
DEFAULT_LAST_K = 3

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


# Table 1 (benchmark track): final checkpoint, mean of the last k checkpoints, IQM of the latter.
BENCHMARK_STAT_COLUMNS = (
    "n_seeds",
    "final_mean",
    "final_std",
    "final_step",
    "last_k",
    "last_k_first_step",
    "last_k_mean",
    "last_k_std",
    "iqm",
    "iqm_ci_low",
    "iqm_ci_high",
)


@dataclass(frozen=True)
class PointStatistic:
    """Seed mean and std (both in percent) of the metric at one evaluation step."""

    mean: float
    std: float
    step: int
    n_seeds: int


@dataclass(frozen=True)
class IQMResult:
    iqm: float
    ci_low: float
    ci_high: float


def _check_metric(metric: str) -> float:
    if metric not in METRICS:
        raise ValueError(f"unknown metric {metric!r} (allowed: {', '.join(METRICS)})")
    return METRICS[metric]


def metric_matrix(curves: pd.DataFrame, metric: str = DEFAULT_METRIC) -> pd.DataFrame:
    """``metric`` (as in the curves, not yet in percent) as a (step x seed) table, restricted to
    steps every seed evaluated."""
    _check_metric(metric)
    missing = [c for c in ("seed", "step", metric) if c not in curves.columns]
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
    values = curves.assign(**{metric: pd.to_numeric(curves[metric]).astype(float)})
    matrix = values.pivot(index="step", columns="seed", values=metric).sort_index()
    matrix = matrix.dropna(axis="index", how="any")
    if matrix.empty:
        raise ValueError(f"the seeds of this cell share no evaluation step with a {metric} value")
    return matrix


def success_matrix(curves: pd.DataFrame) -> pd.DataFrame:
    """Success rate as a (step x seed) table, restricted to steps every seed evaluated."""
    return metric_matrix(curves, "success_rate")


def paper_statistic(curves: pd.DataFrame, metric: str = DEFAULT_METRIC) -> PointStatistic:
    """Max over steps of the seed-mean success, with the seed std at that step (Appendix C, Table 2).

    ``curves`` holds one cell: columns ``seed``, ``step``, ``success_rate`` (or ``metric``).
    """
    factor = _check_metric(metric)
    matrix = metric_matrix(curves, metric)
    seed_mean = matrix.mean(axis="columns").to_numpy()
    best = int(np.argmax(seed_mean))  # argmax returns the first maximum, i.e. the earliest step
    at_best = matrix.iloc[best].to_numpy(dtype=float)
    return PointStatistic(
        mean=float(np.mean(at_best) * factor),
        std=float(np.std(at_best) * factor),
        step=int(matrix.index[best]),
        n_seeds=int(matrix.shape[1]),
    )


def final_statistic(curves: pd.DataFrame, metric: str = DEFAULT_METRIC) -> PointStatistic:
    """Seed mean and std of the metric at the last evaluation step all seeds reached."""
    factor = _check_metric(metric)
    matrix = metric_matrix(curves, metric)
    last = matrix.iloc[-1].to_numpy(dtype=float)
    return PointStatistic(
        mean=float(np.mean(last) * factor),
        std=float(np.std(last) * factor),
        step=int(matrix.index[-1]),
        n_seeds=int(matrix.shape[1]),
    )


@dataclass(frozen=True)
class LastKStatistic:
    """Each seed's mean over the last ``k`` shared evaluation steps; mean and std of those (percent)."""

    mean: float
    std: float
    k: int  # evaluations averaged (fewer than asked if the curve is shorter)
    first_step: int
    last_step: int
    n_seeds: int
    seed_scores: tuple[float, ...]  # per seed, ordered by seed


def last_k_statistic(curves: pd.DataFrame, k: int = DEFAULT_LAST_K, metric: str = DEFAULT_METRIC) -> LastKStatistic:
    """Mean over seeds (± std, ddof = 0) of each seed's mean over its last ``k`` evaluations.

    Only steps every seed reached count, so "last k" means the same checkpoints for every seed.
    """
    if k < 1:
        raise ValueError(f"last_k must be at least 1, got {k}")
    factor = _check_metric(metric)
    tail = metric_matrix(curves, metric).iloc[-k:]
    per_seed = tail.mean(axis="index").to_numpy(dtype=float) * factor
    return LastKStatistic(
        mean=float(np.mean(per_seed)),
        std=float(np.std(per_seed)),
        k=int(tail.shape[0]),
        first_step=int(tail.index[0]),
        last_step=int(tail.index[-1]),
        n_seeds=int(tail.shape[1]),
        seed_scores=tuple(float(v) for v in per_seed),
    )


# Figure 6's ablation tables also give the level of the last quarter of training: one checkpoint of 20
# episodes is noisy, and a run that peaks early and falls back is judged by where it settles.
LATE_FRACTION = 0.25
LATE_STAT_COLUMNS = ("late_mean", "late_std", "late_first_step", "late_evaluations")


def late_statistic(curves: pd.DataFrame, metric: str = DEFAULT_METRIC, fraction: float = LATE_FRACTION) -> LastKStatistic:
    """:func:`last_k_statistic` over the evaluations after step (1 − ``fraction``) · (last step): at
    200k steps evaluated every 2,500, the 20 from 152,500 to 200,000 (at least the last one)."""
    if not 0 < fraction <= 1:
        raise ValueError(f"fraction must be in (0, 1], got {fraction}")
    steps = metric_matrix(curves, metric).index
    k = int((steps > (1 - fraction) * steps[-1]).sum())
    return last_k_statistic(curves, max(k, 1), metric)


def late_table(df: pd.DataFrame, by: Sequence[str], metric: str = DEFAULT_METRIC,
               fraction: float = LATE_FRACTION) -> pd.DataFrame:
    """One row per group of ``by`` with ``LATE_STAT_COLUMNS`` (see :func:`late_statistic`)."""
    def statistics(cell):
        late = late_statistic(cell, metric, fraction)
        return {"late_mean": late.mean, "late_std": late.std, "late_first_step": late.first_step,
                "late_evaluations": late.k}
    return _grouped(df, by, statistics, LATE_STAT_COLUMNS, ("late_first_step", "late_evaluations"))


def seed_scores_at(curves: pd.DataFrame, step: int, metric: str = DEFAULT_METRIC) -> np.ndarray:
    """Each seed's metric (in percent) at ``step``, ordered by seed."""
    factor = _check_metric(metric)
    matrix = metric_matrix(curves, metric)
    if step not in matrix.index:
        raise ValueError(f"step {step} is not an evaluation step shared by all seeds")
    return matrix.loc[step].to_numpy(dtype=float) * factor


def infer_metric(df: pd.DataFrame) -> str:
    """The headline metric of a set of runs: the normalised score for D4RL, else the success rate.

    Decided by the ``suite`` column when present, otherwise by which column holds values.
    """
    if "suite" in df.columns and df["suite"].notna().any():
        suites = set(df["suite"].dropna().astype(str))
        scored = {s in SCORE_SUITES for s in suites}
        if len(scored) > 1:
            raise ValueError(f"runs mix suites with different metrics: {sorted(suites)}")
        return "normalised_score" if scored.pop() else "success_rate"
    has = lambda col: col in df.columns and pd.to_numeric(df[col], errors="coerce").notna().any()  # noqa: E731
    return "normalised_score" if has("normalised_score") and not has("success_rate") else "success_rate"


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
    metric: str = DEFAULT_METRIC,
) -> dict:
    """All statistics of one cell as a dict keyed by ``CELL_STAT_COLUMNS``."""
    peak = paper_statistic(curves, metric)
    final = final_statistic(curves, metric)
    iqm = iqm_with_ci(seed_scores_at(curves, peak.step, metric), confidence, n_resamples, seed)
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


def benchmark_cell_statistics(
    curves: pd.DataFrame,
    metric: str,
    last_k: int = DEFAULT_LAST_K,
    confidence: float = 0.95,
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> dict:
    """Table 1's statistics of one cell, keyed by ``BENCHMARK_STAT_COLUMNS``: the final checkpoint,
    the mean of the last ``last_k`` checkpoints, and the IQM (with a bootstrap CI) of the per-seed
    last-``last_k`` means."""
    final = final_statistic(curves, metric)
    tail = last_k_statistic(curves, last_k, metric)
    iqm = iqm_with_ci(tail.seed_scores, confidence, n_resamples, seed)
    return {
        "n_seeds": tail.n_seeds,
        "final_mean": final.mean,
        "final_std": final.std,
        "final_step": final.step,
        "last_k": tail.k,
        "last_k_first_step": tail.first_step,
        "last_k_mean": tail.mean,
        "last_k_std": tail.std,
        "iqm": iqm.iqm,
        "iqm_ci_low": iqm.ci_low,
        "iqm_ci_high": iqm.ci_high,
    }


def _grouped(df: pd.DataFrame, by: Sequence[str], statistics, columns: Sequence[str], int_columns) -> pd.DataFrame:
    by = list(by)
    missing = [c for c in by if c not in df.columns]
    if missing:
        raise ValueError(f"cannot group by missing column(s) {missing}")
    rows = []
    for keys, cell in df.groupby(by, dropna=False, sort=True):
        keys = keys if isinstance(keys, tuple) else (keys,)
        key_values = dict(zip(by, keys))
        try:
            stats_row = statistics(cell)
        except ValueError as exc:
            raise ValueError(f"cell {key_values}: {exc}") from exc
        rows.append({**key_values, **stats_row})
    table = pd.DataFrame(rows, columns=by + list(columns))
    for col in int_columns:
        table[col] = table[col].astype("Int64")
    return table


def cell_table(
    df: pd.DataFrame,
    by: Sequence[str],
    confidence: float = 0.95,
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
    metric: str = DEFAULT_METRIC,
) -> pd.DataFrame:
    """One row per group of ``by`` (a cell), sorted by the keys, with ``CELL_STAT_COLUMNS``.

    Missing key values (e.g. no ``lam`` outside the ablation) form their own group rather than
    being dropped. The bootstrap seed is fixed, so the table is deterministic.
    """
    return _grouped(
        df, by, lambda cell: cell_statistics(cell, confidence, n_resamples, seed, metric),
        CELL_STAT_COLUMNS, ("n_seeds", "paper_stat_step", "final_step"),
    )


def benchmark_cell_table(
    df: pd.DataFrame,
    by: Sequence[str],
    metric: str,
    last_k: int = DEFAULT_LAST_K,
    confidence: float = 0.95,
    n_resamples: int = DEFAULT_N_RESAMPLES,
    seed: int = DEFAULT_BOOTSTRAP_SEED,
) -> pd.DataFrame:
    """Like :func:`cell_table`, with Table 1's ``BENCHMARK_STAT_COLUMNS``."""
    return _grouped(
        df, by, lambda cell: benchmark_cell_statistics(cell, metric, last_k, confidence, n_resamples, seed),
        BENCHMARK_STAT_COLUMNS, ("n_seeds", "final_step", "last_k", "last_k_first_step"),
    )


# --------------------------------------------------------------------------------------------
# Paper versus ours: the per-cell verdict

PAPER_SEEDS = 5  # the paper reports mean ± std over 5 seeds (Appendix C)
AGREE_TOLERANCE = 10.0  # points (success-rate % or D4RL score): a smaller difference counts as the same
MAX_HALF_WIDTH = 15.0  # points: our 95% interval must be at most this wide each side to support "agrees"
VERDICT_CONFIDENCE = 0.95
AGREES, INCONCLUSIVE, DIFFERS = "agrees", "inconclusive", "differs"
NO_PAPER_VALUE, NO_RUNS = "no paper value", "no runs"
VERDICTS = (AGREES, INCONCLUSIVE, DIFFERS, NO_PAPER_VALUE, NO_RUNS)
VERDICT_RULE = (
    f"Both sides are means over seeds with a std over seeds (ddof = 0; the paper's over {PAPER_SEEDS} seeds), "
    "so each has a standard error std / √(n − 1). A Welch t-test compares the two means: "
    f"*differs* when its {VERDICT_CONFIDENCE:.0%} interval of the difference excludes 0; "
    f"*agrees* when it does not, the difference is at most {AGREE_TOLERANCE:g} points "
    f"and our own {VERDICT_CONFIDENCE:.0%} t-interval is at most ±{MAX_HALF_WIDTH:g} points wide; "
    "*inconclusive* otherwise (our seeds are too few or too spread to tell, or the gap is large but not "
    "significant). Fewer than 2 of our seeds is inconclusive."
)


@dataclass(frozen=True)
class Comparison:
    """One cell's ours-versus-paper comparison (all in points, i.e. percent)."""

    diff: float  # ours − paper
    diff_low: float  # Welch 95% interval of the difference
    diff_high: float
    ours_low: float  # our mean's 95% t-interval
    ours_high: float
    paper_low: float  # the paper mean's 95% t-interval (from its std over PAPER_SEEDS seeds)
    paper_high: float
    verdict: str


def standard_error(std: float, n: int) -> float:
    """Standard error of a mean from a population std (ddof = 0) over ``n`` values: std / √(n − 1)."""
    return float(std) / math.sqrt(n - 1) if n > 1 else math.inf


def _t_quantile(df: float, confidence: float = VERDICT_CONFIDENCE) -> float:
    return float(scipy_stats.t.ppf(0.5 + confidence / 2, df))


def mean_interval(mean: float, std: float, n: int, confidence: float = VERDICT_CONFIDENCE) -> tuple[float, float]:
    """The t-interval of a mean over ``n`` seeds; infinite for one seed, a point for zero spread."""
    se = standard_error(std, n)
    if se == 0:
        return float(mean), float(mean)
    if not math.isfinite(se):
        return -math.inf, math.inf
    half = _t_quantile(n - 1, confidence) * se
    return float(mean) - half, float(mean) + half


def welch_interval(d: float, se_a: float, n_a: int, se_b: float, n_b: int,
                   confidence: float = VERDICT_CONFIDENCE) -> tuple[float, float]:
    """Interval of a difference of two means with Welch–Satterthwaite degrees of freedom."""
    variance = se_a**2 + se_b**2
    if variance == 0:
        return d, d
    if not math.isfinite(variance):
        return -math.inf, math.inf
    df = variance**2 / (se_a**4 / (n_a - 1) + se_b**4 / (n_b - 1))
    half = _t_quantile(df, confidence) * math.sqrt(variance)
    return d - half, d + half


def compare_means(paper_mean: float, paper_std: float, ours_mean: float, ours_std: float, n_seeds: int,
                  paper_seeds: int = PAPER_SEEDS) -> Comparison:
    """The verdict of one cell, from both sides' uncertainty (the text of :data:`VERDICT_RULE`).

    Each side is a mean over seeds with its std over seeds (ddof = 0, as the paper and the
    official plotter print it), so its standard error is std / √(n − 1): the paper's over
    ``paper_seeds`` (5), ours over ``n_seeds``. With d = ours − paper:

    * **differs** when the Welch 95% interval of d (Welch–Satterthwaite degrees of freedom)
      excludes 0: the two means are different beyond both sides' noise;
    * **agrees** when it does not, and |d| ≤ ``AGREE_TOLERANCE`` (10 points), and our own 95%
      t-interval is at most ± ``MAX_HALF_WIDTH`` (15 points): close, and known well enough to say so;
    * **inconclusive** otherwise: a gap that is large but not significant, or our interval too
      wide to tell (three seeds with a spread of 40 points say little). One seed is inconclusive.

    A missing std counts as 0 (a paper mean without a std is taken as exact). E.g. paper
    89.8 ± 11.3 against ours 30.0 ± 42.4 over 3 seeds: d = −59.8, interval about ±125 -> not
    significant, but far from 10 points -> inconclusive.
    """
    paper_std = 0.0 if is_missing(paper_std) else float(paper_std)
    ours_std = 0.0 if is_missing(ours_std) else float(ours_std)
    n = int(n_seeds)
    d = float(ours_mean) - float(paper_mean)
    se_paper, se_ours = standard_error(paper_std, paper_seeds), standard_error(ours_std, n)
    low, high = welch_interval(d, se_ours, n, se_paper, paper_seeds)
    ours_low, ours_high = mean_interval(ours_mean, ours_std, n)
    paper_low, paper_high = mean_interval(paper_mean, paper_std, paper_seeds)
    slack = 1e-9  # so that a value exactly at a limit counts as inside
    if n < 2:
        verdict = INCONCLUSIVE
    elif low > slack or high < -slack:
        verdict = DIFFERS
    elif abs(d) <= AGREE_TOLERANCE + slack and (ours_high - ours_low) / 2 <= MAX_HALF_WIDTH + slack:
        verdict = AGREES
    else:
        verdict = INCONCLUSIVE
    return Comparison(d, low, high, ours_low, ours_high, paper_low, paper_high, verdict)


def is_missing(value) -> bool:
    """None, pandas NA or NaN (a cell the paper or our runs do not give)."""
    if value is None or value is pd.NA:
        return True
    try:
        return math.isnan(float(value))
    except (TypeError, ValueError):
        return False
