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
from dataclasses import dataclass, fields
from datetime import datetime, timezone
from pathlib import Path
from typing import Callable

import numpy as np
import torch
from tqdm import tqdm

from ipl.algos import make_group_agent
from ipl.config import save_config, validate_run_config
from ipl.data.offline import TransitionSampler, Transitions
from ipl.data.windows import PreferenceSegments, PreferenceWindowSampler, segments_from_pool
from ipl.envs.locomotion import ENV_IDS as ENV_NAMES, LocomotionEvaluator
from ipl.evaluation import MetaWorldEvaluator
from ipl.networks import compute_precision
from ipl.utils import (
    atomic_path, atomic_write_text, file_sha256, git_revision, machine_info, package_versions, peak_rss_mb,
)

CHECKPOINT_VERSION = 2
EVAL_SEED = 0  # benchmark evaluation episodes: the same seeded episodes for every run and evaluation
# Config keys that may differ between runs trained as one ensemble.
PER_RUN_KEYS = {("seed",), ("data", "query_size"), ("algo", "lam")}


class TrainingDivergedError(RuntimeError):
    """A loss became NaN or infinite."""


class TrainingInterrupted(KeyboardInterrupt):
    """Ctrl-C (or the scheduler's SIGTERM) during training; the last checkpoint is kept. Still a
    KeyboardInterrupt, so callers that stop on an interrupt keep doing so."""

    def __init__(self, step: int, checkpoint: Path, checkpoint_step: int | None):
        self.step, self.checkpoint, self.checkpoint_step = step, checkpoint, checkpoint_step
        kept = (f"its checkpoint at step {checkpoint_step:,} is kept in {checkpoint}" if checkpoint_step is not None
                else "no checkpoint had been written yet")
        super().__init__(f"interrupted at step {step:,}; {kept}; rerun the same command to resume")


class ProgressLog:
    """One plain line every ``every_seconds`` for job logs, where the progress bar is off: step, rate,
    ETA and the last success rate of each run."""

    def __init__(self, label: str, total: int, start: int, every_seconds: float, enabled: bool):
        self.label, self.total, self.enabled, self.every = label, total, enabled, every_seconds
        self.started_at, self.started_step = time.time(), start
        self.last_print = self.started_at
        self.last_score = "-"

    def score(self, values) -> None:
        self.last_score = " ".join(f"{v:.2f}" for v in values)

    def maybe_print(self, step: int) -> None:
        now = time.time()
        if not self.enabled or now - self.last_print < self.every:
            return
        self.last_print = now
        rate = (step - self.started_step) / max(now - self.started_at, 1e-9)
        eta = (self.total - step) / rate if rate > 0 else float("inf")
        eta_text = "?" if math.isinf(eta) else f"{int(eta // 3600)}h{int(eta % 3600 // 60):02d}m"
        stamp = datetime.now(timezone.utc).strftime("%H:%M:%S")
        print(f"[{stamp}] {self.label}: step {step:,}/{self.total:,} ({100 * step / self.total:.1f}%), "
              f"{rate:.1f} steps/s, ETA {eta_text}, last success {self.last_score}", flush=True)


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


@dataclass
class TrainingData:
    """Everything a group of runs trains and evaluates on."""

    segment_sets: list[PreferenceSegments]  # one per run (query sizes may differ)
    transitions: Transitions | None  # the unlabelled offline data D_o (benchmark suites only)
    make_evaluator: Callable[[], object]
    provenance: dict  # files read and their SHA-256, for meta.json

    @property
    def dims(self) -> tuple[int, int]:
        return self.segment_sets[0].obs_1.shape[-1], self.segment_sets[0].actions_1.shape[-1]


def _metaworld_data(configs: list[dict]) -> TrainingData:
    reference = configs[0]
    if reference.get("data_source") == "official":  # the IPL authors' released v2 files
        from ipl.data.official_metaworld import official_training_data

        return official_training_data(configs)
    by_query_size, dataset = {}, None
    for config in configs:
        key = config["data"]["query_size"]
        if key not in by_query_size:
            dataset, by_query_size[key] = load_preference_data(config)
    schedule = reference["schedule"]
    data_seed = int(dataset.attrs["seed"])

    def make_evaluator():
        return MetaWorldEvaluator(
            reference["task"], data_seed, schedule["eval_episodes"], len(configs),
            max_episode_steps=reference["eval"].get("max_episode_steps", 500),
            stop_on_success=reference["eval"]["stop_on_success"],
            max_envs=reference["eval"].get("max_envs"),
        )

    provenance = {"dataset_sha256": file_sha256(Path(reference["dataset"])), "dataset_seed": data_seed,
                  "data_source": "regenerated"}
    return TrainingData([by_query_size[c["data"]["query_size"]] for c in configs], None, make_evaluator, provenance)


def load_offline_transitions(config: dict) -> Transitions:
    """D_o of a benchmark run: a D4RL v2 hdf5, a RoboMimic low_dim hdf5 or Minari dataset ids
    (``minari:<id>[+<id>...]``), with IQL's reward scaling when the config asks for it."""
    from ipl.data.d4rl import load_d4rl
    from ipl.data.robomimic import load_robomimic

    source, suite = config["dataset"], config["suite"]
    if source.startswith("minari:"):
        from ipl.data.minari_source import load_minari

        env = ENV_NAMES.get(config.get("env", ""))
        transitions = load_minari(source.removeprefix("minari:").split("+"), env=env)
    elif suite == "d4rl":
        transitions = load_d4rl(source, env=ENV_NAMES[config["env"]])
    else:
        transitions = load_robomimic(source)
    if config["data"].get("normalize_rewards"):
        returns = transitions.episode_returns()
        spread = float(returns.max() - returns.min())
        if spread <= 0:
            raise ValueError(f"{source}: every episode has the same return; rewards cannot be normalised")
        transitions.rewards = (transitions.rewards * (1000.0 / spread)).astype(np.float32)
    return transitions


def _benchmark_data(configs: list[dict]) -> TrainingData:
    from ipl.data.preference_transformer import known_checksums, load_preference_transformer

    reference = configs[0]
    labels_path = Path(reference["preferences"])
    known = known_checksums().get(f"{labels_path.parent.name}/{labels_path.name}")
    all_pairs = load_preference_transformer(labels_path, expected_sha256=known)
    if all_pairs.segment_length != reference["data"]["segment_length"]:
        raise ValueError(
            f"{labels_path}: segments have length {all_pairs.segment_length}, but config key "
            f"'data.segment_length' is {reference['data']['segment_length']}"
        )
    segment_sets = []
    for config in configs:
        query_size = config["data"]["query_size"]
        if query_size > len(all_pairs):
            raise ValueError(f"{labels_path}: holds {len(all_pairs)} labelled pairs, config key 'data.query_size' asks for {query_size}")
        # The first `query_size` pairs, as the official loader's capacity does.
        segment_sets.append(PreferenceSegments(*(getattr(all_pairs, f.name)[:query_size] for f in fields(PreferenceSegments))))

    transitions = load_offline_transitions(reference)
    for name, pair_dim, offline_dim in (("observation", all_pairs.obs_1.shape[-1], transitions.observations.shape[-1]),
                                        ("action", all_pairs.actions_1.shape[-1], transitions.actions.shape[-1])):
        if pair_dim != offline_dim:
            raise ValueError(f"{labels_path} has {name}s of size {pair_dim} but {reference['dataset']} has {offline_dim}: "
                             "the label file and the offline dataset are of different environments")
    schedule, eval_config = reference["schedule"], reference["eval"]

    def make_evaluator():
        if reference["suite"] == "d4rl":
            return LocomotionEvaluator(reference["env"], EVAL_SEED, schedule["eval_episodes"], len(configs),
                                       max_episode_steps=eval_config.get("max_episode_steps", 1000),
                                       max_envs=eval_config.get("max_envs"))
        from ipl.data.robomimic import env_metadata
        from ipl.envs.robosuite_env import RobosuiteEvaluator

        return RobosuiteEvaluator(env_metadata(reference["dataset"]), EVAL_SEED, schedule["eval_episodes"], len(configs),
                                  max_episode_steps=eval_config.get("max_episode_steps"), max_envs=eval_config.get("max_envs"))

    dataset_file = Path(reference["dataset"])
    provenance = {
        "dataset_sha256": file_sha256(dataset_file) if dataset_file.is_file() else None,
        "preferences": str(labels_path), "preferences_sha256": file_sha256(labels_path),
        "offline_transitions": len(transitions), "eval_seed": EVAL_SEED,
    }
    return TrainingData(segment_sets, transitions, make_evaluator, provenance)


def load_training_data(configs: list[dict]) -> TrainingData:
    if configs[0]["suite"] == "metaworld":
        return _metaworld_data(configs)
    return _benchmark_data(configs)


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
    if any("normalised_score" in row for row in rows):
        first.append("normalised_score")
    rest = sorted({k for row in rows for k in row} - set(first))
    return first + rest


def train_runs(configs: list[dict], out_dirs: list[str | Path], *, progress: bool = True,
               log_every_seconds: float = 180.0, threads: int | None = None) -> list[Path]:
    """Train one or more runs (as one batched ensemble) and write their run folders.

    With ``progress`` off (job logs) a plain progress line is printed every ``log_every_seconds``.
    Ctrl-C raises ``TrainingInterrupted``, which names the checkpoint that is kept. ``threads``
    (default: the config's ``threads``, else 1) is how many torch threads the updates use: an
    execution setting, so it is recorded in meta.json and not in the run's config."""
    out_dirs = [Path(d) for d in out_dirs]
    for config in configs:
        validate_run_config(config)
    check_groupable(configs)
    reference = configs[0]
    schedule = reference["schedule"]
    total_steps, eval_every = schedule["steps"], schedule["eval_every"]
    checkpoint_every = schedule["checkpoint_every"]
    torch.set_num_threads(int(threads or reference.get("threads", 1)))
    precision = reference["network"].get("precision", "fp32")

    started = time.time()
    data = load_training_data(configs)
    obs_dim, act_dim = data.dims
    seeds = [c["seed"] for c in configs]

    agent = make_group_agent(configs, obs_dim, act_dim)
    sampler = PreferenceWindowSampler(data.segment_sets, reference["data"]["window"], reference["data"]["batch_pairs"], seeds)
    # D_o: an i.i.d. batch of unlabelled transitions per step beside the preference windows.
    offline_sampler = None
    if data.transitions is not None and reference["data"]["offline_batch"] > 0:
        offline_sampler = TransitionSampler(data.transitions, reference["data"]["offline_batch"], seeds)
    evaluator = data.make_evaluator()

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
        if offline_sampler is not None:
            offline_sampler.load_state_dict(state["offline_sampler"])
        averager.load_state_dict(state["averager"])
        rows, step_index, timings = state["rows"], state["step"], state["timings"]
        resumed_from = step_index

    def save_checkpoint():
        state = {
            "version": CHECKPOINT_VERSION, "members": members, "configs": configs, "step": step_index,
            "agent": agent.checkpoint_state(), "sampler": sampler.state_dict(),
            "offline_sampler": None if offline_sampler is None else offline_sampler.state_dict(),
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
    log = ProgressLog(label, total_steps, step_index, log_every_seconds, enabled=not progress)
    checkpointed_at = resumed_from
    try:
        while True:
            if (step_index % eval_every == 0 or step_index == total_steps) and evaluated_at != step_index:
                t0 = time.time()
                with compute_precision(precision):
                    result = evaluator.evaluate(agent.act)
                timings["eval_seconds"] += time.time() - t0
                timings["eval_env_steps"] += result.env_steps
                start_value = None
                if getattr(evaluator, "start_observations", None) is not None and hasattr(agent, "state_value"):
                    starts = torch.from_numpy(evaluator.start_observations).expand(len(configs), -1, -1)
                    start_value = agent.state_value(starts).mean(dim=1)
                for run in range(len(configs)):
                    rows[run].append({
                        "step": step_index,
                        **({} if start_value is None else {"diag_start_value": float(start_value[run])}),
                        "success_rate": float(result.success_rate[run]),
                        "episode_return": float(result.episode_return[run]),
                        **({} if result.normalised_score is None else {"normalised_score": float(result.normalised_score[run])}),
                        **(averager.pop(run) if averager.sums else {}),
                    })
                averager.reset()
                evaluated_at = step_index
                write_progress()
                shown = result.success_rate if result.normalised_score is None else result.normalised_score
                bar.set_postfix(score=" ".join(f"{s:.2f}" for s in shown))
                log.score(shown)
                if step_index % checkpoint_every == 0 and step_index != resumed_from:
                    save_checkpoint()
                    checkpointed_at = step_index
            if step_index >= total_steps:
                break
            t0 = time.time()
            batch = sampler.sample()
            if offline_sampler is not None:
                batch.offline = offline_sampler.sample()
            with compute_precision(precision):
                logs = agent.update(batch, step_index)
            for key, value in logs.items():
                if not key.startswith("diag_") and not torch.isfinite(value).all():
                    bad = [seeds[i] for i in torch.nonzero(~torch.isfinite(value)).flatten().tolist()]
                    raise TrainingDivergedError(
                        f"step {step_index}: loss '{key}' is not finite ({value.tolist()}) for seed(s) {bad} "
                        f"of {label}; lower the learning rate or λ, or check the dataset for extreme values"
                    )
            averager.add(logs)
            timings["train_seconds"] += time.time() - t0
            step_index += 1
            bar.update(1)
            log.maybe_print(step_index)
    except KeyboardInterrupt:
        bar.close()
        evaluator.close()
        raise TrainingInterrupted(step_index, checkpoint_path, checkpointed_at) from None
    bar.close()
    evaluator.close()

    finished = time.time()
    revision = git_revision(Path(__file__).parent)
    for run, (config, out_dir) in enumerate(zip(configs, out_dirs)):
        with atomic_path(out_dir / "policy.pt") as tmp:
            torch.save({k: v[run].clone() for k, v in agent.actor.state_dict().items()}, tmp)
        meta = {
            "method": config["method"], "task": config["task"], "seed": config["seed"],
            "query_size": config["data"]["query_size"], "variant": config["variant"],
            "steps": total_steps, "ensemble_members": len(configs), "ensemble_index": run,
            "suite": config["suite"], "dataset": config["dataset"], **data.provenance,
            "eval_stop_on_success": config["eval"]["stop_on_success"], "precision": precision,
            "eval_fast_env": getattr(evaluator, "fast_env", None),  # the bit-identical fast MetaWorld path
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
