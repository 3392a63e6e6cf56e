"""What a regenerated MetaWorld dataset holds, for checking a task whose results differ from the paper:
per block of episodes (Appendix C: expert, other randomisation, other task, random) how often the
episodes succeed and what they return, and per query size how balanced the labels of the first q pairs
are and how many of their segments contain a success."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ipl.data.metaworld_offline import OfflineDataset, load_metaworld_dataset

BLOCK_COLUMNS = ("task", "block", "episodes", "episode_success_pct", "step_success_pct", "mean_return")
LABEL_COLUMNS = ("task", "query_size", "prefer_second_pct", "prefer_first_pct", "tie_pct",
                 "segments_with_success_pct", "pairs_with_one_success_pct")


def block_rows(data: OfflineDataset) -> list[dict]:
    """One row per block: its episodes, the share that succeed at least once, the share of its steps
    flagged successful, and the mean undiscounted return of an episode."""
    rows = []
    for code, name in enumerate(data.block_names):
        episodes = np.flatnonzero(data.episode_blocks == code)
        spans = [slice(data.episode_starts[e], data.episode_starts[e] + data.episode_lengths[e]) for e in episodes]
        succeeded = [data.successes[s].max() > 0 for s in spans]
        steps = np.concatenate([data.successes[s] for s in spans]) if spans else np.zeros(0)
        rows.append({"task": data.task, "block": name, "episodes": len(episodes),
                     "episode_success_pct": 100 * float(np.mean(succeeded)) if spans else np.nan,
                     "step_success_pct": 100 * float(steps.mean()) if steps.size else np.nan,
                     "mean_return": float(np.mean([data.rewards[s].sum() for s in spans])) if spans else np.nan})
    return rows


def label_rows(data: OfflineDataset, query_sizes) -> list[dict]:
    """One row per query size q (the first q pairs of the pool, as training takes them)."""
    length = data.segment_length
    contains_success = lambda starts: np.array([data.successes[s:s + length].max() > 0 for s in starts])  # noqa: E731
    rows = []
    for q in query_sizes:
        labels = data.preference_labels[:q]
        first, second = contains_success(data.preference_start_1[:q]), contains_success(data.preference_start_2[:q])
        rows.append({"task": data.task, "query_size": int(q),
                     "prefer_second_pct": 100 * float((labels == 1.0).mean()),
                     "prefer_first_pct": 100 * float((labels == 0.0).mean()),
                     "tie_pct": 100 * float((labels == 0.5).mean()),
                     "segments_with_success_pct": 100 * float(np.concatenate([first, second]).mean()),
                     "pairs_with_one_success_pct": 100 * float((first != second).mean())})
    return rows


def dataset_report(paths, query_sizes) -> tuple[list[dict], list[dict]]:
    """Block rows and label rows of every dataset in ``paths`` (each loaded with all its checks)."""
    blocks, labels = [], []
    for path in paths:
        data = load_metaworld_dataset(Path(path))
        blocks += block_rows(data)
        labels += label_rows(data, [q for q in query_sizes if q <= data.pool_size])
    return blocks, labels
