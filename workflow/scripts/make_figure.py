"""Snakemake script: long-format curves -> Figure 5 or Figure 6 (PNG and PDF)."""

import sys

import pandas as pd

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821

from ipl.analysis import figures
from ipl.analysis.curves import read_long_csv

curves = pd.concat([read_long_csv(path) for path in snakemake.input], ignore_index=True)  # noqa: F821
draw = {"fig5": figures.figure5, "fig6": figures.figure6}[snakemake.rule]  # noqa: F821
draw(curves, snakemake.output.png, snakemake.output.pdf)  # noqa: F821
