"""Preference Transformer (Kim et al., ICLR 2023) human-preference label files, in the ``.npz``
format of the IPL release (``datasets/preference_transformer/<dataset>/<file>.npz``).

Keys: ``obs_1``/``obs_2`` (N, L, obs_dim), ``action_1``/``action_2`` (N, L, act_dim), float64;
``label`` (N,) in {0, 0.5, 1}, where 1 means segment 2 is preferred and 0.5 is a tie. Loaded as
float32 ``PreferenceSegments`` (the same type the MetaWorld pool becomes), with actions clipped to
±(1 − 1e−5) as the official loader does. These files carry no rewards (NaN).

The SHA-256 of every file the project knows is kept in ``checksums/preference_transformer.sha256``.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np

from ipl.data.errors import DatasetError
from ipl.data.windows import PreferenceSegments
from ipl.utils import file_sha256 as sha256

CHECKSUMS = Path(__file__).parent / "checksums" / "preference_transformer.sha256"
RELEASE_URL = "https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer"
ACTION_EPS = 1e-5
REQUIRED = ("obs_1", "obs_2", "action_1", "action_2", "label")


def known_checksums() -> dict[str, str]:
    """``{"<dataset>/<file>.npz": sha256}`` for every label file the project knows."""
    sums = {}
    for line in CHECKSUMS.read_text().splitlines():
        if line.strip():
            digest, name = line.split()
            sums[name.removeprefix("./")] = digest
    return sums


def load_preference_transformer(path: str | Path, *, expected_sha256: str | None = None) -> PreferenceSegments:
    """Load and check one label file; every error names the file and the field."""
    path = Path(path)
    fetch = f"get it from {RELEASE_URL}/{path.parent.name}/{path.name}"
    if not path.exists():
        raise DatasetError(f"{path}: file not found; {fetch}", path=path, field=None)
    if expected_sha256 is not None and sha256(path) != expected_sha256:
        raise DatasetError(f"{path}: SHA-256 does not match the project's checksum; the file is corrupt or a different version, {fetch}", path=path, field=None)
    try:
        with np.load(path) as npz:
            missing = [k for k in REQUIRED if k not in npz.files]
            if missing:
                raise DatasetError(f"{path}: field '{missing[0]}' is missing (found {sorted(npz.files)})", path=path, field=missing[0])
            arrays = {k: npz[k] for k in REQUIRED}
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as error:
        if isinstance(error, DatasetError):
            raise
        raise DatasetError(f"{path}: not a readable .npz file ({error}); {fetch}", path=path, field=None) from error

    n = len(arrays["label"])
    obs_shape = arrays["obs_1"].shape
    for key in REQUIRED:
        value = arrays[key]
        if key == "label":
            if value.shape != (n,):
                raise DatasetError(f"{path}: field 'label' has shape {value.shape}, expected ({n},)", path=path, field=key)
            if not np.isin(value, (0.0, 0.5, 1.0)).all():
                raise DatasetError(f"{path}: field 'label' holds values other than 0, 0.5, 1", path=path, field=key)
            continue
        if value.ndim != 3 or value.shape[0] != n or value.shape[1] != obs_shape[1]:
            raise DatasetError(f"{path}: field '{key}' has shape {value.shape}, expected ({n}, {obs_shape[1]}, dim)", path=path, field=key)
        if not np.issubdtype(value.dtype, np.floating):
            raise DatasetError(f"{path}: field '{key}' has dtype {value.dtype}, expected a float type", path=path, field=key)
        if not np.isfinite(value).all():
            raise DatasetError(f"{path}: field '{key}' contains NaN or inf", path=path, field=key)
    if arrays["obs_2"].shape != obs_shape or arrays["action_1"].shape != arrays["action_2"].shape:
        raise DatasetError(f"{path}: field 'obs_2'/'action_2' shapes differ from 'obs_1'/'action_1'", path=path, field="obs_2")

    def actions(key):
        return np.clip(arrays[key], -1 + ACTION_EPS, 1 - ACTION_EPS).astype(np.float32)

    no_rewards = np.full(arrays["label"].shape + (obs_shape[1],), np.nan, dtype=np.float32)
    return PreferenceSegments(
        obs_1=arrays["obs_1"].astype(np.float32), actions_1=actions("action_1"), rewards_1=no_rewards,
        obs_2=arrays["obs_2"].astype(np.float32), actions_2=actions("action_2"), rewards_2=no_rewards.copy(),
        labels=arrays["label"].astype(np.float32),
    )
