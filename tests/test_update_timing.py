"""Timing a job's update on this machine without its dataset (``python -m ipl cost --time-here``)."""

from pathlib import Path

import pytest
import yaml

from ipl.algos.ipl_iql import IPLIQL
from ipl.algos.mr_iql import MRIQL
from ipl.config import deep_merge
from ipl.plan import plan_jobs
from ipl.update_timing import job_configs, phase_weighted, time_job_update, training_phases

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def _job(config: dict, task: str, method: str, scale: str = "smoke"):
    return next(j for j in plan_jobs(config, scale) if j.runs[0].task == task and j.runs[0].method == method)


def test_mr_costs_two_phases_weighted_by_their_length():
    mr = {"schedule": {"steps": 200_000}, "algo": {"reward_steps": 20_000}}
    assert training_phases(mr) == [(0, 20_000), (20_000, 180_000)]
    # 60 ms while the reward model trains, 50 ms after: (0.06 * 20k + 0.05 * 180k) / 200k = 0.051 s.
    assert phase_weighted([0.06, 0.05], training_phases(mr)) == pytest.approx(0.051)
    assert training_phases({"schedule": {"steps": 100}, "algo": {"reward_steps": 500}}) == [(0, 100)]
    assert training_phases({"schedule": {"steps": 100}, "algo": {"lam": 0.5}}) == [(0, 100)]


def test_a_job_is_timed_on_batches_of_its_own_shapes(monkeypatch):
    job = _job(CONFIG, "drawer-open-v3", "ipl_iql")
    reference = job_configs(job)[0]
    shapes = []
    original = IPLIQL.update

    def recording_update(agent, batch, step_index):
        shapes.append((tuple(batch.obs.shape), tuple(batch.actions.shape), batch.offline, agent.runs))
        return original(agent, batch, step_index)

    monkeypatch.setattr(IPLIQL, "update", recording_update)
    seconds = time_job_update(job, threads=1, updates=4, warmup=1)
    assert seconds > 0
    data = reference["data"]
    runs = len(job.runs)
    assert len(shapes) == 5
    assert set(shapes) == {((runs, 2, data["batch_pairs"], data["window"], 39),
                            (runs, 2, data["batch_pairs"], data["window"], 4), None, runs)}


def test_mr_is_timed_in_both_of_its_phases(monkeypatch):
    config = deep_merge(CONFIG, {"scales": {"smoke": {"steps": 200_000}}})  # the paper's length; nothing trains
    job = _job(config, "drawer-open-v3", "mr_iql")
    reward_steps = job_configs(job)[0]["algo"]["reward_steps"]
    assert 0 < reward_steps < 200_000
    steps = []
    original = MRIQL.update
    monkeypatch.setattr(MRIQL, "update", lambda agent, batch, i: (steps.append(i), original(agent, batch, i))[1])
    time_job_update(job, threads=1, updates=2, warmup=1)
    assert steps == [0, 1, 2, reward_steps, reward_steps + 1, reward_steps + 2]


def test_d4rl_jobs_are_timed_with_their_unlabelled_batch_and_robomimic_needs_its_label_file(tmp_path, monkeypatch):
    config = deep_merge(CONFIG, {"benchmark": {"resources": str(tmp_path)}})  # no label files there
    d4rl = _job(config, "hopper-medium-replay-v2", "ipl_iql")
    offline = []
    original = IPLIQL.update
    monkeypatch.setattr(IPLIQL, "update", lambda agent, batch, i: (offline.append(batch.offline), original(agent, batch, i))[1])
    assert time_job_update(d4rl, threads=1, updates=1, warmup=0) > 0
    batch_size = job_configs(d4rl)[0]["data"]["offline_batch"]
    assert offline[0].obs.shape == (len(d4rl.runs), batch_size, 11)  # Hopper's observation size
    robomimic = next(j for j in plan_jobs(config, "smoke") if j.runs[0].task.startswith("lift"))
    assert time_job_update(robomimic, threads=1, updates=1, warmup=0) is None


def test_a_job_can_be_timed_with_copies_of_it_stepping_beside_it():
    """The copies run in their own processes while the job is timed, and are gone afterwards."""
    import multiprocessing

    job = _job(CONFIG, "drawer-open-v3", "ipl_awac")
    assert time_job_update(job, threads=1, updates=3, warmup=1, side_by_side=2) > 0
    assert multiprocessing.active_children() == []
