"""Snakemake script: long-format curves -> one results table (statistics in ipl.analysis.stats)."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821

from ipl.analysis import tables
from ipl.analysis.curves import read_long_csv

curves = read_long_csv(snakemake.input.curves)  # noqa: F821
kind = snakemake.params.table  # noqa: F821
if kind == "table6":
    table = tables.table6(curves, snakemake.input.paper)  # noqa: F821
elif kind == "table2":
    table = tables.table2(curves, snakemake.input.paper)  # noqa: F821
elif kind == "controls":
    table = tables.controls_table(curves)
elif kind == "ablation_lambda":
    table = tables.ablation_table(curves, "lam")
elif kind == "ablation_reward_steps":
    table = tables.ablation_table(curves, "reward_steps")
else:
    raise ValueError(f"unknown table {kind!r}")
tables.write_csv_atomic(table, snakemake.output[0])  # noqa: F821
