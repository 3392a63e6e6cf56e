"""Performance benchmark: every number measured in ONE run on this machine and printed as ratios.

    python bench/run.py                 # ~5 minutes on 2 idle cores; writes results/bench/
    python bench/run.py --repeats 30    # shorter

Measures
  1. ms per seed-step of every method's update: K separate fp32 runs one after another (the naive
     loop), the same K runs as one fp32 ensemble, and as one bf16 ensemble (AMX);
  2. the fraction of the fp32 and of the bf16 matmul rate (a batched matmul of the update's
     dominant shape, timed in the same run) each update reaches, from FLOPs counted by torch;
  3. evaluation env-steps per second, median of 5 repeats per task: the evaluator (pooled
     simulators, batched policy call, metaworld's fast path) vs a bare loop of stock env.step;
  4. projected CPU-hours of paper-scale Table 6 and Table 2 from those rates and the early-stop
     fraction the published runs' evaluations measured: naive, fp32 ensemble, bf16 ensemble;
  5. peak resident memory of one real training job (a subprocess of ``python -m ipl train``);
  6. where an update's time goes (torch.profiler: matmuls, Adam, dtype casts, ReLU, other), per
     network and precision, and each of the performance issue's targets: met, or missed by what factor;
  7. ms per step of one 3x256 run's fp32 update on one and on two torch threads (what
     ``--config threads=2`` buys a job one core cannot finish in time); ``--threads-only`` measures
     just this and prints it, writing nothing.
Writes results/bench/bench.json (everything) and results/bench/summary.json (the headline ratios).
Run it on an otherwise idle machine: the ratios compare numbers measured side by side, but a busy
machine makes both sides noisy.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import torch
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ipl.algos import make_agent  # noqa: E402
from ipl.config import build_run_config  # noqa: E402
from ipl.data.metaworld_offline import generate_metaworld_dataset  # noqa: E402
from ipl.data.windows import PreferenceWindowSampler  # noqa: E402
from ipl.envs.metaworld import make_env, set_configuration, eval_configurations  # noqa: E402
from ipl.networks import compute_precision  # noqa: E402
from ipl.evaluation import MetaWorldEvaluator  # noqa: E402
from ipl.plan import experiment_runs  # noqa: E402
from ipl.train import load_preference_data  # noqa: E402
from ipl.utils import atomic_write_text, machine_info, package_versions  # noqa: E402

TABLE6_TASKS = ["button-press-v3", "drawer-open-v3", "sweep-into-v3", "plate-slide-v3"]
TABLE2_TASKS = ["assembly-v3", *TABLE6_TASKS]


def timed(fn, repeats: int) -> float:
    """Median seconds of ``fn()`` over ``repeats`` calls (after two warm-up calls)."""
    fn(), fn()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return float(np.median(samples))


def matmul_rates(hidden: int, members: int, rows: int, repeats: int) -> dict[str, float]:
    """GFLOP/s of the update's dominant matmul, a batched (members, rows, hidden) @ (hidden, hidden),
    in fp32 and in bf16 (the CPU's AMX units), timed side by side."""
    a, b = torch.randn(members, rows, hidden), torch.randn(members, hidden, hidden)
    rates = {}
    for precision, dtype in (("fp32", torch.float32), ("bf16", torch.bfloat16)):
        x, y = a.to(dtype), b.to(dtype)
        seconds = timed(lambda: [torch.bmm(x, y) for _ in range(20)], repeats) / 20
        rates[precision] = 2 * members * rows * hidden * hidden / seconds / 1e9
    return rates


def update_flops(config: dict, segments) -> int:
    """FLOPs of one run's update (torch's FlopCounterMode)."""
    from torch.utils.flop_counter import FlopCounterMode

    agent = make_agent(config, 39, 4, [1])
    batch = PreferenceWindowSampler([segments], 16, 16, [1]).sample()
    counter = FlopCounterMode(display=False)
    with counter:
        agent.update(batch, 0)
    return counter.get_total_flops()


def update_rates(dataset: Path, method: str, hidden: list[int], members: int, repeats: int) -> dict:
    """ms per seed-step of one method: K separate fp32 runs one after another (the naive loop), the
    same K runs as one fp32 ensemble and as one bf16 ensemble; and the fraction of the fp32 and of
    the bf16 matmul rate each reaches."""
    config = build_run_config("metaworld", method, task="button-press-v3", dataset=dataset, seed=1,
                              overrides={"network": {"hidden": hidden}})
    _, segments = load_preference_data(config)
    seeds = list(range(1, members + 1))
    separate = [make_agent(config, 39, 4, [s]) for s in seeds]
    separate_samplers = [PreferenceWindowSampler([segments], 16, 16, [s]) for s in seeds]
    batched = {p: make_agent(config, 39, 4, seeds) for p in ("fp32", "bf16")}
    batched_sampler = PreferenceWindowSampler([segments] * members, 16, 16, seeds)
    step = {"i": 0}

    def naive():
        for agent, sampler in zip(separate, separate_samplers):
            agent.update(sampler.sample(), step["i"])
        step["i"] += 1

    def ensemble(precision):
        def run():
            with compute_precision(precision):
                batched[precision].update(batched_sampler.sample(), step["i"])
            step["i"] += 1
        return run

    seconds = {"naive": timed(naive, repeats), "fp32": timed(ensemble("fp32"), repeats),
               "bf16": timed(ensemble("bf16"), repeats)}
    flops = update_flops(config, segments)
    # The first hidden layer's shape: 2 critics x K runs, 480 window transitions.
    rates = matmul_rates(hidden[0], 2 * members, 480, max(5, repeats // 4))
    achieved = {p: flops * members / seconds[p] / 1e9 for p in ("fp32", "bf16")}
    return {
        "method": method, "arch": f"{len(hidden)}x{hidden[0]}", "members": members,
        "naive_ms_per_seed_step": 1000 * seconds["naive"] / members,
        "ensemble_ms_per_seed_step": 1000 * seconds["fp32"] / members,
        "ensemble_bf16_ms_per_seed_step": 1000 * seconds["bf16"] / members,
        "speedup": seconds["naive"] / seconds["fp32"],
        "bf16_speedup_vs_fp32_ensemble": seconds["fp32"] / seconds["bf16"],
        "update_flops_per_seed_step": flops,
        "achieved_gflops_per_s": achieved,
        "matmul_gflops_per_s": rates,
        "fraction_of_fp32_matmul_rate": {p: achieved[p] / rates["fp32"] for p in achieved},
        "fraction_of_bf16_matmul_rate": {p: achieved[p] / rates["bf16"] for p in achieved},
    }


def thread_scaling(dataset: Path, method: str, hidden: list[int], repeats: int, max_threads: int = 2,
                   query_size: int = 500) -> dict:
    """ms per step of ONE run's fp32 update on 1..max_threads torch threads, timed in two interleaved
    rounds so that drift in the machine's load hits every thread count alike."""
    config = build_run_config("metaworld", method, task="button-press-v3", dataset=dataset, seed=1,
                              overrides={"network": {"hidden": hidden}, "data": {"query_size": query_size}})
    _, segments = load_preference_data(config)
    agent = make_agent(config, 39, 4, [1])
    sampler = PreferenceWindowSampler([segments], 16, 16, [1])
    step = {"i": 0}

    def update():
        agent.update(sampler.sample(), step["i"])
        step["i"] += 1

    seconds: dict[int, list[float]] = {t: [] for t in range(1, max_threads + 1)}
    try:
        for _ in range(2):
            for threads in seconds:
                torch.set_num_threads(threads)
                seconds[threads].append(timed(update, repeats))
    finally:
        torch.set_num_threads(1)
    ms = {t: 1000 * float(np.median(s)) for t, s in seconds.items()}
    return {"method": method, "arch": f"{len(hidden)}x{hidden[0]}",
            "ms_per_step": {str(t): v for t, v in ms.items()},
            "speedup_vs_one_thread": {str(t): ms[1] / v for t, v in ms.items()}}


def print_thread_scaling(dataset: Path, repeats: int) -> list[dict]:
    rows = []
    for method in ("ipl_iql", "mr_iql"):
        row = thread_scaling(dataset, method, [256, 256, 256], repeats)
        rows.append(row)
        print(f"threads {method:9s} {row['arch']}: " + ", ".join(
            f"{t} thread(s) {ms:.1f} ms/step ({row['speedup_vs_one_thread'][t]:.2f}x)" for t, ms in row["ms_per_step"].items()),
            flush=True)
    return rows


# Where an update's time goes: torch.profiler's self time per op, in the groups the targets turn on.
PROFILE_GROUPS = {
    "matmul": {"aten::mm", "aten::addmm", "aten::bmm", "aten::baddbmm", "aten::matmul"},
    "dtype_casts_and_copies": {"aten::copy_", "aten::_to_copy", "aten::to", "ToCopyBackward0"},
    "relu_forward_backward": {"aten::relu", "aten::clamp_min", "aten::threshold_backward", "ReluBackward0"},
}


def profile_group(name: str, scopes: list[str]) -> str:
    """The group of one profiled op: the optimiser's whole step (and zero_grad) is one group, since
    the update code cannot change what Adam does inside it; the others by op name."""
    if any(scope.startswith("Optimizer.") for scope in scopes) or name.startswith("Optimizer."):
        return "adam_step"
    for group, names in PROFILE_GROUPS.items():
        if name in names:
            return group
    return "other"


def update_profile(dataset: Path, method: str, hidden: list[int], members: int, precision: str, updates: int,
                   query_size: int = 500) -> dict:
    """Fractions of one ensemble update's CPU time per group (matmuls, Adam, casts, ReLU, other) and
    the ops that take most of it, from torch.profiler's self time over ``updates`` updates."""
    from torch.profiler import ProfilerActivity, profile

    config = build_run_config("metaworld", method, task="button-press-v3", dataset=dataset, seed=1,
                              overrides={"network": {"hidden": hidden}, "data": {"query_size": query_size}})
    _, segments = load_preference_data(config)
    seeds = list(range(1, members + 1))
    agent = make_agent(config, 39, 4, seeds)
    sampler = PreferenceWindowSampler([segments] * members, 16, 16, seeds)
    for i in range(3):  # warm-up: the first updates allocate Adam's state
        with compute_precision(precision):
            agent.update(sampler.sample(), i)
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        for i in range(updates):
            with compute_precision(precision):
                agent.update(sampler.sample(), 3 + i)
    groups: dict[str, float] = {}
    ops: dict[str, float] = {}
    for event in prof.events():
        scopes, parent = [], event.cpu_parent
        while parent is not None:
            scopes.append(parent.name)
            parent = parent.cpu_parent
        group = profile_group(event.name, scopes)
        groups[group] = groups.get(group, 0.0) + event.self_cpu_time_total
        ops[event.name] = ops.get(event.name, 0.0) + event.self_cpu_time_total
    total = sum(groups.values()) or 1.0
    top = sorted(ops.items(), key=lambda kv: -kv[1])[:8]
    return {"method": method, "arch": f"{len(hidden)}x{hidden[0]}", "members": members, "precision": precision,
            "updates_profiled": updates,
            "fraction_by_group": {g: groups.get(g, 0.0) / total for g in (*PROFILE_GROUPS, "adam_step", "other")},
            "top_ops": [{"op": name, "fraction": t / total} for name, t in top]}


# The targets, each with the summary key it is judged on and the direction that meets it.
TARGETS = {
    "table6_paper_cpu_hours": ("<=", 16.0),
    "table2_paper_cpu_hours": ("<=", 90.0),
    "small_net_ensemble_speedup_vs_naive": (">=", 4.0),
    "ipl_iql_3x256_speedup_vs_fp32_ensemble": (">=", 3.5),
    "evaluator_speedup_vs_stock_env_step": (">=", 1.0),  # not slower on any task; sweep-into ≥ 1.5 separately
    "peak_rss_mb": ("<=", 1024.0),
}


def target_report(summary: dict, sweep_into_evaluator_speedup: float) -> dict:
    """Each target against its measurement: met or not, and by what factor it is missed (>1 = missed,
    measured / target for a ceiling, target / measured for a floor)."""
    checks = {key: (op, bound, summary[key]) for key, (op, bound) in TARGETS.items()}
    checks["evaluator_speedup_on_sweep_into"] = (">=", 1.5, sweep_into_evaluator_speedup)
    out = {}
    for key, (op, bound, measured) in checks.items():
        factor = measured / bound if op == "<=" else bound / measured
        out[key] = {"target": f"{'≤' if op == '<=' else '≥'} {bound:g}", "measured": measured, "met": factor <= 1.0,
                    "missed_by_factor": max(1.0, factor)}
    return out


def evaluation_rate(task: str, episodes: int, steps: int, repeats: int = 5) -> dict:
    """Env steps per second, the median of ``repeats``: the evaluator as training uses it (pooled
    simulators, one batched policy call per step, metaworld's fast path where proven) against a bare
    loop of stock metaworld ``env.step`` replaying the same actions, and the naive evaluation loop
    (one episode at a time, one policy call per step, stock envs)."""
    weights = torch.randn(1, 39, 4, generator=torch.Generator().manual_seed(0)) * 0.1
    recorded = []

    def policy(obs):
        actions = torch.tanh(torch.bmm(obs, weights.expand(obs.shape[0], -1, -1)))
        recorded.append(actions[0].numpy().astype(np.float64).clip(-1, 1))
        return actions

    # One wave holds every episode, so recorded[t][e] is episode e's action at step t.
    evaluator = MetaWorldEvaluator(task, seed=0, episodes=episodes, runs=1, max_episode_steps=steps, max_envs=episodes)
    evaluator.evaluate(policy)  # warm-up
    stock = [make_env(task, fast=False) for _ in range(episodes)]
    for env, configuration in zip(stock, eval_configurations(task, 0, episodes)):
        set_configuration(env, configuration)
    rates = {"evaluator": [], "stock": [], "naive": []}
    for _ in range(repeats):
        recorded.clear()
        start = time.perf_counter()
        result = evaluator.evaluate(policy)
        rates["evaluator"].append(result.env_steps / (time.perf_counter() - start))
        # The bare loop replays exactly those actions, so both sides simulate the same physics.
        start = time.perf_counter()
        for e, env in enumerate(stock):
            env.reset()
            for t in range(steps):
                env.step(recorded[t][e])
        rates["stock"].append(episodes * steps / (time.perf_counter() - start))
        start = time.perf_counter()
        for env in stock:
            obs, _ = env.reset()
            for _ in range(steps):
                with torch.no_grad():
                    act = policy(torch.as_tensor(obs, dtype=torch.float32).reshape(1, 1, -1))
                obs, *_ = env.step(act.reshape(-1).numpy().astype(np.float64))
        rates["naive"].append(episodes * steps / (time.perf_counter() - start))
    evaluator.close()
    median = {k: float(np.median(v)) for k, v in rates.items()}
    return {"task": task, "repeats": repeats, "evaluator_env_steps_per_s": median["evaluator"],
            "stock_env_steps_per_s": median["stock"], "naive_eval_env_steps_per_s": median["naive"],
            "evaluator_speedup_vs_stock_env_step": median["evaluator"] / median["stock"]}


def peak_memory(dataset: Path, out_dir: Path) -> dict:
    """Peak RSS of one real paper-config training job (3x256 IPL-IQL, 20 evaluation episodes) on
    a paper-scale dataset (400 episodes x 500 steps)."""
    command = [sys.executable, "-m", "ipl", "train", "--method", "ipl_iql", "--task", "button-press-v3",
               "--dataset", str(dataset), "--seed", "1", "--out", str(out_dir), "--no-progress",
               "--set", "schedule.steps=200", "--set", "schedule.eval_every=200", "--set", "eval.max_episode_steps=50"]
    subprocess.run(command, check=True, capture_output=True)
    meta = json.loads((out_dir / "meta.json").read_text())  # the job records its own peak RSS
    return {"job": "ipl_iql 3x256, 20 eval episodes", "peak_rss_mb": meta["peak_rss_mb"]}


def early_stop_fractions(runs_root: Path) -> dict[tuple[str, str], float]:
    """Env steps the published runs' evaluations took, as a fraction of full-length episodes, per
    (task, method): what ending episodes at the first success saves. The paper scale's own runs are the
    measurement where published; the quick scale's policies succeed less often than after 200k steps,
    so a quick-scale fraction errs on the costly side."""
    fractions: dict[tuple[str, str], list[float]] = {}
    for meta_path in sorted(runs_root.glob("*/*/*/*/q*/seed*/meta.json")):
        meta = json.loads(meta_path.read_text())
        config = yaml.safe_load((meta_path.parent / "config.yaml").read_text())
        if not meta.get("eval_stop_on_success") or not meta.get("eval_env_steps"):
            continue
        schedule = config["schedule"]
        full = ((schedule["steps"] // schedule["eval_every"] + 1) * schedule["eval_episodes"]
                * config["eval"].get("max_episode_steps", 500) * meta.get("ensemble_members", 1))
        fractions.setdefault((meta["task"], meta["method"]), []).append(min(1.0, meta["eval_env_steps"] / full))
    return {key: float(np.mean(values)) for key, values in fractions.items()}


def projections(updates: list[dict], evals: dict[str, dict], fractions: dict) -> dict:
    """Paper-scale CPU-hours of Table 6 and Table 2 per setting: updates at the measured per-seed-step
    costs (naive fp32 loop, fp32 ensemble, bf16 ensemble), evaluation (81 evaluations x 20 episodes x
    up to 500 steps per run) at the measured env-step rates: the naive loop at full length on stock
    metaworld, ours with the evaluator and the measured early-stop fraction (1 where none was measured)."""
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    by_key = {(u["method"], u["arch"]): u for u in updates}
    eval_steps_per_run = (200_000 // 2500 + 1) * 20 * 500
    out = {}
    for table in ("table6", "table2"):
        totals = {"naive": 0.0, "fp32": 0.0, "bf16": 0.0}
        missing = set()
        for run in experiment_runs(config, table, "paper"):
            rate = by_key.get((run.method, run.arch))
            if rate is None:
                missing.add(f"{run.method} {run.arch}")
                continue
            env = evals.get(run.task) or next(iter(evals.values()))
            ours_eval = eval_steps_per_run * fractions.get((run.task, run.method), 1.0) / env["evaluator_env_steps_per_s"]
            totals["naive"] += 200_000 * rate["naive_ms_per_seed_step"] / 1000 + eval_steps_per_run / env["stock_env_steps_per_s"]
            totals["fp32"] += 200_000 * rate["ensemble_ms_per_seed_step"] / 1000 + ours_eval
            totals["bf16"] += 200_000 * rate["ensemble_bf16_ms_per_seed_step"] / 1000 + ours_eval
        out[table] = {f"{k}_cpu_hours": v / 3600 for k, v in totals.items()}
        out[table]["not_counted"] = sorted(missing)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=60)
    paper_group = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["scales"]["paper"]["group_size"]
    parser.add_argument("--members", type=int, default=paper_group,
                        help="runs per batched ensemble, as a paper-scale job trains them (config: scales.paper.group_size)")
    parser.add_argument("--members-wide", type=int, default=20,
                        help="a wider ensemble also timed for the small nets (Table 6: 5 seeds x 4 query sizes)")
    parser.add_argument("--out", default=str(ROOT / "results" / "bench"))
    parser.add_argument("--dataset", default=None,
                        help="a paper-scale MetaWorld dataset to reuse (default: generate one, ~3 minutes)")
    parser.add_argument("--eval-repeats", type=int, default=5, help="repeats per task of the evaluation rates")
    parser.add_argument("--profile-updates", type=int, default=30,
                        help="updates profiled per small-net setting (3x256: a fifth of it)")
    parser.add_argument("--threads-only", action="store_true",
                        help="only time one 3x256 run's update on one and two threads; print, write nothing")
    args = parser.parse_args()
    torch.set_num_threads(1)
    if args.threads_only:
        with tempfile.TemporaryDirectory() as tmp:
            dataset = Path(args.dataset) if args.dataset else generate_metaworld_dataset(
                "button-press-v3", 0, Path(tmp) / "bench.h5", episodes_per_block=100, episode_length=500,
                pool_size=10000, progress=False)
            print_thread_scaling(dataset, max(5, args.repeats // 2))
        return

    with tempfile.TemporaryDirectory() as tmp:
        # A paper-scale dataset (~3 minutes), so the memory figure is the real job's.
        dataset = Path(args.dataset) if args.dataset else generate_metaworld_dataset(
            "button-press-v3", 0, Path(tmp) / "bench.h5", episodes_per_block=100, episode_length=500,
            pool_size=10000, progress=False)
        updates, updates_wide = [], []  # at the paper jobs' ensemble size; small nets also at a wider one
        for method, hidden in (("ipl_awac", [64, 64]), ("mr_iql", [64, 64]), ("mr_iql", [35, 35]),
                               ("ipl_iql", [256, 256, 256]), ("mr_iql", [256, 256, 256])):
            small = hidden[0] < 256
            repeats = args.repeats if small else max(5, args.repeats // 4)
            for members, rows in [(args.members, updates)] + ([(args.members_wide, updates_wide)] if small else []):
                u = update_rates(dataset, method, hidden, members, repeats)
                rows.append(u)
                print(f"update {method:9s} {u['arch']:6s} (K={members}): naive {u['naive_ms_per_seed_step']:.2f}, "
                      f"fp32 ensemble {u['ensemble_ms_per_seed_step']:.2f} ({u['speedup']:.2f}x naive), bf16 ensemble "
                      f"{u['ensemble_bf16_ms_per_seed_step']:.2f} ms/seed-step ({u['bf16_speedup_vs_fp32_ensemble']:.2f}x fp32); "
                      f"{u['fraction_of_fp32_matmul_rate']['fp32']:.0%} of the fp32 and "
                      f"{u['fraction_of_bf16_matmul_rate']['bf16']:.0%} of the bf16 matmul rate", flush=True)
        threads = print_thread_scaling(dataset, max(5, args.repeats // 2))
        evals = {}
        for task in TABLE2_TASKS:
            evals[task] = evaluation_rate(task, episodes=20, steps=100, repeats=args.eval_repeats)
            e = evals[task]
            print(f"evaluation {task}: evaluator {e['evaluator_env_steps_per_s']:.0f} vs stock env.step "
                  f"{e['stock_env_steps_per_s']:.0f} env-steps/s ({e['evaluator_speedup_vs_stock_env_step']:.2f}x)", flush=True)
        # Paper-scale runs' own evaluations where published (the protocol projected), else the quick scale's.
        quick_fractions = early_stop_fractions(ROOT / "results" / "runs" / "quick")
        paper_fractions = early_stop_fractions(ROOT / "results" / "runs" / "paper")
        fractions = {**quick_fractions, **paper_fractions}
        projected = projections(updates, evals, fractions)
        for table, p in projected.items():
            print(f"paper-scale {table}: naive {p['naive_cpu_hours']:.0f}, fp32 ensemble {p['fp32_cpu_hours']:.0f}, "
                  f"bf16 ensemble {p['bf16_cpu_hours']:.0f} CPU-hours", flush=True)
        memory = peak_memory(dataset, Path(tmp) / "run")
        print(f"peak RSS of one training job: {memory['peak_rss_mb']:.0f} MB", flush=True)
        profiles = []
        for method, hidden in (("ipl_awac", [64, 64]), ("mr_iql", [64, 64]), ("ipl_iql", [256, 256, 256])):
            for precision in ("fp32", "bf16"):
                prof = update_profile(dataset, method, hidden, args.members, precision,
                                      updates=args.profile_updates if hidden[0] < 256 else max(3, args.profile_updates // 5))
                profiles.append(prof)
                shares = ", ".join(f"{g} {f:.0%}" for g, f in prof["fraction_by_group"].items())
                print(f"profile {method:9s} {prof['arch']:6s} {precision}: {shares}", flush=True)

    default_precision = yaml.safe_load((ROOT / "ipl/configs/metaworld.yaml").read_text())["common"]["network"]["precision"]
    by_key = {(u["method"], u["arch"]): u for u in updates}
    small_keys = (("ipl_awac", "2x64"), ("mr_iql", "2x64"), ("mr_iql", "2x35"))
    small = [by_key[k]["speedup"] for k in small_keys]  # at the ensemble size the paper jobs train
    summary = {
        # With the suite's defaults: ensembles, early-stopped evaluation, the default precision.
        "table6_paper_cpu_hours": projected["table6"][f"{default_precision}_cpu_hours"],
        "table2_paper_cpu_hours": projected["table2"][f"{default_precision}_cpu_hours"],
        "small_net_ensemble_speedup_vs_naive": min(small),
        "ipl_iql_3x256_speedup_vs_fp32_ensemble": by_key[("ipl_iql", "3x256")]["bf16_speedup_vs_fp32_ensemble"],
        "evaluator_speedup_vs_stock_env_step": min(evals[t]["evaluator_speedup_vs_stock_env_step"] for t in TABLE2_TASKS),
        "peak_rss_mb": memory["peak_rss_mb"],
    }
    targets = target_report(summary, evals["sweep-into-v3"]["evaluator_speedup_vs_stock_env_step"])
    for key, t in targets.items():
        state = "met" if t["met"] else f"missed by {t['missed_by_factor']:.2f}x"
        print(f"target {key} {t['target']}: measured {t['measured']:.2f}, {state}")
    report = {
        "measured_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        # The CPU's family and model too: the cost command tells a projection from another CPU apart.
        "machine": {**machine_info(), "torch_threads": 1, "load_average_at_end": os.getloadavg()},
        "versions": package_versions(), "default_precision": default_precision,
        "members": {"paper_jobs": args.members, "small_nets_wide": args.members_wide}, "updates": updates,
        "updates_wide": updates_wide,
        "small_net_ensemble_speedup_vs_naive_wide": min(u["speedup"] for u in updates_wide),
        "evaluation": evals, "early_stop_fraction": {f"{t} {m}": f for (t, m), f in sorted(fractions.items())},
        "early_stop_fraction_scale": {f"{t} {m}": "paper" if (t, m) in paper_fractions else "quick"
                                      for (t, m) in sorted(fractions)},
        "projected_paper_scale": projected, "memory": memory, "profile": profiles, "threads": threads,
        "targets": targets,
        "summary": summary,
    }
    out = Path(args.out)
    atomic_write_text(out / "bench.json", json.dumps(report, indent=2) + "\n")
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary, indent=2))
    print(f"wrote {out / 'bench.json'} and {out / 'summary.json'}")


if __name__ == "__main__":
    main()
