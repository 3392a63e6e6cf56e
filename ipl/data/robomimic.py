"""RoboMimic ``low_dim.hdf5`` datasets (lift / can, ph / mh) as unlabelled offline data.

Layout: group ``data`` with a JSON attribute ``env_args`` (env name and kwargs for robosuite) and one
group per demo (``data/demo_<i>``) holding ``actions``, ``rewards``, ``dones`` and ``obs/<key>``
(plus ``next_obs/<key>``). Observations are the low-dimensional keys concatenated in the order the
official code and Preference Transformer use (so they match the label files' 49 / 53 columns); the
last transition of every demo is terminal. Actions are clipped to ±(1 − 1e−5).
"""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from ipl.data.errors import DatasetError
from ipl.data.offline import Transitions

ACTION_EPS = 1e-5
OBS_KEYS = (
    "object", "robot0_joint_pos", "robot0_joint_pos_cos", "robot0_joint_pos_sin", "robot0_joint_vel",
    "robot0_eef_pos", "robot0_eef_quat", "robot0_gripper_qpos", "robot0_gripper_qvel",
)
DOWNLOAD_HINT = ("robomimic's downloader: python -m robomimic.scripts.download_datasets "
                 "--tasks <lift|can> --dataset_types <ph|mh> --hdf5_types low_dim")


def _fail(path: Path, field: str | None, problem: str) -> DatasetError:
    where = f"field '{field}': " if field else ""
    return DatasetError(
        f"{path}: {where}{problem}. Download the RoboMimic low_dim file again ({DOWNLOAD_HINT}) into {path.parent}/",
        path=path, field=field,
    )


def env_metadata(path: str | Path) -> dict:
    """The robosuite env description stored in the file (``data.attrs['env_args']``)."""
    path = Path(path)
    try:
        with h5py.File(path, "r") as f:
            if "data" not in f or "env_args" not in f["data"].attrs:
                raise _fail(path, "data.attrs.env_args", "missing")
            return json.loads(f["data"].attrs["env_args"])
    except OSError as error:
        raise _fail(path, None, f"not a readable HDF5 file, corrupt or truncated ({error})") from error


def load_robomimic(path: str | Path) -> Transitions:
    path = Path(path)
    if not path.exists():
        raise _fail(path, None, "file not found")
    obs_parts, next_parts, actions, rewards, terminals, starts = [], [], [], [], [], []
    try:
        with h5py.File(path, "r") as f:
            if "data" not in f:
                raise _fail(path, "data", "missing")
            demos = sorted(f["data"].keys(), key=lambda name: int(name.split("_")[-1]))
            if not demos:
                raise _fail(path, "data", "holds no demos")
            total = 0
            for demo in demos:
                group = f["data"][demo]
                for key in ("actions", "rewards", "dones", "obs"):
                    if key not in group:
                        raise _fail(path, f"data/{demo}/{key}", "missing")
                missing = [k for k in OBS_KEYS if k not in group["obs"]]
                if missing:
                    raise _fail(path, f"data/{demo}/obs/{missing[0]}", "missing")
                obs = np.concatenate([group["obs"][k][()].reshape(len(group["actions"]), -1) for k in OBS_KEYS], axis=1)
                if "next_obs" in group:
                    next_obs = np.concatenate([group["next_obs"][k][()].reshape(len(obs), -1) for k in OBS_KEYS], axis=1)
                else:
                    next_obs = np.concatenate([obs[1:], obs[-1:]])
                act = group["actions"][()]
                if len(act) != len(obs) or len(group["rewards"]) != len(obs):
                    raise _fail(path, f"data/{demo}/actions", f"has {len(act)} rows, obs has {len(obs)}")
                if not (np.isfinite(obs).all() and np.isfinite(act).all()):
                    raise _fail(path, f"data/{demo}", "contains NaN or inf")
                done = np.zeros(len(obs), dtype=bool)
                done[-1] = True  # the demo ends in success: terminal, as the official loader does
                obs_parts.append(obs)
                next_parts.append(next_obs)
                actions.append(act)
                rewards.append(group["rewards"][()])
                terminals.append(done)
                starts.append(total)
                total += len(obs)
    except OSError as error:
        raise _fail(path, None, f"not a readable HDF5 file, corrupt or truncated ({error})") from error
    return Transitions(
        observations=np.concatenate(obs_parts).astype(np.float32),
        actions=np.clip(np.concatenate(actions), -1 + ACTION_EPS, 1 - ACTION_EPS).astype(np.float32),
        rewards=np.concatenate(rewards).astype(np.float32),
        next_observations=np.concatenate(next_parts).astype(np.float32),
        terminals=np.concatenate(terminals),
        episode_starts=np.asarray(starts, dtype=np.int64),
    )
