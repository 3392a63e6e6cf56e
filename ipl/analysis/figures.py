"""Figures: learning curves with a mean ± 1 std band across seeds, drawn like the official plotter;
and the site's pictures (a table's learning curves with a 95% t-band, the paper-versus-ours chart,
figures drawn from the runs that exist), at the end of this module.

The band comes from seaborn's ``lineplot(errorbar="sd")``, which the official plotter uses; seaborn
takes the std of a pandas Series, i.e. ``ddof=1``. The tables use ``ddof=0`` (the official printed
summary), so a table's std is a factor sqrt((n-1)/n) smaller than the band's half-width.
"""

from __future__ import annotations

import os
import re
import textwrap
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless workers; must precede pyplot

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import seaborn as sns  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

from ipl.utils import atomic_path  # noqa: E402

from .stats import AGREE_TOLERANCE, METRIC_LABELS, METRICS, infer_metric, mean_interval  # noqa: E402

PNG_DPI = 150
PANEL_SIZE = (3.0, 2.2)  # inches, close to the official plotter's 3x2 default

METHOD_LABELS = {
    "ipl_iql": "IPL",
    "ipl_awac": "IPL (AWAC)",
    "mr_iql": "MR",
    "oracle_iql": "Oracle IQL",
    "zero_reward_iql": "Zero-reward IQL",
}
_METHOD_ORDER = list(METHOD_LABELS)
# The oracle of the benchmark figures is a reference line, not a competing method.
REFERENCE_METHODS = {"oracle_iql": "Oracle IQL (true reward)"}
REFERENCE_STYLE = {"color": "0.45", "linestyle": "--", "linewidth": 1.4}


# --------------------------------------------------------------------------------------------
# Helpers


def _style():
    """Context for one figure: seaborn "paper" context with serif fonts, as in the official plotter."""
    return plt.rc_context(
        {
            **sns.plotting_context("paper"),
            **sns.axes_style("darkgrid"),
            "font.family": "serif",
            "pdf.fonttype": 42,  # embed TrueType so text stays selectable
        }
    )


def _save(fig, out_png, out_pdf) -> tuple[Path, Path | None]:
    """Save PNG and PDF via temp files in the destination folders, then ``os.replace``.
    ``out_pdf`` None: beside the PNG; False: no PDF (a picture for the site only)."""
    out_png = Path(out_png)
    out_pdf = None if out_pdf is False else Path(out_pdf) if out_pdf is not None else out_png.with_suffix(".pdf")
    formats = [(out_png, "png", {"dpi": PNG_DPI})]
    if out_pdf is not None:
        # No creation date, so re-rendering the same data gives the same bytes.
        formats.append((out_pdf, "pdf", {"metadata": {"CreationDate": None}}))
    for target, fmt, extra in formats:
        with atomic_path(target) as tmp:
            fig.savefig(tmp, format=fmt, bbox_inches="tight", **extra)
    return out_png, out_pdf


def _select(df: pd.DataFrame, experiment: str, scale: str | None) -> tuple[pd.DataFrame, str]:
    if "experiment" in df.columns:
        df = df[df["experiment"] == experiment]
    if df.empty:
        raise ValueError(f"no runs of experiment {experiment!r} to plot")
    if "scale" not in df.columns:
        return df, "unknown"
    if scale is not None:
        df = df[df["scale"] == scale]
        if df.empty:
            raise ValueError(f"no runs of experiment {experiment!r} at scale {scale!r}")
        return df, scale
    scales = sorted(str(s) for s in df["scale"].dropna().unique())
    if len(scales) > 1:
        raise ValueError(f"experiment {experiment!r} has runs at several scales {scales}; pass scale=")
    return df, scales[0] if scales else "unknown"


def short_task(task: str) -> str:
    """"drawer-open-v3" -> "drawer-open" (the version suffix only clutters titles)."""
    return re.sub(r"-v\d+$", "", str(task))


def dataset_title(task, query_size) -> str:
    if pd.isna(query_size):
        return short_task(task)
    return f"{short_task(task)} · {int(query_size)} queries"


def _method_key(method: str) -> tuple:
    return (_METHOD_ORDER.index(method) if method in _METHOD_ORDER else len(_METHOD_ORDER), method)


def _method_hue(df: pd.DataFrame) -> pd.Series:
    """Legend label per row; the arch is added only when one figure shows several archs."""
    labels = df["method"].map(lambda m: METHOD_LABELS.get(m, m)).astype(str)
    if "arch" in df.columns and df["arch"].nunique(dropna=True) > 1:
        labels = labels + " (" + df["arch"].astype(str) + ")"
    return labels


def _palette(labels: Sequence[str]) -> dict[str, tuple]:
    colours = sns.color_palette("colorblind", n_colors=max(len(labels), 1))
    return dict(zip(labels, colours))


def _step_formatter(max_step: float) -> FuncFormatter:
    if max_step >= 10_000:
        return FuncFormatter(lambda x, _pos: f"{x / 1000:g}k")
    return FuncFormatter(lambda x, _pos: f"{x:g}")


def _draw_curves(ax, cell: pd.DataFrame, hue_order: Sequence[str], palette: dict) -> None:
    """Seed-mean line with a ±1 std band per hue value; markers when there is a single step."""
    single_step = cell["step"].nunique() == 1
    sns.lineplot(
        data=cell,
        x="step",
        y="value_pct",
        hue="hue",
        hue_order=[h for h in hue_order if h in set(cell["hue"])],
        palette=palette,
        estimator="mean",
        errorbar="sd",
        marker="o" if single_step else None,
        ax=ax,
        legend=False,
    )


def _draw_reference(ax, cell: pd.DataFrame) -> None:
    """The seed mean of a reference run (oracle IQL) as a dashed grey line, without a band."""
    mean = cell.groupby("step")["value_pct"].mean().sort_index()
    single = len(mean) == 1
    ax.plot(mean.index.to_numpy(), mean.to_numpy(), marker="o" if single else None, **REFERENCE_STYLE)


def _format_axes(ax, max_step: float, title: str | None, metric: str = "success_rate") -> None:
    if metric == "success_rate":
        ax.set_ylim(-3, 103)
    ax.xaxis.set_major_formatter(_step_formatter(max_step))
    ax.set_xlabel("")
    ax.set_ylabel("")
    if title:
        ax.set_title(title)


def _legend_handles(hue_order: Sequence[str], palette: dict) -> list[Line2D]:
    return [Line2D([0], [0], color=palette[h], lw=2, label=h) for h in hue_order]


def _with_note(title: str, note: str | None, width: int = 90) -> str:
    """The title with a note under it, wrapped so that a long note does not widen the figure."""
    return f"{title}\n" + textwrap.fill(note, width) if note else title


def _empty_panel(ax, text: str) -> None:
    # Ticks stay: removing them would also remove them from the axes this one shares y with.
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.4")


def _with_plot_columns(df: pd.DataFrame, metric: str = "success_rate") -> pd.DataFrame:
    """Adds ``value_pct``: the metric in percent (success x 100, or the D4RL score as written)."""
    df = df.copy()
    if metric not in df.columns:
        raise ValueError(f"curves have no {metric!r} column to plot")
    df["value_pct"] = pd.to_numeric(df[metric]).astype(float) * METRICS[metric]
    df["step"] = df["step"].astype(float)
    return df


def _curve_grid(df: pd.DataFrame, suptitle: str, out_png, out_pdf, note: str | None = None,
                grid: tuple[Sequence[str], Sequence[int]] | None = None) -> tuple[Path, Path]:
    """Panels: tasks (rows) x query sizes (columns), one line per method; one shared legend.
    ``grid`` (tasks, query sizes) fixes the panels, so a partial figure shows its empty ones."""
    df = _with_plot_columns(df)
    df["hue"] = _method_hue(df)
    methods = sorted(df["method"].unique(), key=_method_key)
    hue_order = list(dict.fromkeys(h for m in methods for h in sorted(df.loc[df["method"] == m, "hue"].unique())))
    palette = _palette(hue_order)

    tasks = sorted(df["task"].unique())
    sizes = sorted(df["query_size"].unique(), key=lambda q: (pd.isna(q), q if not pd.isna(q) else 0))
    if grid is not None:
        tasks, sizes = list(grid[0]), list(grid[1])
    max_step = float(df["step"].max())
    with _style():
        fig, axes = plt.subplots(
            len(tasks),
            len(sizes),
            figsize=(PANEL_SIZE[0] * len(sizes), PANEL_SIZE[1] * len(tasks)),
            squeeze=False,
            sharex=True,
            sharey=True,
        )
        try:
            for row, task in enumerate(tasks):
                for col, size in enumerate(sizes):
                    ax = axes[row, col]
                    size_mask = df["query_size"].isna() if pd.isna(size) else df["query_size"] == size
                    cell = df[(df["task"] == task) & size_mask]
                    if cell.empty:
                        _empty_panel(ax, "no runs")
                    else:
                        _draw_curves(ax, cell, hue_order, palette)
                    _format_axes(ax, max_step, dataset_title(task, size))
            fig.supxlabel("Gradient steps")
            fig.supylabel("Success rate (%)")
            fig.suptitle(_with_note(suptitle, note))
            fig.tight_layout()
            fig.legend(
                handles=_legend_handles(hue_order, palette),
                loc="upper center",
                bbox_to_anchor=(0.5, 0.0),
                ncol=max(len(hue_order), 1),
                frameon=False,
            )
            return _save(fig, out_png, out_pdf)
        finally:
            plt.close(fig)


# --------------------------------------------------------------------------------------------
# Figures


def figure5(
    df_curves: pd.DataFrame, out_png, out_pdf=None, scale: str | None = None, experiment: str = "table2",
    note: str | None = None, grid: tuple[Sequence[str], Sequence[int]] | None = None,
) -> tuple[Path, Path]:
    """Data-scaling learning curves (paper Fig. 5): tasks x query sizes, one line per method.
    ``note`` (e.g. what a partial figure lacks) is printed under the title; ``grid`` (tasks,
    query sizes) draws every planned panel, empty ones included."""
    data, resolved_scale = _select(df_curves, experiment, scale)
    title = f"MetaWorld data scaling: success rate, mean ± 1 std over seeds (scale: {resolved_scale})"
    return _curve_grid(data, title, out_png, out_pdf, note, grid)


def controls_figure(
    df_curves: pd.DataFrame, out_png, out_pdf=None, scale: str | None = None, experiment: str = "controls"
) -> tuple[Path, Path]:
    """Learning curves of the control runs, laid out like :func:`figure5`."""
    data, resolved_scale = _select(df_curves, experiment, scale)
    title = f"Controls: success rate, mean ± 1 std over seeds (scale: {resolved_scale})"
    return _curve_grid(data, title, out_png, out_pdf)


def _format_param(param: str, value) -> str:
    if param == "lam":
        return f"λ = {float(value):g}"
    if param == "reward_steps":
        value = int(value)
        return f"{value // 1000}k steps" if value >= 1000 and value % 1000 == 0 else f"{value} steps"
    return f"{param} = {value}"


# Rows of Figure 6: (swept parameter, row label, experiments: the MetaWorld panel's, then D4RL's).
FIGURE6_ROWS = (
    ("lam", "IPL: λ", ("fig6_lambda", "fig6_d4rl_lambda")),
    ("reward_steps", "MR: reward steps", ("fig6_reward_steps", "fig6_d4rl_reward_steps")),
)
FIGURE6_EXPERIMENTS = tuple(e for _param, _label, experiments in FIGURE6_ROWS for e in experiments)
_SUITE_ORDER = ("metaworld", "d4rl", "robomimic")


def _panel_metric(cell: pd.DataFrame) -> str:
    try:
        return infer_metric(cell)
    except ValueError:
        return "success_rate"


def figure6(df_curves: pd.DataFrame, out_png, out_pdf=None, scale: str | None = None,
            note: str | None = None) -> tuple[Path, Path]:
    """Ablations (paper Fig. 6): top row IPL's λ, bottom row MR's reward steps.

    One column per (task, query size) dataset present in any of the four ablation experiments
    (MetaWorld's first, then D4RL's, each in order of appearance), so the same function draws the
    MetaWorld-only figure and the paper's full one. A MetaWorld column shows the success rate, a
    D4RL column the normalised score. A row with no runs for a dataset shows an empty panel.
    ``note`` (e.g. what a partial figure lacks) is printed under the title.
    """
    parts = []
    for param, _label, experiments in FIGURE6_ROWS:
        for experiment in experiments:
            if "experiment" in df_curves.columns and (df_curves["experiment"] == experiment).any():
                data, _ = _select(df_curves, experiment, scale)
                parts.append(data.assign(_row=param))
    if not parts:
        raise ValueError(f"no {' / '.join(FIGURE6_EXPERIMENTS)} runs (fig6 ablations) to plot")
    df = pd.concat(parts, ignore_index=True)
    scales = sorted(str(s) for s in df["scale"].dropna().unique()) if "scale" in df.columns else []
    if len(scales) > 1:
        raise ValueError(f"figure 6 runs span several scales {scales}; pass scale=")
    resolved_scale = scale or (scales[0] if scales else "unknown")

    datasets = list(dict.fromkeys(zip(df["task"], df["query_size"])))
    metrics = {}
    for task, size in datasets:
        size_mask = df["query_size"].isna() if pd.isna(size) else df["query_size"] == size
        metrics[(task, size)] = _panel_metric(df[(df["task"] == task) & size_mask])
    suite_rank = lambda tq: 0 if metrics[tq] == "success_rate" else 1  # noqa: E731 (MetaWorld first)
    datasets.sort(key=suite_rank)
    frames = {}
    for key in datasets:
        task, size = key
        size_mask = df["query_size"].isna() if pd.isna(size) else df["query_size"] == size
        frames[key] = _with_plot_columns(df[(df["task"] == task) & size_mask], metrics[key])

    with _style():
        fig, axes = plt.subplots(
            len(FIGURE6_ROWS),
            len(datasets),
            figsize=(PANEL_SIZE[0] * len(datasets) + 1.4, PANEL_SIZE[1] * len(FIGURE6_ROWS)),
            squeeze=False,
            sharex="col",  # datasets can have different training lengths (MetaWorld vs D4RL)
        )
        try:
            # Panels of the same metric (success rate, normalised score) share their y axis.
            first_of_metric = {}
            for col, key in enumerate(datasets):
                first = first_of_metric.setdefault(metrics[key], axes[0, col])
                for row in range(len(FIGURE6_ROWS)):
                    if axes[row, col] is not first:
                        axes[row, col].sharey(first)
            for row, (param, row_label, _experiments) in enumerate(FIGURE6_ROWS):
                rows = pd.concat([f[f["_row"] == param] for f in frames.values()], ignore_index=True)
                if not rows.empty:
                    several_methods = rows["method"].nunique() > 1
                    rows["hue"] = [
                        (f"{METHOD_LABELS.get(m, m)} " if several_methods else "") + _format_param(param, v)
                        for m, v in zip(rows["method"], rows[param])
                    ]
                    ordered = rows.sort_values([param, "method"])
                    hue_order = list(dict.fromkeys(ordered["hue"]))
                else:
                    hue_order = []
                palette = dict(zip(hue_order, sns.color_palette("viridis", n_colors=max(len(hue_order), 1))))
                for col, (task, size) in enumerate(datasets):
                    ax = axes[row, col]
                    metric = metrics[(task, size)]
                    cell = rows[(rows["task"] == task) & (rows["query_size"].isna() if pd.isna(size)
                                                          else rows["query_size"] == size)] if not rows.empty else rows
                    if cell.empty:
                        _empty_panel(ax, "no runs")
                    else:
                        _draw_curves(ax, cell, hue_order, palette)
                    # After drawing: seaborn sets its own axis labels.
                    max_step = float(frames[(task, size)]["step"].max())
                    _format_axes(ax, max_step, dataset_title(task, size) if row == 0 else None, metric)
                    new_metric = col == 0 or metrics[datasets[col - 1]] != metric
                    if new_metric:
                        ax.set_ylabel(f"{row_label}\n{METRIC_LABELS[metric]}" if col == 0 else METRIC_LABELS[metric])
                if hue_order:
                    axes[row, -1].legend(
                        handles=_legend_handles(hue_order, palette),
                        loc="center left",
                        bbox_to_anchor=(1.02, 0.5),
                        frameon=False,
                    )
            fig.supxlabel("Gradient steps")
            fig.suptitle(_with_note(f"Ablations: mean ± 1 std over seeds (scale: {resolved_scale})", note))
            fig.tight_layout()
            return _save(fig, out_png, out_pdf)
        finally:
            plt.close(fig)


def benchmark_figure(
    df_curves: pd.DataFrame,
    out_png,
    out_pdf=None,
    *,
    experiment: str,
    metric: str,
    title: str,
    tasks: Sequence[str] | None = None,
    scale: str | None = None,
) -> tuple[Path, Path]:
    """One panel per dataset (a row), IPL and MR as mean ± 1 std over seeds, the oracle (IQL on
    the true reward) as a dashed grey reference line (its seed mean). ``tasks`` fixes the panels
    and their order (a dataset without runs shows an empty panel); default: the datasets present,
    in order of appearance."""
    data, resolved_scale = _select(df_curves, experiment, scale)
    df = _with_plot_columns(data, metric)
    tasks = list(tasks) if tasks is not None else list(dict.fromkeys(df["task"]))
    compared = df[~df["method"].isin(list(REFERENCE_METHODS))].copy()
    reference = df[df["method"].isin(list(REFERENCE_METHODS))]
    compared["hue"] = _method_hue(compared) if not compared.empty else pd.Series(dtype=str)
    methods = sorted(compared["method"].unique(), key=_method_key)
    hue_order = list(dict.fromkeys(h for m in methods for h in sorted(compared.loc[compared["method"] == m, "hue"].unique())))
    palette = _palette(hue_order)
    max_step = float(df["step"].max())
    columns = max(len(tasks), 1)
    with _style():
        fig, axes = plt.subplots(1, columns, figsize=(PANEL_SIZE[0] * columns, PANEL_SIZE[1] + 0.3),
                                 squeeze=False, sharex=True, sharey=metric == "success_rate")
        try:
            for col, task in enumerate(tasks):
                ax = axes[0, col]
                cell = compared[compared["task"] == task]
                ref = reference[reference["task"] == task]
                if cell.empty and ref.empty:
                    _empty_panel(ax, "no runs")
                if not cell.empty:
                    _draw_curves(ax, cell, hue_order, palette)
                for method in sorted(ref["method"].unique()):
                    _draw_reference(ax, ref[ref["method"] == method])
                sizes = sorted({int(q) for q in df.loc[df["task"] == task, "query_size"].dropna()})
                _format_axes(ax, max_step, dataset_title(task, sizes[0] if len(sizes) == 1 else float("nan")), metric)
            axes[0, 0].set_ylabel(METRIC_LABELS[metric])
            fig.supxlabel("Gradient steps")
            fig.suptitle(f"{title}: mean ± 1 std over seeds (scale: {resolved_scale})")
            fig.tight_layout()
            handles = _legend_handles(hue_order, palette)
            handles += [Line2D([0], [0], label=REFERENCE_METHODS[m], **REFERENCE_STYLE)
                        for m in REFERENCE_METHODS if m in set(reference["method"])]
            fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0),
                       ncol=max(len(handles), 1), frameon=False)
            return _save(fig, out_png, out_pdf)
        finally:
            plt.close(fig)


def figure3(df_curves: pd.DataFrame, out_png, out_pdf=None, scale: str | None = None,
            experiment: str = "fig3", tasks: Sequence[str] | None = None) -> tuple[Path, Path]:
    """D4RL locomotion with human preferences (paper Fig. 3): normalised score per dataset."""
    return benchmark_figure(df_curves, out_png, out_pdf, experiment=experiment, metric="normalised_score",
                            title="D4RL locomotion (human preferences), normalised score", tasks=tasks, scale=scale)


def figure4(df_curves: pd.DataFrame, out_png, out_pdf=None, scale: str | None = None,
            experiment: str = "fig4", tasks: Sequence[str] | None = None) -> tuple[Path, Path]:
    """RoboMimic with human preferences (paper Fig. 4): success rate per dataset."""
    return benchmark_figure(df_curves, out_png, out_pdf, experiment=experiment, metric="success_rate",
                            title="RoboMimic (human preferences), success rate", tasks=tasks, scale=scale)


def table6_figure(table: pd.DataFrame, out_png, out_pdf=None) -> tuple[Path, Path]:
    """Table 6 at a glance: per task, ours (filled, ± seed std) beside the paper (hollow, ± std)."""
    tasks = list(dict.fromkeys(table["task"]))
    cells = list(dict.fromkeys(zip(table["method"], table["arch"])))
    sizes = sorted(int(q) for q in table["query_size"].dropna().unique())
    labels = [f"{METHOD_LABELS.get(m, m)} ({a})" for m, a in cells]
    palette = _palette(labels)
    offsets = np.linspace(-0.3, 0.3, num=max(2 * len(cells), 1))
    with _style():
        fig, axes = plt.subplots(
            1, max(len(tasks), 1), figsize=(PANEL_SIZE[0] * max(len(tasks), 1), PANEL_SIZE[1] + 0.6),
            squeeze=False, sharey=True,
        )
        try:
            for col, task in enumerate(tasks):
                ax = axes[0, col]
                for index, ((method, arch), label) in enumerate(zip(cells, labels)):
                    rows = table[(table["task"] == task) & (table["method"] == method) & (table["arch"] == arch)]
                    x = np.array([sizes.index(int(q)) for q in rows["query_size"]], dtype=float)
                    for shift, mean_col, std_col, face in (
                        (offsets[2 * index], "paper_stat_mean", "paper_stat_std", palette[label]),
                        (offsets[min(2 * index + 1, len(offsets) - 1)], "paper_mean", "paper_std", "none"),
                    ):
                        means = rows[mean_col].astype(float).to_numpy()
                        stds = rows[std_col].astype(float).fillna(0).to_numpy()
                        shown = ~np.isnan(means)
                        ax.errorbar(
                            x[shown] + shift, means[shown], yerr=stds[shown], fmt="o", color=palette[label],
                            markerfacecolor=face, capsize=2, lw=1,
                        )
                ax.set_xticks(range(len(sizes)), [str(s) for s in sizes])
                ax.set_ylim(-3, 103)
                ax.set_title(short_task(task))
                ax.set_xlabel("Preference queries")
            axes[0, 0].set_ylabel("Success rate (%)")
            handles = _legend_handles(labels, palette) + [
                Line2D([0], [0], marker="o", color="0.3", lw=0, label="ours"),
                Line2D([0], [0], marker="o", color="0.3", markerfacecolor="none", lw=0, label="paper"),
            ]
            scales = sorted(str(s) for s in table["scale"].dropna().unique()) if "scale" in table else []
            fig.suptitle(f"Table 6: parameter efficiency (scale: {', '.join(scales) or 'unknown'})")
            fig.tight_layout()
            fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=len(handles),
                       frameon=False)
            return _save(fig, out_png, out_pdf)
        finally:
            plt.close(fig)


# --------------------------------------------------------------------------------------------
# Pictures of the site: learning curves per table, the paper-versus-ours chart, partial figures


def _save_png(fig, out_png) -> Path:
    out_png = Path(out_png)
    with atomic_path(out_png) as tmp:
        fig.savefig(tmp, format="png", dpi=PNG_DPI, bbox_inches="tight")
    return out_png


def _t_band(values) -> tuple[float, float]:
    """95% t-interval of the seed mean (the verdict's interval), drawn within 0-100%: a success rate
    cannot leave it, though the interval of 5 seeds far apart can; a point for fewer than 2 seeds."""
    values = np.asarray(values, dtype=float)
    mean = float(values.mean())
    if values.size < 2:
        return mean, mean
    low, high = mean_interval(mean, float(values.std()), values.size)
    return max(low, 0.0), min(high, 100.0)


def _size_label(size) -> str:
    return "no queries" if pd.isna(size) else f"{int(size):,} queries"


def _paper_marks(ax, paper: pd.DataFrame, x: float, palette: dict) -> None:
    """The paper's mean ± std (5 seeds) per query size: a dotted line and a diamond at the right edge."""
    for row in paper.itertuples():
        colour = palette.get(_size_label(row.query_size))
        if colour is None or pd.isna(row.paper_mean):
            continue
        ax.axhline(row.paper_mean, color=colour, linestyle=":", linewidth=1.0)
        yerr = 0 if pd.isna(row.paper_std) else row.paper_std
        ax.errorbar([x], [row.paper_mean], yerr=[yerr], fmt="D", color=colour, markersize=4, capsize=2, lw=1)


def _column_label(method: str, arch: str) -> str:
    return f"{METHOD_LABELS.get(method, method)} {arch}"


PRECISION_PALETTE = {"fp32": "#1f4e9c", "bf16": "#d9730d"}


def learning_curve_grid(df_curves: pd.DataFrame, out_png, *, experiment: str, title: str,
                        paper: pd.DataFrame | None = None, scale: str | None = None,
                        note: str | None = None, hue: str = "query_size") -> Path:
    """Learning curves of one table: tasks (rows) x method and network (columns), the number of
    preference queries (or, with ``hue="precision"``, the network precision) as hue; the line is the
    mean over seeds, the band its 95% t-interval (the interval the verdict uses). ``paper`` (the
    table's rows with ``paper_mean`` / ``paper_std``) is marked per query size: a dotted line and a
    diamond with ± std at the right edge."""
    data, resolved_scale = _select(df_curves, experiment, scale)
    df = _with_plot_columns(data)
    if hue == "precision":
        # Curves record a precision only when it is not fp32 (ipl.plan.Run.record).
        df["hue"] = df["precision"].fillna("fp32").astype(str) if "precision" in df else "fp32"
        hue_order = [p for p in PRECISION_PALETTE if p in set(df["hue"])]
        palette = dict(PRECISION_PALETTE)
    else:
        df["hue"] = df["query_size"].map(_size_label)
        sizes = sorted(df["query_size"].dropna().unique())
        hue_order = [_size_label(q) for q in sizes] + (["no queries"] if df["query_size"].isna().any() else [])
        palette = dict(zip(hue_order, sns.color_palette("viridis", n_colors=max(len(hue_order), 1))))
    tasks = list(dict.fromkeys(sorted(df["task"].unique())))
    columns = sorted(dict.fromkeys(zip(df["method"], df["arch"])), key=lambda c: (_method_key(c[0]), c[1]))
    max_step = float(df["step"].max())
    has_paper = paper is not None and paper["paper_mean"].notna().any()
    with _style():
        fig, axes = plt.subplots(len(tasks), len(columns), squeeze=False, sharex=True, sharey=True,
                                 figsize=(PANEL_SIZE[0] * len(columns) + 0.6, PANEL_SIZE[1] * len(tasks) + 0.6))
        try:
            for row, task in enumerate(tasks):
                for col, (method, arch) in enumerate(columns):
                    ax = axes[row, col]
                    cell = df[(df["task"] == task) & (df["method"] == method) & (df["arch"] == arch)]
                    if cell.empty:
                        _empty_panel(ax, "no runs")
                    else:
                        sns.lineplot(data=cell, x="step", y="value_pct", hue="hue", palette=palette,
                                     hue_order=[h for h in hue_order if h in set(cell["hue"])],
                                     estimator="mean", errorbar=_t_band, err_kws={"alpha": 0.12}, ax=ax, legend=False,
                                     marker="o" if cell["step"].nunique() == 1 else None)
                    if has_paper:
                        mine = paper[(paper["task"] == task) & (paper["method"] == method) & (paper["arch"] == arch)]
                        _paper_marks(ax, mine, max_step * 1.04, palette)
                    _format_axes(ax, max_step, _column_label(method, arch) if row == 0 else None)
                axes[row, 0].set_ylabel(short_task(task))
            fig.supxlabel("Gradient steps")
            fig.supylabel("Success rate (%)")
            fig.suptitle(_with_note(f"{title} (scale: {resolved_scale})", note))
            fig.tight_layout()
            handles = _legend_handles(hue_order, palette)
            handles.append(Line2D([0], [0], color="0.3", lw=6, alpha=0.3, label="ours: mean over seeds, 95% CI"))
            if has_paper:
                handles.append(Line2D([0], [0], color="0.3", marker="D", linestyle=":", markersize=4,
                                      label="paper: mean ± std over 5 seeds"))
            fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0),
                       ncol=min(len(handles), 4), frameon=False)
            return _save_png(fig, out_png)
        finally:
            plt.close(fig)


def table6_curves(df_curves: pd.DataFrame, table: pd.DataFrame | None, out_png, scale: str | None = None) -> Path:
    """Table 6's learning curves with the paper's numbers (``table``: results/<scale>/table6.csv)."""
    return learning_curve_grid(df_curves, out_png, experiment="table6", paper=table, scale=scale,
                               title="Table 6, parameter efficiency: success rate over training")


def table2_curves(df_curves: pd.DataFrame, table: pd.DataFrame | None, out_png, scale: str | None = None) -> Path:
    """Table 2's learning curves (the paper's Table 2 numbers are not available: no marks then)."""
    return learning_curve_grid(df_curves, out_png, experiment="table2", paper=table, scale=scale,
                               title="Table 2, data scaling: success rate over training")


def precision_curves(df_curves: pd.DataFrame, out_png, scale: str | None = None) -> Path:
    """The precision check's curves: fp32 and bf16 overlaid per task, method and network."""
    return learning_curve_grid(df_curves, out_png, experiment="precision_check", scale=scale, hue="precision",
                               title="Precision check: fp32 and bf16 runs of the same seeds, 500 queries")


def controls_curves(df_curves: pd.DataFrame, out_png, scale: str | None = None) -> Path:
    return learning_curve_grid(df_curves, out_png, experiment="controls", scale=scale,
                               title="Controls (oracle and zero-reward IQL): success rate over training")


VERDICT_COLOURS = {"agrees": "#1b7f3b", "inconclusive": "#9a6700", "differs": "#b3261e"}
_TABLE_MARKERS = ("o", "s", "^", "v")


def verdict_counts(verdicts) -> dict[str, int]:
    """Counts of the three comparable verdicts, in a fixed order (cells without a paper value or
    without runs are not counted)."""
    counted = pd.Series(list(verdicts), dtype=object).value_counts()
    return {v: int(counted.get(v, 0)) for v in VERDICT_COLOURS}


def counts_text(counts: dict[str, int]) -> str:
    """{"agrees": 9, ...} -> "9 agree, 20 inconclusive, 19 differ"."""
    words = {"agrees": "agree", "inconclusive": "inconclusive", "differs": "differ"}
    return ", ".join(f"{n} {words[v]}" for v, n in counts.items())


def _compared_cells(table: pd.DataFrame) -> pd.DataFrame:
    """Rows with both a paper value and ours; ``ours`` is the mean the verdict compared."""
    ours_column = table["verdict_on"].iloc[0] if "verdict_on" in table and len(table) else "paper_stat_mean"
    cells = table[table["verdict"].isin(list(VERDICT_COLOURS))].copy()
    cells["ours"] = cells[ours_column].astype(float)
    return cells


def paper_versus_ours(tables: dict[str, pd.DataFrame], out_png, scale: str) -> Path:
    """One point per table cell: the paper's mean (x) against ours (y), each with its 95% interval
    (``paper_ci_*``, ``ours_ci_*`` of the table, clipped to the axes), the identity line with the
    verdict's ± tolerance band, coloured by verdict. ``tables`` maps a title ("Table 6") to its table."""
    cells = {name: _compared_cells(t) for name, t in tables.items()}
    cells = {name: c for name, c in cells.items() if not c.empty}
    if not cells:
        raise ValueError("no table cell has both a paper value and runs")
    every = pd.concat(cells.values(), ignore_index=True)
    counts = verdict_counts(every["verdict"])
    low, high = -5.0, 105.0
    with _style():
        fig, ax = plt.subplots(figsize=(6.2, 6.0))
        try:
            ax.plot([low, high], [low, high], color="0.3", linewidth=1, label="ours = paper")
            ax.fill_between([low, high], [low - AGREE_TOLERANCE, high - AGREE_TOLERANCE],
                            [low + AGREE_TOLERANCE, high + AGREE_TOLERANCE], color="0.5", alpha=0.12,
                            linewidth=0, label=f"within ±{AGREE_TOLERANCE:g} points")
            for marker, (name, table) in zip(_TABLE_MARKERS, cells.items()):
                for verdict, colour in VERDICT_COLOURS.items():
                    part = table[table["verdict"] == verdict]
                    if part.empty:
                        continue
                    x, y = part["paper_mean"].to_numpy(float), part["ours"].to_numpy(float)
                    xerr = _clipped_errors(x, part["paper_ci_low"], part["paper_ci_high"], low, high)
                    yerr = _clipped_errors(y, part["ours_ci_low"], part["ours_ci_high"], low, high)
                    label = f"{verdict} ({counts[verdict]})" + (f", {name}" if len(cells) > 1 else "")
                    ax.errorbar(x, y, xerr=xerr, yerr=yerr, fmt=marker, color=colour, ecolor=colour,
                                elinewidth=0.8, alpha=0.85, capsize=0, markersize=5, label=label)
            ax.set_xlim(low, high)
            ax.set_ylim(low, high)
            ax.set_aspect("equal")
            ax.set_xlabel("Paper: mean over 5 seeds, 95% interval (%)")
            ax.set_ylabel("Ours: the paper's statistic over our seeds, 95% interval (%)")
            ax.set_title(f"Paper versus ours, {' + '.join(cells)} (scale: {scale})\n{counts_text(counts)}")
            ax.legend(loc="upper left", frameon=True, fontsize="small")
            fig.tight_layout()
            return _save_png(fig, out_png)
        finally:
            plt.close(fig)


def _clipped_errors(centre, ci_low, ci_high, low: float, high: float) -> np.ndarray:
    """Error-bar lengths below and above ``centre`` for an interval clipped to [low, high]."""
    lower = np.clip(ci_low.to_numpy(float), low, high)
    upper = np.clip(ci_high.to_numpy(float), low, high)
    return np.vstack([np.maximum(centre - lower, 0), np.maximum(upper - centre, 0)])


def missing_runs_note(df_curves: pd.DataFrame, planned: dict[str, int], labels: dict[str, str]) -> str | None:
    """What a figure drawn from the runs that exist lacks: per experiment, the runs found of those
    planned (``planned``: experiment -> number of runs); None when nothing is missing."""
    missing = []
    for experiment, n_planned in planned.items():
        rows = df_curves[df_curves["experiment"] == experiment] if "experiment" in df_curves else df_curves.iloc[:0]
        found = len(rows.drop_duplicates(subset=[c for c in RUN_KEYS if c in rows.columns])) if len(rows) else 0
        if found < n_planned:
            missing.append(f"{labels.get(experiment, experiment)}: {found} of {n_planned} runs finished")
    return f"Partial: drawn from the runs that exist ({'; '.join(missing)})" if missing else None


RUN_KEYS = ("experiment", "task", "method", "arch", "query_size", "seed", "lam", "reward_steps")
