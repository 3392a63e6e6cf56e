"""Why does the IQL side (MR, oracle IQL) learn nothing on drawer-open while IPL-AWAC does?

One hypothesis per training job, changed one at a time from the paper's settings, on the paper-scale
drawer-open dataset (data seed 0), 2x64 networks, 4,000 queries, seeds 1-3, evaluated every 5,000
steps with 10 episodes (ended at the first success):

    python bench/diagnose_drawer_open.py --dataset results/data/full/drawer-open-v3-seed0.h5
    python bench/diagnose_drawer_open.py --summary-only      # re-tabulate the finished runs

Each run folder (curve.csv with the per-evaluation diagnostics of ipl.algos.base.policy_diagnostics,
config.yaml, meta.json) goes to results/diagnostics/drawer-open-iql/<hypothesis>/seed<k>/, and
summary.csv tabulates, per hypothesis, the success and the diagnostics at the last evaluation. A
finished hypothesis is skipped, a killed one resumes from its checkpoint. The findings page of
Table 6 reads summary.csv (workflow/resources/findings.yaml says what it means).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ipl.config import build_run_config  # noqa: E402
from ipl.train import train_runs  # noqa: E402
from ipl.utils import atomic_write_text  # noqa: E402

OUT = ROOT / "results" / "diagnostics" / "drawer-open-iql"
SEEDS = (1, 2, 3)
# name: (method, what it tests, overrides of the paper's settings)
HYPOTHESES = {
    "ipl_awac": ("ipl_awac", "IPL-AWAC, paper settings: the method that learns (for comparison)", {}),
    "oracle": ("oracle_iql", "oracle IQL, paper settings (β 4, τ 0.7, true reward)", {}),
    "oracle_beta0.1": ("oracle_iql", "oracle IQL with β 0.1: the same as rewards × 1/40 (advantages scale with the reward)",
                       {"algo": {"beta": 0.1}}),
    "bc": ("bc", "behaviour cloning of the same windows: the floor without any reward", {}),
    "mr": ("mr_iql", "MR, paper settings", {}),
    "mr_beta0.1": ("mr_iql", "MR with β 0.1", {"algo": {"beta": 0.1}}),
    "oracle_no_cosine": ("oracle_iql", "oracle IQL without the actor's cosine learning-rate schedule",
                         {"algo": {"actor_cosine": False}}),
    "oracle_beta1": ("oracle_iql", "oracle IQL with β 1", {"algo": {"beta": 1.0}}),
    # The paper's full 200k steps (the actor's cosine schedule anneals over them, as in the paper).
    "oracle_200k": ("oracle_iql", "oracle IQL, paper settings, trained for the paper's 200,000 steps",
                    {"schedule": {"steps": 200_000}}),
}
SUMMARY_COLUMNS = ["success_rate", "diag_advantage_mean", "diag_advantage_std", "diag_weight_at_clip",
                   "diag_weight_below_0.01", "diag_log_prob_data", "diag_log_std", "diag_q", "diag_v",
                   "diag_td_error", "diag_start_value"]


def run_hypothesis(out: Path, name: str, dataset: str, steps: int, eval_every: int, episodes: int,
                   query_size: int) -> None:
    method, _, overrides = HYPOTHESES[name]
    folders = [out / name / f"seed{seed}" for seed in SEEDS]
    if all((f / "curve.csv").is_file() for f in folders):
        print(f"{name}: finished, skipped")
        return
    schedule = {"schedule": {"steps": steps, "eval_every": eval_every, "eval_episodes": episodes,
                             "checkpoint_every": eval_every},
                "eval": {"stop_on_success": True, "max_episode_steps": 500},
                "network": {"hidden": [64, 64]}, "data": {"query_size": query_size}}
    configs = [build_run_config("metaworld", method, task="drawer-open-v3", dataset=dataset, seed=seed,
                                overrides={**schedule, **{k: {**schedule.get(k, {}), **v} for k, v in overrides.items()}})
               for seed in SEEDS]
    print(f"{name}: training {len(configs)} seeds, {configs[0]['schedule']['steps']} steps")
    train_runs(configs, folders, progress=False)


def summarise(out: Path) -> pd.DataFrame:
    rows = []
    for name, (method, what, overrides) in HYPOTHESES.items():
        curves = [pd.read_csv(f) for f in sorted((out / name).glob("seed*/curve.csv"))]
        if not curves:
            continue
        curve = pd.concat(curves, keys=range(len(curves)), names=["seed_index", "row"]).reset_index()
        last = curve[curve["step"] == curve["step"].max()]
        best = curve.groupby("seed_index")["success_rate"].max()
        row = {"hypothesis": name, "method": method, "what": what, "seeds": len(curves),
               "steps": int(curve["step"].max()), "max_success_mean": 100 * best.mean(),
               "first_success_step": (int(curve.loc[curve["success_rate"] > 0, "step"].min())
                                      if (curve["success_rate"] > 0).any() else None)}
        for column in SUMMARY_COLUMNS:
            if column in last:
                row[f"final_{column}"] = float(last[column].mean()) * (100 if column == "success_rate" else 1)
        rows.append(row)
    table = pd.DataFrame(rows)
    atomic_write_text(out / "summary.csv", table.to_csv(index=False))
    return table


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dataset", default="results/data/full/drawer-open-v3-seed0.h5")
    parser.add_argument("--only", nargs="*", default=None, help="hypotheses to run (default: all, in order)")
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--eval-every", type=int, default=5_000)
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--query-size", type=int, default=4000)
    parser.add_argument("--out", type=Path, default=OUT)
    parser.add_argument("--summary-only", action="store_true")
    args = parser.parse_args()
    if not args.summary_only:
        for name in args.only or HYPOTHESES:
            run_hypothesis(args.out, name, args.dataset, args.steps, args.eval_every, args.episodes, args.query_size)
            summarise(args.out)
    print(summarise(args.out).to_string(index=False))


if __name__ == "__main__":
    main()
