"""Snakemake script: long-format curves -> one results table (statistics in ipl.analysis.stats)."""

import sys

import pandas as pd

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821

from ipl.analysis import tables
from ipl.analysis.curves import read_long_csv

inputs = snakemake.input.curves  # noqa: F821
paths = [inputs] if isinstance(inputs, str) else list(inputs)
curves = pd.concat([read_long_csv(path) for path in paths], ignore_index=True)
kind = snakemake.params.table  # noqa: F821
ABLATIONS = {
    "ablation_lambda": ("lam", "fig6_lambda"),
    "ablation_reward_steps": ("reward_steps", "fig6_reward_steps"),
    "ablation_d4rl_lambda": ("lam", "fig6_d4rl_lambda"),
    "ablation_d4rl_reward_steps": ("reward_steps", "fig6_d4rl_reward_steps"),
}
if kind == "table6":
    table = tables.table6(curves, snakemake.input.paper)  # noqa: F821
elif kind == "table2":
    table = tables.table2(curves, snakemake.input.paper)  # noqa: F821
elif kind in ("table1", "table1_d4rl", "table1_robomimic"):
    benchmarks = ("d4rl", "robomimic") if kind == "table1" else (kind.split("_", 1)[1],)
    datasets = snakemake.config.get("benchmark", {}).get("datasets", {})  # noqa: F821
    table = tables.table1(curves, snakemake.input.paper, benchmarks=benchmarks,  # noqa: F821
                          benchmark_of={task: spec["suite"] for task, spec in datasets.items()})
elif kind == "controls":
    table = tables.controls_table(curves)
elif kind == "precision_check":
    table = tables.precision_table(curves)
elif kind in ABLATIONS:
    param, experiment = ABLATIONS[kind]
    table = tables.ablation_table(curves, param, experiment=experiment)
else:
    raise ValueError(f"unknown table {kind!r}")
tables.write_csv_atomic(table, snakemake.output[0])  # noqa: F821
