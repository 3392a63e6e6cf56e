"""Short training runs of every method on real (tiny) generated MetaWorld data: complete finite
curves, determinism, resume after a kill, and a clear stop on a non-finite loss."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ipl.algos import ALGORITHMS
from ipl.config import build_run_config
from ipl.data.metaworld_offline import generate_metaworld_dataset
from ipl.train import TrainingDivergedError, train

TASK = "button-press-v3"
TINY = {
    "network": {"hidden": [32, 32]},
    "data": {"query_size": 100},
    "schedule": {"steps": 60, "eval_every": 20, "eval_episodes": 2, "checkpoint_every": 20},
    "eval": {"max_episode_steps": 30},
}


@pytest.fixture(scope="module")
def tiny_dataset(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("data") / "tiny.h5"
    return generate_metaworld_dataset(TASK, 0, path, episodes_per_block=2, episode_length=60, pool_size=200, progress=False)


def config_for(method, dataset, seed=1, **overrides):
    from ipl.config import deep_merge

    extra = {"algo": {"reward_steps": 30}} if method == "mr_iql" else {}
    return build_run_config("metaworld", method, task=TASK, dataset=dataset, seed=seed,
                            overrides=deep_merge(deep_merge(TINY, extra), overrides))


@pytest.mark.slow
@pytest.mark.parametrize("method", sorted(ALGORITHMS))
def test_short_run_writes_a_complete_finite_curve(method, tiny_dataset, tmp_path):
    curve_path = train(config_for(method, tiny_dataset), tmp_path / "run", progress=False)
    curve = pd.read_csv(curve_path)
    assert list(curve["step"]) == [0, 20, 40, 60]
    assert curve["success_rate"].between(0, 1).all()
    losses = curve.drop(columns=["step", "success_rate", "episode_return"]).iloc[1:]
    if method == "mr_iql":  # r_θ is frozen after reward_steps = 30: no reward loss after that
        assert np.isfinite(losses.pop("loss_reward").iloc[0])
    assert "loss_actor" in losses and np.isfinite(losses.to_numpy(dtype=float)).all()
    for name in ("config.yaml", "meta.json", "policy.pt", "checkpoint.pt"):
        assert (tmp_path / "run" / name).exists()


@pytest.mark.slow
@pytest.mark.parametrize("precision", ["fp32", "bf16"])
def test_same_seed_same_curve_other_seed_other_curve(precision, tiny_dataset, tmp_path):
    network = {"network": {"hidden": [32, 32], "precision": precision}}
    a = train(config_for("ipl_iql", tiny_dataset, **network), tmp_path / "a", progress=False).read_bytes()
    b = train(config_for("ipl_iql", tiny_dataset, **network), tmp_path / "b", progress=False).read_bytes()
    c = train(config_for("ipl_iql", tiny_dataset, seed=2, **network), tmp_path / "c", progress=False).read_bytes()
    assert a == b
    assert a != c


@pytest.mark.slow
@pytest.mark.parametrize("method, precision", [("ipl_iql", "fp32"), ("mr_iql", "fp32"), ("ipl_iql", "bf16")])
def test_resume_after_kill_gives_the_uninterrupted_curve(method, precision, tiny_dataset, tmp_path):
    steps = {"schedule": {"steps": 1200, "eval_every": 100, "checkpoint_every": 100},
             "network": {"hidden": [32, 32], "precision": precision}}
    reference = train(config_for(method, tiny_dataset, **steps), tmp_path / "reference", progress=False)

    run_dir = tmp_path / "killed"
    command = [sys.executable, "-m", "ipl", "train", "--method", method, "--task", TASK, "--dataset", str(tiny_dataset),
               "--seed", "1", "--out", str(run_dir), "--no-progress",
               "--set", "network.hidden=[32,32]", "--set", "data.query_size=100", "--set", "schedule.steps=1200",
               "--set", "schedule.eval_every=100", "--set", "schedule.checkpoint_every=100",
               "--set", "schedule.eval_episodes=2", "--set", "eval.max_episode_steps=30",
               "--set", f"network.precision={precision}"]
    if method == "mr_iql":
        command += ["--set", "algo.reward_steps=30"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    progress = run_dir / "progress.csv"
    deadline = time.time() + 120
    while time.time() < deadline:  # kill once a few checkpoints exist, long before the end
        if progress.exists() and len(progress.read_text().splitlines()) >= 4:
            break
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert not (run_dir / "curve.csv").exists(), "killed too late: the run had already finished"
    assert (run_dir / "checkpoint.pt").exists()

    resumed = subprocess.run(command, capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert (run_dir / "curve.csv").read_bytes() == reference.read_bytes()
    import json

    assert json.loads((run_dir / "meta.json").read_text())["resumed_from_step"] > 0


def test_non_finite_loss_stops_with_step_and_loss_name(tiny_dataset, tmp_path, monkeypatch):
    import torch

    from ipl.algos.ipl_iql import IPLIQL

    original = IPLIQL.update

    def poisoned(self, batch, step_index):
        logs = original(self, batch, step_index)
        if step_index == 7:
            logs["loss_preference"] = torch.full_like(logs["loss_preference"], float("nan"))
        return logs

    monkeypatch.setattr(IPLIQL, "update", poisoned)
    with pytest.raises(TrainingDivergedError, match=r"step 7: loss 'loss_preference' is not finite"):
        train(config_for("ipl_iql", tiny_dataset), tmp_path / "nan", progress=False)
    assert not (tmp_path / "nan" / "curve.csv").exists()


def test_checkpoint_of_a_different_config_is_refused(tiny_dataset, tmp_path):
    train(config_for("bc", tiny_dataset), tmp_path / "run", progress=False)
    with pytest.raises(RuntimeError, match="different run"):
        train(config_for("bc", tiny_dataset, optim={"lr": 1e-3}), tmp_path / "run", progress=False)


def test_missing_or_corrupt_dataset_gives_a_clear_cli_error(tmp_path):
    base = [sys.executable, "-m", "ipl", "train", "--method", "ipl_iql", "--task", TASK, "--seed", "1",
            "--out", str(tmp_path / "run"), "--no-progress"]
    missing = subprocess.run(base + ["--dataset", str(tmp_path / "nope.h5")], capture_output=True, text=True)
    assert missing.returncode == 2
    assert "nope.h5" in missing.stderr and "make-data" in missing.stderr
    corrupt = tmp_path / "corrupt.h5"
    corrupt.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)
    result = subprocess.run(base + ["--dataset", str(corrupt)], capture_output=True, text=True)
    assert result.returncode == 2 and "corrupt.h5" in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_interrupt_ends_with_one_clear_line_and_keeps_the_checkpoint(sig, tiny_dataset, tmp_path):
    run_dir = tmp_path / "interrupted"
    command = [sys.executable, "-m", "ipl", "train", "--method", "ipl_awac", "--task", TASK,
               "--dataset", str(tiny_dataset), "--seed", "1", "--out", str(run_dir), "--no-progress",
               "--set", "network.hidden=[32,32]", "--set", "data.query_size=100", "--set", "schedule.steps=100000",
               "--set", "schedule.eval_every=100", "--set", "schedule.checkpoint_every=100",
               "--set", "schedule.eval_episodes=1", "--set", "eval.max_episode_steps=10"]
    # A shell that starts the test run in the background (nohup, &) makes its children ignore SIGINT;
    # the job gets Ctrl-C's default handling back, as when it is started from a terminal.
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 120
    while time.time() < deadline and not (run_dir / "checkpoint.pt").exists():
        time.sleep(0.05)
    time.sleep(0.3)
    process.send_signal(sig)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130
    assert "Traceback" not in stderr
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "interrupted at step" in lines[0] and "checkpoint at step" in lines[0], stderr
    assert (run_dir / "checkpoint.pt").exists() and not (run_dir / "curve.csv").exists()


def test_job_log_gets_plain_progress_lines(tiny_dataset, tmp_path, capsys):
    from ipl.train import train_runs

    train_runs([config_for("ipl_awac", tiny_dataset)], [tmp_path / "run"], progress=False, log_every_seconds=0)
    lines = [line for line in capsys.readouterr().out.splitlines() if "steps/s" in line]
    assert lines and all("ETA" in line and "last success" in line for line in lines)
    assert "step 60/60 (100.0%)" in lines[-1]


def test_threads_are_recorded_in_meta_not_in_the_run_config(tiny_dataset, tmp_path):
    import json

    import torch
    import yaml

    from ipl.train import train_runs

    config = config_for("ipl_awac", tiny_dataset, schedule={"steps": 20, "eval_every": 20, "eval_episodes": 1})
    try:
        train_runs([config], [tmp_path / "run"], progress=False, threads=2)
    finally:
        torch.set_num_threads(1)  # the tests compute on one thread (tests/conftest.py)
    assert json.loads((tmp_path / "run" / "meta.json").read_text())["threads"] == 2
    assert "threads" not in yaml.safe_load((tmp_path / "run" / "config.yaml").read_text())


def test_cli_refuses_zero_threads(capsys):
    from ipl.cli import main

    with pytest.raises(SystemExit) as stop:
        main(["train", "--method", "ipl_iql", "--task", TASK, "--dataset", "x.h5", "--out", "run", "--threads", "0"])
    assert stop.value.code == 2 and "--threads" in capsys.readouterr().err


@pytest.mark.slow
def test_replay_of_a_run_gives_the_same_curve(tiny_dataset, tmp_path):
    from ipl.cli import main

    train(config_for("ipl_awac", tiny_dataset), tmp_path / "published", progress=False)
    assert main(["replay", str(tmp_path / "published"), "--out", str(tmp_path / "replayed"), "--no-progress"]) == 0
    assert (tmp_path / "replayed/curve.csv").read_bytes() == (tmp_path / "published/curve.csv").read_bytes()


def test_replay_refuses_a_different_dataset(tiny_dataset, tmp_path, capsys):
    from ipl.cli import main

    train(config_for("bc", tiny_dataset, schedule={"steps": 20, "eval_every": 20}), tmp_path / "published", progress=False)
    other = tmp_path / "other.h5"
    other.write_bytes(Path(tiny_dataset).read_bytes() + b"x")
    code = main(["replay", str(tmp_path / "published"), "--out", str(tmp_path / "r"), "--dataset", str(other)])
    assert code == 2 and "SHA-256" in capsys.readouterr().err and not (tmp_path / "r").exists()


def test_cpu_description_names_the_generation_and_vector_width():
    """A VM that names only the vendor still records family, model and the widest vector unit."""
    from ipl.utils import cpu_description

    first = "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 23\nmodel\t\t: 1\nmodel name\t: AMD EPYC\nflags\t\t: fpu avx avx2 fma\n"
    second = "processor\t: 1\nmodel name\t: other\nflags\t\t: avx512f\n"
    assert cpu_description(first + "\n" + second) == {
        "cpu_model": "AMD EPYC", "cpu_family": "23", "cpu_model_number": "1", "cpu_vector": "avx2"}
    xeon = "model name\t: Intel(R) Xeon(R) Platinum\ncpu family\t: 6\nmodel\t\t: 143\nflags\t\t: avx2 avx512f amx_bf16\n"
    assert cpu_description(xeon)["cpu_vector"] == "avx512+amx"
    assert cpu_description("") == {"cpu_model": None, "cpu_family": None, "cpu_model_number": None, "cpu_vector": None}


def test_revision_is_dirty_for_code_edits_not_for_pipeline_outputs(tmp_path):
    """A run that rewrites a committed result (e.g. a dataset's benchmark file) still ran clean code."""
    from ipl.utils import git_revision

    git = lambda *a: subprocess.run(["git", *a], cwd=tmp_path, check=True, capture_output=True)  # noqa: E731
    git("init", "-q")
    (tmp_path / "results").mkdir()
    (tmp_path / "results/bench.tsv").write_text("a\n")
    (tmp_path / "code.py").write_text("x = 1\n")
    git("add", ".")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "init")
    (tmp_path / "results/bench.tsv").write_text("b\n")
    assert not git_revision(tmp_path).endswith("-dirty")
    (tmp_path / "code.py").write_text("x = 2\n")
    assert git_revision(tmp_path).endswith("-dirty")
