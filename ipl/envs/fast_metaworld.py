"""A fast path for MetaWorld's per-step Python overhead, bit-identical to stock metaworld 3.1.1.

Stock ``env.step`` spends most of its time in Python, not in MuJoCo: contact checks walk
``data.contact`` in list comprehensions, ``reward_utils.tolerance`` runs five numpy calls on one
scalar, ``np.linalg.norm`` / ``np.hstack`` / ``np.split`` / ``np.clip`` go through their Python
wrappers for 2- to 39-element vectors, ``Rotation.from_matrix`` validates a 3x3 matrix with a dozen
numpy calls, and every ``data.body("name")`` is a name lookup.

``accelerate(env)`` swaps the class of a stock env of one of ``SUPPORTED_TASKS`` for a subclass
that overrides those methods. Each override computes exactly the stock floating-point result:
the same IEEE operations on the same operands in the same order. Only bookkeeping changes
(cached views instead of name lookups, the ufunc instead of its Python wrapper, scalar
arithmetic instead of 0-d arrays, a vectorised filter instead of a Python filter). Every
override says which stock code it replaces and why it is equal. The physics (``mj_step``,
``mj_forward``) and everything not listed here (``reset``, ``reset_model``, ``evaluate_state``,
...) are the stock code.

The proof is ``tests/test_fast_metaworld.py``: stock and accelerated envs stepped side by side on
random-action and scripted-policy trajectories of every supported task, all outputs compared
with ``np.array_equal``. The fast path only switches on in the environment it was proven in:
the package versions in ``PROVEN_VERSIONS`` and the stock functions it replaces unchanged
(``PROVEN_SOURCE_SHA256``, the sha256 of their source). Otherwise ``accelerate`` warns and leaves
the env stock, and the test fails so that someone re-proves the fast path.

``bench/env_speed.py`` measures stock against fast env-steps per second per task.
"""

from __future__ import annotations

import hashlib
import inspect
import warnings
from functools import lru_cache
from importlib.metadata import version

import mujoco
import numpy as np
from metaworld.envs import (
    SawyerButtonPressEnvV3,
    SawyerDrawerOpenEnvV3,
    SawyerNutAssemblyEnvV3,
    SawyerPlateSlideEnvV3,
    SawyerSweepIntoGoalEnvV3,
)
from metaworld.sawyer_xyz_env import SawyerXYZEnv
from metaworld.utils import reward_utils
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import _rotation_cy

# The versions the fast path was proven against (tests/test_fast_metaworld.py). numpy and scipy
# are here because the proof relies on their internals (what np.linalg.norm, np.clip and
# Rotation.from_matrix compute), not only on metaworld's.
PROVEN_VERSIONS = {"metaworld": "3.1.1", "numpy": "1.26.4", "scipy": "1.17.1"}

STOCK_CLASSES = {
    "assembly-v3": SawyerNutAssemblyEnvV3,
    "button-press-v3": SawyerButtonPressEnvV3,
    "drawer-open-v3": SawyerDrawerOpenEnvV3,
    "plate-slide-v3": SawyerPlateSlideEnvV3,
    "sweep-into-v3": SawyerSweepIntoGoalEnvV3,
}
SUPPORTED_TASKS = tuple(STOCK_CLASSES)

_clip = np.core.umath.clip  # the ufunc that np.clip / ndarray.clip end in (numpy/core/_methods.py _clip)
_sqrt = np.sqrt
_MOCAP_QUAT = np.array([1, 0, 1, 0])  # set_xyz_action's constant (copied into data.mocap_quat)
_ZEROS_GOAL = np.zeros(3)  # the hidden goal of a partially observable observation


# --------------------------------------------------------------------------------------------
# Scalar helpers
# --------------------------------------------------------------------------------------------

def _norm(v: np.ndarray) -> np.floating:
    """``np.linalg.norm(v)`` (``ord`` None or 2) of a 1-D float vector without its wrapper.

    numpy 1.26's norm takes the fast branch for these arguments: ``x = x.ravel(order="K");
    sqnorm = x.dot(x); return sqrt(sqnorm)``. Here are the same three calls; same dtype, result type.
    """
    v = v.ravel(order="K")
    return _sqrt(v.dot(v))


# reward_utils._sigmoids' "long_tail" scale for the default value_at_margin of 0.1, computed by the
# same expression.
_LONG_TAIL_SCALE = float(np.sqrt(1 / reward_utils._DEFAULT_VALUE_AT_MARGIN - 1))
_SCALAR_TYPES = (float, np.float64)


def _tolerance(x, bounds, margin):
    """``reward_utils.tolerance(x, bounds=bounds, margin=margin, sigmoid="long_tail")``.

    Stock evaluates this on one scalar with 0-d arrays (np.logical_and, two np.where, the sigmoid,
    then ``.item()``). For a float64 scalar ``x`` and ``margin`` the same IEEE operations in
    Python floats give the same double:
      ``in_bounds = lower <= x <= upper``; in bounds (both branches of the stock ``np.where``) -> 1.0;
      ``margin == 0`` -> 0.0; else ``d = (lower - x if x < lower else x - upper) / margin`` and
      ``1 / ((d * scale) ** 2 + 1)``. The stock ``d`` is a numpy float64 scalar, whose ``** 2``
      is libm ``pow`` (numpy scalarmath), like Python's float ``** 2`` (and unlike ``d * d``, which
      differs in the last bit for about 1 value in 1000). Python raises OverflowError where
      numpy returns inf; that case, and any other input type, goes to the stock function.
    The result is a Python float, as stock's ``.item()``.
    """
    if type(x) not in _SCALAR_TYPES or type(margin) not in _SCALAR_TYPES:
        return reward_utils.tolerance(x, bounds=bounds, margin=margin, sigmoid="long_tail")
    lower, upper = bounds
    if lower > upper:
        raise ValueError("Lower bound must be <= upper bound.")
    if margin < 0:
        raise ValueError(f"`margin` must be non-negative. Current value: {margin}")
    x, margin = float(x), float(margin)
    if lower <= x <= upper:
        return 1.0
    if margin == 0:
        return 0.0
    d = ((lower - x) if x < lower else (x - upper)) / margin
    try:
        return 1 / ((d * _LONG_TAIL_SCALE) ** 2 + 1)
    except OverflowError:
        return reward_utils.tolerance(x, bounds=bounds, margin=margin, sigmoid="long_tail")


_from_matrix_orthogonal = _rotation_cy._from_matrix_orthogonal


def _quat_from_xmat(xmat: np.ndarray) -> np.ndarray:
    """``Rotation.from_matrix(xmat.reshape(3, 3)).as_quat()`` for MuJoCo's 9-element ``xmat``.

    Stock (scipy 1.17.1, Cython backend): raise if ``det <= 0``; if the Gram matrix M Mᵀ is not
    ``np.isclose`` to I (atol 1e-12, rtol 1e-5) replace M by its SVD orthogonalisation; then
    ``_from_matrix_orthogonal(M)`` computes the quaternion and ``as_quat`` copies it. The checks
    only choose a branch. Here they are recomputed in Python floats and the fast branch is taken
    only with a margin far larger than any rounding difference (off-diagonal |G| <= 5e-13 against
    1e-12, diagonal |G - 1| <= 5e-6 against 1e-5 + 1e-12, det > 0.5 against 0; the Python and
    BLAS sums of three products of entries <= 1 differ by ~1e-15): then stock also takes the
    branch that calls ``_from_matrix_orthogonal`` on the unmodified matrix, which is called here.
    Anything else (a MuJoCo xmat is orthogonal to ~1e-16, so in practice never) goes to scipy.
    """
    a, b, c, d, e, f, g, h, i = xmat.tolist()
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    if (
        det > 0.5
        and abs(a * a + b * b + c * c - 1.0) <= 5e-6
        and abs(d * d + e * e + f * f - 1.0) <= 5e-6
        and abs(g * g + h * h + i * i - 1.0) <= 5e-6
        and abs(a * d + b * e + c * f) <= 5e-13
        and abs(a * g + b * h + c * i) <= 5e-13
        and abs(d * g + e * h + f * i) <= 5e-13
    ):
        return _from_matrix_orthogonal(xmat.reshape(3, 3))
    return Rotation.from_matrix(xmat.reshape(3, 3)).as_quat()


# --------------------------------------------------------------------------------------------
# Cached handles: views into MjData and ids, instead of name lookups on every call
# --------------------------------------------------------------------------------------------

class _Handles:
    """Views into ``data``'s buffers and model ids, made once per env.

    MuJoCo updates ``data``'s arrays in place, so a view always holds the current value: exactly
    what ``data.body(name).xpos`` etc. return on every call (they are views of the same rows).
    Task classes add their own objects' views in ``_make_handles``.
    """

    def __init__(self, env: SawyerXYZEnv):
        data = env.data
        self.data = data
        self.hand_xpos = data.body("hand").xpos
        self.rightclaw_xpos = data.body("rightclaw").xpos
        self.leftclaw_xpos = data.body("leftclaw").xpos
        self.right_ee_xpos = data.site("rightEndEffector").xpos
        self.left_ee_xpos = data.site("leftEndEffector").xpos
        self.leftpad_xpos = data.body("leftpad").xpos
        self.rightpad_xpos = data.body("rightpad").xpos
        self.leftpad_geom = data.geom("leftpad_geom").id
        self.rightpad_geom = data.geom("rightpad_geom").id
        self.site_xpos = data.site_xpos
        self.site_ids: dict[str, int] = {}  # filled on demand by _set_pos_site


def _handles(env) -> _Handles:
    handles = env._fast_handles
    if handles.data is not env.data:  # a new MjData (not in normal use): rebuild the views
        handles = env._fast_handles = env._make_handles()
    return handles


# --------------------------------------------------------------------------------------------
# Overrides shared by every supported task (SawyerXYZEnv / MujocoEnv code)
# --------------------------------------------------------------------------------------------

class FastSawyerXYZEnv(SawyerXYZEnv):
    """Placed before the stock task class in each fast class's MRO. (A subclass of SawyerXYZEnv,
    not a bare mixin, so that a stock instance's ``__class__`` may be assigned a fast class.)"""

    _fast_handles: _Handles

    def _make_handles(self) -> _Handles:
        return _Handles(self)

    # Replaces SawyerXYZEnv.step (with its assert_task_is_set decorator) and, inlined in the same
    # order, SawyerXYZEnv.set_xyz_action, MujocoEnv.do_simulation / _step_mujoco_simulation and
    # SawyerXYZEnv._set_pos_site. Equal: the same numpy operations on the same operands;
    # np.clip(...) is replaced by the ufunc np.clip ends in (same arguments, so same result and
    # dtype), data.site(name).xpos = v by the same copy into data.site_xpos[id], and
    # do_simulation's shape check by a check done once in accelerate() (ctrl always has 2 entries).
    def step(self, action):
        if not self._set_task_called:
            raise RuntimeError("You must call env.set_task before using env.step")
        assert len(action) == 4, f"Actions should be size 4, got {len(action)}"
        data, model = self.data, self.model
        # set_xyz_action(action[:3])
        pos_delta = _clip(action[:3], -1, 1) * self.action_scale
        new_mocap_pos = data.mocap_pos + pos_delta[None]
        new_mocap_pos[0, :] = _clip(new_mocap_pos[0, :], self.mocap_low, self.mocap_high)
        data.mocap_pos = new_mocap_pos
        data.mocap_quat = _MOCAP_QUAT
        if self.curr_path_length >= self.max_path_length:
            raise ValueError("You must reset the env manually once truncate==True")
        # do_simulation([action[-1], -action[-1]], n_frames=self.frame_skip)
        data.ctrl[:] = [action[-1], -action[-1]]
        mujoco.mj_step(model, data, nstep=self.frame_skip)
        mujoco.mj_rnePostConstraint(model, data)
        self.curr_path_length += 1
        for site in self._target_site_config:
            self._set_pos_site(*site)
        if self._did_see_sim_exception:  # never set by metaworld 3.1.1; kept as in stock
            assert self._last_stable_obs is not None
            return (self._last_stable_obs, 0.0, False, False, {
                "success": False, "near_object": 0.0, "grasp_success": False, "grasp_reward": 0.0,
                "in_place_reward": 0.0, "obj_to_target": 0.0, "unscaled_reward": 0.0,
            })
        mujoco.mj_forward(model, data)
        space = self.sawyer_observation_space
        self._last_stable_obs = _clip(self._get_obs(), space.low, space.high, dtype=np.float64)
        reward, info = self.evaluate_state(self._last_stable_obs, action)
        truncate = self.curr_path_length == self.max_path_length
        return np.array(self._last_stable_obs, dtype=np.float64), reward, False, truncate, info

    # Replaces SawyerXYZEnv._set_pos_site: the same asserts and the same 3-double copy, into
    # data.site_xpos[id] (what data.site(name).xpos = ... writes) with the id looked up once.
    def _set_pos_site(self, name, pos):
        assert isinstance(pos, np.ndarray)
        assert pos.ndim == 1
        h = _handles(self)
        if name not in h.site_ids:
            h.site_ids[name] = self.data.site(name).id
        h.site_xpos[h.site_ids[name]] = pos[:3]

    # Replaces SawyerMocapBase.tcp_center: (right.xpos + left.xpos) / 2.0 on cached views of the
    # same two sites.
    @property
    def tcp_center(self):
        h = _handles(self)
        return (h.right_ee_xpos + h.left_ee_xpos) / 2.0

    # Replaces SawyerXYZEnv._get_obs: np.hstack of three 1-D float arrays is np.concatenate of
    # them (numpy/core/shape_base.py); the hidden goal np.zeros_like(pos_goal) is zeros, and the
    # result is float64 either way (curr_obs is float64).
    def _get_obs(self):
        pos_goal = self._get_pos_goal()
        if self._partially_observable:
            pos_goal = _ZEROS_GOAL
        curr_obs = self._get_curr_obs_combined_no_goal()
        obs = np.concatenate((curr_obs, self._prev_obs, pos_goal))
        self._prev_obs = curr_obs
        return obs

    # Replaces SawyerXYZEnv._get_curr_obs_combined_no_goal: the same 18 float64 values written into
    # a zeros(18) buffer instead of np.split / np.hstack (which only copy values): hand position,
    # the clipped gripper opening (norm as in stock; np.clip(v, 0.0, 1.0) of a scalar is the
    # comparisons below, NaN passing through as in clip), then (pos, quat) of each object.
    def _get_curr_obs_combined_no_goal(self):
        h = _handles(self)
        opening = _norm(h.rightclaw_xpos - h.leftclaw_xpos) / 0.1
        if opening < 0.0:
            opening = 0.0
        elif opening > 1.0:
            opening = 1.0
        obj_pos = self._get_pos_objects()
        obj_quat = self._get_quat_objects()
        assert len(obj_pos) % 3 == 0
        assert len(obj_quat) % 4 == 0
        obs = np.zeros(4 + self._obs_obj_max_len)
        obs[0:3] = h.hand_xpos
        obs[3] = opening
        for k in range(len(obj_pos) // 3):
            obs[4 + 7 * k : 7 + 7 * k] = obj_pos[3 * k : 3 * k + 3]
            obs[7 + 7 * k : 11 + 7 * k] = obj_quat[4 * k : 4 * k + 4]
        return obs

    # Replaces SawyerXYZEnv.touching_object: stock filters data.contact in Python for contacts
    # between the object and each pad, then sums efc_force[efc_address] over them in contact
    # order with sum() (starting at int 0). Here the filter is vectorised over the geom1/geom2
    # arrays (the same equality tests), and the sums are the same sum() over the same forces in
    # the same order.
    def touching_object(self, object_geom_id):
        h = _handles(self)
        contact = self.data.contact
        geom1, geom2 = contact.geom1, contact.geom2
        with_object = (geom1 == object_geom_id) | (geom2 == object_geom_id)
        left = with_object & ((geom1 == h.leftpad_geom) | (geom2 == h.leftpad_geom))
        right = with_object & ((geom1 == h.rightpad_geom) | (geom2 == h.rightpad_geom))
        efc_force, efc_address = self.data.efc_force, contact.efc_address
        leftpad_object_contact_force = sum(efc_force[a] for a in efc_address[left])
        rightpad_object_contact_force = sum(efc_force[a] for a in efc_address[right])
        return 0 < leftpad_object_contact_force and 0 < rightpad_object_contact_force


# Stock members every fast class replaces or inlines (see FastSawyerXYZEnv.step), whose source is
# therefore part of the proof.
_COMMON_REPLACES = (
    "step", "set_xyz_action", "do_simulation", "_step_mujoco_simulation", "_set_pos_site",
    "tcp_center", "_get_obs", "_get_curr_obs_combined_no_goal", "get_endeff_pos", "get_body_com",
    "touching_object",
)


# --------------------------------------------------------------------------------------------
# Task overrides. Each compute_reward is the stock v2 branch with np.linalg.norm -> _norm,
# reward_utils.tolerance(..., sigmoid="long_tail") -> _tolerance and tcp_center / get_body_com /
# data.site(...) lookups -> cached views; every other expression is the stock one, in the stock
# order. The v1 reward branch is not replaced: it calls the stock method.
# --------------------------------------------------------------------------------------------

class FastButtonPressEnvV3(FastSawyerXYZEnv, SawyerButtonPressEnvV3):
    REPLACES = _COMMON_REPLACES + ("_get_pos_objects", "_get_quat_objects", "compute_reward")
    _BUTTON_OFFSET = np.array([0.0, -0.193, 0.0])

    def _make_handles(self):
        h = _Handles(self)
        h.button_xpos = self.data.body("button").xpos
        h.button_xquat = self.data.body("button").xquat
        return h

    # Stock: self.get_body_com("button") + np.array([0.0, -0.193, 0.0]); the same sum.
    def _get_pos_objects(self):
        return _handles(self).button_xpos + self._BUTTON_OFFSET

    # Stock: self.data.body("button").xquat; the same view.
    def _get_quat_objects(self):
        return _handles(self).button_xquat

    def compute_reward(self, action, obs):
        assert self._target_pos is not None, "`reset_model()` must be called before `compute_reward()`."
        if self.reward_function_version != "v2":
            return SawyerButtonPressEnvV3.compute_reward(self, action, obs)
        obj = obs[4:7]
        tcp = self.tcp_center

        tcp_to_obj = float(_norm(obj - tcp))
        tcp_to_obj_init = float(_norm(obj - self.init_tcp))
        obj_to_target = abs(self._target_pos[1] - obj[1])

        tcp_closed = max(obs[3], 0.0)
        near_button = _tolerance(tcp_to_obj, bounds=(0, 0.05), margin=tcp_to_obj_init)
        button_pressed = _tolerance(obj_to_target, bounds=(0, 0.005), margin=self._obj_to_target_init)

        reward = 2 * reward_utils.hamacher_product(tcp_closed, near_button)
        if tcp_to_obj <= 0.05:
            reward += 8 * button_pressed
        return (reward, tcp_to_obj, obs[3], obj_to_target, near_button, button_pressed)


class FastDrawerOpenEnvV3(FastSawyerXYZEnv, SawyerDrawerOpenEnvV3):
    REPLACES = _COMMON_REPLACES + ("_get_pos_objects", "_get_quat_objects", "compute_reward")
    _HANDLE_OFFSET = np.array([0.0, -0.16, 0.0])
    _SCALE = np.array([3.0, 3.0, 1.0])

    def _make_handles(self):
        h = _Handles(self)
        h.drawer_link_xpos = self.data.body("drawer_link").xpos
        h.drawer_link_xquat = self.data.body("drawer_link").xquat
        return h

    # Stock: self.get_body_com("drawer_link") + np.array([0.0, -0.16, 0.0]); the same sum.
    def _get_pos_objects(self):
        return _handles(self).drawer_link_xpos + self._HANDLE_OFFSET

    # Stock: self.data.body("drawer_link").xquat; the same view.
    def _get_quat_objects(self):
        return _handles(self).drawer_link_xquat

    def compute_reward(self, action, obs):
        assert self._target_pos is not None, "`reset_model()` must be called before `compute_reward()`."
        if self.reward_function_version != "v2":
            return SawyerDrawerOpenEnvV3.compute_reward(self, action, obs)
        gripper = obs[:3]
        handle = obs[4:7]

        handle_error = float(_norm(handle - self._target_pos))
        reward_for_opening = _tolerance(handle_error, bounds=(0, 0.02), margin=self.maxDist)

        handle_pos_init = self._target_pos + np.array([0.0, self.maxDist, 0.0])
        gripper_error = (handle - gripper) * self._SCALE
        gripper_error_init = (handle_pos_init - self.init_tcp) * self._SCALE
        reward_for_caging = _tolerance(
            float(_norm(gripper_error)), bounds=(0, 0.01), margin=_norm(gripper_error_init)
        )

        reward = reward_for_caging + reward_for_opening
        reward *= 5.0
        return (reward, float(_norm(handle - gripper)), obs[3], handle_error, reward_for_caging,
                reward_for_opening)


class FastPlateSlideEnvV3(FastSawyerXYZEnv, SawyerPlateSlideEnvV3):
    REPLACES = _COMMON_REPLACES + ("_get_pos_objects", "_get_quat_objects", "compute_reward")

    def _make_handles(self):
        h = _Handles(self)
        h.puck_xpos = self.data.geom("puck").xpos
        h.puck_xmat = self.data.geom("puck").xmat
        return h

    # Stock: self.data.geom("puck").xpos; the same view.
    def _get_pos_objects(self):
        return _handles(self).puck_xpos

    # Stock: Rotation.from_matrix(self.data.geom("puck").xmat.reshape(3, 3)).as_quat().
    def _get_quat_objects(self):
        return _quat_from_xmat(_handles(self).puck_xmat)

    def compute_reward(self, action, obs):
        assert self._target_pos is not None and self.obj_init_pos is not None
        if self.reward_function_version != "v2":
            return SawyerPlateSlideEnvV3.compute_reward(self, action, obs)
        _TARGET_RADIUS = 0.05
        tcp = self.tcp_center
        obj = obs[4:7]
        tcp_opened = obs[3]
        target = self._target_pos

        obj_to_target = float(_norm(obj - target))
        in_place_margin = float(_norm(self.obj_init_pos - target))
        in_place = _tolerance(obj_to_target, bounds=(0, _TARGET_RADIUS), margin=in_place_margin)

        tcp_to_obj = float(_norm(tcp - obj))
        obj_grasped_margin = float(_norm(self.init_tcp - self.obj_init_pos))
        object_grasped = _tolerance(tcp_to_obj, bounds=(0, _TARGET_RADIUS), margin=obj_grasped_margin)

        in_place_and_object_grasped = reward_utils.hamacher_product(object_grasped, in_place)
        reward = 8 * in_place_and_object_grasped
        if obj_to_target < _TARGET_RADIUS:
            reward = 10.0
        return (reward, tcp_to_obj, tcp_opened, obj_to_target, object_grasped, in_place)


class FastSweepIntoGoalEnvV3(FastSawyerXYZEnv, SawyerSweepIntoGoalEnvV3):
    REPLACES = _COMMON_REPLACES + (
        "_get_pos_objects", "_get_quat_objects", "compute_reward", "_gripper_caging_reward",
    )

    def _make_handles(self):
        h = _Handles(self)
        h.obj_xpos = self.data.body("obj").xpos
        h.obj_geom_xmat = self.data.geom("objGeom").xmat
        return h

    # Stock: Rotation.from_matrix(self.data.geom("objGeom").xmat.reshape(3, 3)).as_quat().
    def _get_quat_objects(self):
        return _quat_from_xmat(_handles(self).obj_geom_xmat)

    # Stock: self.get_body_com("obj"); the same view.
    def _get_pos_objects(self):
        return _handles(self).obj_xpos

    # Stock SawyerSweepIntoGoalEnvV3._gripper_caging_reward with the substitutions above.
    # (init_left_pad / init_right_pad are, in stock too, live views of the pads' positions.)
    def _gripper_caging_reward(self, action, obj_pos, obj_radius, pad_success_thresh=0,
                               object_reach_radius=0, xz_thresh=0, desired_gripper_effort=1.0,
                               high_density=False, medium_density=False):
        pad_success_margin = 0.05
        grip_success_margin = obj_radius + 0.005
        x_z_success_margin = 0.01

        h = _handles(self)
        tcp = self.tcp_center
        left_pad = h.leftpad_xpos
        right_pad = h.rightpad_xpos
        delta_object_y_left_pad = left_pad[1] - obj_pos[1]
        delta_object_y_right_pad = obj_pos[1] - right_pad[1]
        right_caging_margin = abs(abs(obj_pos[1] - self.init_right_pad[1]) - pad_success_margin)
        left_caging_margin = abs(abs(obj_pos[1] - self.init_left_pad[1]) - pad_success_margin)

        right_caging = _tolerance(delta_object_y_right_pad, bounds=(obj_radius, pad_success_margin),
                                  margin=right_caging_margin)
        left_caging = _tolerance(delta_object_y_left_pad, bounds=(obj_radius, pad_success_margin),
                                 margin=left_caging_margin)
        right_gripping = _tolerance(delta_object_y_right_pad, bounds=(obj_radius, grip_success_margin),
                                    margin=right_caging_margin)
        left_gripping = _tolerance(delta_object_y_left_pad, bounds=(obj_radius, grip_success_margin),
                                   margin=left_caging_margin)

        assert right_caging >= 0 and right_caging <= 1
        assert left_caging >= 0 and left_caging <= 1
        y_caging = reward_utils.hamacher_product(right_caging, left_caging)
        y_gripping = reward_utils.hamacher_product(right_gripping, left_gripping)
        assert y_caging >= 0 and y_caging <= 1

        tcp_xz = tcp + np.array([0.0, -tcp[1], 0.0])
        obj_position_x_z = np.copy(obj_pos) + np.array([0.0, -obj_pos[1], 0.0])
        tcp_obj_norm_x_z = _norm(tcp_xz - obj_position_x_z)
        assert self.obj_init_pos is not None
        init_obj_x_z = self.obj_init_pos + np.array([0.0, -self.obj_init_pos[1], 0.0])
        init_tcp_x_z = self.init_tcp + np.array([0.0, -self.init_tcp[1], 0.0])
        tcp_obj_x_z_margin = _norm(init_obj_x_z - init_tcp_x_z) - x_z_success_margin
        x_z_caging = _tolerance(float(tcp_obj_norm_x_z), bounds=(0, x_z_success_margin),
                                margin=tcp_obj_x_z_margin)

        assert right_caging >= 0 and right_caging <= 1
        gripper_closed = min(max(0, action[-1]), 1)
        assert gripper_closed >= 0 and gripper_closed <= 1
        caging = reward_utils.hamacher_product(y_caging, x_z_caging)
        assert caging >= 0 and caging <= 1
        gripping = y_gripping if caging > 0.95 else 0.0
        assert gripping >= 0 and gripping <= 1
        caging_and_gripping = (caging + gripping) / 2
        assert caging_and_gripping >= 0 and caging_and_gripping <= 1
        return caging_and_gripping

    def compute_reward(self, action, obs):
        assert self._target_pos is not None
        if self.reward_function_version != "v2":
            return SawyerSweepIntoGoalEnvV3.compute_reward(self, action, obs)
        _TARGET_RADIUS = 0.05
        tcp = self.tcp_center
        obj = obs[4:7]
        tcp_opened = obs[3]
        target = np.array([self._target_pos[0], self._target_pos[1], obj[2]])

        obj_to_target = float(_norm(obj - target))
        tcp_to_obj = float(_norm(obj - tcp))
        in_place_margin = _norm(self.obj_init_pos - target)
        in_place = _tolerance(obj_to_target, bounds=(0, _TARGET_RADIUS), margin=in_place_margin)

        object_grasped = self._gripper_caging_reward(action, obj, self.OBJ_RADIUS)
        in_place_and_object_grasped = reward_utils.hamacher_product(object_grasped, in_place)
        reward = (2 * object_grasped) + (6 * in_place_and_object_grasped)
        if obj_to_target < _TARGET_RADIUS:
            reward = 10.0
        return (reward, tcp_to_obj, tcp_opened, obj_to_target, object_grasped, in_place)


class FastNutAssemblyEnvV3(FastSawyerXYZEnv, SawyerNutAssemblyEnvV3):
    REPLACES = _COMMON_REPLACES + (
        "_get_pos_objects", "_get_quat_objects", "compute_reward", "_gripper_caging_reward",
        "_get_site_pos", "_reward_quat", "_reward_pos",
    )
    _IDEAL_QUAT = np.array([0.707, 0, 0, 0.707])
    _POS_SCALE = np.array([1.0, 1.0, 3.0])

    def _make_handles(self):
        h = _Handles(self)
        h.roundnut8_xpos = self.data.site("RoundNut-8").xpos
        h.roundnut_site_xpos = self.data.site("RoundNut").xpos
        h.roundnut_xquat = self.data.body("RoundNut").xquat
        return h

    # Stock: self.data.site("RoundNut-8").xpos; the same view.
    def _get_pos_objects(self):
        return _handles(self).roundnut8_xpos

    # Stock: self.data.body("RoundNut").xquat; the same view.
    def _get_quat_objects(self):
        return _handles(self).roundnut_xquat

    # Stock: self.data.site(site_name).xpos.copy(); the same copy, from a cached view for "RoundNut".
    def _get_site_pos(self, site_name):
        if site_name == "RoundNut":
            return _handles(self).roundnut_site_xpos.copy()
        return self.data.site(site_name).xpos.copy()

    # Stock SawyerNutAssemblyEnvV3._reward_quat with np.linalg.norm -> _norm.
    @staticmethod
    def _reward_quat(obs):
        error = float(_norm(obs[7:11] - FastNutAssemblyEnvV3._IDEAL_QUAT))
        return max(1.0 - error / 0.4, 0.0)

    # Stock SawyerNutAssemblyEnvV3._reward_pos with np.linalg.norm -> _norm and tolerance ->
    # _tolerance (np.log stays np.log: numpy's log of a float64 need not equal math.log's).
    @staticmethod
    def _reward_pos(wrench_center, target_pos):
        pos_error = target_pos - wrench_center
        radius = _norm(pos_error[:2])
        aligned = radius < 0.02
        hooked = pos_error[2] > 0.0
        success = bool(aligned and hooked)
        threshold = 0.02 if success else 0.01
        target_height = 0.0
        if radius > threshold:
            target_height = 0.02 * np.log(radius - threshold) + 0.2
        pos_error[2] = target_height - wrench_center[2]
        a = 0.1
        b = 0.9
        lifted = wrench_center[2] > 0.02 or radius < threshold
        in_place = a * float(lifted) + b * _tolerance(
            float(_norm(pos_error * FastNutAssemblyEnvV3._POS_SCALE)), bounds=(0, 0.02), margin=0.4
        )
        return in_place, success

    def compute_reward(self, actions, obs):
        assert self._target_pos is not None, "`reset_model()` must be called before `compute_reward()`."
        if self.reward_function_version != "v2":
            return SawyerNutAssemblyEnvV3.compute_reward(self, actions, obs)
        hand = obs[:3]
        wrench = obs[4:7]
        wrench_center = self._get_site_pos("RoundNut")
        wrench_threshed = wrench.copy()
        threshold = SawyerNutAssemblyEnvV3.WRENCH_HANDLE_LENGTH / 2.0
        if abs(wrench[0] - hand[0]) < threshold:
            wrench_threshed[0] = hand[0]

        reward_quat = self._reward_quat(obs)
        reward_grab = self._gripper_caging_reward(
            actions, wrench_threshed, object_reach_radius=0.01, obj_radius=0.015,
            pad_success_thresh=0.02, xz_thresh=0.01, medium_density=True,
        )
        reward_in_place, success = self._reward_pos(wrench_center, self._target_pos)

        reward = (2.0 * reward_grab + 6.0 * reward_in_place) * reward_quat
        if success:
            reward = 10.0
        return (reward, reward_grab, reward_quat, reward_in_place, success)

    # Replaces SawyerXYZEnv._gripper_caging_reward (the base version, used by assembly): the stock
    # body with np.linalg.norm -> _norm, reward_utils.tolerance -> _tolerance, get_body_com ->
    # cached views; np.hstack((l, r)) of the two pads' y followed by elementwise np.abs(... - y)
    # is the same subtraction and abs on each scalar.
    def _gripper_caging_reward(self, action, obj_pos, obj_radius, pad_success_thresh,
                               object_reach_radius, xz_thresh, desired_gripper_effort=1.0,
                               high_density=False, medium_density=False):
        assert self.obj_init_pos is not None, (
            "`obj_init_pos` must be initialized before calling this function."
        )
        if high_density and medium_density:
            raise ValueError("Can only be either high_density or medium_density")
        h = _handles(self)
        pad_y_lr = (h.leftpad_xpos[1], h.rightpad_xpos[1])
        caging_lr = [
            _tolerance(
                abs(pad_y - obj_pos[1]),
                bounds=(obj_radius, pad_success_thresh),
                margin=abs(abs(pad_y - self.obj_init_pos[1]) - pad_success_thresh),
            )
            for pad_y in pad_y_lr
        ]
        caging_y = reward_utils.hamacher_product(*caging_lr)

        tcp = self.tcp_center
        xz = [0, 2]
        caging_xz_margin = _norm(self.obj_init_pos[xz] - self.init_tcp[xz])
        caging_xz_margin -= xz_thresh
        caging_xz = _tolerance(
            _norm(tcp[xz] - obj_pos[xz]), bounds=(0, xz_thresh), margin=caging_xz_margin
        )

        gripper_closed = min(max(0, action[-1]), desired_gripper_effort) / desired_gripper_effort

        caging = reward_utils.hamacher_product(caging_y, float(caging_xz))
        gripping = gripper_closed if caging > 0.97 else 0.0
        caging_and_gripping = reward_utils.hamacher_product(caging, gripping)

        if high_density:
            caging_and_gripping = (caging_and_gripping + caging) / 2
        if medium_density:
            tcp = self.tcp_center
            tcp_to_obj = _norm(obj_pos - tcp)
            tcp_to_obj_init = _norm(self.obj_init_pos - self.init_tcp)
            reach_margin = abs(tcp_to_obj_init - object_reach_radius)
            reach = _tolerance(tcp_to_obj, bounds=(0, object_reach_radius), margin=reach_margin)
            caging_and_gripping = (caging_and_gripping + float(reach)) / 2

        return caging_and_gripping


FAST_CLASSES = {
    "assembly-v3": FastNutAssemblyEnvV3,
    "button-press-v3": FastButtonPressEnvV3,
    "drawer-open-v3": FastDrawerOpenEnvV3,
    "plate-slide-v3": FastPlateSlideEnvV3,
    "sweep-into-v3": FastSweepIntoGoalEnvV3,
}


# --------------------------------------------------------------------------------------------
# The proof's preconditions: package versions and the source of every stock function replaced
# --------------------------------------------------------------------------------------------

# Library internals the replacements reproduce (their source, besides the versions above).
_HELPERS = {
    "metaworld.utils.reward_utils.tolerance": reward_utils.tolerance,
    "metaworld.utils.reward_utils._sigmoids": reward_utils._sigmoids,
    "numpy.linalg.norm": np.linalg.norm,
    "numpy.core.fromnumeric.clip": np.core.fromnumeric.clip,
    "numpy.core._methods._clip": np.core._methods._clip,
    "numpy.core.shape_base.hstack": np.core.shape_base.hstack,
}


def _unwrap(member):
    """The function behind a stock class member (a property's getter, a staticmethod's function,
    the function inside metaworld's ``assert_task_is_set`` decorator), and the decorator's inner
    function if there is one."""
    if isinstance(member, property):
        member = member.fget
    if isinstance(member, staticmethod):
        member = member.__func__
    if member.__qualname__.endswith("assert_task_is_set.<locals>.inner"):
        wrapped = next(c.cell_contents for c in member.__closure__ if callable(c.cell_contents))
        return wrapped, member
    return member, None


def stock_sources(task: str) -> dict[str, str]:
    """``{qualified name: source}`` of the stock code the fast class of ``task`` replaces: each
    member in its ``REPLACES``, as the stock task class resolves it, plus ``_HELPERS``."""
    stock = STOCK_CLASSES[task]
    sources = {}
    for name in FAST_CLASSES[task].REPLACES:
        member = inspect.getattr_static(stock, name)
        function, decorator = _unwrap(member)
        key = f"{function.__module__}.{function.__qualname__}"
        sources[key] = inspect.getsource(function)
        if decorator is not None:
            sources[f"{decorator.__module__}.{decorator.__qualname__}"] = inspect.getsource(decorator)
    for key, function in _HELPERS.items():
        sources[key] = inspect.getsource(function)
    return sources


def source_sha256(task: str) -> dict[str, str]:
    sources = stock_sources(task)
    return {key: hashlib.sha256(text.encode("utf-8")).hexdigest() for key, text in sources.items()}


# sha256 of the stock sources the fast path was proven against (metaworld 3.1.1, numpy 1.26.4).
PROVEN_SOURCE_SHA256 = {
    "gymnasium.envs.mujoco.mujoco_env.MujocoEnv._step_mujoco_simulation":
        "04a7e4f3d926707199a707f04fabe4df687d82c52d1e42e2fe0a43aa8c381777",
    "gymnasium.envs.mujoco.mujoco_env.MujocoEnv.do_simulation":
        "e74c4bf660b003c1e64af57ce498a999ac4fa2166b3bef245533058f25b22646",
    "gymnasium.envs.mujoco.mujoco_env.MujocoEnv.get_body_com":
        "a84eb7804d4f3763dbe19f2383086ce778a7b9668bf6e07d13264ddbf110c24b",
    "metaworld.envs.sawyer_assembly_peg_v3.SawyerNutAssemblyEnvV3._get_pos_objects":
        "a34509bd82dcc31190aeae7dcc9128f17528acc1e78ef3d37b156003ecf5753b",
    "metaworld.envs.sawyer_assembly_peg_v3.SawyerNutAssemblyEnvV3._get_quat_objects":
        "321a7072b568bfdc19eea2219e0aa8c1d051f8bbbc0bc29f4437e097e733a00c",
    "metaworld.envs.sawyer_assembly_peg_v3.SawyerNutAssemblyEnvV3._reward_pos":
        "75ba343f1b75b4f5ce078ead653cd45be220f57d133ef8cd1424d779208ec151",
    "metaworld.envs.sawyer_assembly_peg_v3.SawyerNutAssemblyEnvV3._reward_quat":
        "2028189a27c9379b49b82b05f3b8a52d90f999212556ffd3e86fdfa6ed624100",
    "metaworld.envs.sawyer_assembly_peg_v3.SawyerNutAssemblyEnvV3.compute_reward":
        "9d31ab798cd34a0e56c74b946aa6f34f7ff472243b3a85aa872215282d9d5542",
    "metaworld.envs.sawyer_button_press_v3.SawyerButtonPressEnvV3._get_pos_objects":
        "4999fbba837057abc19626c53bcb4fe74b46ef2593c44a5ac8aee7987a003bf8",
    "metaworld.envs.sawyer_button_press_v3.SawyerButtonPressEnvV3._get_quat_objects":
        "7953df46b55eb3a9c57fa3d3f11814a5b2dfdb52ed9d8a5989428476ee74b9c2",
    "metaworld.envs.sawyer_button_press_v3.SawyerButtonPressEnvV3.compute_reward":
        "8af5bd47bf833c19d320d129796b67eda8c4d22ad3c778f96ed4c3cf19254805",
    "metaworld.envs.sawyer_drawer_open_v3.SawyerDrawerOpenEnvV3._get_pos_objects":
        "5a69e306fd49de304657e3fca9bd130b50457e03764a906634acd5e11cf48123",
    "metaworld.envs.sawyer_drawer_open_v3.SawyerDrawerOpenEnvV3._get_quat_objects":
        "3fc970bec2160bee9acc65dfa7d41621ea642d3e2d04059748e375451d0d3660",
    "metaworld.envs.sawyer_drawer_open_v3.SawyerDrawerOpenEnvV3.compute_reward":
        "ad3b3c6072acd0771eb8819c2c375bca31557c015a63e1833ea57d228b025f5a",
    "metaworld.envs.sawyer_plate_slide_v3.SawyerPlateSlideEnvV3._get_pos_objects":
        "8e39618a6797f0243eff4e36a5843e3665aa1afe39abf4138d626e768ee2a771",
    "metaworld.envs.sawyer_plate_slide_v3.SawyerPlateSlideEnvV3._get_quat_objects":
        "67a4e1400506cddecfea35400595f93f8c8db303fb92157ee451d875077dbea6",
    "metaworld.envs.sawyer_plate_slide_v3.SawyerPlateSlideEnvV3.compute_reward":
        "79adab0b0170f0231779d98286769d4be82a4b63beb4990e4b9a8b0687fc683d",
    "metaworld.envs.sawyer_sweep_into_goal_v3.SawyerSweepIntoGoalEnvV3._get_pos_objects":
        "0b3732f4cd487b7a589b98a7b36a241cf475ee8077a19554341a15bed0a45278",
    "metaworld.envs.sawyer_sweep_into_goal_v3.SawyerSweepIntoGoalEnvV3._get_quat_objects":
        "aa7b73cdd3fe88718e59ad2c3cec4c63c68c8c9791f408c19ec6ab7b93844ec0",
    "metaworld.envs.sawyer_sweep_into_goal_v3.SawyerSweepIntoGoalEnvV3._gripper_caging_reward":
        "04034e56a2bff412ef73ba8ba2c61c319f08013678b1daab473c98b09369e42a",
    "metaworld.envs.sawyer_sweep_into_goal_v3.SawyerSweepIntoGoalEnvV3.compute_reward":
        "5a2090d8fb60bc9a5f02ba020c5947027faa099dfcdb0da5c80d2de749130b28",
    "metaworld.sawyer_xyz_env.SawyerMocapBase.get_endeff_pos":
        "7adff0ffe301e562ac5fc525681fb6f68f50762fbf1da2c0f7061cbb4c44c6a8",
    "metaworld.sawyer_xyz_env.SawyerMocapBase.tcp_center":
        "6dadb9f0cff41751bf48290f7cbcaa24d928daec1aecc0b2938cb18aaaf9d83d",
    "metaworld.sawyer_xyz_env.SawyerXYZEnv._Decorators.assert_task_is_set.<locals>.inner":
        "d1fba32bf9781a41747b8eaf48c4149c3708a8aaf577a9f444387f44ad6b4ec6",
    "metaworld.sawyer_xyz_env.SawyerXYZEnv._get_curr_obs_combined_no_goal":
        "8c45967bdc72e4ae04e9236eaf4336c2e11ef4e4f4ac012d38b11864455a98f9",
    "metaworld.sawyer_xyz_env.SawyerXYZEnv._get_obs":
        "6fb5a24d0a078cf83aeb8684bff737c99ee2a7089c9104a3463375214d581784",
    "metaworld.sawyer_xyz_env.SawyerXYZEnv._get_site_pos":
        "bb8caaacc5a314f801c847aa43bc5b06011b008dda0835726a1881e4897f47f8",
    "metaworld.sawyer_xyz_env.SawyerXYZEnv._gripper_caging_reward":
        "d8010bc6a8e477cdedeeaae28e15ab756665b4c81e4982b8941a36f510ca400d",
    "metaworld.sawyer_xyz_env.SawyerXYZEnv._set_pos_site":
        "82529403ebb92dd1edd1d5f6c2f2e6601aef48ba1dd634dc2b3cfbcd2dfad708",
    "metaworld.sawyer_xyz_env.SawyerXYZEnv.set_xyz_action":
        "0fc19d095c6b3c249cd06e4b2e9a1f79fe5c2b253400cf969a6dd037d716515e",
    "metaworld.sawyer_xyz_env.SawyerXYZEnv.step":
        "42574d779e01d2764b5be67314fedad5199ea2b0800a2b034456ddeb3a2fa2f6",
    "metaworld.sawyer_xyz_env.SawyerXYZEnv.touching_object":
        "b8e2c6f38fd9bb0c68d8bef7b19e841515141da727e32cb9847101cd21c1cb6d",
    "metaworld.utils.reward_utils._sigmoids":
        "beccb2487a844485b571e3b8d3d0af04425e5af6aed5c9817eb19751ae15e576",
    "metaworld.utils.reward_utils.tolerance":
        "6a4d52642ce136a8931d4bd903151b417ad3b5f60fcd76459ecb84e43aefc355",
    "numpy.core._methods._clip":
        "10d5933a696f9b5fa148a10ce6bd8f196cd2c615ebd8a019b649f317a046d8f6",
    "numpy.core.fromnumeric.clip":
        "66b85e2ea73b8a075bb436f94f0d9bff30ed7f0fe9b7b1166d03b7c0b8da8d8d",
    "numpy.core.shape_base.hstack":
        "9d5d100233daa803384917213a8727523f8a8c03200a66c6317893a296bd0f3c",
    "numpy.linalg.norm":
        "b03216a9fcd92b61e54d0e5813ed130bdbf66cb67df410a075fbdc75d1529762",
}


@lru_cache(maxsize=None)
def why_not_proven(task: str) -> str | None:
    """None if the fast path of ``task`` may be used here; otherwise the reason it may not."""
    if task not in FAST_CLASSES:
        return f"no fast path for {task!r}; supported: {', '.join(SUPPORTED_TASKS)}"
    for package, proven in PROVEN_VERSIONS.items():
        installed = version(package)
        if installed != proven:
            return f"{package} {installed} is installed; the fast path was proven on {proven}"
    try:
        hashes = source_sha256(task)
    except (OSError, TypeError) as error:  # e.g. sources not shipped
        return f"the stock sources cannot be read ({error})"
    for key, sha in hashes.items():
        if PROVEN_SOURCE_SHA256.get(key) != sha:
            return f"the stock source of {key} is not the one the fast path was proven against"
    return None


def is_accelerated(env) -> bool:
    return isinstance(env, FastSawyerXYZEnv)


def accelerate(env: SawyerXYZEnv, task: str | None = None) -> bool:
    """Switch a stock env of a supported task to its fast class, in place; True if it was.

    Envs of other tasks stay stock. A supported task's env also stays stock, with a warning (once
    per reason), when the installed packages or stock sources are not the proven ones, or the env
    is not exactly the stock class with MetaWorld's two gripper actuators. (The v1 reward, not
    the default, is computed by the stock code.)
    """
    if is_accelerated(env):
        return True
    task = task or next((t for t, cls in STOCK_CLASSES.items() if type(env) is cls), None)
    if task not in STOCK_CLASSES:
        return False
    if type(env) is not STOCK_CLASSES[task]:
        reason = f"{type(env).__name__} is not {STOCK_CLASSES[task].__name__}"
    elif env.model.nu != 2:
        reason = f"the model has {env.model.nu} actuators, the fast step assumes 2"
    else:
        reason = why_not_proven(task)
    if reason is not None:
        _warn_once(f"ipl.envs.fast_metaworld: {task} uses stock MetaWorld: {reason}")
        return False
    env.__class__ = FAST_CLASSES[task]
    env._fast_handles = env._make_handles()
    return True


@lru_cache(maxsize=None)
def _warn_once(message: str) -> None:
    warnings.warn(message, RuntimeWarning, stacklevel=3)
