"""Snakemake script: one picture of the site (rule picture), from what exists at this scale: a table's
learning curves or the paper-versus-ours chart (from the result files, params.sources), or a figure
drawn from the finished runs (params.records), which says what it lacks."""

import json
import sys
from pathlib import Path

import pandas as pd

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake is injected)

from ipl.analysis import figures
from ipl.analysis.curves import load_curves, read_long_csv

picture = snakemake.wildcards.picture  # noqa: F821
# A table's picture: "curves/table6.csv" or "table6.csv" -> its path under results/<scale>/;
# a figure's: the curve.csv of each finished run (params.records).
folder = Path(snakemake.params.folder)  # noqa: F821
sources = {(Path(p).relative_to(folder).as_posix() if Path(p).is_relative_to(folder) else p): p
           for p in snakemake.params.sources}  # noqa: F821
scale = snakemake.params.scale  # noqa: F821
out = snakemake.output[0]  # noqa: F821
if not sources:
    raise SystemExit(f"{picture}: no result at scale {scale} to draw it from yet")

TABLE_TITLES = {"table6.csv": "Table 6", "table2.csv": "Table 2", "table1.csv": "Table 1",
                "table1_d4rl.csv": "Table 1 (D4RL)", "table1_robomimic.csv": "Table 1 (RoboMimic)"}
SWEEP_LABELS = {"fig6_lambda": "IPL λ sweep", "fig6_reward_steps": "MR reward-steps sweep",
                "fig6_d4rl_lambda": "IPL λ sweep (D4RL)", "fig6_d4rl_reward_steps": "MR reward-steps sweep (D4RL)",
                "table2": "Table 2 runs"}


def curves(*names):
    return pd.concat([read_long_csv(sources[n]) for n in names if n in sources], ignore_index=True)


def table(name):
    return pd.read_csv(sources[name]) if name in sources else None


def partial_note(frame):
    return figures.missing_runs_note(frame, json.loads(snakemake.params.planned), SWEEP_LABELS)  # noqa: F821


if picture == "table6_curves":
    figures.table6_curves(curves("curves/table6.csv"), table("table6.csv"), out)
elif picture == "table2_curves":
    figures.table2_curves(curves("curves/table2.csv"), table("table2.csv"), out)
elif picture == "precision_curves":
    figures.precision_curves(curves("curves/precision_check.csv"), out)
elif picture == "controls_curves":
    figures.controls_curves(curves("curves/controls.csv"), out)
elif picture == "paper_vs_ours":
    # Table 1 whole, or its parts when the whole is not there.
    names = [n for n in TABLE_TITLES if n in sources and not (n.startswith("table1_") and "table1.csv" in sources)]
    figures.paper_versus_ours({TABLE_TITLES[n]: table(n) for n in names}, out, scale)
elif picture == "fig5_available":
    frame = load_curves(json.loads(snakemake.params.records))  # noqa: F821 (the finished runs' curve.csv)
    spec = snakemake.config["experiments"]["table2"]  # noqa: F821 (every planned panel, empty ones too)
    figures.figure5(frame, out, False, note=partial_note(frame), grid=(spec["tasks"], spec["query_sizes"]))
elif picture in ("fig6_metaworld_available", "fig6_available"):
    frame = load_curves(json.loads(snakemake.params.records))  # noqa: F821
    figures.figure6(frame, out, False, note=partial_note(frame))
else:
    raise ValueError(f"unknown picture {picture!r}")
