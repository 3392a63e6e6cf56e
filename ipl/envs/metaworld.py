"""MetaWorld v3 environments, configurations and scripted experts.

Configurations ("rand_vec": object and goal positions) are drawn by us from seeded numpy generators
and frozen into the env before each reset, because MetaWorld ignores `reset(seed=...)`.

Seed streams: every random draw of the project for a (task, seed) comes from
`task_seed_sequence(task, seed, stream)` = `SeedSequence([seed, stream, crc32(task)])`:
  stream 0  placeholder configuration of a freshly made env,
  stream 1  offline data collection (ipl.data.metaworld_offline),
  stream 2  evaluation episodes (`eval_configurations`).
Different streams are independent, so evaluation never replays the data's configurations, and
folding the task name in keeps tasks with the same seed apart.
"""

from __future__ import annotations

import zlib

import numpy as np
from metaworld import policies as _mw_policies
from metaworld.env_dict import ALL_V3_ENVIRONMENTS
from metaworld.policies.policy import Policy
from metaworld.sawyer_xyz_env import SawyerXYZEnv

from ipl.envs.fast_metaworld import accelerate

SUITE_TASKS = (
    "assembly-v3", "button-press-v3", "drawer-open-v3", "plate-slide-v3", "sweep-into-v3",
)
ALL_TASKS = tuple(sorted(ALL_V3_ENVIRONMENTS))

PLACEHOLDER_STREAM = 0
DATA_STREAM = 1
EVAL_STREAM = 2

# Where the goal position sits in the 39-D observation (zeroed when partially observable).
GOAL_SLICE = slice(36, 39)

# Policy class names that do not follow "Sawyer<CamelTask>V3Policy".
_POLICY_NAME_EXCEPTIONS = {"peg-insert-side-v3": "SawyerPegInsertionSideV3Policy"}


def _check_task(task: str) -> None:
    if task not in ALL_V3_ENVIRONMENTS:
        raise ValueError(
            f"unknown MetaWorld task {task!r}; valid names are: {', '.join(ALL_TASKS)}"
        )


def task_seed_sequence(task: str, seed: int, stream: int) -> np.random.SeedSequence:
    """The seed sequence of one (task, seed, stream); see the module docstring."""
    _check_task(task)
    return np.random.SeedSequence([int(seed), int(stream), zlib.crc32(task.encode("utf-8"))])


def make_env(task: str, *, goal_observable: bool = False, fast: bool = False) -> SawyerXYZEnv:
    """A raw MetaWorld env of `task`, ready to reset, with 500-step episodes.

    Until `set_configuration` is called it is frozen at a placeholder configuration (stream 0);
    real uses always set one per episode. `fast=True` switches it to the bit-identical fast path
    of `ipl.envs.fast_metaworld` where that is proven (else it stays stock; see
    `fast_metaworld.is_accelerated`). Dataset generation uses stock envs.
    """
    _check_task(task)
    env = ALL_V3_ENVIRONMENTS[task]()
    env._set_task_called = True
    env._partially_observable = not goal_observable
    # The observation space is a cached property computed at construction (partially observable);
    # drop it so it follows the new observability, as set_task does.
    env.__dict__.pop("sawyer_observation_space", None)
    env.observation_space = env.sawyer_observation_space
    placeholder_rng = np.random.default_rng(task_seed_sequence(task, 0, PLACEHOLDER_STREAM))
    set_configuration(env, sample_configurations(env, placeholder_rng, 1)[0])
    if fast:
        accelerate(env, task)
    return env


def set_configuration(env: SawyerXYZEnv, rand_vec: np.ndarray) -> None:
    """Freeze `env` so every following reset uses this object/goal configuration."""
    rand_vec = np.array(rand_vec, dtype=np.float64)
    expected = env._random_reset_space.low.shape
    if rand_vec.shape != expected:
        raise ValueError(f"configuration has shape {rand_vec.shape}, this env needs {expected}")
    env._last_rand_vec = rand_vec
    env._freeze_rand_vec = True


def sample_configurations(env: SawyerXYZEnv, rng: np.random.Generator, n: int) -> np.ndarray:
    """`n` configurations, shape (n, d), uniform over the env's reset space using `rng` only.

    Several tasks reject configurations whose object and goal are too close (a `while` loop in
    `reset_model`); a frozen rejected configuration would loop forever. So each draw is made by
    the env's own `reset_model`, fed from `rng`, which applies the task's rejection rule. The
    env's configuration flags are restored afterwards; its simulator state is not (reset it).
    """
    saved = (env._freeze_rand_vec, env.seeded_rand_vec, env._last_rand_vec, env._np_random)
    configurations = np.empty((n, env._random_reset_space.low.size), dtype=np.float64)
    try:
        env._freeze_rand_vec = False
        env.seeded_rand_vec = True
        env._np_random = rng
        for i in range(n):
            env.reset_model()
            configurations[i] = env._last_rand_vec
    finally:
        env._freeze_rand_vec, env.seeded_rand_vec, env._last_rand_vec, env._np_random = saved
    return configurations


def eval_configurations(task: str, seed: int, n: int) -> np.ndarray:
    """Configurations of `n` evaluation episodes, from stream 2 (disjoint from the data's)."""
    rng = np.random.default_rng(task_seed_sequence(task, seed, EVAL_STREAM))
    return sample_configurations(make_env(task), rng, n)


def policy_class_name(task: str) -> str:
    _check_task(task)
    if task in _POLICY_NAME_EXCEPTIONS:
        return _POLICY_NAME_EXCEPTIONS[task]
    camel = "".join(word.capitalize() for word in task.removesuffix("-v3").split("-"))
    return f"Sawyer{camel}V3Policy"


def scripted_policy(task: str) -> Policy:
    """MetaWorld's scripted expert for `task`; it expects goal-observable observations."""
    return getattr(_mw_policies, policy_class_name(task))()


def goal_observation(env: SawyerXYZEnv, obs: np.ndarray) -> np.ndarray:
    """`obs` with the goal filled in, i.e. what the goal-observable twin of `env` would return.

    Lets the target task's expert act on a partially observable env without a lockstep copy.
    """
    filled = np.array(obs, dtype=np.float64)
    filled[GOAL_SLICE] = env._get_pos_goal()
    return filled
