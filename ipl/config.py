"""Hyperparameter files, run configs and their validation.

A hyperparameter file (``ipl/configs/<name>.yaml``) holds one paper table: ``common`` values,
per-method overrides under ``methods`` and named ``variants`` (e.g. ``official``: the official
code's values where they differ from the paper). A *run config* is what one training job runs:
the file's common values, then the method's, then the variant's, then the job's own overrides,
validated against ``ipl/schemas/run_config.schema.json``. The same files feed the site's Tables 4
and 5, so a value is never typed twice.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any, Iterable

import jsonschema
import yaml

CONFIG_DIR = Path(__file__).parent / "configs"
SCHEMA_PATH = Path(__file__).parent / "schemas" / "run_config.schema.json"


class ConfigError(ValueError):
    """A config value is missing or not allowed; the message names the key."""


def deep_merge(base: dict, override: dict | None) -> dict:
    """Recursive dict merge; ``override`` wins, lists are replaced whole."""
    merged = copy.deepcopy(base)
    for key, value in (override or {}).items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def hparams_path(name_or_path: str | Path) -> Path:
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        return path
    return CONFIG_DIR / f"{name_or_path}.yaml"


def load_hparams(name_or_path: str | Path) -> dict:
    """Load a hyperparameter file by name (``metaworld``) or path."""
    path = hparams_path(name_or_path)
    if not path.exists():
        known = sorted(p.stem for p in CONFIG_DIR.glob("*.yaml"))
        raise ConfigError(f"hyperparameter file '{name_or_path}' not found (known: {', '.join(known)})")
    with open(path) as f:
        hparams = yaml.safe_load(f)
    for key in ("name", "common", "methods"):
        if key not in hparams:
            raise ConfigError(f"{path}: missing top-level key '{key}'")
    return hparams


def method_hparams(hparams: dict, method: str, variant: str = "paper") -> dict:
    """The values a method runs with under a variant (``paper`` = the file's defaults)."""
    if method not in hparams["methods"]:
        raise ConfigError(
            f"config key 'method': '{method}' has no entry in hyperparameter file '{hparams['name']}' "
            f"(allowed: {', '.join(hparams['methods'])})"
        )
    values = deep_merge(hparams["common"], hparams["methods"][method] or {})
    if variant != "paper":
        variants = hparams.get("variants", {})
        if variant not in variants:
            raise ConfigError(
                f"config key 'variant': '{variant}' is not defined in '{hparams['name']}' "
                f"(allowed: paper, {', '.join(variants)})"
            )
        spec = variants[variant] or {}
        values = deep_merge(values, spec.get("common"))
        values = deep_merge(values, (spec.get("methods") or {}).get(method))
    return values


def build_run_config(
    hparams: str | Path | dict,
    method: str,
    *,
    task: str,
    dataset: str | Path,
    seed: int,
    variant: str = "paper",
    overrides: dict | None = None,
) -> dict:
    """Compose and validate the config of one training run."""
    if not isinstance(hparams, dict):
        hparams = load_hparams(hparams)
    config = method_hparams(hparams, method, variant)
    config.update(
        method=method,
        hparams=hparams["name"],
        suite=hparams.get("suite", "metaworld"),
        variant=variant,
        seed=int(seed),
        task=str(task),
        dataset=str(dataset),
    )
    config = deep_merge(config, overrides)
    validate_run_config(config)
    return config



def build_run_configs(hparams: str | Path | dict, method: str, *, task: str, dataset: str | Path, seeds: list[int],
                      query_sizes: list[int | None], variant: str = "paper", overrides: dict | None = None) -> list[dict]:
    """The configs of the runs one job trains together: one per seed, each with its query size
    (None: the hyperparameter file's)."""
    configs = []
    for seed, query_size in zip(seeds, query_sizes, strict=True):
        run_overrides = overrides if query_size is None else deep_merge(overrides or {}, {"data": {"query_size": query_size}})
        configs.append(build_run_config(hparams, method, task=task, dataset=dataset, seed=seed, variant=variant,
                                        overrides=run_overrides))
    return configs

def _schema() -> dict:
    with open(SCHEMA_PATH) as f:
        return json.load(f)


def _describe(error: jsonschema.ValidationError) -> str:
    key = ".".join(str(p) for p in error.absolute_path) or "<top level>"
    if error.validator == "enum":
        allowed = ", ".join(map(str, error.validator_value))
        return f"config key '{key}': {error.instance!r} is not allowed (allowed: {allowed})"
    if error.validator == "additionalProperties":
        return f"config key '{key}': {error.message} (check the spelling against ipl/schemas/run_config.schema.json)"
    if error.validator == "required":
        return f"config key '{key}': {error.message}"
    return f"config key '{key}': {error.message}"


def validate_run_config(config: dict) -> None:
    """Raise ConfigError naming the first bad key (and what is allowed) if the config is invalid."""
    validator = jsonschema.Draft202012Validator(_schema())
    errors = sorted(validator.iter_errors(config), key=lambda e: (len(e.absolute_path), list(map(str, e.absolute_path))))
    if errors:
        raise ConfigError("; ".join(_describe(e) for e in errors[:3]))
    data = config["data"]
    if data["window"] > data["segment_length"]:
        raise ConfigError(
            f"config key 'data.window': {data['window']} is longer than data.segment_length "
            f"{data['segment_length']} (a training window is cut from a stored segment)"
        )
    network = config["network"]
    if network["log_std_min"] >= network["log_std_max"]:
        raise ConfigError("config key 'network.log_std_min': must be below network.log_std_max")


def parse_overrides(pairs: Iterable[str]) -> dict:
    """``["algo.lam=2", "network.hidden=[64,64]"]`` -> nested dict, values parsed as YAML."""
    nested: dict[str, Any] = {}
    for pair in pairs:
        if "=" not in pair:
            raise ConfigError(f"override '{pair}' is not of the form key.path=value")
        key, raw = pair.split("=", 1)
        node = nested
        parts = key.strip().split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = yaml.safe_load(raw)
    return nested


def save_config(config: dict, path: Path) -> None:
    from ipl.utils import atomic_write_text

    atomic_write_text(path, yaml.safe_dump(config, sort_keys=False))
