"""The fast MetaWorld path (ipl/envs/fast_metaworld.py) is bit-identical to stock metaworld 3.1.1.

Stock and accelerated envs of every supported task (Table 6 and Table 2) are stepped side by side
on recorded trajectories, random actions and the noisy scripted expert, over several fixed
evaluation configurations; observations, rewards, flags and every info value must be exactly equal,
with the same types. The fast path is only proven for the installed versions and stock sources,
so an upgrade of metaworld (or of numpy / scipy, whose internals it reproduces) or a changed
stock function fails here and must be re-proven.
"""

import warnings
from importlib.metadata import version

import numpy as np
import pytest
import torch
from scipy.spatial.transform import Rotation

from ipl.envs import fast_metaworld as fm
from ipl.envs.metaworld import (
    eval_configurations,
    goal_observation,
    make_env,
    scripted_policy,
    set_configuration,
)
from ipl.evaluation import MetaWorldEvaluator
from metaworld.utils import reward_utils

TASKS = ("button-press-v3", "drawer-open-v3", "sweep-into-v3", "plate-slide-v3", "assembly-v3")


def assert_identical(a, b, what):
    assert type(a) is type(b), f"{what}: {type(a).__name__} != {type(b).__name__}"
    if isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, what
    assert np.array_equal(a, b), f"{what}: {a!r} != {b!r}"


def assert_same_state(stock, fast, what):
    for name in ("qpos", "qvel", "act", "ctrl", "mocap_pos", "mocap_quat", "site_xpos", "xpos"):
        assert np.array_equal(getattr(stock.data, name), getattr(fast.data, name)), f"{what}: data.{name}"
    assert_identical(stock._prev_obs, fast._prev_obs, f"{what}: _prev_obs")
    assert stock.curr_path_length == fast.curr_path_length, what


def step_both(stock, fast, action, what):
    out_stock, out_fast = stock.step(action), fast.step(action)
    for name, a, b in zip(("obs", "reward", "terminated", "truncated"), out_stock[:4], out_fast[:4]):
        assert_identical(a, b, f"{what}: {name}")
    info_stock, info_fast = out_stock[4], out_fast[4]
    assert list(info_stock) == list(info_fast), what
    for key in info_stock:
        assert_identical(info_stock[key], info_fast[key], f"{what}: info[{key!r}]")
    return out_stock


def assert_same_contact_checks(stock, fast, what):
    """touching_object of every geom in contact, on both envs."""
    geoms = {*stock.data.contact.geom1.tolist(), *stock.data.contact.geom2.tolist()}
    for geom in sorted(geoms):
        assert_identical(stock.touching_object(geom), fast.touching_object(geom), f"{what}: touching_object({geom})")


def reset_both(stock, fast, configuration, what):
    for env in (stock, fast):
        set_configuration(env, configuration)
    (obs_stock, info_stock), (obs_fast, info_fast) = stock.reset(), fast.reset()
    assert_identical(obs_stock, obs_fast, f"{what}: reset obs")
    assert info_stock == info_fast
    return obs_stock


@pytest.fixture(scope="module", params=TASKS)
def env_pair(request):
    task = request.param
    stock, fast = make_env(task), make_env(task, fast=True)
    assert not fm.is_accelerated(stock) and fm.is_accelerated(fast)
    assert type(fast).__mro__[2] is type(stock)  # Fast<Task> -> FastSawyerXYZEnv -> stock class
    yield task, stock, fast
    stock.close()
    fast.close()


def test_random_action_trajectories_are_identical(env_pair):
    task, stock, fast = env_pair
    rng = np.random.default_rng(12345)
    configurations = eval_configurations(task, seed=0, n=3)
    for episode, configuration in enumerate(configurations[:2]):
        what = f"{task} random episode {episode}"
        reset_both(stock, fast, configuration, what)
        # Actions beyond [-1, 1] exercise the clipping; episode 1 steps float32 actions (numpy
        # promotes them differently from float64 ones).
        dtype = np.float32 if episode == 1 else np.float64
        actions = rng.uniform(-1.5, 1.5, size=(150, 4)).astype(dtype)
        for t, action in enumerate(actions):
            step_both(stock, fast, action, f"{what} step {t}")
            if t % 10 == 0:
                assert_same_contact_checks(stock, fast, f"{what} step {t}")
        assert_same_state(stock, fast, what)

    # A short horizon: the truncation flag, then the same error (after the same mocap update).
    what = f"{task} truncated episode"
    for env in (stock, fast):
        env.max_path_length = 60
    try:
        reset_both(stock, fast, configurations[2], what)
        for t in range(60):
            _, _, _, truncated, _ = step_both(stock, fast, rng.uniform(-1, 1, 4), f"{what} step {t}")
        assert truncated
        action = rng.uniform(-1, 1, 4)
        for env in (stock, fast):
            with pytest.raises(ValueError, match="reset the env"):
                env.step(action)
        assert_same_state(stock, fast, what)
    finally:
        for env in (stock, fast):
            del env.max_path_length


def test_scripted_policy_trajectories_are_identical(env_pair):
    """Policy-like trajectories, as in evaluation: the scripted expert (shown the goal the
    partially observable env hides) plus noise, to a mix of successes and failures."""
    task, stock, fast = env_pair
    policy = scripted_policy(task)
    rng = np.random.default_rng(777)
    successes = 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the experts' dtype warnings
        for episode, (configuration, noise) in enumerate(zip(eval_configurations(task, seed=1, n=2), (0.1, 0.5))):
            what = f"{task} policy episode {episode} (noise {noise})"
            obs = reset_both(stock, fast, configuration, what)
            for t in range(200):
                action = policy.get_action(goal_observation(stock, obs)) + rng.normal(0.0, noise, 4)
                obs, _, _, _, info = step_both(stock, fast, np.clip(action, -1.0, 1.0), f"{what} step {t}")
                successes += info["success"] > 0
                if t % 10 == 0:
                    assert_same_contact_checks(stock, fast, f"{what} step {t}")
            assert_same_state(stock, fast, what)
    assert successes > 0, "the trajectories should reach the success branch of the reward"


def test_goal_observable_trajectories_are_identical():
    """The goal-observable observation (the scripted experts' input) follows the other branch."""
    rng = np.random.default_rng(5)
    for task in TASKS:
        stock, fast = make_env(task, goal_observable=True), make_env(task, goal_observable=True, fast=True)
        assert fm.is_accelerated(fast)
        reset_both(stock, fast, eval_configurations(task, seed=2, n=1)[0], task)
        for t in range(40):
            step_both(stock, fast, rng.uniform(-1, 1, 4), f"{task} goal-observable step {t}")


def test_evaluator_results_are_identical_with_the_fast_env():
    weights = torch.randn(1, 39, 4, generator=torch.Generator().manual_seed(0))

    def linear_policy(obs):
        return torch.tanh(torch.bmm(obs, weights.expand(obs.shape[0], -1, -1)))

    for task in ("sweep-into-v3", "assembly-v3"):
        stock = MetaWorldEvaluator(task, seed=0, episodes=2, runs=1, max_episode_steps=60, fast_env=False)
        fast = MetaWorldEvaluator(task, seed=0, episodes=2, runs=1, max_episode_steps=60)
        assert not stock.fast_env and fast.fast_env
        a, b = stock.evaluate(linear_policy), fast.evaluate(linear_policy)
        for name in ("episode_success", "episode_returns", "episode_length"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
        np.testing.assert_array_equal(stock.start_observations, fast.start_observations)


# ---------------------------------------------------------------------------------------------
# The helpers, on inputs beyond what the trajectories reach
# ---------------------------------------------------------------------------------------------

@pytest.mark.filterwarnings("ignore:overflow encountered")
def test_tolerance_equals_stock_long_tail():
    rng = np.random.default_rng(0)
    # ... then edge cases: bounds, margin 0, infinities, NaN, d = inf, (d * scale) ** 2 overflowing.
    xs = [*rng.uniform(-2, 2, 3000), *(10.0 ** rng.uniform(-12, 3, 1000)), 0.0, 0.02, 0.05, -0.0,
          np.inf, -np.inf, np.nan, 1e200, 1e160]
    margins = [*rng.uniform(0, 1, 3000), *(10.0 ** rng.uniform(-12, 3, 1000)), 0.0, 0.0, 0.4, 1.0,
               1.0, 1.0, 1.0, 1e-200, 1.0]
    bounds = [(0, 0.05), (0.015, 0.02), (0.0, 0.0), (-0.1, 0.3)]
    for i, (x, margin) in enumerate(zip(xs, margins)):
        bound = bounds[i % len(bounds)]
        for x_type, margin_type in ((np.float64, np.float64), (float, float), (float, np.float64)):
            expected = reward_utils.tolerance(x_type(x), bounds=bound, margin=margin_type(margin), sigmoid="long_tail")
            got = fm._tolerance(x_type(x), bound, margin_type(margin))
            assert type(got) is type(expected)
            assert np.array_equal(got, expected, equal_nan=True), (x, margin, bound, got, expected)
    # Other input types go to the stock function; its errors are raised as stock raises them.
    assert fm._tolerance(np.array(0.3), (0, 0.05), 0.5) == reward_utils.tolerance(
        np.array(0.3), bounds=(0, 0.05), margin=0.5, sigmoid="long_tail")
    for bound, margin in (((0.1, 0.0), 0.5), ((0, 0.05), -1.0)):
        with pytest.raises(ValueError):
            reward_utils.tolerance(0.3, bounds=bound, margin=margin, sigmoid="long_tail")
        with pytest.raises(ValueError):
            fm._tolerance(0.3, bound, margin)


def test_norm_equals_numpy():
    rng = np.random.default_rng(1)
    for n in (2, 3, 4, 18):
        for dtype in (np.float64, np.float32):
            for _ in range(300):
                v = (rng.normal(size=n) * 10.0 ** rng.uniform(-8, 3)).astype(dtype)
                assert_identical(fm._norm(v), np.linalg.norm(v), "norm")
                assert_identical(fm._norm(v[::2]), np.linalg.norm(v[::2]), "strided norm")


def test_quaternion_equals_scipy():
    rng = np.random.default_rng(2)
    matrices = list(Rotation.random(2000, random_state=3).as_matrix())
    matrices += [m + rng.normal(0, 10.0 ** rng.uniform(-15, -3), (3, 3)) for m in matrices[:500]]  # both branches
    matrices += [np.eye(3), np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])]
    for m in matrices:
        xmat = np.ascontiguousarray(m).reshape(9)
        assert_identical(fm._quat_from_xmat(xmat), Rotation.from_matrix(xmat.reshape(3, 3)).as_quat(), "quat")
    left_handed = np.diag([1.0, 1.0, -1.0]).reshape(9)
    with pytest.raises(ValueError, match="determinant"):
        fm._quat_from_xmat(left_handed)


# ---------------------------------------------------------------------------------------------
# The proof's preconditions
# ---------------------------------------------------------------------------------------------

def test_installed_versions_are_the_proven_ones():
    assert version("metaworld") == "3.1.1", "metaworld changed: re-prove ipl/envs/fast_metaworld.py"
    assert fm.PROVEN_VERSIONS["metaworld"] == "3.1.1"
    for package, proven in fm.PROVEN_VERSIONS.items():
        assert version(package) == proven, f"{package} changed: re-prove ipl/envs/fast_metaworld.py"


def test_replaced_stock_sources_are_the_proven_ones():
    seen = {}
    for task in TASKS:
        for key, sha in fm.source_sha256(task).items():
            assert fm.PROVEN_SOURCE_SHA256.get(key) == sha, f"stock {key} changed: re-prove the fast path"
            seen[key] = sha
    assert seen == fm.PROVEN_SOURCE_SHA256  # no stale entries
    assert "metaworld.sawyer_xyz_env.SawyerXYZEnv.touching_object" in seen
    for task in TASKS:
        assert fm.why_not_proven(task) is None


def test_every_override_is_declared_and_hashed():
    """A method defined by a fast class but missing from its REPLACES would escape the hash check."""
    helpers = {"_make_handles", "REPLACES"}
    for task, cls in fm.FAST_CLASSES.items():
        assert cls.__mro__[1:3] == (fm.FastSawyerXYZEnv, fm.STOCK_CLASSES[task])
        defined = set()
        for klass in (cls, fm.FastSawyerXYZEnv):
            for name, member in vars(klass).items():
                if name.startswith("__") or name in helpers:
                    continue
                if callable(member) or isinstance(member, (property, staticmethod)):
                    defined.add(name)
        assert defined <= set(cls.REPLACES), (task, defined - set(cls.REPLACES))
        assert set(cls.REPLACES) - defined <= {"set_xyz_action", "do_simulation", "_step_mujoco_simulation",
                                               "get_endeff_pos", "get_body_com"}  # inlined into step etc.


def test_unproven_environment_stays_stock(monkeypatch):
    fm.why_not_proven.cache_clear()
    fm._warn_once.cache_clear()
    try:
        monkeypatch.setitem(fm.PROVEN_VERSIONS, "metaworld", "3.0.0")
        with pytest.warns(RuntimeWarning, match="metaworld 3.1.1 is installed"):
            env = make_env("drawer-open-v3", fast=True)
        assert not fm.is_accelerated(env)
        monkeypatch.setitem(fm.PROVEN_VERSIONS, "metaworld", "3.1.1")
        fm.why_not_proven.cache_clear()
        key = "metaworld.utils.reward_utils.tolerance"
        monkeypatch.setitem(fm.PROVEN_SOURCE_SHA256, key, "0" * 64)
        with pytest.warns(RuntimeWarning, match="stock source of " + key):
            assert not fm.accelerate(env)
        assert type(env) is fm.STOCK_CLASSES["drawer-open-v3"]
    finally:
        fm.why_not_proven.cache_clear()
        fm._warn_once.cache_clear()


def test_other_tasks_stay_stock_silently():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = make_env("reach-v3", fast=True)
    assert not fm.is_accelerated(env)
