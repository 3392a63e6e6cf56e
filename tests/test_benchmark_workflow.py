"""The benchmark track in the real DAG: job counts, fail-fast without data, and Figure 3 end to end at
smoke scale on test-made D4RL-format files (trains, evaluates in Hopper-v5, draws the figure)."""

import os
import re
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from benchmark_files import write_d4rl_resources
from test_workflow import CONFIG, job_counts, snakemake, workdir_copy

# urllib honours these: every download goes to a closed local port, i.e. "the network is unreachable".
NO_NETWORK = {"http_proxy": "http://127.0.0.1:9", "https_proxy": "http://127.0.0.1:9",
              "HTTP_PROXY": "http://127.0.0.1:9", "HTTPS_PROXY": "http://127.0.0.1:9", "no_proxy": ""}


def write_configfile(cwd: Path, resources: Path, **experiments) -> Path:
    extra = {"benchmark": {"resources": str(resources)}, "experiments": experiments}
    path = cwd / "test_config.yaml"
    path.write_text(yaml.safe_dump(extra))
    return path


def test_fig3_paper_dry_run_fetches_verifies_then_trains(tmp_path):
    cwd = workdir_copy(tmp_path / "wd")
    out = snakemake(cwd, "-n", "results/fig3.png", "--config", "scale=paper")
    counts = job_counts(out.stdout + out.stderr)
    spec = CONFIG["experiments"]["fig3"]
    assert sum(n for rule, n in counts.items() if rule.startswith("train_")) == len(spec["tasks"]) * len(spec["runs"]) * 5
    # Each dataset: its D4RL file and its label file, fetched and verified once for all runs.
    assert counts["fetch_external"] == counts["verify_external"] == 2 * len(spec["tasks"])


@pytest.mark.slow
def test_missing_files_without_network_stop_the_dag_before_training(tmp_path):
    cwd = workdir_copy(tmp_path / "wd")
    resources = tmp_path / "empty_resources"
    resources.mkdir()
    configfile = write_configfile(cwd, resources)
    env = {**os.environ, **NO_NETWORK}
    started = time.time()
    result = snakemake(cwd, "--cores", "2", "results/fig3.png", "--configfile", str(configfile),
                       "--config", "scale=smoke", check=False, env=env)
    elapsed = time.time() - started
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert elapsed < 120
    assert not (cwd / "results" / "runs").exists()  # no training job started
    # The message names the file, where to get it and where to put it.
    match = re.search(r"error: (\S+) is missing", output)
    assert match, output[-2000:]
    missing = Path(match.group(1))
    relpath = missing.relative_to(resources).as_posix()
    assert relpath in CONFIG["benchmark"]["datasets"]["hopper-medium-replay-v2"].values() or relpath.startswith(
        ("d4rl/", "preference_transformer/"))
    assert "put it at" in output and str(resources / relpath) in output
    assert re.search(r"https?://(rail\.eecs\.berkeley\.edu|raw\.githubusercontent\.com)/\S+", output)


@pytest.mark.slow
def test_fig3_smoke_dag_on_test_made_d4rl_files(tmp_path):
    cwd = workdir_copy(tmp_path / "wd")
    tasks = ["hopper-medium-replay-v2", "walker2d-medium-replay-v2"]
    resources = write_d4rl_resources(tmp_path / "resources", tasks=tasks, pairs=12)
    fig3 = {**CONFIG["experiments"]["fig3"], "tasks": tasks}
    configfile = write_configfile(cwd, resources, fig3=fig3)
    # The label files hold 12 pairs, the real ones 500: tell the plan so.
    datasets = {t: {**CONFIG["benchmark"]["datasets"][t], "query_size": 12} for t in tasks}
    extra = yaml.safe_load(configfile.read_text())
    extra["benchmark"]["datasets"] = datasets
    configfile.write_text(yaml.safe_dump(extra))

    snakemake(cwd, "--cores", "2", "results/fig3.png", "--configfile", str(configfile), "--config", "scale=smoke",
              env={**os.environ, **NO_NETWORK})
    assert (cwd / "results" / "fig3.png").stat().st_size > 10_000
    curves = pd.read_csv(cwd / "results" / "smoke" / "curves" / "fig3.csv")
    assert set(curves["task"]) == set(tasks)
    assert set(curves["method"]) == {"ipl_iql", "mr_iql", "oracle_iql"}
    assert curves["normalised_score"].notna().all()
    assert sorted(curves["step"].unique()) == [0, 20, 40]
    for relpath in ("d4rl/hopper-medium-replay-v2.hdf5", "preference_transformer/hopper-medium-replay-v2/num500_human_train.npz"):
        stamp = cwd / "results" / "data" / "verified" / f"{relpath}.sha256"
        assert stamp.read_text().split()[0] in (resources / "SHA256SUMS.local").read_text()
    # A second run has nothing to do.
    again = snakemake(cwd, "-n", "results/fig3.png", "--configfile", str(configfile), "--config", "scale=smoke")
    assert "Nothing to be done" in again.stdout + again.stderr


def test_tampered_resource_is_refused_before_training(tmp_path):
    resources = write_d4rl_resources(tmp_path / "resources", tasks=["hopper-medium-replay-v2"], pairs=6)
    with open(resources / "d4rl" / "hopper-medium-replay-v2.hdf5", "ab") as f:
        f.write(b"tampered")
    from ipl.cli import main

    code = main(["fetch", "d4rl/hopper-medium-replay-v2.hdf5", "--resources", str(resources), "--no-download",
                 "--record", str(tmp_path / "stamp")])
    assert code != 0 and not (tmp_path / "stamp").exists()
