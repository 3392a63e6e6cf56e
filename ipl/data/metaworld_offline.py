"""MetaWorld offline datasets with scripted preference pools (paper Appendix C).

One HDF5 file per (target task, seed): 4 blocks of episodes recorded in the target task, a pool of
segment pairs labelled by ground-truth reward, and validated loading. The layout is described in
docs_notes/metaworld_data.md and in the root attributes of every file.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from importlib.metadata import version
from pathlib import Path
from typing import Any, NamedTuple

import h5py
import numpy as np
from tqdm import tqdm

from ipl.data.errors import DatasetError
from ipl.utils import atomic_path
from ipl.envs.metaworld import (
    ALL_TASKS,
    DATA_STREAM,
    goal_observation,
    make_env,
    sample_configurations,
    scripted_policy,
    set_configuration,
    task_seed_sequence,
)

FORMAT = "ipl-repro/metaworld-offline"
FORMAT_VERSION = 1

BLOCK_NAMES = ("expert", "other_randomisation", "other_task", "random")
RANDOM_POLICY_NAME = "random"  # episodes/policy_task of the random block (not a task name)
OBS_DIM = 39
ACTION_DIM = 4
MAX_EPISODE_LENGTH = 500  # MetaWorld's max_path_length

OTHER_TASK_RULE = (
    "per episode, uniform (seeded) over the 49 MetaWorld v3 tasks other than the target; "
    "the official code drew unseeded from all 50, target included"
)
EPISODE_END_RULE = (
    "every episode runs episode_length steps; the official code also stopped after 25 "
    "cumulative success steps, which is not done here"
)

# Independent child streams of the data seed sequence, one per source of randomness, so that
# e.g. a different pool_size leaves the episodes unchanged.
_STREAM_ROLES = (
    "recording_configurations",
    "policy_noise",
    "other_randomisation_configurations",
    "other_task",
    "random_actions",
    "preferences",
)

_POLICY_TASK_DTYPE = f"S{max(len(name) for name in (*ALL_TASKS, RANDOM_POLICY_NAME))}"
_HDF5_LIBVER = ("v110", "v110")
_ROWS_PER_CHUNK = 8192

# Noisy expert targets trip MetaWorld's "gain too high" warning on almost every step.
_POLICY_WARNING = r"Constant\(s\) may be too high"


# --------------------------------------------------------------------------------------------
# Preference labelling


def preference_labels(return_1: np.ndarray, return_2: np.ndarray) -> np.ndarray:
    """1.0 if segment 2 has the higher return, 0.0 if segment 1 has, 0.5 on an exact tie."""
    return_1, return_2 = np.asarray(return_1), np.asarray(return_2)
    labels = np.full(np.broadcast(return_1, return_2).shape, 0.5, dtype=np.float32)
    labels[return_2 > return_1] = 1.0
    labels[return_1 > return_2] = 0.0
    return labels


def segment_returns(
    rewards: np.ndarray, starts: np.ndarray, segment_length: int, discount: float = 1.0
) -> np.ndarray:
    """Sum over k < segment_length of discount**k * rewards[start + k], in float64."""
    windows = np.asarray(rewards, dtype=np.float64)[
        np.asarray(starts)[:, None] + np.arange(segment_length)
    ]
    return windows @ (float(discount) ** np.arange(segment_length))


def valid_segment_starts(
    episode_starts: np.ndarray, episode_lengths: np.ndarray, segment_length: int
) -> np.ndarray:
    """Every global step index whose segment of `segment_length` steps stays inside its episode."""
    ranges = [
        np.arange(start, start + length - segment_length + 1, dtype=np.int64)
        for start, length in zip(episode_starts, episode_lengths)
        if length >= segment_length
    ]
    return np.concatenate(ranges) if ranges else np.empty(0, dtype=np.int64)


def sample_preference_pool(
    rewards: np.ndarray,
    episode_starts: np.ndarray,
    episode_lengths: np.ndarray,
    rng: np.random.Generator,
    pool_size: int,
    segment_length: int,
    label_discount: float = 1.0,
) -> dict[str, np.ndarray]:
    """`pool_size` labelled pairs; row i is the i-th draw, so any prefix is itself a pool."""
    candidates = valid_segment_starts(episode_starts, episode_lengths, segment_length)
    if candidates.size == 0:
        raise ValueError(f"no episode is at least segment_length={segment_length} steps long")
    picks = candidates[rng.integers(0, candidates.size, size=(pool_size, 2))]
    start_1, start_2 = picks[:, 0].copy(), picks[:, 1].copy()
    # Labels come from the stored float32 returns so that file contents agree exactly.
    return_1 = segment_returns(rewards, start_1, segment_length, label_discount).astype(np.float32)
    return_2 = segment_returns(rewards, start_2, segment_length, label_discount).astype(np.float32)
    return {
        "start_1": start_1,
        "start_2": start_2,
        "return_1": return_1,
        "return_2": return_2,
        "label": preference_labels(return_1, return_2),
    }


# --------------------------------------------------------------------------------------------
# Rollouts


def other_task_candidates(target_task: str) -> tuple[str, ...]:
    """Tasks whose policy may drive an `other_task` episode: every v3 task except the target."""
    return tuple(name for name in ALL_TASKS if name != target_task)


class _StepArrays:
    """Preallocated per-step arrays of the whole dataset."""

    def __init__(self, n_steps: int):
        self.observations = np.empty((n_steps, OBS_DIM), dtype=np.float32)
        self.actions = np.empty((n_steps, ACTION_DIM), dtype=np.float32)
        self.next_observations = np.empty((n_steps, OBS_DIM), dtype=np.float32)
        self.rewards = np.empty(n_steps, dtype=np.float32)
        self.successes = np.empty(n_steps, dtype=np.float32)
        self.terminals = np.zeros(n_steps, dtype=bool)  # MetaWorld has no terminal states
        self.timeouts = np.zeros(n_steps, dtype=bool)


def _record_episode(
    steps: _StepArrays,
    offset: int,
    recording_env,
    perturbation: np.ndarray,
    policy=None,
    policy_env=None,
) -> None:
    """Run len(perturbation) steps in `recording_env` and store them from row `offset`.

    policy None: the perturbation rows are the actions (random block). Otherwise the action is
    policy(observation) + perturbation, where the policy sees `policy_env` (stepped in lockstep
    with the executed actions) or, without one, the goal-filled observation of the recording env.
    """
    obs, _ = recording_env.reset()
    policy_obs = policy_env.reset()[0] if policy_env is not None else None
    for t in range(len(perturbation)):
        if policy is None:
            proposed = perturbation[t]
        else:
            seen = policy_obs if policy_env is not None else goal_observation(recording_env, obs)
            proposed = policy.get_action(seen) + perturbation[t]
        # Cast before stepping so the stored action is exactly the executed one.
        action = np.clip(proposed, -1.0, 1.0).astype(np.float32)
        next_obs, reward, _, _, info = recording_env.step(action)
        if policy_env is not None:
            policy_obs = policy_env.step(action)[0]
        row = offset + t
        steps.observations[row] = obs
        steps.actions[row] = action
        steps.next_observations[row] = next_obs
        steps.rewards[row] = reward
        steps.successes[row] = float(info["success"])
        obs = next_obs
    steps.timeouts[offset + len(perturbation) - 1] = True


def _check_generation_arguments(
    task, episodes_per_block, episode_length, noise_std, pool_size, segment_length, label_discount
) -> None:
    if task not in ALL_TASKS:
        raise ValueError(
            f"unknown MetaWorld task {task!r}; valid names are: {', '.join(ALL_TASKS)}"
        )
    if episodes_per_block < 1:
        raise ValueError(f"episodes_per_block must be >= 1, got {episodes_per_block}")
    if not 1 <= episode_length <= MAX_EPISODE_LENGTH:
        raise ValueError(f"episode_length must be in 1..{MAX_EPISODE_LENGTH}, got {episode_length}")
    if not 1 <= segment_length <= episode_length:
        raise ValueError(
            f"segment_length must be in 1..episode_length={episode_length}, got {segment_length}"
        )
    if pool_size < 1:
        raise ValueError(f"pool_size must be >= 1, got {pool_size}")
    if not noise_std >= 0:
        raise ValueError(f"noise_std must be >= 0, got {noise_std}")
    if not 0 < label_discount <= 1:
        raise ValueError(f"label_discount must be in (0, 1], got {label_discount}")


def generate_metaworld_dataset(
    task: str,
    seed: int,
    out_path: str | Path,
    *,
    episodes_per_block: int = 100,
    episode_length: int = 500,
    noise_std: float = 1.0,
    pool_size: int = 10_000,
    segment_length: int = 25,
    label_discount: float = 1.0,
    progress: bool = True,
) -> Path:
    """Record the four-block dataset of `task` and its preference pool; write it atomically.

    Same arguments give a byte-identical file. `episode_length` < 500 is meant for tests.
    """
    _check_generation_arguments(
        task, episodes_per_block, episode_length, noise_std, pool_size, segment_length,
        label_discount,
    )
    out_path = Path(out_path)
    rngs = {
        role: np.random.default_rng(child)
        for role, child in zip(
            _STREAM_ROLES, task_seed_sequence(task, seed, DATA_STREAM).spawn(len(_STREAM_ROLES))
        )
    }
    n_episodes = len(BLOCK_NAMES) * episodes_per_block
    recording_env = make_env(task)  # partially observable: stored goals are zero
    configurations = sample_configurations(
        recording_env, rngs["recording_configurations"], n_episodes
    )
    target_policy = scripted_policy(task)
    twin_env = make_env(task, goal_observable=True)
    twin_configurations = sample_configurations(
        twin_env, rngs["other_randomisation_configurations"], episodes_per_block
    )
    other_tasks = other_task_candidates(task)
    other_task_cache: dict[str, tuple[Any, Any]] = {}

    steps = _StepArrays(n_episodes * episode_length)
    episode_blocks = np.empty(n_episodes, dtype=np.int8)
    policy_tasks: list[str] = []
    noise_shape = (episode_length, ACTION_DIM)

    with warnings.catch_warnings(), tqdm(
        total=n_episodes, desc=f"{task} seed={seed}", unit="episode", disable=not progress
    ) as bar:
        warnings.filterwarnings("ignore", message=_POLICY_WARNING)
        for episode in range(n_episodes):
            block_code, index_in_block = divmod(episode, episodes_per_block)
            block = BLOCK_NAMES[block_code]
            policy, policy_env, policy_task = target_policy, None, task
            if block == "random":
                policy, policy_task = None, RANDOM_POLICY_NAME
                perturbation = rngs["random_actions"].uniform(-1.0, 1.0, size=noise_shape)
            else:
                perturbation = rngs["policy_noise"].normal(0.0, noise_std, size=noise_shape)
            if block == "other_randomisation":
                policy_env = twin_env
                set_configuration(twin_env, twin_configurations[index_in_block])
            elif block == "other_task":
                other_rng = rngs["other_task"]
                policy_task = other_tasks[other_rng.integers(len(other_tasks))]
                if policy_task not in other_task_cache:
                    other_task_cache[policy_task] = (
                        make_env(policy_task, goal_observable=True),
                        scripted_policy(policy_task),
                    )
                policy_env, policy = other_task_cache[policy_task]
                set_configuration(policy_env, sample_configurations(policy_env, other_rng, 1)[0])

            set_configuration(recording_env, configurations[episode])
            _record_episode(
                steps, episode * episode_length, recording_env, perturbation, policy, policy_env
            )
            episode_blocks[episode] = block_code
            policy_tasks.append(policy_task)
            bar.set_postfix_str(block, refresh=False)
            bar.update()

    episode_starts = np.arange(n_episodes, dtype=np.int64) * episode_length
    episode_lengths = np.full(n_episodes, episode_length, dtype=np.int64)
    preferences = sample_preference_pool(
        steps.rewards, episode_starts, episode_lengths, rngs["preferences"], pool_size,
        segment_length, label_discount,
    )
    attrs = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "task": task,
        "seed": int(seed),
        "episodes_per_block": int(episodes_per_block),
        "episode_length": int(episode_length),
        "noise_std": float(noise_std),
        "action_clip": "actions clipped to [-1, 1] after noise",
        "observability": "partially observable: goal obs[36:39] zeroed, as in the official data",
        "other_task_rule": OTHER_TASK_RULE,
        "episode_end_rule": EPISODE_END_RULE,
        "segment_length": int(segment_length),
        "pool_size": int(pool_size),
        "label_discount": float(label_discount),
        "label_rule": "1.0 if return_2 > return_1, 0.0 if return_1 > return_2, 0.5 if equal",
        "metaworld_version": version("metaworld"),
        "mujoco_version": version("mujoco"),
    }
    episodes = {
        "start": episode_starts,
        "length": episode_lengths,
        "block": episode_blocks,
        "policy_task": np.array([name.encode("ascii") for name in policy_tasks],
                                dtype=_POLICY_TASK_DTYPE),
        "configuration": configurations,
    }
    _write_atomically(out_path, steps, episodes, preferences, attrs)
    return out_path


# --------------------------------------------------------------------------------------------
# Writing


def _write_atomically(path: Path, steps: _StepArrays, episodes, preferences, attrs) -> None:
    """Write to a temporary file beside `path`, then rename it into place (ipl.utils.atomic_path)."""
    with atomic_path(path) as temporary:
        with h5py.File(temporary, "w", libver=_HDF5_LIBVER, track_order=False) as f:
            for key, value in attrs.items():
                f.attrs[key] = value
            for key in ("observations", "actions", "next_observations", "rewards", "successes",
                        "terminals", "timeouts"):
                data = getattr(steps, key)
                # Fixed chunks keep the bytes deterministic; gzip cuts the size about five-fold.
                f.create_dataset(
                    key, data=data, chunks=(min(len(data), _ROWS_PER_CHUNK), *data.shape[1:]),
                    compression="gzip", compression_opts=4, shuffle=True, track_times=False,
                )
            episode_group = f.create_group("episodes", track_times=False)
            for key, value in episodes.items():
                episode_group.create_dataset(key, data=value, track_times=False)
            episode_group["block"].attrs["names"] = list(BLOCK_NAMES)
            preference_group = f.create_group("preferences", track_times=False)
            for key, value in preferences.items():
                preference_group.create_dataset(key, data=value, track_times=False)


# --------------------------------------------------------------------------------------------
# Loading


class PreferencePairs(NamedTuple):
    """The first query_size pairs: global start steps of both segments and the label."""

    start_1: np.ndarray
    start_2: np.ndarray
    label: np.ndarray


@dataclass(frozen=True, eq=False)
class OfflineDataset:
    """A validated MetaWorld offline dataset, fully in memory."""

    path: Path
    observations: np.ndarray  # (N, 39) float32
    actions: np.ndarray  # (N, 4) float32, executed (clipped) actions
    next_observations: np.ndarray  # (N, 39) float32
    rewards: np.ndarray  # (N,) float32, dense MetaWorld reward
    successes: np.ndarray  # (N,) float32 0/1, info["success"]
    terminals: np.ndarray  # (N,) bool, all False
    timeouts: np.ndarray  # (N,) bool, True on each episode's last step
    episode_starts: np.ndarray  # (E,) int64
    episode_lengths: np.ndarray  # (E,) int64
    episode_blocks: np.ndarray  # (E,) int8, index into block_names
    episode_policy_tasks: np.ndarray  # (E,) str, whose policy acted ("random" for random)
    episode_configurations: np.ndarray  # (E, d) float64, recording env rand_vec
    preference_start_1: np.ndarray  # (P,) int64
    preference_start_2: np.ndarray  # (P,) int64
    preference_return_1: np.ndarray  # (P,) float32
    preference_return_2: np.ndarray  # (P,) float32
    preference_labels: np.ndarray  # (P,) float32, 1.0 = segment 2 preferred
    block_names: tuple[str, ...] = BLOCK_NAMES
    attrs: dict[str, Any] = field(default_factory=dict)

    @property
    def task(self) -> str:
        return self.attrs["task"]

    @property
    def seed(self) -> int:
        return self.attrs["seed"]

    @property
    def segment_length(self) -> int:
        return self.attrs["segment_length"]

    @property
    def pool_size(self) -> int:
        return len(self.preference_labels)

    @property
    def num_steps(self) -> int:
        return len(self.rewards)

    @property
    def num_episodes(self) -> int:
        return len(self.episode_starts)

    def preference_pairs(self, query_size: int) -> PreferencePairs:
        """The first `query_size` pairs of the pool (so smaller query sets are nested in larger)."""
        if not 1 <= query_size <= self.pool_size:
            raise DatasetError(
                f"{self.path}: field 'preferences': query_size={query_size} is outside "
                f"1..{self.pool_size}, the pool size of this file. Ask for at most "
                f"{self.pool_size} pairs or regenerate the data with a larger pool_size.",
                path=self.path, field="preferences",
            )
        return PreferencePairs(
            self.preference_start_1[:query_size],
            self.preference_start_2[:query_size],
            self.preference_labels[:query_size],
        )

    def episodes_in_block(self, block: str) -> np.ndarray:
        """Indices of the episodes recorded in `block` (one of block_names)."""
        return np.flatnonzero(self.episode_blocks == self.block_names.index(block))

    def episode_of_step(self, steps: np.ndarray | int) -> np.ndarray:
        """Episode index holding each global step index."""
        return np.searchsorted(self.episode_starts, steps, side="right") - 1

    def segment(self, start: int, length: int | None = None) -> dict[str, np.ndarray]:
        """Views of steps start..start+length-1 (default: the preference segment length)."""
        length = self.segment_length if length is None else length
        episode = int(self.episode_of_step(start))
        episode_end = self.episode_starts[episode] + self.episode_lengths[episode]
        if start < 0 or length < 1 or start + length > episode_end:
            raise ValueError(f"steps {start}..{start + length - 1} are not inside one episode")
        window = slice(start, start + length)
        return {
            "observations": self.observations[window],
            "actions": self.actions[window],
            "rewards": self.rewards[window],
            "next_observations": self.next_observations[window],
            "successes": self.successes[window],
        }


# name -> (dtype, shape after the first axis; None = any size)
_STEP_FIELDS = {
    "observations": (np.float32, (OBS_DIM,)),
    "actions": (np.float32, (ACTION_DIM,)),
    "next_observations": (np.float32, (OBS_DIM,)),
    "rewards": (np.float32, ()),
    "successes": (np.float32, ()),
    "terminals": (np.bool_, ()),
    "timeouts": (np.bool_, ()),
}
_EPISODE_FIELDS = {
    "episodes/start": (np.int64, ()),
    "episodes/length": (np.int64, ()),
    "episodes/block": (np.int8, ()),
    "episodes/policy_task": (np.bytes_, ()),
    "episodes/configuration": (np.float64, (None,)),
}
_PREFERENCE_FIELDS = {
    "preferences/start_1": (np.int64, ()),
    "preferences/start_2": (np.int64, ()),
    "preferences/return_1": (np.float32, ()),
    "preferences/return_2": (np.float32, ()),
    "preferences/label": (np.float32, ()),
}
_REQUIRED_ATTRS = {
    "format": str, "format_version": int, "task": str, "seed": int, "episodes_per_block": int,
    "episode_length": int, "noise_std": float, "other_task_rule": str, "segment_length": int,
    "pool_size": int, "label_discount": float, "metaworld_version": str,
}


def _plain(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    return value


class _Checker:
    """Builds DatasetErrors that name the file, the field and the regeneration command."""

    def __init__(self, path: Path):
        self.path = path
        self.task = "<task>"
        self.seed = "<seed>"

    def error(self, field_name: str | None, problem: str) -> DatasetError:
        """field_name None: the problem is with the file as a whole."""
        subject = "the file" if field_name is None else f"field '{field_name}'"
        return DatasetError(f"{self.path}: {subject} {problem}. {self.fix()}", path=self.path, field=field_name)

    def fix(self) -> str:
        """What regenerates the file: the workflow knows each data profile's options from the path
        (results/data/<profile>/<task>-seed<k>.h5, rule make_dataset), so deleting and asking for
        it again is the fix; a file elsewhere needs make-data with the options it was made with."""
        if self.path.parent.parent.name == "data" and self.path.parent.parent.parent.name == "results":
            return f"Delete it and let the workflow make it again: `rm {self.path} && snakemake --cores 1 {self.path}`."
        task = self.task if self.task != "<task>" else "TASK"
        seed = self.seed if self.seed != "<seed>" else "SEED"
        return (f"Delete it and make it again with `python -m ipl make-data --task {task} --seed {seed} "
                f"--out {self.path}` plus the --episodes-per-block, --episode-length and --pool-size it was made with.")

    def require_none(self, offending: np.ndarray, field_name: str, problem: str) -> None:
        """Fail if `offending` (indices) is non-empty; `problem` gets the first index."""
        if offending.size:
            raise self.error(field_name, f"{problem} (first at {int(offending[0])})")

    def require(self, ok: bool, field_name: str, problem: str) -> None:
        if not ok:
            raise self.error(field_name, problem)

    def read(self, f: h5py.File, name: str, dtype, trailing: tuple) -> np.ndarray:
        self.require(name in f, name, "is missing")
        dataset = f[name]
        self.require(isinstance(dataset, h5py.Dataset), name, "is not a dataset")
        if dtype is np.bytes_:
            dtype_ok, wanted = dataset.dtype.kind == "S", "fixed-length bytes"
        else:
            dtype_ok, wanted = dataset.dtype == np.dtype(dtype), np.dtype(dtype).name
        self.require(dtype_ok, name, f"has dtype {dataset.dtype}, expected {wanted}")
        shape_ok = dataset.ndim == 1 + len(trailing) and all(
            want is None or got == want for got, want in zip(dataset.shape[1:], trailing)
        )
        expected = "(n, " + ", ".join("any" if d is None else str(d) for d in trailing) + ")"
        self.require(shape_ok, name, f"has shape {dataset.shape}, expected {expected}")
        try:
            data = dataset[()]
        except (OSError, RuntimeError, ValueError) as exc:
            raise self.error(name, f"cannot be read ({exc}); the file is corrupt or truncated")
        if data.dtype.kind == "f" and data.size:
            bad_rows = np.flatnonzero(~np.isfinite(data).reshape(len(data), -1).all(axis=1))
            self.require_none(bad_rows, name, "has NaN or infinite values, row")
        return data


def load_metaworld_dataset(path: str | Path) -> OfflineDataset:
    """Load and validate a file written by `generate_metaworld_dataset`.

    Raises DatasetError (naming the file, the field and how to regenerate) on any problem.
    """
    path = Path(path)
    check = _Checker(path)
    if not path.is_file():
        raise check.error(None, "does not exist")
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise check.error(
            None, f"is not a readable HDF5 file: it is corrupt or truncated ({exc})"
        ) from None
    with f:
        attrs = {key: _plain(value) for key, value in f.attrs.items()}
        check.require(attrs.get("format") == FORMAT, "format",
                      f"is {attrs.get('format')!r}, expected {FORMAT!r} (not a MetaWorld dataset)")
        check.task = attrs.get("task", check.task)
        check.seed = attrs.get("seed", check.seed)
        check.require(attrs.get("format_version") == FORMAT_VERSION, "format_version",
                      f"is {attrs.get('format_version')!r}, this code reads {FORMAT_VERSION}")
        for key, kind in _REQUIRED_ATTRS.items():
            check.require(key in attrs, key, "is missing from the root attributes")
            value = attrs[key]
            ok = isinstance(value, kind) and not isinstance(value, bool)
            if kind is float:
                ok = isinstance(value, (int, float)) and np.isfinite(value)
            check.require(ok, key, f"is {value!r}, expected a {kind.__name__}")
        arrays = {
            name: check.read(f, name, dtype, trailing)
            for fields in (_STEP_FIELDS, _EPISODE_FIELDS, _PREFERENCE_FIELDS)
            for name, (dtype, trailing) in fields.items()
        }
        block_names = f["episodes/block"].attrs.get("names")
        check.require(block_names is not None, "episodes/block",
                      "has no 'names' attribute mapping codes to block names")
        block_names = tuple(_plain(name) for name in block_names)

    _check_consistency(check, arrays, attrs, block_names)
    return OfflineDataset(
        path=path,
        observations=arrays["observations"],
        actions=arrays["actions"],
        next_observations=arrays["next_observations"],
        rewards=arrays["rewards"],
        successes=arrays["successes"],
        terminals=arrays["terminals"],
        timeouts=arrays["timeouts"],
        episode_starts=arrays["episodes/start"],
        episode_lengths=arrays["episodes/length"],
        episode_blocks=arrays["episodes/block"],
        episode_policy_tasks=arrays["episodes/policy_task"].astype(str),
        episode_configurations=arrays["episodes/configuration"],
        preference_start_1=arrays["preferences/start_1"],
        preference_start_2=arrays["preferences/start_2"],
        preference_return_1=arrays["preferences/return_1"],
        preference_return_2=arrays["preferences/return_2"],
        preference_labels=arrays["preferences/label"],
        block_names=block_names,
        attrs=attrs,
    )


def _check_consistency(check: _Checker, arrays: dict, attrs: dict, block_names: tuple) -> None:
    n_steps = len(arrays["observations"])
    check.require(n_steps > 0, "observations", "is empty")
    for name in _STEP_FIELDS:
        check.require(len(arrays[name]) == n_steps, name,
                      f"has {len(arrays[name])} rows, observations has {n_steps}")
    actions = arrays["actions"]
    check.require(bool(np.all(np.abs(actions) <= 1.0)), "actions", "has values outside [-1, 1]")
    successes = arrays["successes"]
    check.require(bool(np.all((successes == 0) | (successes == 1))), "successes",
                  "has values other than 0 and 1")

    starts, lengths = arrays["episodes/start"], arrays["episodes/length"]
    n_episodes = len(starts)
    check.require(n_episodes > 0, "episodes/start", "is empty")
    for name in _EPISODE_FIELDS:
        check.require(len(arrays[name]) == n_episodes, name,
                      f"has {len(arrays[name])} rows, episodes/start has {n_episodes}")
    check.require(bool(np.all(lengths >= 1)), "episodes/length", "has an episode shorter than 1")
    check.require(int(lengths.sum()) == n_steps, "episodes/length",
                  f"sums to {int(lengths.sum())} steps, the file has {n_steps}")
    expected_starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    check.require(bool(np.array_equal(starts, expected_starts)), "episodes/start",
                  "does not tile the steps in order (start[i+1] != start[i] + length[i])")
    last_steps = starts + lengths - 1
    expected_timeouts = np.zeros(n_steps, dtype=bool)
    expected_timeouts[last_steps] = True
    check.require_none(np.flatnonzero(arrays["timeouts"] != expected_timeouts), "timeouts",
                       "disagrees with the episode table, step")
    within = np.ones(n_steps - 1, dtype=bool)
    within[last_steps[:-1]] = False  # no continuity across episode ends
    jumps = np.flatnonzero(
        within & np.any(arrays["observations"][1:] != arrays["next_observations"][:-1], axis=1)
    )
    check.require_none(jumps, "next_observations",
                       "does not match the next row of observations, step")
    blocks = arrays["episodes/block"]
    check.require(bool(np.all((blocks >= 0) & (blocks < len(block_names)))), "episodes/block",
                  f"has codes outside 0..{len(block_names) - 1}")

    segment_length, pool_size = attrs["segment_length"], attrs["pool_size"]
    for name in _PREFERENCE_FIELDS:
        check.require(len(arrays[name]) == pool_size, name,
                      f"has {len(arrays[name])} rows, the pool_size attribute says {pool_size}")
    check.require(segment_length >= 1, "segment_length", f"is {segment_length}, expected >= 1")
    for which in ("1", "2"):
        name = f"preferences/start_{which}"
        segment_starts = arrays[name]
        inside = (segment_starts >= 0) & (segment_starts + segment_length <= n_steps)
        check.require(bool(np.all(inside)), name, "has a segment outside the dataset")
        episode = np.searchsorted(starts, segment_starts, side="right") - 1
        episode_ends = starts[episode] + lengths[episode]
        crossing = np.flatnonzero(segment_starts + segment_length > episode_ends)
        check.require_none(crossing, name, "has a segment crossing an episode boundary, pair")
        recomputed = segment_returns(arrays["rewards"], segment_starts, segment_length,
                                     attrs["label_discount"])
        stored = arrays[f"preferences/return_{which}"]
        check.require(bool(np.allclose(recomputed, stored, rtol=1e-5, atol=1e-4)),
                      f"preferences/return_{which}", "disagrees with the rewards of its segments")
    labels_ok = np.array_equal(
        arrays["preferences/label"],
        preference_labels(arrays["preferences/return_1"], arrays["preferences/return_2"]),
    )
    check.require(labels_ok, "preferences/label", "disagrees with return_1 and return_2")
