"""The training loop: data, agent, evaluation schedule, checkpoints, resume and run outputs.

A run folder holds
  - ``config.yaml``   the resolved config the run trained with,
  - ``curve.csv``     one row per evaluation: step, success_rate, episode_return and the mean of each
                      training loss since the previous evaluation (written once, atomically, at the end),
  - ``progress.csv``  the same rows while training runs (for watching; never read as a result),
  - ``meta.json``     package versions, git revision, seed, dataset checksum, wall-clock,
  - ``checkpoint.pt`` the latest checkpoint (every ``schedule.checkpoint_every`` steps, at an
                      evaluation step), from which a killed run resumes with the same command,
  - ``policy.pt``     the final actor weights.

Several runs whose networks have the same shapes (different seeds, query sizes or λ) can train
together as one batched ensemble: ``train_runs`` takes one config and one folder per run.
Everything that is random is drawn per run (data sampling, network init, policy noise), so each
run's curve is the one it would have alone.
"""

from __future__ import annotations

import csv
import io
import json
import math
import socket
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from ipl.algos import make_agent
from ipl.config import save_config, validate_run_config
from ipl.data.windows import PreferenceWindowSampler, segments_from_pool
from ipl.evaluation import MetaWorldEvaluator
from ipl.utils import (
    atomic_path, atomic_write_text, file_sha256, git_revision, machine_info, package_versions, peak_rss_mb,
)

CHECKPOINT_VERSION = 1
# Config keys that may differ between runs trained as one ensemble.
PER_RUN_KEYS = {("seed",), ("data", "query_size"), ("algo", "lam")}


class TrainingDivergedError(RuntimeError):
    """A loss became NaN or infinite."""


def _flatten(d: dict, prefix=()) -> dict:
    out = {}
    for key, value in d.items():
        if isinstance(value, dict):
            out.update(_flatten(value, prefix + (key,)))
        else:
            out[prefix + (key,)] = value
    return out


def check_groupable(configs: list[dict]) -> None:
    reference = {k: v for k, v in _flatten(configs[0]).items() if k not in PER_RUN_KEYS}
    for config in configs[1:]:
        other = {k: v for k, v in _flatten(config).items() if k not in PER_RUN_KEYS}
        if other != reference:
            differing = sorted(".".join(k) for k in set(reference) ^ set(other) | {k for k in reference if reference.get(k) != other.get(k)})
            raise ValueError(f"runs cannot train as one ensemble: their configs differ in {', '.join(differing)}")


def load_preference_data(config: dict):
    """The run's preference segments from its MetaWorld dataset file (checked on load)."""
    from ipl.data.metaworld_offline import load_metaworld_dataset

    dataset = load_metaworld_dataset(config["dataset"])
    stored_length = int(dataset.attrs["segment_length"])
    if stored_length != config["data"]["segment_length"]:
        raise ValueError(
            f"{config['dataset']}: stored segments have length {stored_length}, but config key "
            f"'data.segment_length' is {config['data']['segment_length']}"
        )
    start_1, start_2, labels = dataset.preference_pairs(config["data"]["query_size"])
    segments = segments_from_pool(
        dataset.observations, dataset.actions, dataset.rewards, start_1, start_2, labels, stored_length
    )
    return dataset, segments


class _LossAverager:
    """Mean of each logged loss since the last evaluation, per run."""

    def __init__(self):
        self.sums: dict[str, torch.Tensor] = {}
        self.counts: dict[str, int] = {}

    def add(self, logs: dict[str, torch.Tensor]) -> None:
        for key, value in logs.items():
            self.sums[key] = self.sums.get(key, 0.0) + value.double()
            self.counts[key] = self.counts.get(key, 0) + 1

    def pop(self, run: int) -> dict[str, float]:
        return {k: float(self.sums[k][run] / self.counts[k]) for k in self.sums}

    def reset(self) -> None:
        self.sums, self.counts = {}, {}

    def state_dict(self):
        return {"sums": self.sums, "counts": self.counts}

    def load_state_dict(self, state):
        self.sums, self.counts = state["sums"], state["counts"]


def _rows_to_csv(rows: list[dict], columns: list[str]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ("" if row.get(k) is None or (isinstance(row.get(k), float) and math.isnan(row[k])) else row[k]) for k in columns})
    return buffer.getvalue()


def _columns(rows: list[dict]) -> list[str]:
    first = ["step", "success_rate", "episode_return"]
    rest = sorted({k for row in rows for k in row} - set(first))
    return first + rest


def train_runs(configs: list[dict], out_dirs: list[str | Path], *, progress: bool = True) -> list[Path]:
    """Train one or more runs (as one batched ensemble) and write their run folders."""
    out_dirs = [Path(d) for d in out_dirs]
    for config in configs:
        validate_run_config(config)
    check_groupable(configs)
    reference = configs[0]
    schedule = reference["schedule"]
    total_steps, eval_every = schedule["steps"], schedule["eval_every"]
    checkpoint_every = schedule["checkpoint_every"]
    torch.set_num_threads(int(reference.get("threads", 1)))

    started = time.time()
    dataset_segments = {}
    segment_sets = []
    dataset = None
    for config in configs:
        key = config["data"]["query_size"]
        if key not in dataset_segments:
            dataset, dataset_segments[key] = load_preference_data(config)
        segment_sets.append(dataset_segments[key])
    obs_dim = segment_sets[0].obs_1.shape[-1]
    act_dim = segment_sets[0].actions_1.shape[-1]
    seeds = [c["seed"] for c in configs]

    agent = make_agent(reference, obs_dim, act_dim, seeds)
    if hasattr(agent, "lam"):
        agent.lam.copy_(torch.tensor([float(c["algo"]["lam"]) for c in configs]))
    sampler = PreferenceWindowSampler(segment_sets, reference["data"]["window"], reference["data"]["batch_pairs"], seeds)
    evaluator = MetaWorldEvaluator(
        reference["task"], int(dataset.attrs["seed"]), schedule["eval_episodes"], len(configs),
        max_episode_steps=reference["eval"].get("max_episode_steps", 500),
        stop_on_success=reference["eval"]["stop_on_success"],
        max_envs=reference["eval"].get("max_envs"),
    )

    for config, out_dir in zip(configs, out_dirs):
        out_dir.mkdir(parents=True, exist_ok=True)
        save_config(config, out_dir / "config.yaml")

    # The ensemble's checkpoint lives in the first run's folder and names all its members.
    checkpoint_path = out_dirs[0] / "checkpoint.pt"
    members = [str(d.resolve()) for d in out_dirs]
    rows: list[list[dict]] = [[] for _ in configs]
    averager = _LossAverager()
    step_index, resumed_from = 0, None
    timings = {"train_seconds": 0.0, "eval_seconds": 0.0, "eval_env_steps": 0}
    if checkpoint_path.exists():
        state = torch.load(checkpoint_path, weights_only=False)
        if state.get("version") != CHECKPOINT_VERSION or state.get("members") != members or state.get("configs") != configs:
            raise RuntimeError(
                f"{checkpoint_path} belongs to a different run (config or members changed); "
                "delete it to start this run from scratch"
            )
        agent.load_checkpoint_state(state["agent"])
        sampler.load_state_dict(state["sampler"])
        averager.load_state_dict(state["averager"])
        rows, step_index, timings = state["rows"], state["step"], state["timings"]
        resumed_from = step_index

    def save_checkpoint():
        state = {
            "version": CHECKPOINT_VERSION, "members": members, "configs": configs, "step": step_index,
            "agent": agent.checkpoint_state(), "sampler": sampler.state_dict(),
            "averager": averager.state_dict(), "rows": rows, "timings": timings,
        }
        with atomic_path(checkpoint_path) as tmp:
            torch.save(state, tmp)

    def write_progress():
        for run_rows, out_dir in zip(rows, out_dirs):
            atomic_write_text(out_dir / "progress.csv", _rows_to_csv(run_rows, _columns(run_rows)))

    label = f"{reference['method']} {reference['task']} seeds {','.join(map(str, seeds))}"
    bar = tqdm(total=total_steps, initial=step_index, desc=label, disable=not progress, mininterval=5.0, unit="step")
    evaluated_at = rows[0][-1]["step"] if rows[0] else None
    while True:
        if (step_index % eval_every == 0 or step_index == total_steps) and evaluated_at != step_index:
            t0 = time.time()
            result = evaluator.evaluate(agent.act)
            timings["eval_seconds"] += time.time() - t0
            timings["eval_env_steps"] += result.env_steps
            for run in range(len(configs)):
                rows[run].append({
                    "step": step_index,
                    "success_rate": float(result.success_rate[run]),
                    "episode_return": float(result.episode_return[run]),
                    **(averager.pop(run) if averager.sums else {}),
                })
            averager.reset()
            evaluated_at = step_index
            write_progress()
            bar.set_postfix(success=" ".join(f"{s:.2f}" for s in result.success_rate))
            if step_index % checkpoint_every == 0 and step_index != resumed_from:
                save_checkpoint()
        if step_index >= total_steps:
            break
        t0 = time.time()
        batch = sampler.sample()
        logs = agent.update(batch, step_index)
        for key, value in logs.items():
            if not torch.isfinite(value).all():
                bad = [seeds[i] for i in torch.nonzero(~torch.isfinite(value)).flatten().tolist()]
                raise TrainingDivergedError(
                    f"step {step_index}: loss '{key}' is not finite ({value.tolist()}) for seed(s) {bad} "
                    f"of {label}; lower the learning rate or λ, or check the dataset for extreme values"
                )
        averager.add(logs)
        timings["train_seconds"] += time.time() - t0
        step_index += 1
        bar.update(1)
    bar.close()
    evaluator.close()

    finished = time.time()
    revision = git_revision(Path(__file__).parent)
    dataset_sha = file_sha256(Path(reference["dataset"]))
    for run, (config, out_dir) in enumerate(zip(configs, out_dirs)):
        with atomic_path(out_dir / "policy.pt") as tmp:
            torch.save({k: v[run].clone() for k, v in agent.actor.state_dict().items()}, tmp)
        meta = {
            "method": config["method"], "task": config["task"], "seed": config["seed"],
            "query_size": config["data"]["query_size"], "variant": config["variant"],
            "steps": total_steps, "ensemble_members": len(configs), "ensemble_index": run,
            "dataset": config["dataset"], "dataset_sha256": dataset_sha,
            "dataset_seed": int(dataset.attrs["seed"]),
            "eval_stop_on_success": config["eval"]["stop_on_success"],
            "resumed_from_step": resumed_from,
            "wall_clock_seconds_this_session": round(finished - started, 3),
            **{k: round(v, 3) if isinstance(v, float) else v for k, v in timings.items()},
            "finished_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "git_revision": revision, "host": socket.gethostname(), "threads": torch.get_num_threads(),
            "peak_rss_mb": peak_rss_mb(),
            "machine": machine_info(), "versions": package_versions(),
            # Learnable parameters of one run (target networks excluded), cf. the appendix's Table 6 budget.
            "parameters_per_run": sum(
                p.numel() for name, p in agent.named_parameters() if "_target" not in name
            ) // len(configs),
        }
        atomic_write_text(out_dir / "meta.json", json.dumps(meta, indent=2) + "\n")
        # The curve is written last: its presence means the run is complete.
        atomic_write_text(out_dir / "curve.csv", _rows_to_csv(rows[run], _columns(rows[run])))
    return [d / "curve.csv" for d in out_dirs]


def train(config: dict, out_dir: str | Path, *, progress: bool = True) -> Path:
    return train_runs([config], [out_dir], progress=progress)[0]
