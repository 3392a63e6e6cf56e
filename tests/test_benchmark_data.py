"""D4RL and RoboMimic loaders on tiny files written here in the exact hdf5 layouts (real dtypes and
attributes): episodes split at terminals and timeouts, discount 0 only at true terminals, batches
per run, and named errors for corrupt or incomplete files."""

import json

import h5py
import numpy as np
import pytest

from ipl.data.d4rl import load_d4rl, normalised_score
from ipl.data.errors import DatasetError
from ipl.data.offline import TransitionSampler
from ipl.data.robomimic import OBS_KEYS, env_metadata, load_robomimic


def write_d4rl(path, with_next=True):
    """Three episodes of hopper shape: a terminal after 4 steps, a timeout after 3, then 2 steps."""
    n = 9
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(n, 11)).astype(np.float32)
    with h5py.File(path, "w") as f:
        f["observations"] = obs
        f["actions"] = rng.uniform(-1, 1, size=(n, 3)).astype(np.float32)
        f["actions"][0] = 1.0
        f["rewards"] = np.arange(n, dtype=np.float32)
        f["terminals"] = np.array([0, 0, 0, 1, 0, 0, 0, 0, 0], dtype=bool)
        f["timeouts"] = np.array([0, 0, 0, 0, 0, 0, 1, 0, 0], dtype=bool)
        if with_next:
            f["next_observations"] = np.concatenate([obs[1:], obs[-1:]])
        f.create_group("metadata").attrs["algorithm"] = "SAC"
        f["infos/qpos"] = rng.normal(size=(n, 6))
    return path


def test_d4rl_splits_episodes_and_discounts_only_terminals(tmp_path):
    data = load_d4rl(write_d4rl(tmp_path / "hopper-medium-replay-v2.hdf5"), env="hopper")
    assert len(data) == 9
    assert data.episode_starts.tolist() == [0, 4, 7]
    assert data.discounts.tolist() == [1, 1, 1, 0, 1, 1, 1, 1, 1]  # the timeout keeps bootstrapping
    assert data.observations.dtype == np.float32 and np.abs(data.actions).max() < 1.0
    assert data.episode_returns().tolist() == [0 + 1 + 2 + 3, 4 + 5 + 6, 7 + 8]


def test_d4rl_without_next_observations_drops_steps_without_a_successor(tmp_path):
    data = load_d4rl(write_d4rl(tmp_path / "old.hdf5", with_next=False))
    assert len(data) == 7  # step 6 (a timeout) and the file's last step have no o′
    assert data.rewards.tolist() == [0, 1, 2, 3, 4, 5, 7]
    assert data.episode_starts.tolist() == [0, 4, 6]


def test_d4rl_errors_name_file_and_field(tmp_path):
    path = write_d4rl(tmp_path / "hopper-medium-expert-v2.hdf5")
    with pytest.raises(DatasetError, match="hopper-medium-expert-v2.hdf5.*'observations'.*walker2d needs 17"):
        load_d4rl(path, env="walker2d")
    with h5py.File(path, "a") as f:
        del f["timeouts"]
    with pytest.raises(DatasetError, match="'timeouts': missing.*rail.eecs.berkeley.edu"):
        load_d4rl(path)
    truncated = tmp_path / "truncated.hdf5"
    truncated.write_bytes(write_d4rl(tmp_path / "full.hdf5").read_bytes()[:1000])
    with pytest.raises(DatasetError, match="truncated.hdf5.*corrupt or truncated"):
        load_d4rl(truncated)
    with pytest.raises(DatasetError, match="not found"):
        load_d4rl(tmp_path / "absent.hdf5")


def test_d4rl_normalised_score_uses_the_reference_returns():
    assert normalised_score("hopper", -20.272305) == pytest.approx(0.0)
    assert normalised_score("hopper", 3234.3) == pytest.approx(100.0)
    assert normalised_score("walker2d", (4592.3 + 1.629008) / 2) == pytest.approx(50.0)


LIFT_DIMS = {"object": 10, "robot0_joint_pos": 7, "robot0_joint_pos_cos": 7, "robot0_joint_pos_sin": 7,
             "robot0_joint_vel": 7, "robot0_eef_pos": 3, "robot0_eef_quat": 4, "robot0_gripper_qpos": 2,
             "robot0_gripper_qvel": 2}


def write_robomimic(path, lengths=(5, 3)):
    rng = np.random.default_rng(1)
    env_args = {"env_name": "Lift", "type": 1, "env_kwargs": {"robots": ["Panda"], "control_freq": 20, "horizon": 500}}
    with h5py.File(path, "w") as f:
        data = f.create_group("data")
        data.attrs["env_args"] = json.dumps(env_args)
        data.attrs["total"] = sum(lengths)
        for i, length in enumerate(lengths):
            demo = data.create_group(f"demo_{i}")
            demo.attrs["num_samples"] = length
            demo["actions"] = rng.uniform(-1, 1, size=(length, 7))
            demo["rewards"] = np.r_[np.zeros(length - 1), 1.0]
            demo["dones"] = np.r_[np.zeros(length - 1), 1].astype(np.int64)
            demo["states"] = rng.normal(size=(length, 32))
            for key, dim in LIFT_DIMS.items():
                demo[f"obs/{key}"] = rng.normal(size=(length, dim))
                demo[f"next_obs/{key}"] = rng.normal(size=(length, dim))
    return path


def test_robomimic_concatenates_obs_keys_in_order_and_ends_demos(tmp_path):
    path = write_robomimic(tmp_path / "low_dim.hdf5")
    data = load_robomimic(path)
    assert data.observations.shape == (8, 49)  # Lift: the 49 columns of the PT label files
    with h5py.File(path) as f:
        expected = np.concatenate([f[f"data/demo_0/obs/{k}"][0] for k in OBS_KEYS])
    np.testing.assert_allclose(data.observations[0], expected, rtol=1e-6)
    assert data.episode_starts.tolist() == [0, 5]
    assert data.terminals.tolist() == [0, 0, 0, 0, 1, 0, 0, 1]
    assert env_metadata(path)["env_name"] == "Lift"


def test_robomimic_errors_name_file_and_field(tmp_path):
    path = write_robomimic(tmp_path / "can_ph.hdf5")
    with h5py.File(path, "a") as f:
        del f["data/demo_1/obs/robot0_eef_quat"]
    with pytest.raises(DatasetError, match="can_ph.hdf5.*data/demo_1/obs/robot0_eef_quat"):
        load_robomimic(path)


def test_transition_sampler_draws_per_run_streams(tmp_path):
    data = load_d4rl(write_d4rl(tmp_path / "d.hdf5"))
    both = TransitionSampler(data, 6, seeds=[1, 2]).sample()
    alone = TransitionSampler(data, 6, seeds=[2]).sample()
    assert both.obs.shape == (2, 6, 11) and both.discounts.shape == (2, 6)
    assert np.array_equal(both.rewards[1].numpy(), alone.rewards[0].numpy())
