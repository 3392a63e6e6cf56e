"""The experiment plan: the workflow config's experiments expanded into runs and training jobs.

The Snakefile and the tests both use this module, so the job counts a dry run shows come from the
config alone. A *run* is one seed of one (task, method, arch, variant, sweep value, query size); its
folder name is made of exactly those values, so a run that two experiments share (e.g. Table 2's
IPL run at λ = 0.5 and Figure 6's λ = 0.5 point) is trained once. A *job* trains ``group_size``
runs that differ only by seed and query size as one batched ensemble (``group_size`` 1 = one run per
job).
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass, field
from itertools import product

from ipl.config import ConfigError, build_run_config, load_hparams, method_hparams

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

    @property
    def param(self) -> str:
        """Folder component of the swept value; "default" when it equals the method's default."""
        return "default" if self.sweep_key is None else f"{self.sweep_key}{self.sweep_value:g}"

    @property
    def run_dir(self) -> str:
        return (f"results/runs/{self.scale}/{self.task}/{self.method}-{self.arch}/{self.variant}/"
                f"{self.param}/q{self.query_size}/seed{self.seed}")

    @property
    def curve(self) -> str:
        return f"{self.run_dir}/curve.csv"

    @property
    def group_key(self) -> tuple:
        return (self.scale, self.task, self.method, self.arch, self.variant, self.hparams, self.sweep_key, self.sweep_value)

    def record(self, experiment: str) -> dict:
        """Metadata of this run for the analysis layer."""
        return {
            "experiment": experiment, "task": self.task, "method": self.method, "arch": self.arch,
            "query_size": self.query_size, "seed": self.seed, "scale": self.scale, "variant": self.variant,
            "lam": self.sweep_value if self.sweep_key == "lam" else None,
            "reward_steps": self.sweep_value if self.sweep_key == "reward_steps" else None,
            "path": self.curve,
        }


@dataclass
class Job:
    name: str
    runs: list[Run]
    dataset: str
    overrides: dict = field(default_factory=dict)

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


def dataset_path(config: dict, scale: str, task: str) -> str:
    profile = config["scales"][scale]["data"]["profile"]
    return f"results/data/{profile}/{task}-seed{config['data_seed']}.h5"


def run_overrides(config: dict, run: Run) -> dict:
    """What a run changes in its method's hyperparameters: architecture, schedule of the scale,
    query size and the swept value."""
    scale = config["scales"][run.scale]
    overrides = {
        "network": {"hidden": arch_hidden(run.arch)},
        "data": {"query_size": run.query_size},
        "schedule": {"steps": scale["steps"], "eval_every": scale["eval_every"],
                     "eval_episodes": scale["eval_episodes"], "checkpoint_every": scale["eval_every"]},
        "eval": {"max_episode_steps": scale["max_episode_steps"],
                 "stop_on_success": bool(scale.get("stop_on_success", False))},
    }
    if run.sweep_key is not None:
        overrides["algo"] = {run.sweep_key: run.sweep_value}
    return overrides


def experiment_runs(config: dict, experiment: str, scale: str | None = None) -> list[Run]:
    scale = scale or config["scale"]
    spec = config["experiments"][experiment]
    hparams = load_hparams(spec["hparams"])
    variant = config.get("variant", "paper")
    runs = []
    sweep = spec.get("sweep")
    for task, entry, query_size, seed in product(spec["tasks"], spec["runs"], spec["query_sizes"], config["scales"][scale]["seeds"]):
        values = [None] if sweep is None else sweep["values"]
        for value in values:
            key = None
            if sweep is not None:
                default = method_hparams(hparams, entry["method"], variant)["algo"].get(sweep["key"])
                key, value = (None, None) if value == default else (sweep["key"], value)
            runs.append(Run(scale, task, entry["method"], entry["arch"], variant, spec["hparams"], int(query_size), int(seed), key, value))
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


def plan_jobs(config: dict, scale: str | None = None) -> list[Job]:
    """Every training job of the scale, each run in exactly one job."""
    scale = scale or config["scale"]
    unique: dict[str, Run] = {}
    for experiment in config["experiments"]:
        for run in experiment_runs(config, experiment, scale):
            unique.setdefault(run.run_dir, run)
    # A top-level `group_size` (e.g. --config group_size=20) overrides the scale's.
    group_size = int(config.get("group_size") or config["scales"][scale]["group_size"])
    by_key: dict[tuple, list[Run]] = {}
    for run in sorted(unique.values(), key=lambda r: (r.group_key.__repr__(), r.query_size, r.seed)):
        by_key.setdefault(run.group_key, []).append(run)
    jobs = []
    for key, runs in by_key.items():
        for start in range(0, len(runs), group_size):
            members = runs[start : start + group_size]
            first = members[0]
            members_tag = f"q{first.query_size}_seed{first.seed}" + (f"_x{len(members)}" if len(members) > 1 else "")
            name = re.sub(r"[^A-Za-z0-9]+", "_", f"train_{scale}_{first.task}_{first.method}_{first.arch}_{first.variant}_{first.param}_{members_tag}")
            overrides = run_overrides(config, first)
            overrides["data"].pop("query_size")
            jobs.append(Job(name, members, dataset_path(config, scale, first.task), overrides))
    return jobs


def validate_plan(config: dict) -> None:
    """Fail before any job runs: every run's config must validate, and query sizes must fit the
    preference pool of the scale's datasets."""
    for scale_name, scale in config["scales"].items():
        pool = scale["data"]["pool_size"]
        for name, spec in config["experiments"].items():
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
