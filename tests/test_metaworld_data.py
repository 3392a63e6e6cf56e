"""MetaWorld env wrapper, offline data recipe, preference pool and validated loading."""

import hashlib
import shutil
import warnings
from pathlib import Path

import h5py
import numpy as np
import pytest

from ipl.data.errors import DatasetError
from ipl.data.metaworld_offline import (
    BLOCK_NAMES,
    FORMAT,
    RANDOM_POLICY_NAME,
    load_metaworld_dataset,
    other_task_candidates,
    preference_labels,
    sample_preference_pool,
    segment_returns,
    valid_segment_starts,
)
from ipl.envs.metaworld import (
    ALL_TASKS,
    SUITE_TASKS,
    eval_configurations,
    goal_observation,
    make_env,
    sample_configurations,
    scripted_policy,
    set_configuration,
)

TINY = dict(episodes_per_block=2, episode_length=60, pool_size=200, segment_length=25)


def sha256(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


# ----------------------------------------------------------------------------- env wrapper


def test_all_fifty_tasks_have_a_scripted_policy():
    from metaworld.policies import ENV_POLICY_MAP

    assert len(ALL_TASKS) == 50 and set(SUITE_TASKS) <= set(ALL_TASKS)
    for task in ALL_TASKS:
        policy = scripted_policy(task)
        assert type(policy) is ENV_POLICY_MAP[task], task


def test_unknown_task_names_it_and_lists_valid_names():
    with pytest.raises(ValueError, match="button-pres-v3") as caught:
        make_env("button-pres-v3")
    assert "button-press-v3" in str(caught.value) and "assembly-v3" in str(caught.value)


def test_goal_observation_matches_goal_observable_twin():
    policy_rng = np.random.default_rng(0)
    for task in SUITE_TASKS:
        hidden, visible = make_env(task), make_env(task, goal_observable=True)
        assert hidden.max_path_length == 500
        configuration = sample_configurations(hidden, np.random.default_rng(1), 1)[0]
        set_configuration(hidden, configuration)
        set_configuration(visible, configuration)
        hidden_obs, visible_obs = hidden.reset()[0], visible.reset()[0]
        for _ in range(20):
            assert np.all(hidden_obs[36:39] == 0)
            np.testing.assert_array_equal(goal_observation(hidden, hidden_obs), visible_obs)
            action = policy_rng.uniform(-1, 1, 4).astype(np.float32)
            hidden_obs = hidden.step(action)[0]
            visible_obs = visible.step(action)[0]


def test_configurations_are_seeded_frozen_and_disjoint_from_data(tiny_metaworld):
    env = make_env("assembly-v3")  # rejects close object/goal pairs while sampling
    global_state = np.random.get_state()[1].copy()
    first = sample_configurations(env, np.random.default_rng(5), 4)
    np.testing.assert_array_equal(first, sample_configurations(env, np.random.default_rng(5), 4))
    np.testing.assert_array_equal(np.random.get_state()[1], global_state)
    set_configuration(env, first[2])
    env.reset()
    np.testing.assert_array_equal(env._last_rand_vec, first[2])
    env.reset()
    np.testing.assert_array_equal(env._last_rand_vec, first[2])

    evaluation = eval_configurations("button-press-v3", 0, 8)
    np.testing.assert_array_equal(evaluation, eval_configurations("button-press-v3", 0, 8))
    data = tiny_metaworld.episode_configurations
    assert not np.any(np.all(np.isclose(evaluation[:, None], data[None]), axis=-1))
    assert not np.allclose(evaluation, eval_configurations("button-press-v3", 1, 8))


def test_scripted_expert_without_noise_solves_button_press():
    env, policy = make_env("button-press-v3"), scripted_policy("button-press-v3")
    successes = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for configuration in eval_configurations("button-press-v3", 0, 10):
            set_configuration(env, configuration)
            obs, _ = env.reset()
            solved = False
            for _ in range(env.max_path_length):
                action = np.clip(policy.get_action(goal_observation(env, obs)), -1, 1)
                obs, _, _, truncated, info = env.step(action.astype(np.float32))
                solved = solved or info["success"] == 1.0
                if solved:  # the per-episode max cannot change any more
                    break
            successes.append(solved)
    assert sum(successes) >= 9, successes


# ----------------------------------------------------------------------------- labels


def test_labels_follow_returns_and_ties_give_one_half():
    labels = preference_labels(np.array([1.0, 2.0, 3.0, -1.0]), np.array([2.0, 2.0, 1.0, -0.5]))
    np.testing.assert_array_equal(labels, [1.0, 0.5, 0.0, 1.0])
    assert labels.dtype == np.float32


def test_segment_returns_are_undiscounted_sums_by_default():
    rewards = np.arange(10, dtype=np.float32)
    np.testing.assert_allclose(segment_returns(rewards, np.array([0, 5]), 3), [3.0, 18.0])
    np.testing.assert_allclose(segment_returns(rewards, np.array([1]), 2, 0.5), [1 + 0.5 * 2])


def test_valid_starts_never_cross_an_episode_end():
    starts = valid_segment_starts(np.array([0, 10, 15]), np.array([10, 5, 3]), 5)
    np.testing.assert_array_equal(starts, [0, 1, 2, 3, 4, 5, 10])


def test_stored_segments_stay_inside_one_episode(tiny_metaworld):
    data = tiny_metaworld
    length = data.segment_length
    for starts in (data.preference_start_1, data.preference_start_2):
        first_episode = data.episode_of_step(starts)
        np.testing.assert_array_equal(first_episode, data.episode_of_step(starts + length - 1))
        assert not np.any(data.timeouts[starts[:, None] + np.arange(length - 1)])


def test_stored_labels_agree_with_stored_rewards(tiny_metaworld):
    data = tiny_metaworld
    return_1 = segment_returns(data.rewards, data.preference_start_1, data.segment_length)
    return_2 = segment_returns(data.rewards, data.preference_start_2, data.segment_length)
    np.testing.assert_allclose(data.preference_return_1, return_1, rtol=1e-6)
    np.testing.assert_allclose(data.preference_return_2, return_2, rtol=1e-6)
    clear = np.abs(return_2 - return_1) > 1e-3
    np.testing.assert_array_equal(data.preference_labels[clear], (return_2 > return_1)[clear])
    assert set(np.unique(data.preference_labels[clear])) == {0.0, 1.0}


def test_query_sets_are_nested_prefixes(tiny_metaworld):
    data = tiny_metaworld
    small, large = data.preference_pairs(50), data.preference_pairs(120)
    for small_part, large_part in zip(small, large):
        np.testing.assert_array_equal(small_part, large_part[:50])
    # Pair i is the i-th draw: a smaller pool drawn from the same stream is a prefix.
    pools = [
        sample_preference_pool(data.rewards, data.episode_starts, data.episode_lengths,
                               np.random.default_rng(3), size, data.segment_length)
        for size in (30, 90)
    ]
    for key in pools[0]:
        np.testing.assert_array_equal(pools[0][key], pools[1][key][:30])


def test_query_size_above_pool_raises_naming_both(tiny_metaworld):
    with pytest.raises(DatasetError) as caught:
        tiny_metaworld.preference_pairs(201)
    assert "query_size=201" in str(caught.value) and "200" in str(caught.value)


# ----------------------------------------------------------------------------- recipe, format


def test_block_bookkeeping(tiny_metaworld):
    data = tiny_metaworld
    per_block = TINY["episodes_per_block"]
    assert data.block_names == BLOCK_NAMES
    np.testing.assert_array_equal(data.episode_blocks, np.repeat(np.arange(4), per_block))
    np.testing.assert_array_equal(data.episode_lengths, TINY["episode_length"])
    tasks = dict(zip(BLOCK_NAMES, np.split(data.episode_policy_tasks, 4)))
    assert set(tasks["expert"]) == set(tasks["other_randomisation"]) == {data.task}
    assert data.task not in tasks["other_task"]
    assert set(tasks["other_task"]) <= set(ALL_TASKS)
    assert set(tasks["random"]) == {RANDOM_POLICY_NAME}
    assert data.num_steps == 4 * per_block * TINY["episode_length"]
    assert len(np.unique(data.episode_configurations, axis=0)) == data.num_episodes


def test_other_task_is_drawn_from_the_49_other_tasks():
    for task in SUITE_TASKS:
        candidates = other_task_candidates(task)
        assert len(candidates) == 49 and task not in candidates
        assert set(candidates) | {task} == set(ALL_TASKS)


def test_stored_steps_follow_the_format(tiny_metaworld):
    data = tiny_metaworld
    assert data.attrs["format"] == FORMAT and data.attrs["format_version"] == 1
    assert data.attrs["metaworld_version"] == "3.1.1"
    assert data.observations.dtype == np.float32 and data.observations.shape[1] == 39
    assert np.all(data.observations[:, 36:39] == 0)  # partially observable, as evaluated
    assert np.all(np.abs(data.actions) <= 1) and not data.terminals.any()
    assert data.timeouts.sum() == data.num_episodes
    assert set(np.unique(data.successes)) <= {0.0, 1.0}
    random_steps = data.episodes_in_block("random")
    assert data.episode_starts[random_steps[0]] > 0


def test_same_seed_gives_identical_bytes_other_seed_differs(
    tiny_metaworld_path, make_tiny_metaworld, tmp_path
):
    again = make_tiny_metaworld(tmp_path / "again.h5", seed=0)
    assert sha256(again) == sha256(tiny_metaworld_path)
    other = make_tiny_metaworld(tmp_path / "other.h5", seed=1)
    assert sha256(other) != sha256(tiny_metaworld_path)
    assert not np.allclose(load_metaworld_dataset(other).rewards,
                           load_metaworld_dataset(again).rewards)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["again.h5", "other.h5"]  # no temp left


# ----------------------------------------------------------------------------- validation


def _drop(f, name):
    del f[name]


def _replace(f, name, data):
    del f[name]
    f[name] = data


CORRUPTIONS = {
    "missing key": ("rewards", lambda f: _drop(f, "rewards")),
    "missing episode key": ("episodes/length", lambda f: _drop(f, "episodes/length")),
    "wrong shape": ("actions", lambda f: _replace(f, "actions", f["actions"][:, :3])),
    "wrong rows": ("successes", lambda f: _replace(f, "successes", f["successes"][:-1])),
    "wrong dtype": ("rewards", lambda f: _replace(f, "rewards", f["rewards"][()].astype("f8"))),
    "nan": ("observations", lambda f: f["observations"].__setitem__((5, 3), np.nan)),
    "crossing segment": ("preferences/start_1",
                         lambda f: f["preferences/start_1"].__setitem__(0, 50)),
    "bad timeout": ("timeouts", lambda f: f["timeouts"].__setitem__(3, True)),
    "wrong label": ("preferences/label", lambda f: _replace(
        f, "preferences/label", 1 - f["preferences/label"][()])),
}


@pytest.mark.parametrize("corruption", sorted(CORRUPTIONS))
def test_corrupted_field_raises_naming_file_and_field(tiny_metaworld_path, tmp_path, corruption):
    field, corrupt = CORRUPTIONS[corruption]
    broken = tmp_path / "broken.h5"
    shutil.copy(tiny_metaworld_path, broken)
    with h5py.File(broken, "r+") as f:
        corrupt(f)
    with pytest.raises(DatasetError) as caught:
        load_metaworld_dataset(broken)
    message = str(caught.value)
    assert str(broken) in message and f"'{field}'" in message, message
    assert "make-data --task button-press-v3 --seed 0" in message


def test_truncated_or_missing_file_raises_naming_file(tiny_metaworld_path, tmp_path):
    truncated = tmp_path / "truncated.h5"
    content = tiny_metaworld_path.read_bytes()
    truncated.write_bytes(content[: len(content) * 3 // 4])
    with pytest.raises(DatasetError, match="truncated") as caught:
        load_metaworld_dataset(truncated)
    assert str(truncated) in str(caught.value) and "make-data" in str(caught.value)
    with pytest.raises(DatasetError, match="does not exist"):
        load_metaworld_dataset(tmp_path / "absent.h5")


def test_corrupt_workflow_dataset_says_delete_and_rerun_snakemake(tiny_metaworld_path, tmp_path):
    """A file the workflow made is fixed by deleting it and asking Snakemake for it again (which
    knows the data profile's options); a placeholder command would write a full-size file there."""
    broken = tmp_path / "results" / "data" / "tiny" / "button-press-v3-seed0.h5"
    broken.parent.mkdir(parents=True)
    content = tiny_metaworld_path.read_bytes()
    broken.write_bytes(content[: len(content) // 2])
    with pytest.raises(DatasetError) as caught:
        load_metaworld_dataset(broken)
    message = str(caught.value)
    assert f"rm {broken} && snakemake --cores 1 {broken}" in message and "<task>" not in message


def test_dataset_report_by_hand():
    """4 blocks of one 4-step episode; only the expert's succeeds, at steps 1 and 2 (reward 1 per step).
    Pairs of 2-step segments: (0 | 4) labelled "first", (4 | 8) a tie."""
    from ipl.data.metaworld_offline import OfflineDataset
    from ipl.data.report import block_rows, label_rows

    zeros = np.zeros(16, dtype=np.float32)
    data = OfflineDataset(
        path=Path("hand.h5"), observations=np.zeros((16, 39), np.float32), actions=np.zeros((16, 4), np.float32),
        next_observations=np.zeros((16, 39), np.float32), rewards=np.r_[np.ones(4), np.zeros(12)].astype(np.float32),
        successes=np.r_[[0, 1, 1, 0], np.zeros(12)].astype(np.float32), terminals=zeros.astype(bool),
        timeouts=zeros.astype(bool), episode_starts=np.array([0, 4, 8, 12]), episode_lengths=np.array([4, 4, 4, 4]),
        episode_blocks=np.array([0, 1, 2, 3], np.int8), episode_policy_tasks=np.array(["a", "a", "b", "random"]),
        episode_configurations=np.zeros((4, 6)), preference_start_1=np.array([0, 4]),
        preference_start_2=np.array([4, 8]), preference_return_1=np.array([1.0, 0.0], np.float32),
        preference_return_2=np.array([0.0, 0.0], np.float32), preference_labels=np.array([0.0, 0.5], np.float32),
        attrs={"task": "hand-v3", "segment_length": 2, "seed": 0})
    expert, other = block_rows(data)[:2]
    assert (expert["block"], expert["episode_success_pct"], expert["step_success_pct"], expert["mean_return"]) == \
        ("expert", 100.0, 50.0, 4.0)
    assert (other["episode_success_pct"], other["mean_return"]) == (0.0, 0.0)
    [labels] = label_rows(data, [2])
    assert (labels["prefer_first_pct"], labels["tie_pct"], labels["prefer_second_pct"]) == (50.0, 50.0, 0.0)
    # Segments [0:2] (a success), [4:6], [4:6], [8:10]; only the first pair has exactly one success.
    assert (labels["segments_with_success_pct"], labels["pairs_with_one_success_pct"]) == (25.0, 50.0)
