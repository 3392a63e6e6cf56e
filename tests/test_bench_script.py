"""bench/run.py's own arithmetic: how it judges the performance targets and groups a profile."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("bench_run", ROOT / "bench" / "run.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def summary(**changes):
    values = {"table6_paper_cpu_hours": 16.0, "table2_paper_cpu_hours": 90.0,
              "small_net_ensemble_speedup_vs_naive": 4.0, "ipl_iql_3x256_speedup_vs_fp32_ensemble": 3.5,
              "evaluator_speedup_vs_stock_env_step": 1.0, "peak_rss_mb": 1024.0}
    return {**values, **changes}


def test_targets_exactly_at_their_bounds_are_met(bench):
    report = bench.target_report(summary(), sweep_into_evaluator_speedup=1.5)
    assert all(t["met"] and t["missed_by_factor"] == 1.0 for t in report.values())
    assert set(report) == {*summary(), "evaluator_speedup_on_sweep_into"}


def test_missed_targets_give_the_factor_in_the_direction_that_counts(bench):
    # A ceiling is missed by measured / target: 48 CPU-hours against 16 is 3x.
    # A floor is missed by target / measured: a 2x speedup against the 4x target is 2x.
    report = bench.target_report(summary(table6_paper_cpu_hours=48.0, small_net_ensemble_speedup_vs_naive=2.0,
                                         peak_rss_mb=512.0), sweep_into_evaluator_speedup=1.2)
    assert not report["table6_paper_cpu_hours"]["met"]
    assert report["table6_paper_cpu_hours"]["missed_by_factor"] == pytest.approx(3.0)
    assert report["small_net_ensemble_speedup_vs_naive"]["missed_by_factor"] == pytest.approx(2.0)
    assert report["evaluator_speedup_on_sweep_into"]["missed_by_factor"] == pytest.approx(1.25)
    # Beating a target is "met" with factor 1, not a factor below 1.
    assert report["peak_rss_mb"] == {"target": "≤ 1024", "measured": 512.0, "met": True, "missed_by_factor": 1.0}


def test_profile_groups_put_everything_inside_the_optimiser_step_in_one_group(bench):
    assert bench.profile_group("aten::sqrt", ["Optimizer.step#Adam.step"]) == "adam_step"
    assert bench.profile_group("aten::copy_", ["aten::to", "Optimizer.step#Adam.step"]) == "adam_step"
    assert bench.profile_group("Optimizer.zero_grad#Adam.zero_grad", []) == "adam_step"
    assert bench.profile_group("aten::copy_", ["aten::to"]) == "dtype_casts_and_copies"
    assert bench.profile_group("aten::baddbmm", []) == "matmul"
    assert bench.profile_group("aten::threshold_backward", []) == "relu_forward_backward"
    assert bench.profile_group("aten::sum", []) == "other"


def test_update_profile_fractions_cover_the_update(bench, tiny_metaworld_path):
    profile = bench.update_profile(tiny_metaworld_path, "ipl_awac", [8, 8], members=2, precision="fp32", updates=2,
                                   query_size=50)
    fractions = profile["fraction_by_group"]
    assert set(fractions) == {"matmul", "dtype_casts_and_copies", "relu_forward_backward", "adam_step", "other"}
    assert sum(fractions.values()) == pytest.approx(1.0)
    assert fractions["matmul"] > 0 and fractions["adam_step"] > 0
    assert profile["top_ops"] and all(0 < op["fraction"] <= 1 for op in profile["top_ops"])


def test_thread_scaling_times_one_run_on_each_thread_count(bench, tiny_metaworld_path):
    import torch

    row = bench.thread_scaling(tiny_metaworld_path, "ipl_iql", [8, 8], repeats=2, query_size=50)
    assert set(row["ms_per_step"]) == {"1", "2"} and all(ms > 0 for ms in row["ms_per_step"].values())
    assert row["speedup_vs_one_thread"]["1"] == 1.0
    assert torch.get_num_threads() == 1  # the tests' one thread is restored
