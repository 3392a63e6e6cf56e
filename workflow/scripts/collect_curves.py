"""Snakemake script: every run's curve.csv of one experiment -> results/<scale>/curves/<experiment>.csv,
and beside it the list of the runs it holds (<experiment>.runs.json, see rerun_request in common.smk)."""

import json
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake is injected)

from ipl.analysis.curves import load_curves, write_long_csv
from ipl.utils import atomic_write_text

records = json.loads(snakemake.params.records)  # noqa: F821
write_long_csv(load_curves(records), snakemake.output.curves)  # noqa: F821
atomic_write_text(snakemake.output.runs, json.dumps(records, indent=1) + "\n")  # noqa: F821
