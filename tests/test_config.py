from pathlib import Path

import pytest

from ipl.config import ConfigError, build_run_config, load_hparams, method_hparams, parse_overrides

RUN = dict(task="drawer-open-v3", dataset="data.h5", seed=1)


def test_paper_defaults_follow_table5():
    config = build_run_config("metaworld", "ipl_iql", **RUN)
    assert config["network"]["hidden"] == [256, 256, 256]
    assert config["algo"]["beta"] == 4.0 and config["algo"]["expectile"] == 0.7 and config["algo"]["lam"] == 0.5
    assert config["data"]["batch_pairs"] == 16 and config["data"]["segment_length"] == 25 and config["data"]["window"] == 16
    assert config["schedule"]["steps"] == 200_000 and config["optim"]["lr"] == 3e-4
    assert build_run_config("metaworld", "mr_iql", **RUN)["algo"]["reward_steps"] == 20_000


def test_official_variant_holds_the_codes_values():
    hparams = load_hparams("metaworld")
    iql = method_hparams(hparams, "ipl_iql", "official")
    assert (iql["algo"]["lam"], iql["algo"]["beta"], iql["algo"]["expectile"]) == (3.0, 3.0, 0.75)
    awac = method_hparams(hparams, "ipl_awac", "official")
    assert awac["algo"]["lam"] == 0.0625 and awac["network"]["n_critics"] == 2
    assert method_hparams(hparams, "ipl_awac")["network"]["n_critics"] == 1


def test_overrides_are_parsed_as_yaml():
    assert parse_overrides(["algo.lam=2", "network.hidden=[64,64]", "eval.stop_on_success=true"]) == {
        "algo": {"lam": 2}, "network": {"hidden": [64, 64]}, "eval": {"stop_on_success": True}
    }
    with pytest.raises(ConfigError, match="key.path=value"):
        parse_overrides(["lam"])


@pytest.mark.parametrize(
    "method, overrides, key",
    [
        ("ipl_iql", {"algo": {"lam": -1.0}}, "algo.lam"),
        ("ipl_iql", {"algo": {"expectile": 1.5}}, "algo.expectile"),
        ("ipl_iql", {"data": {"window": 30}}, "data.window"),
        ("ipl_iql", {"network": {"hidden": []}}, "network.hidden"),
        ("ipl_iql", {"algo": {"lamda": 1.0}}, "algo"),
        ("mr_iql", {"algo": {"reward_steps": -5}}, "algo.reward_steps"),
        ("ipl_iql", {"schedule": {"steps": "many"}}, "schedule.steps"),
    ],
)
def test_bad_values_name_the_key(method, overrides, key):
    with pytest.raises(ConfigError, match=f"'{key}'"):
        build_run_config("metaworld", method, overrides=overrides, **RUN)


def test_unknown_method_and_variant_list_what_is_allowed():
    with pytest.raises(ConfigError, match="'method'.*allowed: ipl_iql"):
        build_run_config("metaworld", "dqn", **RUN)
    with pytest.raises(ConfigError, match="'variant'.*allowed: paper, official"):
        build_run_config("metaworld", "ipl_iql", variant="typo", **RUN)
    with pytest.raises(ConfigError, match="not found"):
        load_hparams("nope")


@pytest.mark.parametrize("name", ["metaworld", "d4rl", "robomimic"])
@pytest.mark.parametrize("variant", ["paper", "official"])
def test_every_shipped_method_config_validates(name, variant):
    hparams = load_hparams(name)
    # The benchmark suites also read a label file and (D4RL) name their gymnasium env.
    extra = {"metaworld": {}, "d4rl": {"preferences": "labels.npz", "env": "Hopper-v5"},
             "robomimic": {"preferences": "labels.npz"}}[name]
    for method in hparams["methods"]:
        config = build_run_config(hparams, method, variant=variant, overrides=extra, **RUN)
        assert config["suite"] == name


def test_benchmark_config_without_its_label_file_names_the_key():
    with pytest.raises(ConfigError, match="'preferences' is a required property"):
        build_run_config("robomimic", "ipl_iql", **RUN)
    with pytest.raises(ConfigError, match="'env' is a required property"):
        build_run_config("d4rl", "ipl_iql", overrides={"preferences": "labels.npz"}, **RUN)


def test_precision_check_plans_each_run_in_both_precisions():
    import yaml

    from ipl.plan import experiment_runs, plan_jobs

    config = yaml.safe_load(Path("config/config.yaml").read_text())
    config["scale"] = "quick"
    runs = experiment_runs(config, "precision_check")
    by_precision = {p: [r for r in runs if r.precision == p] for p in ("fp32", "bf16")}
    assert len(by_precision["fp32"]) == len(by_precision["bf16"]) == 3 * 4 * 3  # tasks x networks x seeds
    assert all("/paper-bf16/" in r.run_dir for r in by_precision["bf16"])
    # The fp32 runs of the Table 6 methods are Table 6's own runs: nothing is trained twice.
    table6 = {r.run_dir for r in experiment_runs(config, "table6")}
    assert {r.run_dir for r in by_precision["fp32"] if r.method != "ipl_iql"} <= table6
    jobs = [j for j in plan_jobs(config) if any(r.precision == "bf16" for r in j.runs)]
    assert jobs and all({r.precision for r in j.runs} == {"bf16"} for j in jobs)


def test_finished_runs_get_no_job_whatever_the_grouping():
    """Figure 6's quick IPL-IQL runs at 500 queries trained as a 3-run job; Table 2 shares them, and its
    12-run grouping would put them in a job with its other query sizes and train them again."""
    import yaml

    from ipl.plan import plan_jobs

    config = yaml.safe_load(Path("config/config.yaml").read_text())
    config["scale"] = "quick"
    shared = lambda run: (run.task, run.method, run.query_size, run.sweep_key) == ("drawer-open-v3", "ipl_iql", 500, None)  # noqa: E731
    grouped = [j for j in plan_jobs(config) if any(shared(r) for r in j.runs)]
    assert any(len(j.runs) == 12 for j in grouped)  # without knowing they finished: a 12-run job
    jobs = plan_jobs(config, finished=lambda run: shared(run) and run.precision == "fp32")
    assert not any(shared(r) and r.precision == "fp32" for j in jobs for r in j.runs)
    table2 = [j for j in jobs if j.runs[0].task == "drawer-open-v3" and j.runs[0].method == "ipl_iql"
              and j.runs[0].sweep_key is None and j.runs[0].precision == "fp32"]
    assert sorted(len(j.runs) for j in table2) == [9]  # the other query sizes, 3 seeds each


def test_a_scales_batch_size_reaches_its_runs_and_the_site_says_it_departs():
    """The smoke scale trains on batches of 2 preference pairs (cheap steps); the paper and quick
    scales keep the method's batch (Tables 4, 5), and the site lists smoke's as a departure."""
    import yaml

    from ipl.config import build_run_config
    from ipl.plan import plan_jobs, run_overrides
    from ipl.site.status import scale_description

    config = yaml.safe_load(Path("config/config.yaml").read_text())
    smoke = plan_jobs(config, "smoke")
    assert smoke and all("--set data.batch_pairs=2 " in j.command() for j in smoke)
    run = smoke[0].runs[0]
    built = build_run_config(run.hparams, run.method, task=run.task, dataset=smoke[0].dataset, seed=run.seed,
                             variant=run.variant, overrides=run_overrides(config, run))
    assert built["data"]["batch_pairs"] == 2
    assert not any("batch_pairs" in j.command() for scale in ("paper", "quick") for j in plan_jobs(config, scale))
    departures = scale_description(config, "smoke", ("metaworld", "d4rl"))["departures"]
    assert "MetaWorld: batches of 2 preference pairs (paper: 16)" in departures
    assert "D4RL: batches of 2 preference pairs (paper: 8)" in departures
    assert not any("preference pairs" in d for d in scale_description(config, "quick")["departures"])
