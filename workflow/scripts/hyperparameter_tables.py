"""Snakemake script: Tables 4 and 5 rendered from the very hyperparameter files the jobs read."""

import sys

import pandas as pd

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821

from ipl.analysis import tables
from ipl.config import load_hparams

d4rl, robomimic = (load_hparams(path) for path in snakemake.input.table4)  # noqa: F821
parts = []
for method in ("ipl_iql", "mr_iql"):
    part = tables.hyperparameter_table_by_benchmark({"Locomotion": d4rl, "Robomimic": robomimic}, method)
    part.insert(0, "method", method)
    parts.append(part)
tables.write_csv_atomic(pd.concat(parts, ignore_index=True), snakemake.output.table4)  # noqa: F821

metaworld = load_hparams(snakemake.input.table5)  # noqa: F821
table5 = tables.hyperparameter_table(metaworld, columns=["ipl_iql", "ipl_awac", "mr_iql", "oracle_iql", "zero_reward_iql"])
tables.write_csv_atomic(table5, snakemake.output.table5)  # noqa: F821
