"""Fast tests of ipl.analysis on synthetic curves built here, plus a check of paper_results.csv."""

from __future__ import annotations

import csv
import re
import warnings
from pathlib import Path

import matplotlib.image
import numpy as np
import pandas as pd
import pytest

from ipl.analysis import curves, stats, tables

REPO = Path(__file__).resolve().parents[1]
PAPER_CSV = REPO / "workflow" / "resources" / "paper_results.csv"
APPENDIX = Path("/work/shared/paper/ipl-appendix.txt")
TABLE6_SOURCE = "IPL appendix, Table 6 (arXiv 2305.15363v2 appendix text in the project's paper source)"
TABLE2_SOURCE = (
    "not available: the numeric cells of the paper's main-text Table 2 are not in the project's paper source"
)
TABLE1_SOURCE = (
    "not available to this project (main-text Table 1): the numeric cells of the paper's main-text Table 1 "
    "are not in the project's paper source"
)
D4RL_DATASETS = {"hopper-medium-replay-v2": 500, "hopper-medium-expert-v2": 100,
                 "walker2d-medium-replay-v2": 500, "walker2d-medium-expert-v2": 100}
ROBOMIMIC_DATASETS = {"lift-ph": 100, "lift-mh": 500, "can-ph": 100, "can-mh": 500}
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


# --------------------------------------------------------------------------------------------
# Synthetic data


def cell_frame(success_by_seed: dict[int, list[float]], steps=(0, 2500, 5000)) -> pd.DataFrame:
    """One cell in long format: {seed: [success at each step]}."""
    rows = [
        {"seed": seed, "step": step, "success_rate": value}
        for seed, values in success_by_seed.items()
        for step, value in zip(steps, values)
    ]
    return pd.DataFrame(rows)


def write_curve(path: Path, steps, success, losses: dict[str, list[float]] | None = None) -> Path:
    frame = pd.DataFrame({"step": steps, "success_rate": success, "episode_return": np.arange(len(steps)) * 10.0})
    for name, values in (losses or {}).items():
        frame[name] = values
    path.parent.mkdir(parents=True, exist_ok=True)
    frame.to_csv(path, index=False)
    return path


def synthetic_runs(tmp_path: Path, cells: list[dict], seeds_success: dict, steps=(0, 2500, 5000)) -> pd.DataFrame:
    """Write one curve per (cell, seed) and load them; seeds_success maps a cell index to {seed: [success...]}."""
    records = []
    for index, meta in enumerate(cells):
        for seed, values in seeds_success[index].items():
            name = "_".join(str(v) for v in meta.values())
            path = write_curve(tmp_path / name / f"seed-{seed}" / "curve.csv", list(steps), values)
            records.append({**meta, "seed": seed, "path": str(path)})
    return curves.load_curves(records)


def table6_meta(task, method, arch, query_size, scale="quick"):
    return {"experiment": "table6", "task": task, "method": method, "arch": arch,
            "query_size": query_size, "scale": scale}


# --------------------------------------------------------------------------------------------
# Statistics


# Hand-worked cell: 2 seeds x 3 steps (0, 2500, 5000).
#   seed 1: 0.1, 0.8, 0.5
#   seed 2: 0.9, 0.6, 0.1
#   seed means per step: 0.5, 0.7, 0.3 -> max at step 2500 -> mean 70.0
#   values at 2500: 0.8, 0.6 -> ddof=0 std = |0.8 - 0.6| / 2 = 0.1 -> 10.0
#   (averaging each seed's own max would give (0.8 + 0.9) / 2 = 85, which the paper rejects)
#   final step 5000: 0.5, 0.1 -> mean 30.0, std 0.2 -> 20.0
HAND_CELL = {1: [0.1, 0.8, 0.5], 2: [0.9, 0.6, 0.1]}


def test_paper_statistic_hand_worked():
    result = stats.paper_statistic(cell_frame(HAND_CELL))
    assert result.mean == pytest.approx(70.0)
    assert result.std == pytest.approx(10.0)
    assert result.step == 2500
    assert result.n_seeds == 2


def test_final_statistic_hand_worked():
    result = stats.final_statistic(cell_frame(HAND_CELL))
    assert result.mean == pytest.approx(30.0)
    assert result.std == pytest.approx(20.0)
    assert result.step == 5000


def test_paper_statistic_ties_pick_earliest_step_and_uses_shared_steps():
    # Seed means 0.5, 0.5, 0.2: a tie, so the earlier step 0 wins.
    tie = cell_frame({1: [0.5, 0.5, 0.2], 2: [0.5, 0.5, 0.2]})
    assert stats.paper_statistic(tie).step == 0
    # Seed 2 stopped after step 2500: step 5000 (where seed 1 alone is 1.0) must not count.
    partial = pd.concat([
        cell_frame({1: [0.0, 0.4, 1.0]}),
        cell_frame({2: [0.0, 0.6]}, steps=(0, 2500)),
    ])
    peak = stats.paper_statistic(partial)
    assert (peak.step, peak.mean) == (2500, pytest.approx(50.0))
    assert stats.final_statistic(partial).step == 2500


def test_paper_statistic_rejects_duplicate_seed_steps():
    doubled = pd.concat([cell_frame(HAND_CELL), cell_frame(HAND_CELL)])
    with pytest.raises(ValueError, match="more than one row"):
        stats.paper_statistic(doubled)


def test_iqm_of_known_values_and_deterministic_ci():
    # 8 values, trim 25% = 2 from each end -> mean of [2, 3, 4, 5] = 3.5.
    values = [0, 1, 2, 3, 4, 5, 6, 100]
    first = stats.iqm_with_ci(values)
    assert first.iqm == pytest.approx(3.5)
    assert first.ci_low <= first.iqm <= first.ci_high
    assert first.ci_low < first.ci_high
    assert stats.iqm_with_ci(values) == first
    assert stats.iqm_with_ci(values, n_resamples=2000, seed=7) == stats.iqm_with_ci(values, n_resamples=2000, seed=7)


def test_iqm_degenerate_cases_give_point_ci_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert stats.iqm_with_ci([42.0]) == stats.IQMResult(42.0, 42.0, 42.0)
        assert stats.iqm_with_ci([5.0, 5.0, 5.0, 5.0, 5.0]) == stats.IQMResult(5.0, 5.0, 5.0)
        near = stats.iqm_with_ci([0.0, 0.0, 0.0, 0.0, 5.0])
    assert near.ci_low <= near.iqm <= near.ci_high
    with pytest.raises(ValueError):
        stats.iqm_with_ci([])


def test_cell_table_columns_and_determinism():
    frame = pd.concat([
        cell_frame(HAND_CELL).assign(task="a", method="m"),
        cell_frame({1: [0.2, 0.2, 0.2], 2: [0.4, 0.4, 0.4], 3: [0.6, 0.6, 0.6]}).assign(task="b", method="m"),
    ])
    table = stats.cell_table(frame, by=["task", "method"])
    assert list(table.columns) == ["task", "method", *stats.CELL_STAT_COLUMNS]
    assert list(table["task"]) == ["a", "b"]
    row_a = table.iloc[0]
    assert (row_a.n_seeds, row_a.paper_stat_step, row_a.final_step) == (2, 2500, 5000)
    assert row_a.paper_stat_mean == pytest.approx(70.0)
    # IQM of the per-seed scores at the chosen step [80, 60]: 2 values, nothing trimmed -> 70.
    assert row_a.iqm == pytest.approx(70.0)
    assert row_a.iqm_ci_low <= 70.0 <= row_a.iqm_ci_high
    # Cell b is flat; first step of the tie is reported, IQM of [20, 40, 60] trims 0 -> 40.
    row_b = table.iloc[1]
    assert (row_b.paper_stat_step, row_b.paper_stat_mean) == (0, pytest.approx(40.0))
    assert row_b.iqm == pytest.approx(40.0)
    pd.testing.assert_frame_equal(table, stats.cell_table(frame, by=["task", "method"]))


def test_cell_table_names_the_cell_mixing_runs():
    mixed = pd.concat([cell_frame(HAND_CELL), cell_frame(HAND_CELL)]).assign(task="x")
    with pytest.raises(ValueError, match="'task': 'x'"):
        stats.cell_table(mixed, by=["task"])


# --------------------------------------------------------------------------------------------
# Loading curves


def test_load_curves_long_format(tmp_path):
    ipl = write_curve(tmp_path / "ipl.csv", [0, 2500], [0.0, 0.5], {"loss_preference": [1.0, 0.5]})
    mr = write_curve(tmp_path / "mr.csv", [0, 2500], [0.1, 0.2], {"loss_reward": [2.0, 1.0]})
    base = {"experiment": "fig6_lambda", "task": "drawer-open-v3", "arch": "3x256", "query_size": 500, "seed": 1}
    df = curves.load_curves([
        {**base, "method": "ipl_iql", "lam": 0.5, "path": str(ipl)},
        {**base, "method": "mr_iql", "reward_steps": 20000, "scale": "quick", "path": str(mr)},
    ])
    assert len(df) == 4
    assert "path" not in df.columns
    assert list(df.columns[: len(curves.METADATA_COLUMNS)]) == list(curves.METADATA_COLUMNS)
    assert {"step", "success_rate", "episode_return", "loss_preference", "loss_reward"} <= set(df.columns)
    ipl_rows = df[df["method"] == "ipl_iql"]
    assert ipl_rows["loss_reward"].isna().all() and ipl_rows["lam"].eq(0.5).all()
    assert ipl_rows["reward_steps"].isna().all() and ipl_rows["scale"].isna().all()
    assert df["step"].dtype == np.int64


def test_load_curves_errors_name_the_file(tmp_path):
    base = {"experiment": "table6", "task": "t", "method": "m", "arch": "2x64", "query_size": 500, "seed": 1}
    missing = tmp_path / "nope" / "curve.csv"
    with pytest.raises(curves.CurveError, match=re.escape(str(missing))):
        curves.load_curves([{**base, "path": str(missing)}])
    no_success = tmp_path / "bad.csv"
    pd.DataFrame({"step": [0, 2500], "episode_return": [1.0, 2.0]}).to_csv(no_success, index=False)
    with pytest.raises(curves.CurveError, match=re.escape(str(no_success)) + ".*success_rate"):
        curves.load_curves([{**base, "path": str(no_success)}])
    no_step = tmp_path / "nostep.csv"
    pd.DataFrame({"success_rate": [0.0]}).to_csv(no_step, index=False)
    with pytest.raises(curves.CurveError, match=re.escape(str(no_step)) + ".*step"):
        curves.load_curves([{**base, "path": str(no_step)}])
    with pytest.raises(curves.CurveError, match="lacks key"):
        curves.load_curves([{"path": str(no_step)}])


def test_write_long_csv_roundtrip_without_leftovers(tmp_path):
    path = write_curve(tmp_path / "c.csv", [0, 2500], [0.0, 0.5], {"loss_actor": [1.0, 0.5]})
    df = curves.load_curves([{"experiment": "table2", "task": "t", "method": "m", "arch": "3x256",
                              "query_size": 500, "seed": 3, "scale": "smoke", "path": str(path)}])
    out = tmp_path / "out" / "curves_long.csv"
    curves.write_long_csv(df, out)
    assert sorted(p.name for p in out.parent.iterdir()) == ["curves_long.csv"]
    pd.testing.assert_frame_equal(curves.read_long_csv(out), df, check_dtype=False)


# --------------------------------------------------------------------------------------------
# Result tables


@pytest.mark.parametrize(
    "paper_mean, paper_std, ours, ours_std, n_seeds, expected",
    [
        # The drawer-open IPL-AWAC 500 cell: SE ours 42.4/√2 = 29.98, paper 11.3/√4 = 5.65,
        # Welch df ≈ 2.1, t ≈ 4.1: the 95% interval of −59.8 is about ±125 -> contains 0, but the gap
        # is far above 10 points -> inconclusive (it "agreed" under the old IQM-CI rule).
        (89.8, 11.3, 30.0, 42.4, 3, "inconclusive"),
        # 0 on every seed against 13.4 ± 13.9: −13.4 ± t(4) 2.776 × 6.95 = [−32.7, 5.9] -> not
        # significant, but 13.4 > 10 points -> inconclusive, not "agrees".
        (13.4, 13.9, 0.0, 0.0, 3, "inconclusive"),
        # 0 against 99.5 ± 0.9: −99.5 ± 2.776 × 0.45 -> excludes 0 -> differs.
        (99.5, 0.9, 0.0, 0.0, 3, "differs"),
        # 96.7 ± 4.7 over 3 seeds against 95.8 ± 5.2: our interval ± 4.303 × 3.32 = ± 14.3 (<= 15),
        # gap 0.9, Welch interval ≈ 0.9 ± 11.4 -> agrees.
        (95.8, 5.2, 96.7, 4.7, 3, "agrees"),
        # A small gap (2) but our interval is ± 4.303 × 7.07 = ± 30.4 -> too wide to tell.
        (50.0, 10.0, 52.0, 10.0, 3, "inconclusive"),
        # One seed has no spread to estimate -> inconclusive whatever the values.
        (50.0, 10.0, 50.0, 0.0, 1, "inconclusive"),
        # No spread on either side: equal means agree, different means differ.
        (50.0, 0.0, 50.0, 0.0, 5, "agrees"),
        (50.0, 0.0, 60.0, 0.0, 5, "differs"),
        # A gap of exactly the 10-point tolerance, not significant (± 2.776 × 10), ours exact -> agrees.
        (50.0, 20.0, 60.0, 0.0, 5, "agrees"),
        (float("nan"), float("nan"), 60.0, 5.0, 3, "no paper value"),
        (50.0, 5.0, float("nan"), float("nan"), 0, "no runs"),
    ],
)
def test_verdict(paper_mean, paper_std, ours, ours_std, n_seeds, expected):
    assert tables.verdict(paper_mean, paper_std, ours, ours_std, n_seeds) == expected


def test_comparison_intervals_by_hand():
    # 0 ± 0 over 3 seeds against 13.4 ± 13.9 over 5: only the paper side is uncertain, df = 4.
    c = stats.compare_means(13.4, 13.9, 0.0, 0.0, 3)
    half = 2.7764451 * 13.9 / 2
    assert (c.diff_low, c.diff_high) == (pytest.approx(-13.4 - half), pytest.approx(-13.4 + half))
    assert (c.ours_low, c.ours_high) == (0.0, 0.0)
    assert (c.paper_low, c.paper_high) == (pytest.approx(13.4 - half), pytest.approx(13.4 + half))
    # Ours 30.0 ± 42.4 over 3 seeds: t(2) = 4.3027 times 42.4 / √2.
    c = stats.compare_means(89.8, 11.3, 30.0, 42.4, 3)
    assert c.ours_high - 30.0 == pytest.approx(4.3026527 * 42.4 / np.sqrt(2))
    assert c.diff_low < 0 < c.diff_high and c.verdict == "inconclusive"
    assert "Welch" in stats.VERDICT_RULE and "inconclusive" in stats.VERDICT_RULE


def table6_synthetic(tmp_path):
    cells = [
        # Paper 99.0 ± 1.0. Ours 96.8 ± 3.87 (ddof 0) over 5 seeds [90, 95, 99, 100, 100]: our interval
        # ± 2.776 × 1.93 = ± 5.4, Welch interval of −2.2 about ± 5.3 contains 0 -> agrees. IQM 98.
        table6_meta("button-press-v3", "mr_iql", "2x35", 4000),
        # Paper 89.8 ± 11.3. Ours 80 on every seed: −9.8 ± 2.776 × 5.65 contains 0, 9.8 <= 10 -> agrees.
        table6_meta("drawer-open-v3", "ipl_awac", "2x64", 500),
        # Paper 55.8 ± 5.9. Ours 20 everywhere -> differs.
        table6_meta("sweep-into-v3", "mr_iql", "2x64", 1000),
    ]
    flat = lambda v: [v, v, v]  # noqa: E731
    seeds = {
        0: {s: flat(v) for s, v in zip(range(1, 6), [0.90, 0.95, 0.99, 1.0, 1.0])},
        1: {s: flat(0.8) for s in range(1, 6)},
        2: {s: flat(0.2) for s in range(1, 6)},
    }
    return synthetic_runs(tmp_path, cells, seeds)


def test_table6_has_paper_grid_and_verdicts(tmp_path):
    df = table6_synthetic(tmp_path)
    table = tables.table6(df, PAPER_CSV)
    assert len(table) == 48
    expected_columns = ["task", "method", "arch", "query_size", "scale", *stats.CELL_STAT_COLUMNS,
                        "paper_mean", "paper_std", "paper_source", *tables.COMPARISON_COLUMNS]
    assert list(table.columns) == expected_columns
    assert table["paper_mean"].notna().all() and table["paper_std"].notna().all()
    assert (table["paper_source"] == TABLE6_SOURCE).all()
    assert (table["scale"] == "quick").all()

    by_cell = table.set_index(["task", "method", "arch", "query_size"])
    first = by_cell.loc[("button-press-v3", "mr_iql", "2x35", 500)]
    assert (first.paper_mean, first.paper_std) == (73.9, 8.9)

    agrees_ci = by_cell.loc[("button-press-v3", "mr_iql", "2x35", 4000)]
    assert agrees_ci.paper_stat_mean == pytest.approx(96.8)
    assert agrees_ci.iqm == pytest.approx(98.0)
    assert agrees_ci["diff"] == pytest.approx(96.8 - 99.0)
    assert agrees_ci.verdict == "agrees"
    agrees_std = by_cell.loc[("drawer-open-v3", "ipl_awac", "2x64", 500)]
    assert agrees_std.iqm_ci_low == agrees_std.iqm_ci_high == pytest.approx(80.0)
    assert agrees_std.verdict == "agrees"
    assert by_cell.loc[("sweep-into-v3", "mr_iql", "2x64", 1000)].verdict == "differs"
    assert (table["verdict"] == "no runs").sum() == 45
    assert (table.loc[table["verdict"] == "no runs", "n_seeds"] == 0).all()


def test_table6_missing_paper_cell_and_extra_runs(tmp_path):
    df = table6_synthetic(tmp_path)
    extra = synthetic_runs(tmp_path / "extra", [table6_meta("assembly-v3", "mr_iql", "2x35", 500)],
                           {0: {1: [0.1, 0.1, 0.1]}})
    paper = pd.read_csv(PAPER_CSV)
    blank = (paper["table"] == "table6") & (paper["task"] == "sweep-into-v3") & (paper["method"] == "mr_iql") \
        & (paper["arch"] == "2x64") & (paper["query_size"] == 1000)
    paper.loc[blank, ["mean", "std"]] = np.nan
    edited = tmp_path / "paper.csv"
    paper.to_csv(edited, index=False)

    table = tables.table6(pd.concat([df, extra], ignore_index=True), edited)
    assert len(table) == 49
    by_cell = table.set_index(["task", "method", "arch", "query_size"])
    assert by_cell.loc[("sweep-into-v3", "mr_iql", "2x64", 1000)].verdict == "no paper value"
    assert by_cell.loc[("assembly-v3", "mr_iql", "2x35", 500)].verdict == "no paper value"
    assert table.iloc[-1]["task"] == "assembly-v3"  # runs outside the paper grid come last


def test_table6_refuses_mixed_scales(tmp_path):
    quick = table6_synthetic(tmp_path / "q")
    paper_scale = quick.assign(scale="paper")
    with pytest.raises(ValueError, match="several scales"):
        tables.table6(pd.concat([quick, paper_scale]), PAPER_CSV)
    assert len(tables.table6(pd.concat([quick, paper_scale]), PAPER_CSV, scale="paper")) == 48


def test_table2_paper_columns_empty(tmp_path):
    cells = [{"experiment": "table2", "task": "drawer-open-v3", "method": m, "arch": "3x256",
              "query_size": 500, "scale": "smoke"} for m in ("mr_iql", "ipl_iql")]
    df = synthetic_runs(tmp_path, cells, {0: {1: [0.0, 0.2, 0.4]}, 1: {1: [0.0, 0.5, 0.9]}})
    table = tables.table2(df, PAPER_CSV)
    assert len(table) == 40
    assert table["paper_mean"].isna().all() and table["paper_std"].isna().all() and table["diff"].isna().all()
    assert (table["verdict"] == "no paper value").all()
    assert (table["paper_source"] == TABLE2_SOURCE).all()
    ipl = table.set_index(["task", "method", "arch", "query_size"]).loc[("drawer-open-v3", "ipl_iql", "3x256", 500)]
    assert (ipl.n_seeds, ipl.paper_stat_mean, ipl.paper_stat_step) == (1, pytest.approx(90.0), 5000)


def test_late_statistic_averages_the_last_quarter_of_training():
    # Steps 0..8000 every 1000: the last quarter is after step 6000, i.e. steps 7000 and 8000.
    # Seed 1 (0.5 + 1.0) / 2 = 75%, seed 2 (0.0 + 0.5) / 2 = 25% -> mean 50, std (ddof 0) 25.
    curve = {1: [0.0] * 7 + [0.5, 1.0], 2: [0.9] * 7 + [0.0, 0.5]}
    cell = pd.DataFrame([{"seed": seed, "step": 1000 * i, "success_rate": v}
                         for seed, values in curve.items() for i, v in enumerate(values)])
    late = stats.late_statistic(cell)
    assert (late.mean, late.std, late.k, late.first_step) == (pytest.approx(50.0), pytest.approx(25.0), 2, 7000)
    # A curve with one evaluation after step 0 still averages that one.
    assert stats.late_statistic(cell[cell.step <= 1000]).k == 1
    with pytest.raises(ValueError, match="fraction"):
        stats.late_statistic(cell, fraction=0)


def test_controls_and_ablation_tables(tmp_path):
    controls = synthetic_runs(
        tmp_path / "c",
        [{"experiment": "controls", "task": "drawer-open-v3", "method": m, "arch": "3x256", "query_size": 500,
          "scale": "quick"} for m in ("oracle_iql", "zero_reward_iql")],
        {0: {1: [0.0, 0.9, 1.0], 2: [0.0, 0.7, 0.8]}, 1: {1: [0.0, 0.0, 0.1], 2: [0.0, 0.1, 0.1]}},
    )
    ctable = tables.controls_table(controls)
    assert list(ctable["method"]) == ["oracle_iql", "zero_reward_iql"]
    assert list(ctable.columns) == tables.CELL_KEYS + ["scale", *stats.CELL_STAT_COLUMNS]
    assert ctable.iloc[0].paper_stat_mean == pytest.approx(90.0)

    lam_cells = [{"experiment": "fig6_lambda", "task": "drawer-open-v3", "method": "ipl_iql", "arch": "3x256",
                  "query_size": 500, "lam": lam, "scale": "quick"} for lam in (0.5, 2.0)]
    ablation = synthetic_runs(tmp_path / "a", lam_cells, {0: {1: [0.1, 0.2, 0.3]}, 1: {1: [0.4, 0.5, 0.6]}})
    atable = tables.ablation_table(pd.concat([controls, ablation], ignore_index=True), "lam")
    assert list(atable["lam"]) == [0.5, 2.0]
    assert list(atable["paper_stat_mean"]) == [pytest.approx(30.0), pytest.approx(60.0)]
    # Three evaluations: the last quarter is the last one.
    assert list(atable["late_mean"]) == [pytest.approx(30.0), pytest.approx(60.0)]
    assert list(atable["late_evaluations"]) == [1, 1]
    assert list(tables.ablation_table(controls, "lam").columns)[-5:] == [*stats.LATE_STAT_COLUMNS, "metric"]


def test_write_csv_atomic(tmp_path):
    target = tmp_path / "deep" / "t.csv"
    tables.write_csv_atomic(pd.DataFrame({"a": [1, 2]}), target)
    assert target.read_text().splitlines() == ["a", "1", "2"]
    assert [p.name for p in target.parent.iterdir()] == ["t.csv"]


# --------------------------------------------------------------------------------------------
# Hyperparameter tables

HPARAMS = {
    "name": "metaworld",
    "source": "IPL appendix, Table 5",
    "common": {
        "network": {"hidden": [256, 256, 256]},
        "optim": {"lr": 3e-4},
        "algo": {"beta": 4.0, "expectile": 0.7, "discount": 0.99},
        "data": {"batch_pairs": 16, "segment_length": 25, "window": 16, "offline_batch": 256},
        "schedule": {"steps": 200000},
    },
    "methods": {
        "mr_iql": {"algo": {"reward_steps": 20000}},
        "ipl_iql": {"algo": {"lam": 0.5, "beta": 3.0}, "mystery": {"knob": 7}},
    },
}


def test_hyperparameter_table_flattens_and_formats():
    table = tables.hyperparameter_table(HPARAMS)
    assert list(table.columns) == ["parameter", "label", "section", "mr_iql", "ipl_iql"]
    rows = table.set_index("parameter")
    assert rows.loc["network.hidden", "label"] == "Q, V, π Arch"
    assert rows.loc["network.hidden", "mr_iql"] == "3x 256d"
    assert rows.loc["optim.lr", "ipl_iql"] == "0.0003"
    assert rows.loc["algo.beta", "mr_iql"] == "4.0" and rows.loc["algo.beta", "ipl_iql"] == "3.0"
    assert rows.loc["algo.expectile", "label"] == "τ"
    assert rows.loc["schedule.steps", "mr_iql"] == "200k"
    assert rows.loc["data.batch_pairs", "label"] == "D_p Batch Size"
    assert rows.loc["algo.reward_steps"].tolist()[1:] == ["mr_iql", "20k", "—"]
    assert rows.loc["algo.lam"].tolist()[1:] == ["ipl_iql", "—", "0.5"]
    assert rows.loc["algo.lam", "label"] == "λ"
    # Unknown keys are kept under their dotted name.
    assert rows.loc["mystery.knob"].tolist() == ["mystery.knob", "ipl_iql", "—", "7"]
    assert rows.loc["data.offline_batch", "section"] == "common"
    assert list(table["parameter"][:2]) == ["network.hidden", "optim.lr"]  # paper row order first
    assert table.attrs["name"] == "metaworld" and table.attrs["source"] == "IPL appendix, Table 5"
    assert HPARAMS["common"]["algo"]["beta"] == 4.0  # the config is not mutated


def test_hyperparameter_table_column_selection_and_benchmarks():
    headed = tables.hyperparameter_table(HPARAMS, columns={"ipl_iql": "IPL", "mr_iql": "MR"})
    assert list(headed.columns[3:]) == ["IPL", "MR"]
    with pytest.raises(ValueError, match="no method"):
        tables.hyperparameter_table(HPARAMS, columns=["pt"])
    locomotion = {**HPARAMS, "common": {**HPARAMS["common"], "schedule": {"steps": 1_000_000}}}
    by_bench = tables.hyperparameter_table_by_benchmark({"Locomotion": locomotion, "MetaWorld": HPARAMS}, "mr_iql")
    steps = by_bench.set_index("parameter").loc["schedule.steps"]
    assert (steps["Locomotion"], steps["MetaWorld"]) == ("1 Mil", "200k")
    assert tables.format_hyperparameter("data.segment_length", [100, 50]) == "100, 50"
    assert tables.format_hyperparameter("network.hidden", [256, 128]) == "256d, 128d"


# --------------------------------------------------------------------------------------------
# Figures


def assert_png_and_pdf(png: Path, pdf: Path):
    assert png.read_bytes()[:8] == PNG_SIGNATURE
    image = matplotlib.image.imread(png)
    assert image.ndim == 3 and image.shape[0] > 50 and image.shape[1] > 50
    assert pdf.read_bytes()[:5] == b"%PDF-"
    assert not [p for p in png.parent.iterdir() if p.name.startswith(".")]  # no temp files left


def scaling_runs(tmp_path, seeds=(1, 2, 3), steps=(0, 2500, 5000, 7500)):
    cells = [{"experiment": "table2", "task": t, "method": m, "arch": "3x256", "query_size": q, "scale": "smoke"}
             for t in ("drawer-open-v3", "plate-slide-v3") for m in ("ipl_iql", "mr_iql") for q in (500, 1000)]
    rng = np.random.default_rng(0)
    success = {i: {s: list(rng.uniform(0, 1, len(steps))) for s in seeds} for i in range(len(cells))}
    return synthetic_runs(tmp_path, cells, success, steps=steps)


def test_figure5_writes_png_and_pdf(tmp_path):
    from ipl.analysis import figures

    png, pdf = figures.figure5(scaling_runs(tmp_path / "runs"), tmp_path / "fig" / "figure5.png")
    assert pdf == tmp_path / "fig" / "figure5.pdf"
    assert_png_and_pdf(png, pdf)


def test_figures_handle_single_seed_and_single_step(tmp_path):
    from ipl.analysis import figures

    df = scaling_runs(tmp_path / "runs", seeds=(1,), steps=(0,))
    png, pdf = figures.figure5(df, tmp_path / "f5.png", tmp_path / "other" / "f5.pdf")
    assert_png_and_pdf(png, pdf)
    controls = df.assign(experiment="controls", method="oracle_iql").drop_duplicates(["task", "query_size"])
    assert_png_and_pdf(*figures.controls_figure(controls, tmp_path / "controls.png"))


def test_figure6_columns_follow_datasets(tmp_path):
    from ipl.analysis import figures

    base = {"task": "drawer-open-v3", "arch": "3x256", "query_size": 500, "scale": "quick"}
    cells = [{**base, "experiment": "fig6_lambda", "method": "ipl_iql", "lam": lam} for lam in (0.5, 1.0, 4.0)]
    cells += [{**base, "experiment": "fig6_reward_steps", "method": "mr_iql", "reward_steps": r} for r in (5000, 20000)]
    # A second dataset present only in the λ row: its reward-steps panel is left empty.
    cells += [{**base, "task": "hopper-medium-replay-v2", "experiment": "fig6_lambda", "method": "ipl_iql", "lam": 0.5}]
    success = {i: {1: [0.1, 0.3, 0.5], 2: [0.2, 0.4, 0.4]} for i in range(len(cells))}
    df = synthetic_runs(tmp_path / "runs", cells, success)
    assert_png_and_pdf(*figures.figure6(df, tmp_path / "figure6.png"))
    single = df[(df["seed"] == 1) & (df["step"] == 0)]
    assert_png_and_pdf(*figures.figure6(single, tmp_path / "figure6_single.png"))
    with pytest.raises(ValueError, match="no fig6"):
        figures.figure6(df.assign(experiment="table2"), tmp_path / "none.png")


def assert_png(png: Path):
    assert png.read_bytes()[:8] == PNG_SIGNATURE
    image = matplotlib.image.imread(png)
    assert image.ndim == 3 and image.shape[0] > 50 and image.shape[1] > 50
    assert not png.with_suffix(".pdf").exists()  # the site's pictures are PNG only


def test_table6_learning_curves_with_the_papers_marks(tmp_path):
    from ipl.analysis import figures

    df = table6_synthetic(tmp_path / "runs")
    table = tables.table6(df, PAPER_CSV)
    assert_png(figures.table6_curves(df, table, tmp_path / "table6_curves.png"))
    # Table 2 has no paper numbers, a single seed has no band: both still draw.
    runs = scaling_runs(tmp_path / "scaling", seeds=(1,))
    assert_png(figures.table2_curves(runs, tables.table2(runs, PAPER_CSV), tmp_path / "table2_curves.png"))


def test_t_band_is_the_verdicts_interval():
    from ipl.analysis import figures

    # Seeds 0.4, 0.5, 0.6 (x100): mean 50, std (ddof 0) 8.165, SE 8.165 / √2, t(2) = 4.303: 50 ± 24.8.
    low, high = figures._t_band([40.0, 50.0, 60.0])
    assert (low + high) / 2 == pytest.approx(50.0)
    assert high - 50.0 == pytest.approx(4.3026527 * np.std([40, 50, 60]) / np.sqrt(2))
    assert figures._t_band([30.0]) == (30.0, 30.0)
    # Seeds 0, 0, 100: the interval 33.3 ± 4.303 · 47.14 / √2 = [-110, 177] is drawn as 0-100%.
    assert figures._t_band([0.0, 0.0, 100.0]) == (0.0, 100.0)
    assert figures._t_band([90.0, 100.0, 100.0])[1] == 100.0 and figures._t_band([90.0, 100.0, 100.0])[0] > 80


def test_paper_versus_ours_chart_and_counts(tmp_path):
    from ipl.analysis import figures

    table = tables.table6(table6_synthetic(tmp_path / "runs"), PAPER_CSV)
    counts = figures.verdict_counts(table["verdict"])
    assert counts == {"agrees": 2, "inconclusive": 0, "differs": 1}  # the 45 "no runs" cells are not counted
    assert figures.counts_text(counts) == "2 agree, 0 inconclusive, 1 differ"
    assert_png(figures.paper_versus_ours({"Table 6": table}, tmp_path / "paper_vs_ours.png", "quick"))
    with pytest.raises(ValueError, match="no table cell"):
        figures.paper_versus_ours({"Table 2": tables.table2(table6_synthetic(tmp_path / "r2"), PAPER_CSV)},
                                  tmp_path / "none.png", "quick")


def test_partial_figure_names_what_is_missing(tmp_path):
    from ipl.analysis import figures

    base = {"task": "drawer-open-v3", "arch": "3x256", "query_size": 500, "scale": "quick"}
    cells = [{**base, "experiment": "fig6_lambda", "method": "ipl_iql", "lam": lam} for lam in (0.5, 1.0)]
    df = synthetic_runs(tmp_path / "runs", cells, {i: {1: [0.1, 0.3, 0.5], 2: [0.2, 0.4, 0.4]} for i in range(2)})
    note = figures.missing_runs_note(df, {"fig6_lambda": 4, "fig6_reward_steps": 6},
                                     {"fig6_reward_steps": "MR reward-steps sweep"})
    # 2 λ values x 2 seeds = 4 runs: the λ sweep is complete, the reward-steps sweep absent.
    assert note.startswith("Partial") and "MR reward-steps sweep: 0 of 6 runs finished" in note and "fig6_lambda" not in note
    assert "fig6_lambda: 4 of 5 runs finished" in figures.missing_runs_note(df, {"fig6_lambda": 5}, {})
    assert figures.missing_runs_note(df, {"fig6_lambda": 4}, {}) is None
    assert_png(figures.figure6(df, tmp_path / "fig6_partial.png", False, note=note)[0])
    # Figure 5 from two of its cells, in the planned grid of 2 tasks x 3 query sizes (4 empty panels).
    runs = scaling_runs(tmp_path / "scaling")
    runs = runs[(runs["task"] == "drawer-open-v3") & (runs["query_size"] == 500)]
    grid = (["drawer-open-v3", "assembly-v3"], [500, 1000, 2000])
    assert_png(figures.figure5(runs, tmp_path / "fig5_partial.png", False, note="Partial", grid=grid)[0])


def test_table6_figure(tmp_path):
    from ipl.analysis import figures

    table = tables.table6(table6_synthetic(tmp_path / "runs"), PAPER_CSV)
    assert_png_and_pdf(*figures.table6_figure(table, tmp_path / "table6.png"))


# --------------------------------------------------------------------------------------------
# paper_results.csv against the appendix text

TASK_LABELS = {"Button Press": "button-press-v3", "Drawer Open": "drawer-open-v3",
               "Sweep Into": "sweep-into-v3", "Plate Slide": "plate-slide-v3"}
METHOD_LABELS = {"MR (35)": ("mr_iql", "2x35"), "MR (64)": ("mr_iql", "2x64"), "IPL (64)": ("ipl_awac", "2x64")}


def parse_appendix_table6(text: str) -> dict[tuple, tuple[str, str]]:
    """{(task, method, arch, query_size): (mean, std)} as the strings printed in the appendix."""
    lines = text.splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("Preference Queries"))
    sizes = [int(f) for f in lines[header].split("\t")[1:] if f.strip()]
    cells, task = {}, None
    for line in lines[header + 1:]:
        if line.startswith("Table 6:"):
            break
        if not line.strip():
            continue
        fields = [f.strip() for f in line.split("\t")]
        task = TASK_LABELS[fields[0]] if fields[0] else task
        method, arch = METHOD_LABELS[fields[1]]
        values = re.findall(r"(\d+(?:\.\d+)?)\s*\\pm\s*(\d+(?:\.\d+)?)", line)
        assert len(values) == len(sizes), line
        for size, (mean, std) in zip(sizes, values):
            cells[(task, method, arch, size)] = (mean, std)
    return cells


def read_paper_rows() -> list[dict]:
    with PAPER_CSV.open(newline="") as stream:
        return list(csv.DictReader(stream))


def test_paper_results_match_appendix_table6():
    if not APPENDIX.is_file():
        pytest.skip(f"appendix text not found at {APPENDIX}; cannot cross-check Table 6")
    appendix = parse_appendix_table6(APPENDIX.read_text())
    assert len(appendix) == 48
    rows = [r for r in read_paper_rows() if r["table"] == "table6"]
    ours = {(r["task"], r["method"], r["arch"], int(r["query_size"])): (r["mean"], r["std"]) for r in rows}
    assert len(ours) == len(rows) == 48
    assert ours == appendix  # every number, compared as the printed decimal string
    assert {r["source"] for r in rows} == {TABLE6_SOURCE}


def test_paper_results_table2_rows_are_empty():
    rows = [r for r in read_paper_rows() if r["table"] == "table2"]
    cells = {(r["task"], r["method"], r["arch"], int(r["query_size"])) for r in rows}
    tasks = {"assembly-v3", "button-press-v3", "drawer-open-v3", "plate-slide-v3", "sweep-into-v3"}
    expected = {(t, m, "3x256", q) for t in tasks for m in ("mr_iql", "ipl_iql") for q in (500, 1000, 2000, 4000)}
    assert len(rows) == 40 and cells == expected
    assert all(r["mean"] == "" and r["std"] == "" and r["source"] == TABLE2_SOURCE for r in rows)
    assert list(read_paper_rows()[0]) == list(tables.PAPER_COLUMNS)
    assert len(tables.load_paper_results(PAPER_CSV)) == 104


def test_paper_results_table1_rows_are_empty():
    rows = [r for r in read_paper_rows() if r["table"] == "table1"]
    cells = {(r["task"], r["method"], r["arch"], int(r["query_size"])) for r in rows}
    datasets = {**D4RL_DATASETS, **ROBOMIMIC_DATASETS}
    assert cells == {(t, m, "2x256", q) for t, q in datasets.items() for m in ("mr_iql", "ipl_iql")}
    assert len(rows) == 16
    assert all(r["mean"] == "" and r["std"] == "" and r["source"] == TABLE1_SOURCE for r in rows)


# --------------------------------------------------------------------------------------------
# The benchmark track: D4RL (normalised score) and RoboMimic (success rate) curves


def write_benchmark_curve(path: Path, steps, *, score=None, success=None) -> Path:
    """A curve as the benchmark runs write it: D4RL has an empty success_rate, RoboMimic an empty score."""
    frame = pd.DataFrame({
        "step": list(steps),
        "success_rate": success if success is not None else [""] * len(steps),
        "episode_return": np.arange(len(steps)) * 100.0,
        "normalised_score": score if score is not None else [""] * len(steps),
        "loss_actor": np.linspace(1, 0, len(steps)),
    })
    path.parent.mkdir(parents=True, exist_ok=True)
    frame.to_csv(path, index=False)
    return path


def benchmark_runs(tmp_path: Path, values: dict, steps=(0, 20, 40, 60), experiment_of=None, scale="smoke",
                   extra=None) -> pd.DataFrame:
    """values: {(suite, task, method): {seed: [value per step]}} -> long curves via load_curves."""
    records = []
    for (suite, task, method), by_seed in values.items():
        query_size = {**D4RL_DATASETS, **ROBOMIMIC_DATASETS}.get(task, 500)
        experiment = (experiment_of or {}).get(suite) or {"d4rl": "fig3", "robomimic": "fig4"}[suite]
        for seed, series in by_seed.items():
            path = tmp_path / experiment / task / method / f"seed{seed}" / "curve.csv"
            kind = {"score": series} if suite == "d4rl" else {"success": series}
            write_benchmark_curve(path, steps, **kind)
            records.append({"experiment": experiment, "suite": suite, "task": task, "method": method,
                            "arch": "2x256", "query_size": query_size, "seed": seed, "scale": scale,
                            "variant": "paper", **(extra or {}), "path": str(path)})
    return curves.load_curves(records)


def test_load_curves_carries_normalised_score(tmp_path):
    d4rl = benchmark_runs(tmp_path / "d", {("d4rl", "hopper-medium-replay-v2", "ipl_iql"): {1: [1.0, 20.5, 30.0, 45.0]}})
    assert d4rl["normalised_score"].tolist() == [1.0, 20.5, 30.0, 45.0]
    assert d4rl["success_rate"].isna().all() and d4rl["suite"].eq("d4rl").all()
    robo = benchmark_runs(tmp_path / "r", {("robomimic", "lift-ph", "mr_iql"): {1: [0.0, 0.2, 0.4, 0.6]}})
    assert robo["normalised_score"].isna().all() and robo["success_rate"].tolist() == [0.0, 0.2, 0.4, 0.6]
    # A MetaWorld curve has no normalised_score column at all: the long table still has one (NaN).
    mw = write_curve(tmp_path / "mw.csv", [0, 2500], [0.0, 0.5])
    df = curves.load_curves([{"experiment": "table2", "suite": "metaworld", "task": "t", "method": "m",
                              "arch": "3x256", "query_size": 500, "seed": 1, "path": str(mw)}])
    assert "normalised_score" in df.columns and df["normalised_score"].isna().all()
    both = pd.concat([d4rl, robo, df], ignore_index=True)
    out = tmp_path / "long.csv"
    curves.write_long_csv(both, out)
    back = curves.read_long_csv(out)
    assert back["normalised_score"].dtype == float and back["normalised_score"].notna().sum() == 4
    assert back["success_rate"].notna().sum() == 6


def test_load_curves_checks_the_metric_of_the_suite(tmp_path):
    base = {"experiment": "fig3", "task": "hopper-medium-replay-v2", "method": "ipl_iql", "arch": "2x256",
            "query_size": 500, "seed": 1}
    no_score = write_benchmark_curve(tmp_path / "a.csv", [0, 20], success=[0.1, 0.2])
    with pytest.raises(curves.CurveError, match="normalised_score"):
        curves.load_curves([{**base, "suite": "d4rl", "path": str(no_score)}])
    empty_success = write_benchmark_curve(tmp_path / "b.csv", [0, 20], score=[1.0, 2.0])
    with pytest.raises(curves.CurveError, match="success_rate"):
        curves.load_curves([{**base, "suite": "robomimic", "path": str(empty_success)}])
    # Without a suite, a row needs one of the two values.
    assert len(curves.load_curves([{**base, "path": str(empty_success)}])) == 2
    neither = tmp_path / "c.csv"
    pd.DataFrame({"step": [0], "success_rate": [""], "normalised_score": [""]}).to_csv(neither, index=False)
    with pytest.raises(curves.CurveError, match="finite"):
        curves.load_curves([{**base, "path": str(neither)}])
    garbage = tmp_path / "d.csv"
    pd.DataFrame({"step": [0], "success_rate": [""], "normalised_score": ["lots"]}).to_csv(garbage, index=False)
    with pytest.raises(curves.CurveError, match="non-numbers"):
        curves.load_curves([{**base, "suite": "d4rl", "path": str(garbage)}])


def test_last_k_statistic_hand_worked():
    # Steps 0, 2500, 5000; last 2 evaluations: seed 1 (0.8 + 0.5) / 2 = 0.65, seed 2 (0.6 + 0.1) / 2 = 0.35
    # -> mean 50.0, std (ddof 0) 15.0.
    tail = stats.last_k_statistic(cell_frame(HAND_CELL), k=2)
    assert (tail.mean, tail.std) == (pytest.approx(50.0), pytest.approx(15.0))
    assert (tail.k, tail.first_step, tail.last_step, tail.n_seeds) == (2, 2500, 5000, 2)
    assert tail.seed_scores == (pytest.approx(65.0), pytest.approx(35.0))
    # k larger than the curve: every shared evaluation, and k says how many.
    assert stats.last_k_statistic(cell_frame(HAND_CELL), k=10).k == 3
    # The normalised score is already in percent: no factor 100.
    scores = cell_frame({1: [10.0, 50.0, 70.0], 2: [20.0, 30.0, 90.0]}).rename(columns={"success_rate": "normalised_score"})
    assert stats.last_k_statistic(scores, k=1, metric="normalised_score").mean == pytest.approx(80.0)
    assert stats.final_statistic(scores, metric="normalised_score").std == pytest.approx(10.0)
    with pytest.raises(ValueError, match="unknown metric"):
        stats.final_statistic(scores, metric="reward")


def table1_synthetic(tmp_path):
    values = {
        # Scores at steps 0, 20, 40, 60. Last 3 means: seed 1 (20 + 40 + 60) / 3 = 40, seed 2 (40 + 50 + 90) / 3 = 60.
        ("d4rl", "hopper-medium-replay-v2", "ipl_iql"): {1: [0.0, 20.0, 40.0, 60.0], 2: [10.0, 40.0, 50.0, 90.0]},
        ("d4rl", "hopper-medium-replay-v2", "mr_iql"): {1: [0.0, 10.0, 10.0, 10.0], 2: [0.0, 30.0, 30.0, 30.0]},
        ("d4rl", "hopper-medium-replay-v2", "oracle_iql"): {1: [5.0, 80.0, 90.0, 100.0], 2: [5.0, 80.0, 90.0, 100.0]},
        # Success 0.0, 0.5, 1.0, 1.0 and 0.0, 0.0, 0.5, 0.5: last 3 means 5/6 and 1/3 -> 58.33 ± 25.
        ("robomimic", "lift-ph", "ipl_iql"): {1: [0.0, 0.5, 1.0, 1.0], 2: [0.0, 0.0, 0.5, 0.5]},
    }
    return benchmark_runs(tmp_path, values)


def test_table1_hand_computed_values_and_missing_paper_cells(tmp_path):
    table = tables.table1(table1_synthetic(tmp_path), PAPER_CSV)
    expected_columns = ["benchmark", "task", "method", "arch", "query_size", "scale", "metric",
                        *stats.BENCHMARK_STAT_COLUMNS, "paper_mean", "paper_std", "paper_source", "verdict_on",
                        *tables.COMPARISON_COLUMNS]
    assert list(table.columns) == expected_columns
    # The 16 paper cells (IPL and MR on 8 datasets) plus the oracle reference row.
    assert len(table) == 17
    assert list(table["benchmark"]) == ["d4rl"] * 9 + ["robomimic"] * 8
    assert list(table["task"][:3]) == ["hopper-medium-replay-v2"] * 3
    assert list(table["method"][:3]) == ["ipl_iql", "mr_iql", "oracle_iql"]
    assert (table["scale"] == "smoke").all()
    assert table["paper_mean"].isna().all() and table["paper_std"].isna().all() and table["diff"].isna().all()
    paper_rows = table[table["method"] != "oracle_iql"]
    assert (paper_rows["paper_source"] == TABLE1_SOURCE).all()
    assert (table.loc[table["method"] == "oracle_iql", "paper_source"] == "").all()

    cells = table.set_index(["task", "method"])
    ipl = cells.loc[("hopper-medium-replay-v2", "ipl_iql")]
    assert ipl.metric == "normalised_score" and ipl.n_seeds == 2
    assert (ipl.final_mean, ipl.final_std, ipl.final_step) == (pytest.approx(75.0), pytest.approx(15.0), 60)
    assert (ipl.last_k, ipl.last_k_first_step) == (3, 20)
    assert (ipl.last_k_mean, ipl.last_k_std) == (pytest.approx(50.0), pytest.approx(10.0))
    assert ipl.iqm == pytest.approx(50.0) and ipl.iqm_ci_low <= 50.0 <= ipl.iqm_ci_high
    assert ipl.verdict == "no paper value"
    mr = cells.loc[("hopper-medium-replay-v2", "mr_iql")]
    assert (mr.last_k_mean, mr.last_k_std, mr.final_mean) == (pytest.approx(20.0), pytest.approx(10.0), pytest.approx(20.0))
    oracle = cells.loc[("hopper-medium-replay-v2", "oracle_iql")]
    assert oracle.last_k_mean == pytest.approx(90.0) and oracle.iqm_ci_low == oracle.iqm_ci_high == pytest.approx(90.0)
    lift = cells.loc[("lift-ph", "ipl_iql")]
    assert lift.metric == "success_rate" and lift.query_size == 100
    assert (lift.final_mean, lift.final_std) == (pytest.approx(75.0), pytest.approx(25.0))
    assert (lift.last_k_mean, lift.last_k_std) == (pytest.approx(175 / 3), pytest.approx(25.0))
    no_runs = cells.loc[("can-mh", "mr_iql")]
    # No runs and no paper number: the missing paper number decides the verdict, as in Table 2.
    assert no_runs.n_seeds == 0 and no_runs.verdict == "no paper value" and pd.isna(no_runs.last_k_mean)


def test_table1_per_benchmark_and_last_k(tmp_path):
    df = table1_synthetic(tmp_path)
    d4rl = tables.table1(df, PAPER_CSV, benchmarks=("d4rl",))
    assert set(d4rl["benchmark"]) == {"d4rl"} and len(d4rl) == 9
    robo = tables.table1(df[df["experiment"] == "fig4"], PAPER_CSV, benchmarks=("robomimic",))
    assert set(robo["benchmark"]) == {"robomimic"} and len(robo) == 8
    assert robo.set_index(["task", "method"]).loc[("lift-ph", "ipl_iql")].n_seeds == 2
    full = tables.table1(df, PAPER_CSV)
    pd.testing.assert_frame_equal(pd.concat([d4rl, robo], ignore_index=True), full)
    one = tables.table1(df, PAPER_CSV, benchmarks=("d4rl",), last_k=1).set_index(["task", "method"])
    ipl = one.loc[("hopper-medium-replay-v2", "ipl_iql")]
    assert (ipl.last_k, ipl.last_k_mean) == (1, pytest.approx(ipl.final_mean))
    # The benchmark of a dataset can come from the workflow config instead of its name.
    mapping = {t: "d4rl" for t in D4RL_DATASETS} | {t: "robomimic" for t in ROBOMIMIC_DATASETS}
    pd.testing.assert_frame_equal(tables.table1(df, PAPER_CSV, benchmark_of=mapping), full)
    with pytest.raises(ValueError, match="unknown benchmark"):
        tables.table1(df, PAPER_CSV, benchmarks=("atari",))


def test_d4rl_ablation_table_uses_the_normalised_score(tmp_path):
    values = {("d4rl", "walker2d-medium-replay-v2", "ipl_iql"): {1: [0.0, 10.0, 30.0, 20.0]}}
    lam_half = benchmark_runs(tmp_path / "a", values, experiment_of={"d4rl": "fig6_d4rl_lambda"}, extra={"lam": 0.5})
    lam_two = benchmark_runs(tmp_path / "b", values, experiment_of={"d4rl": "fig6_d4rl_lambda"}, extra={"lam": 2.0})
    table = tables.ablation_table(pd.concat([lam_half, lam_two], ignore_index=True), "lam",
                                  experiment="fig6_d4rl_lambda")
    assert list(table["lam"]) == [0.5, 2.0] and (table["metric"] == "normalised_score").all()
    assert list(table["paper_stat_mean"]) == [pytest.approx(30.0)] * 2
    assert list(table["final_mean"]) == [pytest.approx(20.0)] * 2


def benchmark_figure_runs(tmp_path, suite, datasets, steps=(0, 20, 40, 60)):
    rng = np.random.default_rng(1)
    values = {}
    for task in datasets:
        for method in ("ipl_iql", "mr_iql", "oracle_iql"):
            draw = (lambda: list(rng.uniform(-5, 110, len(steps)))) if suite == "d4rl" \
                else (lambda: list(rng.uniform(0, 1, len(steps))))
            values[(suite, task, method)] = {seed: draw() for seed in (1, 2)}
    return benchmark_runs(tmp_path, values, steps=steps)


def test_figure3_and_figure4_write_decodable_png_and_pdf(tmp_path):
    from ipl.analysis import figures

    d4rl = benchmark_figure_runs(tmp_path / "d", "d4rl", D4RL_DATASETS)
    assert_png_and_pdf(*figures.figure3(d4rl, tmp_path / "fig3.png", tasks=list(D4RL_DATASETS)))
    robo = benchmark_figure_runs(tmp_path / "r", "robomimic", ROBOMIMIC_DATASETS)
    assert_png_and_pdf(*figures.figure4(robo, tmp_path / "fig4.png", tasks=list(ROBOMIMIC_DATASETS)))
    # A dataset without runs gets an empty panel; the oracle alone still draws its reference line.
    partial = d4rl[d4rl["task"] != "hopper-medium-expert-v2"]
    assert_png_and_pdf(*figures.figure3(partial, tmp_path / "partial.png", tasks=list(D4RL_DATASETS)))
    oracle_only = robo[robo["method"] == "oracle_iql"]
    assert_png_and_pdf(*figures.figure4(oracle_only, tmp_path / "oracle.png"))
    single = d4rl[(d4rl["seed"] == 1) & (d4rl["step"] == 0)]
    assert_png_and_pdf(*figures.figure3(single, tmp_path / "single.png"))
    with pytest.raises(ValueError, match="no runs of experiment 'fig3'"):
        figures.figure3(robo, tmp_path / "none.png")


def test_figure6_full_with_d4rl_panels(tmp_path):
    from ipl.analysis import figures

    base = {"task": "drawer-open-v3", "arch": "3x256", "query_size": 500, "scale": "smoke"}
    cells = [{**base, "experiment": "fig6_lambda", "method": "ipl_iql", "lam": lam} for lam in (0.5, 2.0)]
    cells += [{**base, "experiment": "fig6_reward_steps", "method": "mr_iql", "reward_steps": r} for r in (5000, 20000)]
    metaworld = synthetic_runs(tmp_path / "mw", cells, {i: {1: [0.1, 0.3, 0.5], 2: [0.2, 0.4, 0.4]} for i in range(4)},
                               steps=(0, 20, 40))
    parts = [metaworld]
    for task in ("walker2d-medium-replay-v2", "walker2d-medium-expert-v2"):
        for lam in (0.5, 2.0):
            parts.append(benchmark_runs(tmp_path / f"l{lam}", {("d4rl", task, "ipl_iql"): {1: [1.0, 40.0, 60.0, 80.0]}},
                                        experiment_of={"d4rl": "fig6_d4rl_lambda"}, extra={"lam": lam}))
        for steps in (5000, 20000):
            parts.append(benchmark_runs(tmp_path / f"r{steps}", {("d4rl", task, "mr_iql"): {1: [1.0, 10.0, 70.0, 30.0]}},
                                        experiment_of={"d4rl": "fig6_d4rl_reward_steps"}, extra={"reward_steps": steps}))
    df = pd.concat(parts, ignore_index=True)
    assert_png_and_pdf(*figures.figure6(df, tmp_path / "fig6.png"))
    metaworld_png = tmp_path / "fig6_metaworld.png"
    assert_png_and_pdf(*figures.figure6(metaworld, metaworld_png))
    # Three columns (drawer-open, two Walker2D datasets) make a wider figure than one.
    assert matplotlib.image.imread(tmp_path / "fig6.png").shape[1] > matplotlib.image.imread(metaworld_png).shape[1]
    # D4RL panels only (no MetaWorld runs at all) also draw.
    assert_png_and_pdf(*figures.figure6(df[df["suite"] == "d4rl"], tmp_path / "fig6_d4rl.png"))


# --------------------------------------------------------------------------------------------
# The precision check: bf16 against fp32


def precision_runs(tmp_path):
    """Cells of the precision check, each seed's success flat over 3 steps, worked out by hand:
      A drawer-open IPL-AWAC 2x64: 80 on every seed in both -> Δ 0, no spread -> agrees
      B sweep-into MR 2x64: fp32 90, bf16 20 on every seed -> Δ −70 with no spread -> differs
      C button-press MR 2x35: fp32 seeds 20/50/80 (mean 50, std 24.49), bf16 30/50/70 (mean 50, std 16.33):
        Δ 0 is not significant, but bf16's interval is ± 4.303 × 16.33 / √2 = ± 49.7 > 15 -> inconclusive
      D button-press IPL-AWAC 2x64: fp32 only -> no runs
      E sweep-into IPL-IQL 3x256: 60 on every seed in both -> agrees
      F drawer-open MR 2x64: 0 on every seed in both -> inconclusive (neither ever succeeds)
    """
    cells = {"A": ("drawer-open-v3", "ipl_awac", "2x64", {"fp32": [0.8] * 3, "bf16": [0.8] * 3}),
             "B": ("sweep-into-v3", "mr_iql", "2x64", {"fp32": [0.9] * 3, "bf16": [0.2] * 3}),
             "C": ("button-press-v3", "mr_iql", "2x35", {"fp32": [0.2, 0.5, 0.8], "bf16": [0.3, 0.5, 0.7]}),
             "D": ("button-press-v3", "ipl_awac", "2x64", {"fp32": [0.4] * 3}),
             "E": ("sweep-into-v3", "ipl_iql", "3x256", {"fp32": [0.6] * 3, "bf16": [0.6] * 3}),
             "F": ("drawer-open-v3", "mr_iql", "2x64", {"fp32": [0.0] * 3, "bf16": [0.0] * 3})}
    records = []
    for name, (task, method, arch, by_precision) in cells.items():
        for precision, values in by_precision.items():
            for seed, value in enumerate(values, start=1):
                path = write_curve(tmp_path / name / precision / f"seed{seed}" / "curve.csv", [0, 1500, 3000], [value] * 3)
                record = {"experiment": "precision_check", "task": task, "method": method, "arch": arch,
                          "query_size": 500, "seed": seed, "scale": "quick", "path": str(path)}
                if precision != "fp32":  # as ipl.plan.Run.record writes it
                    record["precision"] = precision
                records.append(record)
    return curves.load_curves(records)


def test_precision_table_compares_bf16_with_fp32_by_hand(tmp_path):
    table = tables.precision_table(precision_runs(tmp_path)).set_index(["task", "method", "arch"])
    a = table.loc[("drawer-open-v3", "ipl_awac", "2x64")]
    assert (a.fp32_mean, a.bf16_mean, a["diff"]) == (pytest.approx(80.0), pytest.approx(80.0), 0.0)
    assert a.verdict == "agrees"
    b = table.loc[("sweep-into-v3", "mr_iql", "2x64")]
    assert b["diff"] == pytest.approx(-70.0) and b.verdict == "differs"
    c = table.loc[("button-press-v3", "mr_iql", "2x35")]
    assert (c.fp32_mean, c.bf16_mean) == (pytest.approx(50.0), pytest.approx(50.0))
    assert c.fp32_std == pytest.approx(100 * np.sqrt(0.06)) and c.bf16_std == pytest.approx(100 * np.sqrt(0.08 / 3))
    assert c.bf16_ci_high - 50.0 == pytest.approx(4.3026527 * 100 * np.sqrt(0.08 / 3) / np.sqrt(2))
    assert c.verdict == "inconclusive"
    d = table.loc[("button-press-v3", "ipl_awac", "2x64")]
    assert d.verdict == "no runs" and d.bf16_n_seeds == 0 and d.fp32_n_seeds == 3 and np.isnan(d["diff"])
    assert table.loc[("drawer-open-v3", "mr_iql", "2x64")].verdict == "inconclusive"
    assert set(table["scale"]) == {"quick"}


def test_precision_verdicts_allow_bf16_only_where_every_cell_agrees(tmp_path):
    decisions = tables.precision_verdicts(tables.precision_table(precision_runs(tmp_path)))
    by_net = {(r.method, r.arch): r for r in decisions.itertuples()}
    assert by_net[("ipl_iql", "3x256")].bf16_default
    # IPL-AWAC agrees on drawer-open but has no bf16 runs on button-press: not yet.
    assert not by_net[("ipl_awac", "2x64")].bf16_default and by_net[("ipl_awac", "2x64")].agrees == 1
    assert not by_net[("mr_iql", "2x64")].bf16_default and by_net[("mr_iql", "2x64")].differs == 1
    assert not by_net[("mr_iql", "2x35")].bf16_default


def test_precision_curves_picture(tmp_path):
    from ipl.analysis import figures

    out = figures.precision_curves(precision_runs(tmp_path), tmp_path / "precision_curves.png")
    assert matplotlib.image.imread(out).shape[0] > 100


# --------------------------------------------------------------------------------------------
# Table 6's claim: IPL-AWAC 2x64 at or above both MR networks


def claim_cells():
    """A Table 6 result table by hand (ours: the paper's statistic over n seeds; the paper's, over 5):
      drawer-open 500: IPL 90 ± 0 against MR 2x64 10 ± 0 (5 seeds each) -> +80, no spread -> above;
                       MR 2x35 has no runs -> no comparison of ours. Paper 89.8 ± 11.3 vs 13.4 ± 13.9:
                       +76.4, standard errors 5.65 and 6.95, Welch df 7.68 -> about ± 20.9 -> above
      sweep-into 500:  IPL 50 ± 10 against MR 2x64 60 ± 10: −10, standard errors 5 and 5, df 8,
                       t 2.306 x 7.07 = ± 16.3 -> level; against MR 2x35 60 ± 0 with IPL 10 ± 0 -> below
    """
    def cell(task, method, arch, n, mean, std, paper_mean, paper_std, query_size=500):
        return {"task": task, "method": method, "arch": arch, "query_size": query_size, "n_seeds": n,
                "paper_stat_mean": mean if n else np.nan, "paper_stat_std": std if n else np.nan,
                "paper_mean": paper_mean, "paper_std": paper_std}

    return pd.DataFrame([
        cell("drawer-open-v3", "ipl_awac", "2x64", 5, 90.0, 0.0, 89.8, 11.3),
        cell("drawer-open-v3", "mr_iql", "2x64", 5, 10.0, 0.0, 13.4, 13.9),
        cell("drawer-open-v3", "mr_iql", "2x35", 0, np.nan, np.nan, 9.2, 8.2),
        cell("sweep-into-v3", "ipl_awac", "2x64", 5, 50.0, 10.0, 60.0, 10.0),
        cell("sweep-into-v3", "mr_iql", "2x64", 5, 60.0, 10.0, 50.0, 10.0),
        cell("sweep-into-v3", "ipl_awac", "2x64", 5, 10.0, 0.0, 10.0, 0.0, query_size=1000),
        cell("sweep-into-v3", "mr_iql", "2x35", 5, 60.0, 0.0, 60.0, 0.0, query_size=1000),
    ])


def test_claim_table_by_hand():
    claims = tables.claim_table(claim_cells()).set_index(["task", "query_size", "base_method", "base_arch"])
    drawer = claims.loc[("drawer-open-v3", 500, "mr_iql", "2x64")]
    assert (drawer.ours_diff, drawer.ours_low, drawer.ours_high, drawer.ours_relation) == (80.0, 80.0, 80.0, "above")
    assert drawer.paper_diff == pytest.approx(76.4) and drawer.paper_relation == "above"
    assert drawer.paper_high - drawer.paper_diff == pytest.approx(20.9, abs=0.1)
    no_runs = claims.loc[("drawer-open-v3", 500, "mr_iql", "2x35")]
    assert no_runs.ours_relation == "no runs" and np.isnan(no_runs.ours_diff) and no_runs.paper_relation == "above"
    level = claims.loc[("sweep-into-v3", 500, "mr_iql", "2x64")]
    assert level.ours_diff == -10.0 and level.ours_high == pytest.approx(-10.0 + 2.306004 * np.sqrt(50))
    assert level.ours_relation == "level"
    assert claims.loc[("sweep-into-v3", 1000, "mr_iql", "2x35")].ours_relation == "below"
    summary = {s["task"]: s for s in tables.claim_summary(tables.claim_table(claim_cells()))}
    assert (summary["drawer-open-v3"]["compared"], summary["drawer-open-v3"]["of"]) == (1, 2)
    assert not summary["drawer-open-v3"]["contradicted"] and summary["drawer-open-v3"]["ours_above"] == 1
    assert summary["sweep-into-v3"]["contradicted"] and summary["sweep-into-v3"]["ours_level"] == 1
