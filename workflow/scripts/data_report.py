"""Snakemake script: the datasets of Table 6 and Table 2 -> results/<scale>/data_blocks.csv, data_labels.csv."""

import sys

import pandas as pd

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake is injected)

from ipl.analysis.tables import write_csv_atomic
from ipl.data.report import BLOCK_COLUMNS, LABEL_COLUMNS, dataset_report

blocks, labels = dataset_report(list(snakemake.input), snakemake.params.query_sizes)  # noqa: F821
write_csv_atomic(pd.DataFrame(blocks, columns=list(BLOCK_COLUMNS)), snakemake.output.blocks)  # noqa: F821
write_csv_atomic(pd.DataFrame(labels, columns=list(LABEL_COLUMNS)), snakemake.output.labels)  # noqa: F821
