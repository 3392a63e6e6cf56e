"""Snakemake script: every run's curve.csv of one experiment -> results/curves/<experiment>.csv."""

import json
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake is injected)

from ipl.analysis.curves import load_curves, write_long_csv

records = json.loads(snakemake.params.records)  # noqa: F821
write_long_csv(load_curves(records), snakemake.output[0])  # noqa: F821
