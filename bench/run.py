"""Performance benchmark: every number measured in ONE run on this machine and printed as ratios.

    python bench/run.py                 # ~5 minutes on 2 idle cores; writes results/bench/
    python bench/run.py --repeats 30    # shorter

Measures
  1. seed-steps per second of the update: K separate runs stepped one after another (the naive
     loop) vs the same K runs as one batched ensemble, for 2x64 and 3x256 networks;
  2. the 3x256 IPL-IQL update's achieved FLOP rate (FLOPs counted by torch's FlopCounterMode) vs a
     plain matmul of the update's dominant shape, timed in the same run;
  3. evaluation env-steps per second (the evaluator, batched policy call) vs a bare env.step loop
     over the same simulators;
  4. projected CPU-hours of paper-scale Table 6 and Table 2 from those rates, naive vs ours;
  5. peak resident memory of one real training job (a subprocess of ``python -m ipl train``).
Run it on an otherwise idle machine: the ratios compare numbers measured side by side, but a busy
machine makes both sides noisy.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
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
from ipl.evaluation import MetaWorldEvaluator  # noqa: E402
from ipl.plan import experiment_runs  # noqa: E402
from ipl.train import load_preference_data  # noqa: E402
from ipl.utils import atomic_write_text, package_versions  # noqa: E402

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


def update_rates(dataset: Path, method: str, hidden: list[int], members: int, repeats: int) -> dict:
    config = build_run_config("metaworld", method, task="button-press-v3", dataset=dataset, seed=1,
                              overrides={"network": {"hidden": hidden}})
    _, segments = load_preference_data(config)
    seeds = list(range(1, members + 1))
    separate = [make_agent(config, 39, 4, [s]) for s in seeds]
    separate_samplers = [PreferenceWindowSampler([segments], 16, 16, [s]) for s in seeds]
    batched = make_agent(config, 39, 4, seeds)
    batched_sampler = PreferenceWindowSampler([segments] * members, 16, 16, seeds)
    step = {"i": 0}

    def naive():
        for agent, sampler in zip(separate, separate_samplers):
            agent.update(sampler.sample(), step["i"])
        step["i"] += 1

    def ensemble():
        batched.update(batched_sampler.sample(), step["i"])
        step["i"] += 1

    naive_s, ensemble_s = timed(naive, repeats), timed(ensemble, repeats)
    return {
        "method": method, "arch": f"{len(hidden)}x{hidden[0]}", "members": members,
        "naive_seed_steps_per_s": members / naive_s, "ensemble_seed_steps_per_s": members / ensemble_s,
        "speedup": naive_s / ensemble_s, "naive_ms_per_seed_step": 1000 * naive_s / members,
        "ensemble_ms_per_seed_step": 1000 * ensemble_s / members,
    }


def flop_rate(dataset: Path, repeats: int) -> dict:
    from torch.utils.flop_counter import FlopCounterMode

    config = build_run_config("metaworld", "ipl_iql", task="button-press-v3", dataset=dataset, seed=1)
    _, segments = load_preference_data(config)
    agent = make_agent(config, 39, 4, [1])
    sampler = PreferenceWindowSampler([segments], 16, 16, [1])
    batch = sampler.sample()
    counter = FlopCounterMode(display=False)
    with counter:
        agent.update(batch, 0)
    flops = counter.get_total_flops()
    update_s = timed(lambda: agent.update(batch, 0), repeats)
    # The update's dominant matmul: 480 transitions through a 256x256 hidden layer.
    a, b = torch.randn(480, 256), torch.randn(256, 256)
    matmul_s = timed(lambda: [torch.mm(a, b) for _ in range(50)], repeats) / 50
    matmul_rate = 2 * 480 * 256 * 256 / matmul_s
    return {
        "update_flops": flops, "update_ms": 1000 * update_s, "update_gflops_per_s": flops / update_s / 1e9,
        "matmul_shape": "480x256 @ 256x256", "matmul_gflops_per_s": matmul_rate / 1e9,
        "fraction_of_matmul_rate": (flops / update_s) / matmul_rate,
    }


def evaluation_rate(task: str, episodes: int, steps: int) -> dict:
    weights = torch.randn(1, 39, 4, generator=torch.Generator().manual_seed(0)) * 0.1

    recorded = []

    def policy(obs):
        actions = torch.tanh(torch.bmm(obs, weights.expand(obs.shape[0], -1, -1)))
        recorded.append(actions[0].numpy().astype(np.float64).clip(-1, 1))
        return actions

    # One wave holds every episode, so recorded[t][e] is episode e's action at step t.
    evaluator = MetaWorldEvaluator(task, seed=0, episodes=episodes, runs=1, max_episode_steps=steps, max_envs=episodes)
    evaluator.evaluate(policy)  # warm-up
    recorded.clear()
    start = time.perf_counter()
    result = evaluator.evaluate(policy)
    evaluator_rate = result.env_steps / (time.perf_counter() - start)

    # The bare loop replays exactly those actions, so both sides simulate the same physics.
    envs = [make_env(task) for _ in range(episodes)]
    for env, configuration in zip(envs, eval_configurations(task, 0, episodes)):
        set_configuration(env, configuration)
    start = time.perf_counter()
    for e, env in enumerate(envs):
        env.reset()
        for t in range(steps):
            env.step(recorded[t][e])
    bare_rate = episodes * steps / (time.perf_counter() - start)

    # The naive evaluation loop: one episode at a time, one policy call per env step.
    start = time.perf_counter()
    for env in envs:
        obs, _ = env.reset()
        for _ in range(steps):
            with torch.no_grad():
                act = policy(torch.as_tensor(obs, dtype=torch.float32).reshape(1, 1, -1))
            obs, *_ = env.step(act.reshape(-1).numpy().astype(np.float64))
    naive_rate = episodes * steps / (time.perf_counter() - start)
    return {"task": task, "evaluator_env_steps_per_s": evaluator_rate, "bare_env_steps_per_s": bare_rate,
            "naive_eval_env_steps_per_s": naive_rate, "evaluator_slowdown": bare_rate / evaluator_rate - 1.0}


def peak_memory(dataset: Path, out_dir: Path) -> dict:
    """Peak RSS of one real paper-config training job (3x256 IPL-IQL, 20 evaluation episodes) on
    a paper-scale dataset (400 episodes x 500 steps)."""
    command = [sys.executable, "-m", "ipl", "train", "--method", "ipl_iql", "--task", "button-press-v3",
               "--dataset", str(dataset), "--seed", "1", "--out", str(out_dir), "--no-progress",
               "--set", "schedule.steps=200", "--set", "schedule.eval_every=200", "--set", "eval.max_episode_steps=50"]
    subprocess.run(command, check=True, capture_output=True)
    meta = json.loads((out_dir / "meta.json").read_text())  # the job records its own peak RSS
    return {"job": "ipl_iql 3x256, 20 eval episodes", "peak_rss_mb": meta["peak_rss_mb"]}


def projections(updates: list[dict], evals: dict[str, dict]) -> dict:
    """Paper-scale CPU-hours of Table 6 and Table 2: updates at the measured per-seed-step costs,
    evaluation at the measured env-step rates (81 evaluations x 20 episodes x 500 steps per run)."""
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    by_key = {(u["method"], u["arch"]): u for u in updates}
    eval_steps_per_run = (200_000 // 2500 + 1) * 20 * 500
    out = {}
    for table in ("table6", "table2"):
        naive = ours = 0.0
        for run in experiment_runs(config, table, "paper"):
            rate = by_key.get((run.method, run.arch))
            if rate is None:
                continue
            env = evals.get(run.task) or next(iter(evals.values()))
            eval_naive = eval_steps_per_run / env["naive_eval_env_steps_per_s"]
            eval_ours = eval_steps_per_run / env["evaluator_env_steps_per_s"]
            naive += 200_000 * rate["naive_ms_per_seed_step"] / 1000 + eval_naive
            ours += 200_000 * rate["ensemble_ms_per_seed_step"] / 1000 + eval_ours
        out[table] = {"naive_cpu_hours": naive / 3600, "ours_cpu_hours": ours / 3600, "ratio": ours / naive}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=60)
    parser.add_argument("--members", type=int, default=20,
                        help="runs per batched ensemble for the small nets (Table 6: 5 seeds x 4 query sizes)")
    parser.add_argument("--members-large", type=int, default=5, help="runs per ensemble for the 3x256 nets")
    parser.add_argument("--out", default=str(ROOT / "results" / "bench"))
    args = parser.parse_args()
    torch.set_num_threads(1)

    with tempfile.TemporaryDirectory() as tmp:
        # A paper-scale dataset (~3 minutes), so the memory figure is the real job's.
        dataset = generate_metaworld_dataset("button-press-v3", 0, Path(tmp) / "bench.h5", episodes_per_block=100,
                                             episode_length=500, pool_size=10000, progress=False)
        updates = []
        for method, hidden in (("ipl_awac", [64, 64]), ("mr_iql", [64, 64]), ("mr_iql", [35, 35]),
                               ("ipl_iql", [256, 256, 256]), ("mr_iql", [256, 256, 256])):
            small = hidden[0] < 256
            repeats = args.repeats if small else max(5, args.repeats // 4)
            members = args.members if small else args.members_large
            updates.append(update_rates(dataset, method, hidden, members, repeats))
            print(f"update {method:9s} {updates[-1]['arch']:6s}: ensemble of {members} is "
                  f"{updates[-1]['speedup']:.2f}x the naive loop's seed-steps/s", flush=True)
        flops = flop_rate(dataset, max(5, args.repeats // 4))
        print(f"3x256 update: {flops['update_gflops_per_s']:.1f} GFLOP/s = {flops['fraction_of_matmul_rate']:.0%} "
              f"of a {flops['matmul_shape']} matmul ({flops['matmul_gflops_per_s']:.1f} GFLOP/s)", flush=True)
        evals = {}
        for task in TABLE2_TASKS:
            evals[task] = evaluation_rate(task, episodes=20, steps=100)
            print(f"evaluation {task}: {evals[task]['evaluator_env_steps_per_s']:.0f} env-steps/s vs bare "
                  f"{evals[task]['bare_env_steps_per_s']:.0f} ({evals[task]['evaluator_slowdown']:+.1%})", flush=True)
        projected = projections(updates, evals)
        for table, p in projected.items():
            print(f"paper-scale {table}: {p['ours_cpu_hours']:.0f} CPU-h vs naive {p['naive_cpu_hours']:.0f} "
                  f"({p['ratio']:.0%})", flush=True)
        memory = peak_memory(dataset, Path(tmp) / "run")
        print(f"peak RSS of one training job: {memory['peak_rss_mb']:.0f} MB", flush=True)

    report = {
        "measured_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "machine": {"platform": platform.platform(), "cpu_count": os.cpu_count(), "torch_threads": 1,
                    "load_average_at_end": os.getloadavg()},
        "versions": package_versions(),
        "members": {"small_nets": args.members, "3x256": args.members_large}, "updates": updates, "flops": flops, "evaluation": evals,
        "projected_paper_scale": projected, "memory": memory,
    }
    out = Path(args.out)
    atomic_write_text(out / "bench.json", json.dumps(report, indent=2) + "\n")
    print(f"wrote {out / 'bench.json'}")


if __name__ == "__main__":
    main()
