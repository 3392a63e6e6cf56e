"""The IPL authors' released MetaWorld preference files (data_source: official): registry, fetch, the
loader on test-made files in the release's format, the plan, the DAG without the files, and Table 6 at
smoke scale trained on them."""

import json
import os
import re
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from ipl.config import ConfigError, build_run_config
from ipl.data import official_metaworld as official
from ipl.data.errors import DatasetError
from ipl.data.fetch import ensure_file, load_registry, verify_file
from ipl.plan import experiment_external_files, plan_jobs, validate_plan
from test_workflow import CONFIG, job_counts, snakemake, workdir_copy

NO_NETWORK = {"http_proxy": "http://127.0.0.1:9", "https_proxy": "http://127.0.0.1:9",
              "HTTP_PROXY": "http://127.0.0.1:9", "HTTPS_PROXY": "http://127.0.0.1:9", "no_proxy": ""}
RELEASE_URL = "https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/metaworld/"
TABLE6_TASKS = CONFIG["experiments"]["table6"]["tasks"]


def release_arrays(pairs=40, seed=0, dtype=np.float64) -> dict:
    """Arrays in the release's layout: labels 0 / 1 only (its labeller is strict)."""
    rng = np.random.default_rng(seed)
    return {
        "obs_1": rng.normal(size=(pairs, 25, 39)).astype(dtype), "obs_2": rng.normal(size=(pairs, 25, 39)).astype(dtype),
        "action_1": rng.uniform(-1, 1, size=(pairs, 25, 4)).astype(dtype),
        "action_2": rng.uniform(-1, 1, size=(pairs, 25, 4)).astype(dtype),
        "label": rng.integers(0, 2, size=pairs).astype(dtype),
    }


def write_release_file(path, **arrays) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as f:  # a file object: np.savez would append .npz to a str path
        np.savez(f, **(arrays or release_arrays()))
    return path


def write_release_resources(resources, tasks, pairs) -> Path:
    """A resources folder with a release-format file per task, pinned in SHA256SUMS.local as a user would."""
    from benchmark_files import sha256

    lines = []
    for i, task in enumerate(tasks):
        relpath = official.release_relpath(task)
        write_release_file(Path(resources) / relpath, **release_arrays(pairs, seed=i, dtype=np.float32))
        lines.append(f"{sha256(Path(resources) / relpath)}  {relpath}")
    (Path(resources) / "SHA256SUMS.local").write_text("\n".join(lines) + "\n")
    return Path(resources)


def official_config(resources=None) -> dict:
    config = {**CONFIG, "data_source": "official"}
    if resources is not None:
        config["benchmark"] = {**CONFIG["benchmark"], "resources": str(resources)}
    return config


def run_config(path, method="ipl_awac", query_size=10, **schedule) -> dict:
    steps = {"steps": 2, "eval_every": 2, "eval_episodes": 1, "checkpoint_every": 2, **schedule}
    return build_run_config("metaworld", method, task="button-press-v3", dataset=str(path), seed=1, overrides={
        "data_source": "official", "network": {"hidden": [16, 16]}, "data": {"query_size": query_size},
        "schedule": steps, "eval": {"max_episode_steps": 5, "stop_on_success": False},
    })


# ------------------------------------------------------------------------------------------------
# Registry and fetch


def test_registry_holds_the_six_release_files_without_digests():
    registry = load_registry()
    relpaths = sorted(k for k in registry if k.startswith(f"{official.RESOURCE_FOLDER}/"))
    assert relpaths == sorted(f"metaworld_official/{t}_10000.npz" for t in official.RELEASE_TASKS)
    for relpath in relpaths:
        entry = registry[relpath]
        assert entry.url == RELEASE_URL + Path(relpath).name and entry.sha256 is None
    # Every v3 task of the release maps to its registry key.
    assert {official.release_relpath(t.replace("-v2", "-v3")) for t in official.RELEASE_TASKS} == set(relpaths)


def test_fetch_pins_a_release_file_on_first_use_and_checks_it_after(tmp_path):
    from ipl.cli import main

    relpath = "metaworld_official/drawer-open-v2_10000.npz"
    source = write_release_file(tmp_path / "mirror" / "drawer-open-v2_10000.npz")
    resources = tmp_path / "resources"
    refused = main(["fetch", relpath, "--resources", str(resources), "--url", source.as_uri()])
    assert refused != 0 and not (resources / relpath).exists()  # no digest known: not without allow-unpinned
    assert main(["fetch", relpath, "--resources", str(resources), "--url", source.as_uri(), "--allow-unpinned"]) == 0
    digest = verify_file(relpath, resources)  # pinned in SHA256SUMS.local on first use
    assert f"{digest}  {relpath}" in (resources / "SHA256SUMS.local").read_text()
    with open(resources / relpath, "ab") as f:
        f.write(b"changed")
    with pytest.raises(DatasetError, match="does not match"):
        ensure_file(relpath, resources)


# ------------------------------------------------------------------------------------------------
# Loader


def test_loader_returns_the_first_pairs_as_preference_segments(tmp_path):
    arrays = release_arrays(pairs=40)
    path = write_release_file(tmp_path / "button-press-v2_10000.npz", **arrays)
    segments = official.load_release_preferences(path, 30)
    assert len(segments) == 30 and segments.segment_length == 25
    assert segments.obs_1.dtype == np.float32 and segments.obs_1.shape == (30, 25, 39)
    assert segments.actions_2.shape == (30, 25, 4)
    np.testing.assert_array_equal(segments.obs_2, arrays["obs_2"][:30].astype(np.float32))
    np.testing.assert_array_equal(segments.actions_1, arrays["action_1"][:30].astype(np.float32))
    np.testing.assert_array_equal(segments.labels, arrays["label"][:30])
    assert np.isnan(segments.rewards_1).all() and np.isnan(segments.rewards_2).all()
    assert segments.rewards_1.shape == (30, 25)


def test_wrong_key_is_named(tmp_path):
    arrays = release_arrays()
    arrays["actions_1"] = arrays.pop("action_1")  # the Transitions spelling, not the release's
    path = write_release_file(tmp_path / "x.npz", **arrays)
    with pytest.raises(DatasetError, match=r"key 'action_1' is missing") as error:
        official.load_release_preferences(path, 10)
    assert error.value.field == "action_1" and str(path) in str(error.value)


@pytest.mark.parametrize("key, shape", [("obs_1", (40, 25, 40)), ("obs_2", (40, 50, 39)), ("action_2", (39, 25, 4)),
                                        ("label", (40, 1))])
def test_wrong_shape_is_named(tmp_path, key, shape):
    arrays = release_arrays()
    arrays[key] = np.zeros(shape)
    path = write_release_file(tmp_path / "x.npz", **arrays)
    with pytest.raises(DatasetError, match=re.escape(f"key '{key}' has shape {shape}")) as error:
        official.load_release_preferences(path, 10)
    assert error.value.field == key


@pytest.mark.parametrize("bad", [2.0, 0.5, -1.0, np.nan])
def test_bad_label_is_named(tmp_path, bad):
    arrays = release_arrays()
    arrays["label"][7] = bad
    path = write_release_file(tmp_path / "x.npz", **arrays)
    with pytest.raises(DatasetError, match="key 'label'") as error:
        official.load_release_preferences(path, 10)
    assert error.value.field == "label" and "pair 7" in str(error.value)


def test_query_size_larger_than_the_file_is_refused(tmp_path):
    path = write_release_file(tmp_path / "x.npz")
    with pytest.raises(DatasetError, match=r"holds 40 labelled pairs, but the query size .* is 41"):
        official.load_release_preferences(path, 41)


def test_not_an_npz_is_named(tmp_path):
    path = tmp_path / "x.npz"
    path.write_text("<html>404</html>")
    with pytest.raises(DatasetError, match="cannot be read"):
        official.load_release_preferences(path, 10)


def test_oracle_iql_is_refused_naming_the_file(tmp_path):
    path = write_release_file(tmp_path / "button-press-v2_10000.npz")
    with pytest.raises(DatasetError, match="oracle IQL") as error:
        official.official_training_data([run_config(path, method="oracle_iql")])
    assert str(path) in str(error.value) and "per-step" in str(error.value)


def test_training_on_a_release_file_records_the_source(tmp_path):
    from ipl.train import train_runs

    path = write_release_file(tmp_path / "button-press-v2_10000.npz")
    configs = [run_config(path, query_size=q) for q in (10, 20)]
    train_runs(configs, [tmp_path / "q10", tmp_path / "q20"], progress=False)
    for folder in ("q10", "q20"):
        meta = json.loads((tmp_path / folder / "meta.json").read_text())
        assert meta["data_source"] == "official" and meta["dataset"] == str(path)
        assert meta["task"] == "button-press-v3"  # evaluated in the v3 environment
        assert yaml.safe_load((tmp_path / folder / "config.yaml").read_text())["data_source"] == "official"
        assert len(pd.read_csv(tmp_path / folder / "curve.csv")) == 2


# ------------------------------------------------------------------------------------------------
# Plan


def test_regenerated_run_paths_are_unchanged_and_official_ones_apart():
    regenerated = {r.run_dir for j in plan_jobs(CONFIG, "quick") for r in j.runs}
    assert "results/runs/quick/drawer-open-v3/ipl_awac-2x64/paper/default/q500/seed1" in regenerated
    jobs = [j for j in plan_jobs(official_config(), "quick") if j.runs[0].hparams == "metaworld"]
    released = {r.run_dir for j in jobs for r in j.runs}
    assert "results/runs/quick/drawer-open-v3/official-data/ipl_awac-2x64/paper/default/q500/seed1" in released
    assert not regenerated & released
    assert all("_official_" in j.name for j in jobs)  # their own log and benchmark files


def test_official_plan_trains_on_the_registry_files():
    registry = load_registry()
    for experiment in ("table6", "table2"):
        files = experiment_external_files(official_config(), experiment)
        tasks = CONFIG["experiments"][experiment]["tasks"]
        assert files == [f"metaworld_official/{t.replace('-v3', '-v2')}_10000.npz" for t in tasks]
        assert all(f in registry for f in files)
    metaworld = [j for j in plan_jobs(official_config(), "paper") if j.runs[0].hparams == "metaworld"]
    assert all(j.runs[0].data_source == "official" for j in metaworld)
    for job in metaworld:
        assert job.external == [official.release_relpath(job.runs[0].task)]
        assert job.dataset == f"resources/{job.external[0]}"
        assert "--set data_source=official" in job.command()
        assert (job.refusal is not None) == (job.runs[0].method == "oracle_iql")


def test_official_task_without_a_release_file_is_a_config_error():
    config = official_config()
    config["experiments"] = {**CONFIG["experiments"], "table6": {**CONFIG["experiments"]["table6"], "tasks": ["reach-v3"]}}
    with pytest.raises(ConfigError, match=r"experiments\.table6\.tasks: .*'reach-v3'"):
        validate_plan(config)


# ------------------------------------------------------------------------------------------------
# The DAG


def write_configfile(cwd: Path, resources: Path, **experiments) -> Path:
    path = cwd / "test_config.yaml"
    path.write_text(yaml.safe_dump({"benchmark": {"resources": str(resources)}, "experiments": experiments}))
    return path


@pytest.mark.parametrize("experiment", ["table6", "table2"])
def test_paper_dry_run_plans_the_paper_jobs_on_the_release_files(tmp_path, experiment):
    cwd = workdir_copy(tmp_path)
    out = snakemake(cwd, "-n", f"results/{experiment}.csv", "--config", "data_source=official")
    text = out.stdout + out.stderr
    counts = job_counts(text)
    spec = CONFIG["experiments"][experiment]
    runs = len(spec["tasks"]) * len(spec["runs"]) * len(spec["query_sizes"]) * len(CONFIG["scales"]["paper"]["seeds"])
    jobs = runs // CONFIG["scales"]["paper"]["group_size"]  # a job trains the 5 seeds of a cell
    assert sum(n for rule, n in counts.items() if rule.startswith("train_")) == jobs  # 48 for Table 6, 40 for Table 2
    assert counts["fetch_external"] == counts["verify_external"] == len(spec["tasks"])
    assert "make_dataset" not in counts  # nothing regenerated
    datasets = set(re.findall(r"--dataset (\S+)", text))
    assert datasets == {f"resources/{official.release_relpath(t)}" for t in spec["tasks"]}
    assert "results/runs/paper/" in text and "/official-data/" in text


def test_missing_release_files_stop_the_dag_before_training(tmp_path):
    cwd = workdir_copy(tmp_path / "wd")
    resources = tmp_path / "empty_resources"
    resources.mkdir()
    configfile = write_configfile(cwd, resources)
    started = time.time()
    result = snakemake(cwd, "--cores", "2", "results/table6.csv", "--configfile", str(configfile),
                       "--config", "scale=smoke", "data_source=official", check=False, env={**os.environ, **NO_NETWORK})
    output = result.stdout + result.stderr
    assert result.returncode != 0 and time.time() - started < 120
    assert not (cwd / "results" / "runs").exists()  # no training job started
    for task in TABLE6_TASKS:  # each file: named, where to get it, where to put it
        relpath = official.release_relpath(task)
        assert f"error: {resources / relpath} is missing" in output, output[-3000:]
        assert RELEASE_URL + Path(relpath).name in output
        assert f"put it at {resources / relpath}" in output


def test_oracle_iql_on_release_files_stops_the_dag_naming_the_file(tmp_path):
    cwd = workdir_copy(tmp_path)
    result = snakemake(cwd, "-n", "results/controls.csv", "--config", "data_source=official", check=False)
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert "oracle IQL" in output and re.search(r"resources/metaworld_official/[a-z-]+-v2_10000\.npz", output)
    assert not (cwd / "results").exists()


@pytest.mark.slow
def test_table6_smoke_dag_on_test_made_release_files(tmp_path):
    cwd = workdir_copy(tmp_path / "wd")
    (cwd / "mkdocs.yml").write_text((Path(__file__).resolve().parents[1] / "mkdocs.yml").read_text())
    tasks = TABLE6_TASKS[:2]  # two of the four tasks keep it short; every method, network and query size
    largest = max(CONFIG["experiments"]["table6"]["query_sizes"])
    resources = write_release_resources(tmp_path / "resources", tasks, pairs=largest)
    configfile = write_configfile(cwd, resources, table6={**CONFIG["experiments"]["table6"], "tasks": tasks})
    settings = ["--configfile", str(configfile), "--config", "scale=smoke", "data_source=official"]
    snakemake(cwd, "--cores", "2", "results/table6.csv", *settings, env={**os.environ, **NO_NETWORK})

    table6 = pd.read_csv(cwd / "results" / "table6.csv")
    trained = table6[table6["n_seeds"] > 0]  # the table keeps a row for every paper cell
    assert set(trained["task"]) == set(tasks) and len(trained) == 2 * 3 * 4 and set(table6["scale"]) == {"smoke"}
    # The official-data results have a folder of their own: the regenerated tables are never replaced.
    assert (cwd / "results/smoke/official-data/table6.csv").read_bytes() == (cwd / "results/table6.csv").read_bytes()
    assert not (cwd / "results/smoke/table6.csv").exists()
    curves = pd.read_csv(cwd / "results" / "smoke" / "official-data" / "curves" / "table6.csv")
    assert set(curves["data_source"]) == {"official"} and set(curves["task"]) == set(tasks)
    assert sorted(curves["step"].unique()) == [0, 20, 40]  # trained, and evaluated in MetaWorld v3
    assert not (cwd / "results" / "data" / "tiny").exists()  # nothing regenerated
    metas = sorted((cwd / "results" / "runs" / "smoke").glob("*/official-data/*/*/*/*/*/meta.json"))
    assert len(metas) == 2 * 3 * 4 * len(CONFIG["scales"]["smoke"]["seeds"])
    meta = json.loads(metas[0].read_text())
    assert meta["data_source"] == "official" and meta["dataset"].startswith(str(resources / "metaworld_official"))
    assert meta["dataset_sha256"] in (resources / "SHA256SUMS.local").read_text()

    # The site's pages render from these runs (never training); their curves say which data they had.
    snakemake(cwd, "--cores", "1", "site_pages", *settings)
    page = (cwd / "site" / "tables" / "table6.md").read_text()
    assert "Table 6" in page
    # Beside the regenerated data, which this folder lacks: every trained cell is missing on that side.
    section = page.split("beside the authors' released files (v2)")[1]
    assert len(re.findall(r"<tr data-source-cell=", section)) == len(trained)
    assert section.count("no regenerated runs</span></td>") == len(trained)
