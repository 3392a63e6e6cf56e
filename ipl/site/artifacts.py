"""The catalogue of paper artifacts the site shows, and where each scale keeps its result files.

An artifact (a table or figure of the paper, or the controls) names its result files, the
experiments whose runs made it, and its page; ``at_scale`` turns ``results/<name>`` into
``results/<scale>/<name>``, where the pipeline writes each scale's results.
"""

from __future__ import annotations

from dataclasses import dataclass

from ipl.analysis.tables import BENCHMARK_LABELS


SUITE_LABELS = {"metaworld": "MetaWorld", **BENCHMARK_LABELS}


@dataclass(frozen=True)


class Artifact:
    id: str
    title: str
    what: str
    kind: str  # table | table1 | hyperparameters | figure | planned (not implemented, no page)
    page: str | None = None  # path of the page inside the docs folder
    outputs: tuple[str, ...] = ()  # result files the artifact is (the first is the Snakemake target)
    experiments: tuple[str, ...] = ()  # experiments whose runs produced it
    not_yet: str | None = None  # set when the suite cannot produce it yet
    in_paper: bool = True
    parts: tuple[str, ...] = ()  # result files that each hold part of it (Table 1 per benchmark)

    @property
    def target(self) -> str:
        return self.outputs[0]


FIG6_METAWORLD = ("fig6_lambda", "fig6_reward_steps")


FIG6_D4RL = ("fig6_d4rl_lambda", "fig6_d4rl_reward_steps")


ARTIFACTS = (
    Artifact("table1", "Table 1", "D4RL and RoboMimic with human preferences: IPL vs MR (oracle IQL as a reference)",
             "table1", "tables/table1.md", ("results/table1.csv",), ("fig3", "fig4"),
             parts=("results/table1_d4rl.csv", "results/table1_robomimic.csv")),
    Artifact("table2", "Table 2", "MetaWorld data scaling: MR vs IPL, 5 tasks × 4 query sizes", "table",
             "tables/table2.md", ("results/table2.csv",), ("table2",)),
    Artifact("table4", "Table 4", "Hyperparameters of the D4RL and RoboMimic benchmarks", "hyperparameters",
             "hyperparameters/table4.md", ("results/table4.csv",)),
    Artifact("table5", "Table 5", "Hyperparameters of the MetaWorld experiments", "hyperparameters",
             "hyperparameters/table5.md", ("results/table5.csv",)),
    Artifact("table6", "Table 6", "Parameter efficiency: MR (2×35, 2×64) vs IPL-AWAC (2×64)", "table",
             "tables/table6.md", ("results/table6.csv",), ("table6",)),
    Artifact("fig3", "Figure 3", "D4RL locomotion learning curves (human preferences)", "figure",
             "figures/fig3.md", ("results/fig3.png", "results/fig3.pdf"), ("fig3",)),
    Artifact("fig4", "Figure 4", "RoboMimic learning curves (human preferences)", "figure",
             "figures/fig4.md", ("results/fig4.png", "results/fig4.pdf"), ("fig4",)),
    Artifact("fig5", "Figure 5", "MetaWorld data-scaling learning curves", "figure",
             "figures/fig5.md", ("results/fig5.png", "results/fig5.pdf"), ("table2",)),
    Artifact("fig6", "Figure 6", "Ablations: IPL's λ and MR's reward steps (MetaWorld and D4RL panels)", "figure",
             "figures/fig6.md", ("results/fig6.png", "results/fig6.pdf"), FIG6_METAWORLD + FIG6_D4RL),
    Artifact("fig6_metaworld", "Figure 6, MetaWorld panels", "Ablations on MetaWorld Drawer Open only (no external data)",
             "figure", "figures/fig6_metaworld.md", ("results/fig6_metaworld.png", "results/fig6_metaworld.pdf"),
             FIG6_METAWORLD),
    Artifact("controls", "Controls", "Oracle-reward and zero-reward IQL (not a paper artifact)", "table",
             "tables/controls.md", ("results/controls.csv",), ("controls",), in_paper=False),
    Artifact("precision", "Precision check", "fp32 against bf16 on the same seeds (not a paper artifact)", "check",
             "checks/precision.md", ("results/precision_check.csv",), ("precision_check",), in_paper=False),
)

ARTIFACT_BY_ID = {a.id: a for a in ARTIFACTS}

# Every result file the site reads (none is a declared input of the site rule; see site.smk).
RESULT_TABLES = ("table1", "table1_d4rl", "table1_robomimic", "table2", "table4", "table5", "table6", "controls",
                 "precision_check", "data_blocks", "data_labels", "fig6_lambda", "fig6_reward_steps", "fig6_d4rl_lambda", "fig6_d4rl_reward_steps")

FIGURES = tuple(a.id for a in ARTIFACTS if a.kind == "figure")

# The curves each figure is drawn from (as in workflow/rules/figures.smk).
FIGURE_CURVES = {a.id: a.experiments for a in ARTIFACTS if a.kind == "figure"}

# The ablation tables of the Figure 6 pages: (experiment = table name, swept key, row label).
ABLATIONS = {
    "fig6_lambda": ("lam", "IPL: λ (MetaWorld)"),
    "fig6_reward_steps": ("reward_steps", "MR: reward steps (MetaWorld)"),
    "fig6_d4rl_lambda": ("lam", "IPL: λ (D4RL)"),
    "fig6_d4rl_reward_steps": ("reward_steps", "MR: reward steps (D4RL)"),
}


# Rendered from the configs, not from runs: the same at every scale, so at the top of results/.
SCALE_FREE = ("results/table4.csv", "results/table5.csv")


def scale_order(config: dict) -> list[str]:
    """The scales an artifact is looked for in, best evidence first: the paper's protocol, then the
    other configured scales in config order, smoke last (it only exercises the code)."""
    names = list(config["scales"])
    return sorted(names, key=lambda s: (s != "paper", s == "smoke", names.index(s)))


def at_scale(path: str, scale: str | None) -> str:
    """results/<name> -> results/<scale>/<name>, where the pipeline writes each scale's results
    (workflow/rules/aggregate.smk); Tables 4 and 5 have no scale."""
    if path in SCALE_FREE or scale is None:
        return path
    return f"results/{scale}/" + path.removeprefix("results/")


def result_files(config: dict) -> list[str]:
    """Every result file the site may read, at every configured scale."""
    names = [f"{name}.csv" for name in RESULT_TABLES if f"results/{name}.csv" not in SCALE_FREE]
    names += [f"{fig}.{ext}" for fig in FIGURES for ext in ("png", "pdf")]
    names += [f"{picture.id}.png" for picture in PICTURES]
    names += [f"curves/{experiment}.csv" for experiment in config["experiments"]]
    return list(SCALE_FREE) + [f"results/{scale}/{name}" for scale in config["scales"] for name in names]



@dataclass(frozen=True)
class Picture:
    """A picture of the site, drawn by rule ``picture`` (workflow/rules/figures.smk) into
    results/<scale>/<id>.png at the scale its artifact's page shows; never made by the site build."""

    id: str
    artifact: str  # the artifact whose page (and scale) shows it
    alt: str  # what the picture shows, for readers who cannot see it

    def path(self, scale: str) -> str:
        return f"results/{scale}/{self.id}.png"

    def command(self, scale: str) -> str:
        return f"snakemake --cores 2 {self.path(scale)} --config scale={scale}"


_CURVES_ALT = ("success rate over gradient steps per task (rows) and method and network (columns), one line per "
               "number of preference queries: the mean over seeds with its 95% t-interval as a band")
PICTURES = (
    Picture("paper_vs_ours", "table6", "Paper versus ours: one point per table cell, the paper's mean over 5 seeds "
            "(x) against ours (y), each with its 95% interval, the identity line with a ±10-point band, points "
            "coloured by verdict (agrees, inconclusive, differs)"),
    Picture("table6_curves", "table6", f"Table 6 learning curves: {_CURVES_ALT}; the paper's mean ± std over 5 "
            "seeds is a dotted line and a diamond at the right edge of each panel"),
    Picture("table2_curves", "table2", f"Table 2 learning curves: {_CURVES_ALT}"),
    Picture("controls_curves", "controls", f"Learning curves of the controls: {_CURVES_ALT}"),
    Picture("precision_curves", "precision", "Precision check: success rate over gradient steps per task (rows) "
            "and method and network (columns), fp32 (blue) and bf16 (orange) runs of the same seeds overlaid: the "
            "mean over seeds with its 95% t-interval as a band"),
    Picture("fig5_available", "fig5", "Figure 5 from the runs that exist: success rate over gradient steps per "
            "task and number of queries, one line per method; the title says which runs are missing"),
    Picture("fig6_metaworld_available", "fig6_metaworld", "Figure 6's MetaWorld panels from the runs that exist: "
            "IPL's success rate per value of λ (top) and MR's per number of reward steps (bottom) on drawer-open; "
            "the title says which runs are missing"),
    Picture("fig6_available", "fig6", "Figure 6 from the runs that exist: IPL per value of λ (top) and MR per "
            "number of reward steps (bottom), one column per dataset; the title says which runs are missing"),
)
PICTURES_OF = {a.id: [p for p in PICTURES if p.artifact == a.id] for a in ARTIFACTS}
