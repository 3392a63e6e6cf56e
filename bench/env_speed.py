"""Stock vs fast MetaWorld ``env.step`` rate per task, measured side by side in one run.

    python bench/env_speed.py                          # the Table 2 tasks, ~1 minute
    python bench/env_speed.py --tasks sweep-into-v3 --steps 1000 --repeats 9 --json out.json

``env_speedups(tasks, steps, repeats)`` (importable, e.g. by bench/run.py) returns, per task, the
env-steps per second of stock metaworld and of the fast path (``ipl.envs.fast_metaworld``), each
the median of ``repeats`` runs of the same workload, and the speedup, the median of the repeats'
paired ratios. The two envs replay the same actions from the same configurations, alternately
first within each repeat, so slow phases of a busy machine hit both. Only ``env.step`` is timed
(not ``reset``). For scale, ``physics_steps_per_s`` is MuJoCo alone on the same actions
(``mj_step`` + ``mj_rnePostConstraint`` + ``mj_forward``: the floor of either path).

Workload per repeat: one episode of the scripted expert's actions plus noise (recorded once on a
stock env, then replayed) and one episode of uniform random actions, ``steps // 2`` steps each,
from the task's first two evaluation configurations. ``identical`` checks that both paths returned
the same last observations and summed rewards (the proof is tests/test_fast_metaworld.py).
"""

from __future__ import annotations

import argparse
import gc
import json
import statistics
import sys
import time
import warnings
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ipl.envs.fast_metaworld import is_accelerated  # noqa: E402
from ipl.envs.metaworld import (  # noqa: E402
    eval_configurations,
    goal_observation,
    make_env,
    scripted_policy,
    set_configuration,
)

TABLE2_TASKS = ("assembly-v3", "button-press-v3", "drawer-open-v3", "sweep-into-v3", "plate-slide-v3")


def _workload(task: str, steps: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """[(configuration, actions (n, 4))]: a noisy-expert episode and a random-action episode."""
    rng = np.random.default_rng(seed)
    configurations = eval_configurations(task, seed, 2)
    n = max(1, steps // 2)
    env, policy = make_env(task), scripted_policy(task)
    set_configuration(env, configurations[0])
    obs, _ = env.reset()
    expert = np.empty((n, 4))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the experts' dtype warnings
        for t in range(n):
            expert[t] = np.clip(policy.get_action(goal_observation(env, obs)) + rng.normal(0.0, 0.3, 4), -1, 1)
            obs = env.step(expert[t])[0]
    env.close()
    return [(configurations[0], expert), (configurations[1], rng.uniform(-1.0, 1.0, size=(n, 4)))]


def _run_env(env, workload) -> tuple[float, list]:
    """Seconds spent in env.step over the workload, and (last obs, summed reward) per episode."""
    seconds, outcome = 0.0, []
    for configuration, actions in workload:
        set_configuration(env, configuration)
        env.reset()
        total = 0.0
        start = time.perf_counter()
        for action in actions:
            obs, reward, _, _, _ = env.step(action)
            total += reward
        seconds += time.perf_counter() - start
        outcome.append((obs, total))
    return seconds, outcome


def _run_physics(env, workload) -> float:
    """Seconds of MuJoCo alone for the same actions (mocap and gripper set as env.step sets them)."""
    seconds = 0.0
    model, data = env.model, env.data
    for configuration, actions in workload:
        set_configuration(env, configuration)
        env.reset()
        deltas = np.clip(actions[:, :3], -1, 1) * env.action_scale
        start = time.perf_counter()
        for action, delta in zip(actions, deltas):
            data.mocap_pos[0] = np.clip(data.mocap_pos[0] + delta, env.mocap_low, env.mocap_high)
            data.ctrl[:] = (action[3], -action[3])
            mujoco.mj_step(model, data, nstep=env.frame_skip)
            mujoco.mj_rnePostConstraint(model, data)
            mujoco.mj_forward(model, data)
        seconds += time.perf_counter() - start
    return seconds


def env_speedups(tasks=TABLE2_TASKS, steps: int = 500, repeats: int = 5, seed: int = 0) -> dict:
    """``{task: {stock_steps_per_s, fast_steps_per_s, speedup, physics_steps_per_s, ...}}``; each
    rate the median of ``repeats`` (>= 5 recommended), the speedup the median paired ratio."""
    results = {}
    for task in tasks:
        workload = _workload(task, steps, seed)
        n_steps = sum(len(actions) for _, actions in workload)
        stock, fast, physics = make_env(task), make_env(task, fast=True), make_env(task)
        for env in (stock, fast):  # warm-up
            _run_env(env, workload[:1])
        stock_s, fast_s, physics_s, identical = [], [], [], True
        gc_was_enabled = gc.isenabled()
        gc.disable()
        try:
            for r in range(repeats):
                order = (stock, fast) if r % 2 == 0 else (fast, stock)
                runs = {id(env): _run_env(env, workload) for env in order}
                stock_s.append(runs[id(stock)][0])
                fast_s.append(runs[id(fast)][0])
                for (obs_a, total_a), (obs_b, total_b) in zip(runs[id(stock)][1], runs[id(fast)][1]):
                    identical &= bool(np.array_equal(obs_a, obs_b) and total_a == total_b)
                physics_s.append(_run_physics(physics, workload))
        finally:
            if gc_was_enabled:
                gc.enable()
        results[task] = {
            "stock_steps_per_s": n_steps / statistics.median(stock_s),
            "fast_steps_per_s": n_steps / statistics.median(fast_s),
            "speedup": statistics.median(s / f for s, f in zip(stock_s, fast_s)),
            "physics_steps_per_s": n_steps / statistics.median(physics_s),
            "stock_steps_per_s_repeats": [n_steps / s for s in stock_s],
            "fast_steps_per_s_repeats": [n_steps / s for s in fast_s],
            "steps_per_repeat": n_steps, "repeats": repeats,
            "fast_path_used": is_accelerated(fast), "identical": identical,
        }
        for env in (stock, fast, physics):
            env.close()
    return results


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tasks", nargs="+", default=list(TABLE2_TASKS))
    parser.add_argument("--steps", type=int, default=500, help="env steps per repeat (half expert, half random)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args(argv)
    results = env_speedups(args.tasks, args.steps, args.repeats)
    print(f"{'task':18s} {'stock/s':>9s} {'fast/s':>9s} {'speedup':>8s} {'physics/s':>10s}  identical")
    for task, r in results.items():
        print(f"{task:18s} {r['stock_steps_per_s']:9.0f} {r['fast_steps_per_s']:9.0f} {r['speedup']:7.2f}x"
              f" {r['physics_steps_per_s']:10.0f}  {r['identical'] and r['fast_path_used']}")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
