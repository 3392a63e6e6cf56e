"""The experiment plan: the workflow config's experiments expanded into runs and training jobs.

The Snakefile and the tests both use this module, so the job counts a dry run shows come from the
config alone. A *run* is one seed of one (task, method, arch, variant, sweep value, query size); its
folder name is made of exactly those values, so a run that two experiments share (e.g. Table 2's
IPL run at λ = 0.5 and Figure 6's λ = 0.5 point) is trained once. A *job* trains ``group_size``
runs that differ only by seed and query size as one batched ensemble (``group_size`` 1 = one run per
job).
"""

from __future__ import annotations

import functools
import re
import shlex
from dataclasses import dataclass, field
from itertools import product

from ipl.config import ConfigError, build_run_config, load_hparams, method_hparams
from ipl.data import official_metaworld as official

ARCH_PATTERN = re.compile(r"^(\d+)x(\d+)$")


def arch_hidden(arch: str) -> list[int]:
    """"3x256" -> [256, 256, 256]."""
    match = ARCH_PATTERN.match(arch)
    if not match:
        raise ConfigError(f"config key 'arch': '{arch}' is not of the form <layers>x<width>, e.g. 3x256")
    return [int(match.group(2))] * int(match.group(1))


@dataclass(frozen=True)
class Run:
    scale: str
    task: str
    method: str
    arch: str
    variant: str
    hparams: str
    query_size: int
    seed: int
    sweep_key: str | None = None
    sweep_value: float | int | None = None
    data_source: str = "regenerated"  # MetaWorld: "official" trains on the IPL authors' released files
    precision: str = "fp32"  # network.precision: bf16 runs the hidden layers' matmuls in bfloat16

    @property
    def official_data(self) -> bool:
        return self.data_source == official.OFFICIAL

    @property
    def param(self) -> str:
        """Folder component of the swept value; "default" when it equals the method's default."""
        return "default" if self.sweep_key is None else f"{self.sweep_key}{self.sweep_value:g}"

    @property
    def setting(self) -> str:
        """Folder component of the hyperparameter variant, and of the precision when it is not fp32
        (fp32 runs keep the paths the published runs have)."""
        return self.variant if self.precision == "fp32" else f"{self.variant}-{self.precision}"

    @property
    def run_dir(self) -> str:
        # Only official runs get the extra component: the regenerated (published) runs keep their paths.
        task = f"{self.task}/{official.RUN_FOLDER}" if self.official_data else self.task
        return (f"results/runs/{self.scale}/{task}/{self.method}-{self.arch}/{self.setting}/"
                f"{self.param}/q{self.query_size}/seed{self.seed}")

    @property
    def curve(self) -> str:
        return f"{self.run_dir}/curve.csv"

    @property
    def group_key(self) -> tuple:
        key = (self.scale, self.task, self.method, self.arch, self.variant, self.hparams, self.sweep_key, self.sweep_value)
        key += (self.data_source,) if self.official_data else ()
        return key + ((self.precision,) if self.precision != "fp32" else ())

    def record(self, experiment: str) -> dict:
        """Metadata of this run for the analysis layer."""
        return {
            "experiment": experiment, "suite": suite_of(self.hparams), "task": self.task,
            "method": self.method, "arch": self.arch,
            "query_size": self.query_size, "seed": self.seed, "scale": self.scale, "variant": self.variant,
            "lam": self.sweep_value if self.sweep_key == "lam" else None,
            "reward_steps": self.sweep_value if self.sweep_key == "reward_steps" else None,
            "path": self.curve,
            # Only when official, so the regenerated curves (and what Snakemake compares) stay as they were.
            **({"data_source": self.data_source} if self.official_data else {}),
            **({"precision": self.precision} if self.precision != "fp32" else {}),
        }


@dataclass
class Job:
    name: str
    runs: list[Run]
    dataset: str
    overrides: dict = field(default_factory=dict)
    external: list[str] = field(default_factory=list)  # external files (relative to the resources folder)
    refusal: str | None = None  # why this job cannot train (the workflow stops before it, saying so)

    @property
    def inputs(self) -> list[str]:
        """Files the job reads: its dataset, and for a benchmark job the verification stamps."""
        if self.dataset.startswith("minari:"):
            return [verified_stamp(f) for f in self.external]
        return [self.dataset] + [verified_stamp(f) for f in self.external]

    @property
    def curves(self) -> list[str]:
        return [r.curve for r in self.runs]

    @property
    def metas(self) -> list[str]:
        return [f"{r.run_dir}/meta.json" for r in self.runs]

    def command(self, python: str = "python") -> str:
        """The ``python -m ipl train`` command of this job."""
        first = self.runs[0]
        parts = [python, "-m", "ipl", "train", "--hparams", first.hparams, "--method", first.method,
                 "--variant", first.variant, "--task", first.task, "--dataset", self.dataset, "--no-progress"]
        parts += ["--seed", *[str(r.seed) for r in self.runs]]
        parts += ["--out", *[r.run_dir for r in self.runs]]
        for key, value in _flat_overrides(self.overrides):
            parts += ["--set", f"{key}={value}"]
        parts += ["--query-size", *[str(r.query_size) for r in self.runs]]
        return shlex.join(parts)


def _flat_overrides(overrides: dict, prefix: str = ""):
    for key, value in overrides.items():
        if isinstance(value, dict):
            yield from _flat_overrides(value, f"{prefix}{key}.")
        elif isinstance(value, list):
            yield f"{prefix}{key}", "[" + ",".join(map(str, value)) + "]"
        else:
            yield f"{prefix}{key}", value


BENCHMARK_SUITES = ("d4rl", "robomimic")


@functools.lru_cache(maxsize=None)  # called once per run record: read each hyperparameter file once
def suite_of(hparams_name: str) -> str:
    """"metaworld", "d4rl" or "robomimic": which data, evaluation and schedule a run uses."""
    return load_hparams(hparams_name).get("suite", "metaworld")


def benchmark_dataset(config: dict, task: str) -> dict:
    """The `benchmark.datasets` entry of a D4RL / RoboMimic task."""
    datasets = config.get("benchmark", {}).get("datasets", {})
    if task not in datasets:
        raise ConfigError(
            f"config key 'benchmark.datasets': no entry for task '{task}' (defined: {', '.join(datasets) or 'none'})"
        )
    return datasets[task]


def resource_path(config: dict, relpath: str) -> str:
    """Where an external file lives: `benchmark.resources`/relpath."""
    return f"{config['benchmark']['resources'].rstrip('/')}/{relpath}"


def external_files(config: dict, task: str) -> list[str]:
    """The external files (paths relative to the resources folder) that a benchmark task trains on."""
    spec = benchmark_dataset(config, task)
    # A Minari D_o ("minari:<id>") lives in Minari's own folder (`minari download <id>`), not here.
    return [f for f in (spec["offline"], spec["preferences"]) if not f.startswith("minari:")]


def experiment_external_files(config: dict, experiment: str) -> list[str]:
    spec = config["experiments"][experiment]
    if suite_of(spec["hparams"]) not in BENCHMARK_SUITES:
        return [official.release_relpath(t) for t in spec["tasks"]] if official.uses_official_data(config) else []
    files: list[str] = []
    for task in spec["tasks"]:
        files += [f for f in external_files(config, task) if f not in files]
    return files


def missing_external_files(config: dict, experiment: str) -> list[str]:
    """External files of an experiment that are not in the resources folder (relative paths)."""
    import os

    return [f for f in experiment_external_files(config, experiment) if not os.path.exists(resource_path(config, f))]


def verified_stamp(relpath: str) -> str:
    """The workflow's record that an external file was checked against its SHA-256."""
    return f"results/data/verified/{relpath}.sha256"


def dataset_path(config: dict, scale: str, task: str) -> str:
    """The offline dataset a run trains on: a regenerated MetaWorld file, or an external D_o file."""
    if task in config.get("benchmark", {}).get("datasets", {}) and not task.endswith("-v3"):
        offline = benchmark_dataset(config, task)["offline"]
        return offline if offline.startswith("minari:") else resource_path(config, offline)
    if official.uses_official_data(config):
        return resource_path(config, official.release_relpath(task))
    profile = config["scales"][scale]["data"]["profile"]
    return f"results/data/{profile}/{task}-seed{config['data_seed']}.h5"


def scale_schedule(config: dict, scale: str, suite: str) -> dict:
    """The scale's schedule for a suite: the MetaWorld values, replaced by `scales.<scale>.suites.<suite>`."""
    spec = {k: v for k, v in config["scales"][scale].items() if k not in ("suites", "data")}
    if suite != "metaworld":
        # MetaWorld's 500-step limit and early stop do not carry over; the suite says its own.
        spec.pop("max_episode_steps", None)
        spec.pop("stop_on_success", None)
    spec.update(config["scales"][scale].get("suites", {}).get(suite, {}))
    return spec


def run_overrides(config: dict, run: Run) -> dict:
    """What a run changes in its method's hyperparameters: architecture, schedule of the scale,
    query size and the swept value."""
    suite = suite_of(run.hparams)
    scale = scale_schedule(config, run.scale, suite)
    overrides = {
        "network": {"hidden": arch_hidden(run.arch)},
        "data": {"query_size": run.query_size},
        "schedule": {"steps": scale["steps"], "eval_every": scale["eval_every"],
                     "eval_episodes": scale["eval_episodes"], "checkpoint_every": scale["eval_every"]},
        "eval": {"stop_on_success": bool(scale.get("stop_on_success", False))},
    }
    if "max_episode_steps" in scale:  # else the environment's own horizon
        overrides["eval"]["max_episode_steps"] = scale["max_episode_steps"]
    if "batch_pairs" in scale:  # else the method's (Tables 4, 5)
        overrides["data"]["batch_pairs"] = scale["batch_pairs"]
    if suite in BENCHMARK_SUITES:
        spec = benchmark_dataset(config, run.task)
        overrides["data"].update(segment_length=spec["segment_length"], window=spec["window"])
        overrides["preferences"] = resource_path(config, spec["preferences"])
        if "env" in spec:
            overrides["env"] = spec["env"]
    if run.sweep_key is not None:
        overrides["algo"] = {run.sweep_key: run.sweep_value}
    if run.official_data:
        overrides["data_source"] = run.data_source
    if run.precision != "fp32":
        overrides["network"]["precision"] = run.precision
    return overrides


def experiment_runs(config: dict, experiment: str, scale: str | None = None) -> list[Run]:
    scale = scale or config["scale"]
    spec = config["experiments"][experiment]
    hparams = load_hparams(spec["hparams"])
    variant = config.get("variant", "paper")
    metaworld = suite_of(spec["hparams"]) not in BENCHMARK_SUITES
    source = config.get("data_source", "regenerated") if metaworld else "regenerated"
    runs = []
    sweep = spec.get("sweep")
    combos = []
    for task in spec["tasks"]:
        if suite_of(spec["hparams"]) in BENCHMARK_SUITES:
            # A benchmark task's query count is fixed by its label file.
            query_sizes = [benchmark_dataset(config, task)["query_size"]]
        else:
            query_sizes = spec["query_sizes"]
        combos += [(task, entry, q, seed) for entry, q, seed in product(spec["runs"], query_sizes, config["scales"][scale]["seeds"])]
    # The precision check trains each run in both precisions; every other experiment uses the global one.
    precisions = spec.get("precisions", [config.get("precision", "fp32")])
    for (task, entry, query_size, seed), precision in product(combos, precisions):
        values = [None] if sweep is None else sweep["values"]
        for value in values:
            key = None
            if sweep is not None:
                default = method_hparams(hparams, entry["method"], variant)["algo"].get(sweep["key"])
                key, value = (None, None) if value == default else (sweep["key"], value)
            runs.append(Run(scale, task, entry["method"], entry["arch"], variant, spec["hparams"], int(query_size), int(seed),
                            key, value, source, precision))
    return runs


def experiment_records(config: dict, experiment: str, scale: str | None = None) -> list[dict]:
    """Records for the analysis layer; a swept run at the default value carries that value."""
    spec = config["experiments"][experiment]
    records = []
    for run in experiment_runs(config, experiment, scale):
        record = run.record(experiment)
        sweep = spec.get("sweep")
        if sweep is not None and run.sweep_key is None:
            hparams = load_hparams(spec["hparams"])
            record[sweep["key"]] = method_hparams(hparams, run.method, run.variant)["algo"][sweep["key"]]
        records.append(record)
    return records


def plan_jobs(config: dict, scale: str | None = None, finished=None) -> list[Job]:
    """Every training job of the scale, each run in exactly one job.

    ``finished(run)`` (e.g. its curve.csv and meta.json exist) leaves such runs out before grouping:
    they need no job, and a grouping that changed since they trained (another ``group_size``, or an
    experiment that shares runs with another) then never puts a published run into a job that would
    train it again."""
    scale = scale or config["scale"]
    unique: dict[str, Run] = {}
    for experiment in config["experiments"]:
        for run in experiment_runs(config, experiment, scale):
            if finished is None or not finished(run):
                unique.setdefault(run.run_dir, run)
    by_key: dict[tuple, list[Run]] = {}
    for run in sorted(unique.values(), key=lambda r: (r.group_key.__repr__(), r.query_size, r.seed)):
        by_key.setdefault(run.group_key, []).append(run)
    jobs = []
    for key, runs in by_key.items():
        # A top-level `group_size` (e.g. --config group_size=20) overrides the scale's.
        group_size = int(config.get("group_size") or scale_schedule(config, scale, suite_of(runs[0].hparams))["group_size"])
        for start in range(0, len(runs), group_size):
            members = runs[start : start + group_size]
            first = members[0]
            members_tag = f"q{first.query_size}_seed{first.seed}" + (f"_x{len(members)}" if len(members) > 1 else "")
            task_tag = f"{first.task}_official" if first.official_data else first.task  # its own log and benchmark files
            name = re.sub(r"[^A-Za-z0-9]+", "_", f"train_{scale}_{task_tag}_{first.method}_{first.arch}_{first.setting}_{first.param}_{members_tag}")
            overrides = run_overrides(config, first)
            overrides["data"].pop("query_size")
            job = Job(name, members, dataset_path(config, scale, first.task), overrides)
            if suite_of(first.hparams) in BENCHMARK_SUITES:
                job.external = external_files(config, first.task)
            elif first.official_data:
                job.external = [official.release_relpath(first.task)]
                job.refusal = official.oracle_refusal(first.method, job.dataset)
            jobs.append(job)
    return jobs


def _check_official_experiment(name: str, spec: dict) -> None:
    """Every task has a released file, and no query size asks for more pairs than a file holds."""
    for task in spec["tasks"]:
        try:
            official.release_task(task)
        except ConfigError as error:
            raise ConfigError(f"experiments.{name}.tasks: {error}") from None
    for query_size in spec["query_sizes"]:
        if query_size > official.PAIRS:
            raise ConfigError(f"config key 'experiments.{name}.query_sizes': {query_size} is larger than the "
                              f"{official.PAIRS:,} pairs of a released MetaWorld file (data_source: official)")


def validate_plan(config: dict) -> None:
    """Fail before any job runs: every run's config must validate, and query sizes must fit the
    preference pool of the scale's datasets."""
    for scale_name, scale in config["scales"].items():
        pool = scale["data"]["pool_size"]
        for name, spec in config["experiments"].items():
            if suite_of(spec["hparams"]) in BENCHMARK_SUITES:
                for task in spec["tasks"]:
                    try:
                        benchmark_dataset(config, task)
                    except ConfigError as error:
                        raise ConfigError(f"experiments.{name}.tasks: {error}") from None
                continue
            if "query_sizes" not in spec:
                raise ConfigError(f"config key 'experiments.{name}.query_sizes': required for MetaWorld experiments")
            if official.uses_official_data(config):  # the released files' own pairs, whatever the scale
                _check_official_experiment(name, spec)
                continue
            for query_size in spec["query_sizes"]:
                if query_size > pool:
                    raise ConfigError(
                        f"config key 'experiments.{name}.query_sizes': {query_size} is larger than the preference "
                        f"pool of scale '{scale_name}' (scales.{scale_name}.data.pool_size = {pool})"
                    )
    scale = config["scale"]
    seen = set()
    for name, spec in config["experiments"].items():
        for run in experiment_runs(config, name, scale):
            signature = (run.method, run.arch, run.hparams, run.sweep_key, run.sweep_value, run.query_size)
            if signature in seen:
                continue
            seen.add(signature)
            try:
                build_run_config(run.hparams, run.method, task=run.task, dataset="-", seed=run.seed,
                                 variant=run.variant, overrides=run_overrides(config, run))
            except ConfigError as error:
                raise ConfigError(f"experiments.{name}: {error}") from None
