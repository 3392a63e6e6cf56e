"""The real Preference Transformer label files (skipped where ../shared is absent)."""

from pathlib import Path

import numpy as np
import pytest

from ipl.data.errors import DatasetError
from ipl.data.preference_transformer import known_checksums, load_preference_transformer, sha256

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data" / "preference_transformer"
needs_shared = pytest.mark.skipif(not SHARED.exists(), reason=f"real label files not present at {SHARED}")

# Shapes and label counts measured on the release files (official-code.md §6).
EXPECTED = {
    "hopper-medium-expert-v2/num100_human_train.npz": ((100, 100, 11), 3, (32, 28, 40)),
    "walker2d-medium-expert-v2/num100_human_train.npz": ((100, 100, 17), 6, (30, 24, 46)),
    "Can/num100_q50_human_train.npz": ((100, 50, 53), 7, (24, 34, 42)),
    "Lift/num100_q50_human_train.npz": ((100, 50, 49), 7, (35, 55, 10)),
    "Square/num100_q50_human_train.npz": ((100, 50, 53), 7, (41, 28, 31)),
}


@needs_shared
@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_real_label_files_load_with_shapes_and_labels(name):
    obs_shape, act_dim, counts = EXPECTED[name]
    segments = load_preference_transformer(SHARED / name, expected_sha256=known_checksums()[name])
    assert segments.obs_1.shape == segments.obs_2.shape == obs_shape
    assert segments.actions_1.shape == obs_shape[:2] + (act_dim,)
    assert segments.obs_1.dtype == np.float32
    assert tuple(int((segments.labels == v).sum()) for v in (0.0, 0.5, 1.0)) == counts
    assert np.abs(segments.actions_1).max() < 1.0


@needs_shared
def test_every_shared_file_matches_the_projects_checksum():
    sums = known_checksums()
    files = sorted(p.relative_to(SHARED).as_posix() for p in SHARED.rglob("*.npz"))
    assert files, "no label files found"
    for name in files:
        assert sha256(SHARED / name) == sums[name], name


def test_corrupt_and_incomplete_files_give_named_errors(tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(DatasetError, match="bad.npz"):
        load_preference_transformer(bad)
    partial = tmp_path / "partial.npz"
    np.savez(partial, obs_1=np.zeros((2, 4, 3)), obs_2=np.zeros((2, 4, 3)), action_1=np.zeros((2, 4, 1)), action_2=np.zeros((2, 4, 1)))
    with pytest.raises(DatasetError, match="partial.npz.*'label'"):
        load_preference_transformer(partial)
    with pytest.raises(DatasetError, match="SHA-256"):
        np.savez(partial, obs_1=np.zeros((2, 4, 3)), obs_2=np.zeros((2, 4, 3)), action_1=np.zeros((2, 4, 1)),
                 action_2=np.zeros((2, 4, 1)), label=np.zeros(2))
        load_preference_transformer(partial, expected_sha256="0" * 64)
    with pytest.raises(DatasetError, match="missing.npz.*not found"):
        load_preference_transformer(tmp_path / "missing.npz")
