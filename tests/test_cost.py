"""The cost command: projected CPU-hours from measured rates, before a target runs."""

import json
import re
from pathlib import Path

import pytest
import yaml

from ipl.cost import (CostModel, describe, hours, main, measured_against_projection, pending_jobs, project,
                      target_experiments, wall_clock_seconds)

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def test_wall_clock_packs_jobs_longest_first():
    assert wall_clock_seconds([4, 3, 3, 2], 2) == 6  # {4, 2} and {3, 3}
    assert wall_clock_seconds([10, 1, 1], 4) == 10
    assert wall_clock_seconds([5, 5], 1) == 10


def test_targets_map_to_their_experiments():
    assert target_experiments(CONFIG, "results/fig5.png") == ["table2"]
    assert target_experiments(CONFIG, "results/quick/fig6_metaworld.png") == ["fig6_lambda", "fig6_reward_steps"]
    assert target_experiments(CONFIG, "results/curves/controls.csv") == ["controls"]


def _bench(root: Path, ms: float, env_rate: float) -> None:
    bench = {"updates": [{"method": "ipl_awac", "arch": "2x64", "naive_ms_per_seed_step": 2 * ms,
                          "ensemble_ms_per_seed_step": ms}],
             "evaluation": {"drawer-open-v3": {"evaluator_env_steps_per_s": env_rate}}}
    (root / "results/bench").mkdir(parents=True)
    (root / "results/bench/bench.json").write_text(json.dumps(bench))


def test_projection_from_bench_json_is_worked_out_by_hand(tmp_path):
    config = dict(CONFIG, scale="quick")
    config["experiments"] = {"table6": {**CONFIG["experiments"]["table6"], "tasks": ["drawer-open-v3"],
                                        "runs": [{"method": "ipl_awac", "arch": "2x64"}]}}
    _bench(tmp_path, ms=1.0, env_rate=1000.0)
    jobs = pending_jobs(config, ["table6"], tmp_path)
    # quick: 12 runs (4 query sizes x 3 seeds) in one job of 15,000 steps; 11 evaluations x 10 episodes x 500 steps.
    assert [len(j.runs) for j in jobs] == [12]
    projection = project(config, jobs, tmp_path)
    update = 12 * 15_000 * 1.0 / 1000
    evaluation = 12 * 11 * 10 * 500 / 1000.0
    assert projection["cpu_seconds"] == pytest.approx(update + evaluation)


def test_measured_job_of_the_same_kind_is_preferred(tmp_path):
    config = dict(CONFIG, scale="quick", group_size=6)
    config["experiments"] = {"table6": {**CONFIG["experiments"]["table6"], "tasks": ["drawer-open-v3"],
                                        "runs": [{"method": "ipl_awac", "arch": "2x64"}]}}
    first, second = pending_jobs(config, ["table6"], tmp_path)
    for run in first.runs:  # the first job finished, with its benchmark file
        folder = tmp_path / run.run_dir
        folder.mkdir(parents=True)
        (folder / "curve.csv").write_text("step,success_rate\n")
        (folder / "meta.json").write_text(json.dumps({"eval_env_steps": 0}))
    bench = tmp_path / f"results/benchmarks/quick/train/{first.name}.tsv"
    bench.parent.mkdir(parents=True)
    bench.write_text("s\th:m:s\tmax_rss\tcpu_time\n100\t0:01:40\t900\t900.0\n")
    assert pending_jobs(config, ["table6"], tmp_path) == [second]
    estimate = CostModel(config, "quick", tmp_path).estimate(second)
    assert estimate.cpu_seconds == pytest.approx(900.0) and estimate.source.startswith("measured")


def _one_finished_ipl_awac_job(tmp_path, meta: dict, cpu_seconds: float):
    """Drawer-open IPL-AWAC 2x64 at the quick scale in two jobs of 6 runs; the first finished, with
    this meta.json in each run and this CPU time in its benchmark file. Returns config and both jobs."""
    config = dict(CONFIG, scale="quick", group_size=6)
    config["experiments"] = {"table6": {**CONFIG["experiments"]["table6"], "tasks": ["drawer-open-v3"],
                                        "runs": [{"method": "ipl_awac", "arch": "2x64"}]}}
    _bench(tmp_path, ms=1.0, env_rate=1000.0)
    first, second = pending_jobs(config, ["table6"], tmp_path)
    for run in first.runs:
        folder = tmp_path / run.run_dir
        folder.mkdir(parents=True)
        (folder / "curve.csv").write_text("step,success_rate\n")
        (folder / "meta.json").write_text(json.dumps(meta))
    bench = tmp_path / f"results/benchmarks/quick/train/{first.name}.tsv"
    bench.parent.mkdir(parents=True)
    bench.write_text(f"s\th:m:s\tmax_rss\tcpu_time\n100\t0:01:40\t900\t{cpu_seconds}\n")
    return config, first, second


def test_measured_cost_is_set_against_the_bench_projection(tmp_path):
    """The site's "what it cost": a finished job's benchmark file beside bench.json's projection for it."""
    config, _, _ = _one_finished_ipl_awac_job(tmp_path, {"eval_env_steps": 6 * 11 * 10 * 500}, 900.0)  # full length
    [row] = measured_against_projection(config, "quick", tmp_path, "table6")
    # 6 runs x 15,000 steps x 1 ms + 6 runs x 11 evaluations x 10 episodes x 500 steps at 1,000 steps/s.
    assert (row["jobs"], row["runs"], row["measured_cpu_seconds"]) == (1, 6, 900.0)
    assert row["projected_cpu_seconds"] == pytest.approx(6 * 15.0 + 6 * 55.0)


def test_a_resumed_job_is_costed_for_the_steps_its_benchmark_file_timed(tmp_path):
    """Snakemake benchmarks the invocation that finished a job: after a resume at step 5,000 of 15,000 its
    file holds two thirds of the job, so both the measured rate and the projection it is set against say so."""
    meta = {"eval_env_steps": 6 * 11 * 10 * 500, "resumed_from_step": 5000}
    config, _, second = _one_finished_ipl_awac_job(tmp_path, meta, 600.0)
    [row] = measured_against_projection(config, "quick", tmp_path, "table6")
    assert (row["jobs"], row["resumed_jobs"], row["measured_cpu_seconds"]) == (1, 1, 600.0)
    assert row["projected_cpu_seconds"] == pytest.approx((6 * 15.0 + 6 * 55.0) * 2 / 3)
    # 600 CPU-s for 6 runs x 10,000 steps: the next job of the kind is projected at the full job's 900.
    assert CostModel(config, "quick", tmp_path).estimate(second).cpu_seconds == pytest.approx(900.0)


def test_a_finished_job_projects_only_jobs_of_its_precision_and_size(tmp_path):
    """Jobs of one task, method and network cost alike only in the same precision (and variant, data
    source and number of runs): a finished fp32 job of 6 runs projects the next such job, not a bf16
    one (bf16 halves a 3x256 update) nor a job of 4 runs (an ensemble is cheaper per run)."""
    config, _, second = _one_finished_ipl_awac_job(tmp_path, {"eval_env_steps": 0}, 900.0)
    assert CostModel(config, "quick", tmp_path).estimate(second).source.startswith("measured")
    bf16 = dict(config, precision="bf16")  # the same cells in bf16: two jobs of 6, none finished
    assert all(CostModel(bf16, "quick", tmp_path).estimate(j).source == "bench.json (its CPU not recorded)"
               for j in pending_jobs(bf16, ["table6"], tmp_path))
    smaller = dict(config, group_size=4)  # 4 runs per job: an ensemble of another size
    assert all(CostModel(smaller, "quick", tmp_path).estimate(j).source == "bench.json (its CPU not recorded)"
               for j in pending_jobs(smaller, ["table6"], tmp_path))


def test_jobs_that_ran_on_this_cpu_are_preferred(tmp_path):
    """Finished jobs of one kind on two CPUs: a machine like one of them is projected from its own
    (the median of them), any other from all of them; runs that recorded no CPU count as elsewhere."""
    config = dict(CONFIG, scale="quick", group_size=3)
    config["experiments"] = {"table6": {**CONFIG["experiments"]["table6"], "tasks": ["drawer-open-v3"],
                                        "runs": [{"method": "ipl_awac", "arch": "2x64"}]}}
    jobs = pending_jobs(config, ["table6"], tmp_path)
    assert len(jobs) == 4
    # 3 runs x 15,000 steps per job: 450 CPU-s is 0.01 s per run-step.
    for job, cpu_seconds, machine in ((jobs[0], 450.0, {"cpu_family": "23", "cpu_model_number": "1"}),
                                      (jobs[1], 900.0, {"cpu_family": "25", "cpu_model_number": "17"}),
                                      (jobs[2], 1350.0, {})):
        for run in job.runs:
            folder = tmp_path / run.run_dir
            folder.mkdir(parents=True)
            (folder / "curve.csv").write_text("step,success_rate\n")
            (folder / "meta.json").write_text(json.dumps({"eval_env_steps": 0, "machine": machine}))
        bench = tmp_path / f"results/benchmarks/quick/train/{job.name}.tsv"
        bench.parent.mkdir(parents=True, exist_ok=True)
        bench.write_text(f"s\th:m:s\tmax_rss\tcpu_time\n100\t0:01:40\t900\t{cpu_seconds}\n")
    last = jobs[3]
    zen1 = CostModel(config, "quick", tmp_path, cpu=("23", "1")).estimate(last)
    assert zen1.cpu_seconds == pytest.approx(450.0)
    assert zen1.source == "measured job of the same kind (1, on this CPU (family 23 model 1))"
    elsewhere = CostModel(config, "quick", tmp_path, cpu=("6", "106")).estimate(last)
    assert elsewhere.cpu_seconds == pytest.approx(900.0)  # median of 450, 900 and 1,350
    assert elsewhere.source == "measured jobs of the same kind (3, on other CPUs)"


def test_wall_clock_gives_a_job_on_several_threads_that_many_cores():
    assert wall_clock_seconds([4, 3, 3, 2], 2, threads=2) == 12  # one job at a time
    assert wall_clock_seconds([4, 3, 3, 2], 4, threads=2) == 6
    assert wall_clock_seconds([4, 3], 1, threads=2) == 7  # --cores 1 still runs the jobs, one by one


def test_a_bench_json_projection_says_which_cpu_it_was_timed_on(tmp_path):
    """bench.json records the CPU bench/run.py ran on; a projection from it says whether that is this
    CPU, and which it was when not (a CPU generation can halve a job's time)."""
    config = dict(CONFIG, scale="quick")
    config["experiments"] = {"table6": {**CONFIG["experiments"]["table6"], "tasks": ["drawer-open-v3"],
                                        "runs": [{"method": "ipl_awac", "arch": "2x64"}]}}
    _bench(tmp_path, ms=1.0, env_rate=1000.0)
    bench_json = tmp_path / "results/bench/bench.json"
    bench = json.loads(bench_json.read_text())
    bench["machine"] = {"cpu_model": "AMD EPYC", "cpu_family": "25", "cpu_model_number": "1"}
    bench_json.write_text(json.dumps(bench))
    [job] = pending_jobs(config, ["table6"], tmp_path)
    assert CostModel(config, "quick", tmp_path, cpu=("25", "1")).estimate(job).source == "bench.json (timed on this CPU)"
    assert (CostModel(config, "quick", tmp_path, cpu=("26", "2")).estimate(job).source
            == "bench.json (timed on another CPU: family 25 model 1)")


def test_a_job_on_two_threads_is_costed_apart_from_one_thread_jobs(tmp_path):
    """A two-thread job spends more CPU time for less wall-clock: its rates never stand in for a
    one-thread job's, a two-thread job is projected from them (CPU and wall-clock), and before any
    has finished from the one-thread rate with no speed-up assumed."""
    config, first, second = _one_finished_ipl_awac_job(tmp_path, {"eval_env_steps": 0, "threads": 2}, 1200.0)
    bench = tmp_path / f"results/benchmarks/quick/train/{first.name}.tsv"
    bench.write_text("s\th:m:s\tmax_rss\tcpu_time\n700\t0:11:40\t900\t1200.0\n")
    one_thread = CostModel(config, "quick", tmp_path).estimate(second)
    assert one_thread.source == "bench.json (its CPU not recorded)"  # not the two-thread job's 1,200 CPU-s
    two_threads = CostModel(dict(config, threads=2), "quick", tmp_path).estimate(second)
    assert (two_threads.cpu_seconds, two_threads.wall_seconds) == (pytest.approx(1200.0), pytest.approx(700.0))
    projection = project(dict(config, threads=2), [second], tmp_path)
    assert projection["known_seconds"] == [pytest.approx(700.0)] and projection["threads"] == 2
    [row] = measured_against_projection(config, "quick", tmp_path, "table6")
    assert row["threads"] == 2 and row["measured_cpu_seconds"] == 1200.0

    (tmp_path / first.runs[0].run_dir / "meta.json").write_text(json.dumps({"eval_env_steps": 0, "threads": 1}))
    fallback = CostModel(dict(config, threads=2), "quick", tmp_path).estimate(second)
    assert fallback.cpu_seconds == pytest.approx(1200.0) and fallback.wall_seconds is None
    assert fallback.source.endswith("on one thread")


def test_cost_command_prints_cpu_hours_and_wall_clock(capsys):
    # Table 2 at the paper's scale: its runs are not in the repository (Table 6's all are, so it has
    # nothing left to train).
    assert main(["results/table2.csv", "--config", "scale=paper", "--cores", "2", "--root", str(ROOT)]) == 0
    out = capsys.readouterr().out
    assert re.search(r"\d+ runs to train in \d+ jobs", out) and "CPU-hours" in out and "--cores 2" in out


def test_cost_command_names_a_bad_target(capsys):
    assert main(["results/nothing.csv", "--root", str(ROOT)]) == 2
    assert "nothing" in capsys.readouterr().err


def test_hours_round_once():
    assert hours(3599.9) == "1 h 00 min"  # not "0 h 60 min"
    assert hours(2 * 3600 + 29 * 60 + 40) == "2 h 30 min"


def test_time_here_projects_from_the_update_timed_on_this_machine(tmp_path, monkeypatch):
    """--time-here: the job's update timed here (stubbed: 2 ms per step on its 2 threads) times its
    steps, plus bench.json's evaluation; ahead of the finished job of the same kind measured elsewhere."""
    config, first, second = _one_finished_ipl_awac_job(tmp_path, {"eval_env_steps": 0, "threads": 2}, 1200.0)
    timed_jobs = []
    monkeypatch.setattr("ipl.update_timing.time_job_update",
                        lambda job, threads, side_by_side=1: (timed_jobs.append((job.name, threads)), 0.002)[1])
    model = CostModel(dict(config, threads=2), "quick", tmp_path, time_here=True)
    estimate = model.estimate(second)
    # quick: 15,000 steps; 6 runs x 11 evaluations x 10 episodes x 500 steps at bench.json's 1,000
    # env-steps/s (full length: the finished job recorded no evaluation env steps).
    wall = 0.002 * 15_000 + 6 * 11 * 10 * 500 / 1000.0
    assert (estimate.wall_seconds, estimate.cpu_seconds) == (pytest.approx(wall), pytest.approx(2 * wall))
    assert estimate.source.startswith("its update timed here on 2 threads")
    model.estimate(second)
    assert timed_jobs == [(second.name, 2)]  # once per kind of job
    projection = project(dict(config, threads=2), [second], tmp_path, time_here=True)
    assert projection["timed_here"] == {"drawer-open-v3 ipl_awac 2x64 fp32, 6 runs per job": 0.002}
    described = describe(projection, [2], "t")
    assert "timed here: drawer-open-v3 ipl_awac 2x64 fp32, 6 runs per job: 2.0 ms per update step" in described
    assert f"longest job: {hours(wall)} wall-clock (2 threads per job)" in described


def test_time_here_times_as_many_jobs_side_by_side_as_the_cores_pack(tmp_path, monkeypatch):
    """Two one-thread jobs on --cores 2 share the machine: each is timed with a copy stepping beside
    it; one job alone, or --cores 1, is timed alone."""
    config, first, second = _one_finished_ipl_awac_job(tmp_path, {"eval_env_steps": 0}, 900.0)
    beside = []
    monkeypatch.setattr("ipl.update_timing.time_job_update",
                        lambda job, threads, side_by_side=1: (beside.append(side_by_side), 0.004)[1])
    projection = project(config, [first, second], tmp_path, time_here=True, cores=2)
    assert beside == [2] and projection["side_by_side"] == 2
    assert {e.source for e in projection["estimates"]} == {
        "its update timed here on 1 thread, 2 jobs side by side, evaluation from bench.json"}
    assert "4.0 ms per update step (each of 2 jobs side by side)" in describe(projection, [2], "t")
    project(config, [second], tmp_path, time_here=True, cores=2)
    project(config, [first, second], tmp_path, time_here=True, cores=1)
    project(dict(config, threads=2), [first, second], tmp_path, time_here=True, cores=2)
    assert beside == [2, 1, 1, 1]


def test_time_here_falls_back_when_the_job_cannot_be_timed_here(tmp_path, monkeypatch):
    config, first, second = _one_finished_ipl_awac_job(tmp_path, {"eval_env_steps": 0}, 900.0)
    monkeypatch.setattr("ipl.update_timing.time_job_update", lambda job, threads, side_by_side=1: None)
    estimate = CostModel(config, "quick", tmp_path, time_here=True).estimate(second)
    assert estimate.cpu_seconds == pytest.approx(900.0) and estimate.source.startswith("measured")
