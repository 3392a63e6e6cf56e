"""The Snakemake workflow: job counts from the config, config errors before any job, the SLURM
profile, and the real DAG end to end at smoke scale in a temporary folder."""

import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def workdir_copy(tmp_path: Path) -> Path:
    """A fresh copy of the workflow (Snakefile, workflow/, config/, ipl/configs via the package)."""
    tmp_path.mkdir(parents=True, exist_ok=True)
    for name in ("Snakefile", "workflow", "config", "ipl", "profiles"):
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(source, tmp_path / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy(source, tmp_path / name)
    return tmp_path


def snakemake(cwd: Path, *args: str, check=True, env=None) -> subprocess.CompletedProcess:
    result = subprocess.run(SNAKEMAKE + list(args), cwd=cwd, capture_output=True, text=True, timeout=1800, env=env)
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}")
    return result


def job_counts(output: str) -> dict[str, int]:
    counts = {}
    for line in output.splitlines():
        match = re.match(r"^(\S+)\s+(\d+)$", line.strip())
        if match and match.group(1) != "total":
            counts[match.group(1)] = int(match.group(2))
    return counts


def expected_runs(experiment: str, scale: str) -> int:
    spec = CONFIG["experiments"][experiment]
    sweep = len(spec.get("sweep", {}).get("values", [None]))
    return len(spec["tasks"]) * len(spec["runs"]) * len(spec["query_sizes"]) * sweep * len(CONFIG["scales"][scale]["seeds"])


@pytest.mark.parametrize("target, experiment", [("results/table6.csv", "table6"), ("results/table2.csv", "table2")])
def test_paper_scale_dry_run_counts_one_training_job_per_cell(tmp_path, target, experiment):
    cwd = workdir_copy(tmp_path)
    out = snakemake(cwd, "-n", target, "--config", "scale=paper")
    counts = job_counts(out.stdout + out.stderr)
    training = sum(n for rule, n in counts.items() if rule.startswith("train_"))
    # A paper-scale job trains the 5 seeds of one cell as one ensemble.
    assert CONFIG["scales"]["paper"]["group_size"] == len(CONFIG["scales"]["paper"]["seeds"]) == 5
    assert training == expected_runs(experiment, "paper") // 5  # 240 / 5 for Table 6, 200 / 5 for Table 2
    assert counts["make_dataset"] == len(CONFIG["experiments"][experiment]["tasks"])


def test_a_table_published_from_part_of_its_runs_does_not_pass_for_the_full_one(tmp_path):
    """`finished_only=True` publishes a campaign's pieces; afterwards the full target must still train
    the rest. Snakemake does not rerun a job whose output exists because an input is missing, so rule
    curves records the runs it aggregated and is asked to rerun when they differ (rerun_request)."""
    cwd = workdir_copy(tmp_path)
    out = snakemake(cwd, "--cores", "1", "results/paper/curves/table6.csv", "--config", "scale=paper", "finished_only=True")
    assert (cwd / "results" / "paper" / "curves" / "table6.csv").is_file()  # no run finished: an empty table
    assert "Nothing to be done" in (lambda o: o.stdout + o.stderr)(
        snakemake(cwd, "-n", "results/paper/curves/table6.csv", "--config", "scale=paper", "finished_only=True"))
    counts = job_counts((lambda o: o.stdout + o.stderr)(snakemake(cwd, "-n", "results/table6.csv", "--config", "scale=paper")))
    assert counts.get("curves") == 1
    assert sum(n for rule, n in counts.items() if rule.startswith("train_")) == expected_runs("table6", "paper") // 5


@pytest.mark.parametrize(
    "edit, key",
    [
        (lambda c: c["experiments"]["table6"]["runs"].append({"method": "dqn", "arch": "2x64"}), "dqn"),
        (lambda c: c["experiments"]["fig6_lambda"]["sweep"].update(values=[-1.0]), "fig6_lambda"),
        (lambda c: c["experiments"]["table6"]["query_sizes"].append(20000), "experiments.table6.query_sizes"),
        (lambda c: c.update(scale="huge"), "scale"),
        (lambda c: c.update(threads=0), "threads"),
    ],
    ids=["unknown-method", "negative-lambda", "query-size-over-pool", "unknown-scale", "zero-threads"],
)
def test_bad_config_fails_before_any_job_naming_the_key(tmp_path, edit, key):
    cwd = workdir_copy(tmp_path)
    config = yaml.safe_load((cwd / "config" / "config.yaml").read_text())
    edit(config)
    (cwd / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    result = snakemake(cwd, "--cores", "1", "results/table6.csv", check=False)
    assert result.returncode != 0
    assert key in result.stdout + result.stderr
    assert not (cwd / "results").exists(), "a job ran before the config was rejected"


def test_threads_reach_the_training_command_capped_by_cores(tmp_path):
    """`--config threads=2` gives each training job two torch threads (Snakemake's `threads`, so
    --cores caps it) without changing the job's params: finished runs are not retrained for it."""
    cwd = workdir_copy(tmp_path)
    commands = lambda *extra: [line for line in (lambda o: o.stdout + o.stderr)(snakemake(  # noqa: E731
        cwd, "-n", "-p", "results/table6.csv", "--config", "scale=smoke", *extra)).splitlines() if "ipl train" in line]
    two = commands("threads=2", "--cores", "2")
    assert two and all("--threads 2" in c for c in two)
    assert all("--threads 1" in c for c in commands("threads=2", "--cores", "1"))
    assert all("--threads 1" in c for c in commands("--cores", "2"))


def test_slurm_profile_builds_the_dag(tmp_path):
    cwd = workdir_copy(tmp_path)
    out = snakemake(cwd, "--executor", "slurm", "--workflow-profile", "profiles/slurm", "--dry-run",
                    "results/table6.csv")
    assert "train_" in out.stdout + out.stderr


@pytest.mark.slow
def test_smoke_dag_end_to_end(smoke_workdir):
    cwd = smoke_workdir  # the smoke DAG ran once for the whole session (tests/conftest.py)
    targets = ["results/table6.csv", "results/fig5.png", "results/fig6_metaworld.png", "results/table4.csv", "results/table5.csv"]

    table6 = pd.read_csv(cwd / "results/table6.csv")
    assert len(table6) == 48 and set(table6["scale"]) == {"smoke"}
    assert table6[["task", "method", "arch", "query_size"]].drop_duplicates().shape[0] == 48
    for column in ("paper_stat_mean", "final_mean", "iqm"):
        assert table6[column].between(0, 100).all()
    assert table6["paper_mean"].notna().all() and table6["paper_std"].notna().all()
    assert (table6["n_seeds"] == len(CONFIG["scales"]["smoke"]["seeds"])).all()

    for figure in ("fig5", "fig6_metaworld"):
        assert (cwd / f"results/{figure}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (cwd / f"results/smoke/{figure}.pdf").read_bytes()[:4] == b"%PDF"

    from ipl.config import load_hparams, method_hparams

    table5 = pd.read_csv(cwd / "results/table5.csv").set_index("parameter")
    metaworld = load_hparams("metaworld")
    assert table5.loc["algo.lam", "ipl_iql"] == str(method_hparams(metaworld, "ipl_iql")["algo"]["lam"])
    assert table5.loc["algo.beta", "mr_iql"] == str(method_hparams(metaworld, "mr_iql")["algo"]["beta"])
    table4 = pd.read_csv(cwd / "results/table4.csv")
    lam = table4[(table4["method"] == "ipl_iql") & (table4["parameter"] == "algo.lam")].iloc[0]
    assert (float(lam["Locomotion"]), float(lam["Robomimic"])) == (0.5, 4.0)
    # Every training job left a benchmark file (the site reports CPU-hours from them).
    assert list((cwd / "results/benchmarks/smoke/train").glob("*.tsv"))

    # A second invocation has nothing to do.
    again = snakemake(cwd, "--cores", "2", *targets, "--config", "scale=smoke", "-n")
    assert "Nothing to be done" in again.stdout + again.stderr


def test_grouped_job_gives_the_curves_of_ungrouped_jobs(tmp_path):
    """Runs trained as one ensemble job end with the per-seed curves of one job per run (equal
    success; losses equal to float tolerance: batched kernels may round differently)."""
    curves = {}
    for group_size in (1, 8):
        cwd = workdir_copy(tmp_path / f"group{group_size}")
        config = yaml.safe_load((cwd / "config" / "config.yaml").read_text())
        config["scales"]["smoke"]["group_size"] = group_size
        (cwd / "config" / "config.yaml").write_text(yaml.safe_dump(config))
        targets = [f"results/runs/smoke/drawer-open-v3/ipl_iql-3x256/paper/lam1/q500/seed{s}/curve.csv" for s in (1, 2)]
        out = snakemake(cwd, "--cores", "1", *targets, "--config", "scale=smoke")
        counts = job_counts(out.stdout + out.stderr)
        assert sum(n for rule, n in counts.items() if rule.startswith("train_")) == (2 if group_size == 1 else 1)
        curves[group_size] = [pd.read_csv(cwd / t) for t in targets]
    for alone, grouped in zip(curves[1], curves[8]):
        pd.testing.assert_series_equal(alone["success_rate"], grouped["success_rate"])
        pd.testing.assert_frame_equal(alone, grouped, rtol=1e-3, atol=1e-3)


# ------------------------------------------------------------------------------------------------
# Every scale in its own place: a run at one scale never overwrites or invalidates another's.


def _digests(folder: Path) -> dict[str, tuple[str, float]]:
    import hashlib

    return {str(p.relative_to(folder)): (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime)
            for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.slow
def test_smoke_run_leaves_the_published_quick_results_untouched(tmp_path):
    cwd = workdir_copy(tmp_path)
    published = ROOT / "results" / "quick"
    shutil.copytree(published, cwd / "results" / "quick")
    shutil.copytree(ROOT / "results" / "runs" / "quick", cwd / "results" / "runs" / "quick")
    before = _digests(cwd / "results")
    snakemake(cwd, "--cores", "2", "results/fig6_lambda.csv", "--config", "scale=smoke")
    after = _digests(cwd / "results")
    assert {k: v for k, v in after.items() if k in before} == before, "a smoke run changed a published file"
    # The smoke table is in its own folder, and the target the user typed is its copy.
    smoke = cwd / "results/smoke/fig6_lambda.csv"
    assert set(pd.read_csv(smoke)["scale"]) == {"smoke"}
    assert (cwd / "results/fig6_lambda.csv").read_bytes() == smoke.read_bytes()

    # The site shows the quick results, not the smoke ones, and calls neither "reproduced".
    from ipl.site.render import ARTIFACT_BY_ID, Evidence, artifact_status

    config = dict(CONFIG, scale="smoke")
    status = artifact_status(cwd, config, Evidence(cwd, config), ARTIFACT_BY_ID["table6"])
    assert status["scale"] == "quick" and status["state"] == "quick scale"
    assert status["files"] == ["results/quick/table6.csv"]


def test_current_scale_target_is_a_copy_of_the_scale_folder(tmp_path):
    cwd = workdir_copy(tmp_path)
    out = snakemake(cwd, "-n", "results/table6.csv", "results/curves/table6.csv", "--config", "scale=smoke")
    text = out.stdout + out.stderr
    assert "results/smoke/table6.csv" in text and "results/smoke/curves/table6.csv" in text
    assert {"current_scale", "current_scale_curves"} <= set(job_counts(text))


@pytest.mark.slow
def test_dataset_is_judged_by_content_not_mtime(smoke_workdir):
    """A byte-identical regenerated dataset retrains nothing; a missing one neither (the published
    runs stand); one whose content differs from what the runs recorded retrains exactly its runs."""
    cwd = smoke_workdir
    dataset = cwd / "results/data/tiny/drawer-open-v3-seed0.h5"
    original = dataset.read_bytes()
    targets = ["results/table6.csv", "--config", "scale=smoke"]

    def planned_training():
        out = snakemake(cwd, "-n", *targets)
        counts = job_counts(out.stdout + out.stderr)
        return {rule: n for rule, n in counts.items() if rule.startswith("train_") or rule in ("make_dataset", "dataset_changed")}

    try:
        dataset.touch()  # newer than every run, same content
        assert planned_training() == {}
        dataset.unlink()  # a fresh clone: no datasets, published runs
        assert planned_training() == {}
        dataset.write_bytes(original + b"changed")
        planned = planned_training()
        assert planned.pop("dataset_changed") == 1
        assert planned and all("drawer_open" in rule for rule in planned), planned
    finally:
        dataset.write_bytes(original)
    assert planned_training() == {}


def test_finished_only_aggregates_without_training(tmp_path):
    """A campaign published in pieces: `finished_only=True` tables the finished runs, trains nothing."""
    cwd = workdir_copy(tmp_path)
    out = snakemake(cwd, "-n", "results/table6.csv", "--config", "scale=paper", "finished_only=True")
    counts = job_counts(out.stdout + out.stderr)
    assert {"curves", "table6"} <= set(counts)
    assert not [rule for rule in counts if rule.startswith("train_") or rule == "make_dataset"], counts


def test_bf16_runs_and_results_live_apart_from_fp32(tmp_path):
    cwd = workdir_copy(tmp_path)
    out = snakemake(cwd, "-n", "results/table6.csv", "--config", "scale=quick", "precision=bf16")
    text = out.stdout + out.stderr
    assert "results/quick/bf16/table6.csv" in text and "/paper-bf16/default/" in text
    assert "network.precision=bf16" in text
    assert "results/quick/table6.csv" not in text.replace("results/quick/bf16/", "")


def test_official_variant_runs_and_results_live_apart_from_the_papers(tmp_path):
    cwd = workdir_copy(tmp_path)
    out = snakemake(cwd, "-n", "results/table6.csv", "--config", "scale=quick", "variant=official")
    text = out.stdout + out.stderr
    assert "results/quick/variant-official/table6.csv" in text and "/official/default/" in text
    assert "results/quick/table6.csv" not in text.replace("results/quick/variant-official/", "")
    # its aggregation logs too: the default setting's logs stay those of the default's tables
    assert "results/logs/quick/variant-official/aggregate/table6.log" in text
    assert "results/logs/quick/aggregate/" not in text


def test_a_job_asks_for_one_and_a_half_times_its_projected_time(tmp_path):
    """The runtime resource (SLURM's --time) follows the cost projection, never below the config's floor."""
    cwd = workdir_copy(tmp_path)
    out = snakemake(cwd, "-n", "results/table2.csv", "--config", "scale=paper")
    floor = CONFIG["resources"]["runtime_minutes"]["paper"]
    assert set(re.findall(r"runtime=(\d+)", out.stdout)) <= {str(floor), "30"}  # no bench.json: the floor
    (cwd / "results" / "bench").mkdir(parents=True)
    shutil.copy(ROOT / "results" / "bench" / "bench.json", cwd / "results" / "bench" / "bench.json")
    out = snakemake(cwd, "-n", "results/table2.csv", "--config", "scale=paper")
    from ipl.cost import CostModel
    from ipl.plan import plan_jobs

    config = dict(CONFIG, scale="paper")
    job = next(j for j in plan_jobs(config, "paper") if j.name.startswith("train_paper_assembly_v3_ipl_iql_3x256"))
    expected = max(floor, math.ceil(1.5 * CostModel(config, "paper", cwd).estimate(job).cpu_seconds / 60))
    block = out.stdout[out.stdout.index(f"rule {job.name}:"):].split("\n\n")[0]
    assert f"runtime={expected}," in block and expected > floor  # a 5-run 3x256 job: about 12 hours
