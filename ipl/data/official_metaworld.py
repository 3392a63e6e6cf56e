"""The IPL authors' own MetaWorld preference files, as a second data source beside the regenerated ones.

The release (github.com/jhejna/inverse-preference-learning) ships ``datasets/metaworld/<task>_10000.npz``
for six MetaWorld v2 tasks. Each holds N = 10,000 labelled pairs of 25-step segments:

    obs_1, obs_2        (N, 25, 39)
    action_1, action_2  (N, 25, 4)
    label               (N,)   1 = segment 2 preferred, 0 = segment 1 (the labeller is strict: no ties)

There are no per-step rewards, so the oracle-reward control cannot train on them. A query size q takes the
first q pairs, as the official loader's ``capacity`` does. With ``data_source: official`` in the workflow
config the MetaWorld experiments train on these files (fetched into ``<resources>/metaworld_official/``)
and still evaluate in the MetaWorld v3 environments, so a difference from the regenerated runs is the data's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ipl.data.errors import DatasetError

DATA_SOURCES = ("regenerated", "official")
OFFICIAL = "official"
RESOURCE_FOLDER = "metaworld_official"
RUN_FOLDER = "official-data"  # the run-path component of an official run (regenerated runs have none)
RELEASE_TASKS = ("assembly-v2", "button-press-v2", "door-close-v2", "drawer-open-v2", "plate-slide-v2",
                 "sweep-into-v2")
PAIRS = 10_000
SEGMENT_LENGTH, OBS_DIM, ACTION_DIM = 25, 39, 4
# Episodes are evaluated on the configurations of this seed: those of the regenerated runs at the default
# data_seed 0, so both sources meet the same evaluation episodes.
EVAL_SEED = 0
SITE_NOTE = ("; **data: not regenerated**, these runs trained on the IPL authors' released MetaWorld v2 preference "
             "files (`datasets/metaworld/<task>_10000.npz`, `data_source: official`) and were evaluated in the "
             "MetaWorld v3 environments")
_SHAPES = {"obs_1": (SEGMENT_LENGTH, OBS_DIM), "obs_2": (SEGMENT_LENGTH, OBS_DIM),
           "action_1": (SEGMENT_LENGTH, ACTION_DIM), "action_2": (SEGMENT_LENGTH, ACTION_DIM), "label": ()}


# ------------------------------------------------------------------------------------------------
# Which file a task trains on


def uses_official_data(config: dict) -> bool:
    """Whether the workflow config's MetaWorld experiments train on the released files."""
    return config.get("data_source", "regenerated") == OFFICIAL


def release_task(task: str) -> str:
    """Our v3 task name -> the release's v2 name ("drawer-open-v3" -> "drawer-open-v2")."""
    from ipl.config import ConfigError

    name = task.removesuffix("-v3") + "-v2"
    if not task.endswith("-v3") or name not in RELEASE_TASKS:
        available = ", ".join(t.removesuffix("-v2") + "-v3" for t in RELEASE_TASKS)
        raise ConfigError(f"config key 'data_source': 'official' has no released preference file for task '{task}' "
                          f"(the release has: {available}); use data_source: regenerated for it")
    return name


def release_relpath(task: str) -> str:
    """Where a task's released file lives, relative to the resources folder (its registry key)."""
    return f"{RESOURCE_FOLDER}/{release_task(task)}_{PAIRS}.npz"


def oracle_refusal(method: str, path: str | Path) -> str | None:
    """Why ``method`` cannot train on a released file, or None when it can."""
    if method != "oracle_iql":
        return None
    return (f"{path}: oracle IQL trains on per-step ground-truth rewards, and the released MetaWorld preference "
            f"files hold none (only obs_1, obs_2, action_1, action_2, label), so it cannot run with "
            f"data_source: official. Train the oracle control on the regenerated data (data_source: regenerated).")


# ------------------------------------------------------------------------------------------------
# Loading


def _format_error(path: Path, field: str | None, problem: str) -> DatasetError:
    subject = "the file" if field is None else f"key '{field}'"
    return DatasetError(f"{path}: {subject} {problem}. Expected the release's format: obs_1, obs_2 (N, 25, 39); "
                        f"action_1, action_2 (N, 25, 4); label (N,) in {{0, 1}}.", path=path, field=field)


def _read_arrays(path: Path) -> dict[str, np.ndarray]:
    if not path.is_file():
        raise DatasetError(f"{path} does not exist; fetch it with `python -m ipl fetch {RESOURCE_FOLDER}/{path.name}` "
                           f"(URL in ipl/data/external_files.yaml)", path=path)
    try:
        with np.load(path, allow_pickle=False) as npz:
            missing = [key for key in _SHAPES if key not in npz.files]
            if missing:
                raise _format_error(path, missing[0], f"is missing (keys found: {', '.join(npz.files) or 'none'})")
            return {key: npz[key] for key in _SHAPES}
    except DatasetError:
        raise
    except (OSError, ValueError) as error:  # not a zip, truncated, or an object array
        raise _format_error(path, None, f"cannot be read as an .npz of numeric arrays ({error})") from error


def _check_arrays(path: Path, arrays: dict[str, np.ndarray]) -> None:
    pairs = len(arrays["label"]) if arrays["label"].ndim else 0
    for key, trailing in _SHAPES.items():
        array = arrays[key]
        if array.shape != (pairs, *trailing) or pairs == 0:
            wanted = "(N, " + ", ".join(map(str, trailing)) + ")" if trailing else "(N,)"
            raise _format_error(path, key, f"has shape {array.shape}, expected {wanted} with N = {pairs or 'at least 1'}")
        if array.dtype.kind not in "fiub":
            raise _format_error(path, key, f"has dtype {array.dtype}, expected numbers")
        bad = np.flatnonzero(~np.isfinite(array.reshape(pairs, -1)).all(axis=1))
        if bad.size:
            raise _format_error(path, key, f"has NaN or infinite values (first in pair {int(bad[0])})")
    labels = arrays["label"]
    bad = np.flatnonzero((labels != 0) & (labels != 1))
    if bad.size:
        raise _format_error(path, "label", f"has value {labels[bad[0]]!r} at pair {int(bad[0])}; labels must be 0 or 1")


def read_release_file(path: str | Path):
    """Every pair of a released file, checked, as ``PreferenceSegments`` (float32, rewards NaN)."""
    from ipl.data.windows import PreferenceSegments

    path = Path(path)
    arrays = _read_arrays(path)
    _check_arrays(path, arrays)
    as_float = lambda key: np.ascontiguousarray(arrays[key], dtype=np.float32)  # noqa: E731
    unknown_rewards = np.full(arrays["label"].shape + (SEGMENT_LENGTH,), np.nan, dtype=np.float32)
    return PreferenceSegments(
        obs_1=as_float("obs_1"), actions_1=as_float("action_1"), rewards_1=unknown_rewards,
        obs_2=as_float("obs_2"), actions_2=as_float("action_2"), rewards_2=unknown_rewards.copy(),
        labels=as_float("label"),
    )


def first_pairs(segments, query_size: int, path: str | Path):
    """The first ``query_size`` pairs (the official loader's ``capacity``: a prefix, the same for every seed)."""
    from dataclasses import fields

    if not 1 <= query_size <= len(segments):
        raise DatasetError(f"{path}: holds {len(segments)} labelled pairs, but the query size (config key "
                           f"'data.query_size') is {query_size}", path=path, field="label")
    return type(segments)(**{f.name: getattr(segments, f.name)[:query_size] for f in fields(segments)})


def load_release_preferences(path: str | Path, query_size: int):
    """The first ``query_size`` pairs of a released file."""
    return first_pairs(read_release_file(path), query_size, path)


# ------------------------------------------------------------------------------------------------
# Training data (called by ipl.train for runs whose config has data_source: official)


def official_training_data(configs: list[dict]):
    """``ipl.train.TrainingData`` of a group of runs on one released file, evaluated in MetaWorld v3."""
    from ipl.train import TrainingData
    from ipl.utils import file_sha256

    reference = configs[0]
    path = Path(reference["dataset"])
    refusal = oracle_refusal(reference["method"], path)
    if refusal:
        raise DatasetError(refusal, path=path)
    if reference["data"]["segment_length"] != SEGMENT_LENGTH:
        raise DatasetError(f"{path}: segments have length {SEGMENT_LENGTH}, but config key 'data.segment_length' "
                           f"is {reference['data']['segment_length']}", path=path)
    every_pair = read_release_file(path)
    segment_sets = [first_pairs(every_pair, c["data"]["query_size"], path) for c in configs]
    provenance = {"dataset_sha256": file_sha256(path), "data_source": OFFICIAL, "dataset_seed": None,
                  "dataset_pairs": len(every_pair), "eval_seed": EVAL_SEED}
    return TrainingData(segment_sets, None, _evaluator_factory(reference, len(configs)), provenance)


def _evaluator_factory(reference: dict, runs: int):
    def make_evaluator():
        from ipl.evaluation import MetaWorldEvaluator

        return MetaWorldEvaluator(
            reference["task"], EVAL_SEED, reference["schedule"]["eval_episodes"], runs,
            max_episode_steps=reference["eval"].get("max_episode_steps", 500),
            stop_on_success=reference["eval"]["stop_on_success"], max_envs=reference["eval"].get("max_envs"),
        )

    return make_evaluator
