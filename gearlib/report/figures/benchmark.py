"""Figures of the benchmark page: probability of detection and ROC curves of the detectors, and the
classifiers' scores, noise robustness, confusion matrices and leakage, and a figure that says why there is
nothing to draw."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from itertools import product

import numpy as np
import pandas as pd
from matplotlib import colormaps
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from sklearn.metrics import roc_curve

from gearlib.core.noise_levels import clean_first
from gearlib.ml.detection import DETECTOR_KEYS, recall_columns
from gearlib.ml.pod import FITTED, pod_curve
from gearlib.report.figures.common import figure_grid

#: Axis label of each classification / regression score column.
METRIC_LABELS = {
    "accuracy": "accuracy [-]",
    "balanced_accuracy": "balanced accuracy [-]",
    "f1_macro": "macro F1 [-]",
    "mae_mm": "mean absolute error [mm]",
    "r2": "R² [-]",
}



def _variant_level_cells(frame: pd.DataFrame) -> tuple[list[list[tuple[str, str]]], int]:
    """One row per variant of its (variant, noise level) panels, the cleanest first, and the
    number of columns: variants of different noise models have their own levels."""
    rows = [[(v, lv) for lv in clean_first(frame.loc[frame["variant"] == v, "noise_level"])]
            for v in pd.unique(frame["variant"])]
    return rows, max([len(r) for r in rows] + [1])


def _cell_axes(cells: list[list[tuple[str, str]]], ax: np.ndarray):
    """Each (variant, level) panel with its axes; the axes a variant with fewer levels leaves empty are hidden."""
    for r, row in enumerate(cells):
        for c in range(len(row), ax.shape[1]):
            ax[r, c].set_axis_off()
        for c, cell in enumerate(row):
            yield cell, ax[r, c]

def _bars(a, table: pd.DataFrame, err: pd.DataFrame | None = None) -> None:
    """Grouped bars: one group per row of ``table``, one bar per column."""
    n = table.shape[1]
    width = 0.8 / max(n, 1)
    x = np.arange(len(table))
    for i, col in enumerate(table.columns):
        yerr = None if err is None else err[col].to_numpy()
        a.bar(x + (i - (n - 1) / 2) * width, table[col].to_numpy(), width, yerr=yerr,
              capsize=2, label=str(col))
    a.set_xticks(x, [str(i) for i in table.index], fontsize=8, rotation=15)


def scores_figure(scores: pd.DataFrame, metrics: Mapping[str, str]) -> Figure:
    """Mean score and fold spread per protocol and model, one panel per task.

    Parameters
    ----------
    scores : DataFrame
        Rows of ``scores.parquet`` (columns ``task``, ``model``, ``protocol``, ``fold`` and the
        metric columns), already restricted to one noise level and channel set.
    metrics : mapping of str to str
        Task -> metric column drawn for it (e.g. balanced accuracy, MAE).
    """
    tasks = [t for t in metrics if t in set(scores["task"])]
    fig, ax = figure_grid(len(tasks), 1, 12.0, 3.3 * len(tasks) + 0.4)
    for a, task in zip(ax[:, 0], tasks):
        metric = metrics[task]
        sub = scores[scores["task"] == task]
        g = sub.groupby(["protocol", "model"])[metric]
        order = {"index": list(pd.unique(sub["protocol"])), "columns": list(pd.unique(sub["model"]))}
        _bars(a, g.mean().unstack("model").reindex(**order),
              g.std(ddof=0).unstack("model").reindex(**order))
        if metric == "mae_mm":
            a.set_yscale("log")  # one poor model's error would flatten every other bar
        a.set_ylabel(METRIC_LABELS.get(metric, metric) + (" (log)" if metric == "mae_mm" else ""),
                     fontsize=8)
        a.set_title(f"task: {task}", loc="left", fontsize=9)
        a.grid(axis="y", alpha=0.3, which="both")
        a.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
    ax[-1, 0].set_xlabel("protocol (error bars: standard deviation over folds)")
    fig.suptitle("Scores per protocol and model")
    return fig


def noise_figure(same: pd.DataFrame, cross: pd.DataFrame, metrics: Mapping[str, str]) -> Figure:
    """Score against sensor noise level, one colour per model, one panel per task.

    Parameters
    ----------
    same : DataFrame
        Score rows trained and tested at the same level (solid lines); models scored at one
        level only are left out.
    cross : DataFrame
        Score rows trained at the cleanest level and tested at each level (dashed lines).
    metrics : mapping of str to str
        Task -> metric column. Points are means over folds, at each ``noise_level`` from the cleanest.
    """
    # only models scored at more than one level make a curve
    levels = same.groupby(["task", "model"])["noise_level"].transform("nunique")
    same = same[levels > 1]
    tasks = [t for t in metrics if t in set(same["task"]) | set(cross["task"])]
    models = list(pd.unique(pd.concat([same["model"], cross["model"]])))
    color = {m: colormaps["tab10"](i % 10) for i, m in enumerate(models)}
    fig, ax = figure_grid(1, max(len(tasks), 1), 4.5 * max(len(tasks), 1), 3.6)
    if not tasks:
        ax[0, 0].text(0.5, 0.5, "no scores at more than one noise level", ha="center",
                      va="center", transform=ax[0, 0].transAxes)
        ax[0, 0].set_axis_off()
        return fig
    order = clean_first(pd.concat([same["noise_level"], cross["noise_level"]]))
    for a, task in zip(ax[0], tasks):
        metric = metrics[task]
        for df, style in ((same, "-"), (cross, "--")):
            sub = df[df["task"] == task]
            mean = sub.groupby(["noise_level", "model"])[metric].mean().unstack("model")
            mean = mean.reindex(order)
            for model in mean.columns:
                a.plot(range(len(order)), mean[model], style, color=color[model], marker="o", ms=3)
        a.set_xticks(range(len(order)), order, fontsize=7)
        a.set_xlabel("noise level (the cleanest first)")
        a.set_ylabel(METRIC_LABELS.get(metric, metric), fontsize=8)
        a.set_title(f"task: {task}", fontsize=9)
        a.grid(alpha=0.3)
    handles = [Line2D([], [], color=color[m], marker="o", ms=3, label=m) for m in models]
    handles += [Line2D([], [], color="k", ls="-", label="trained at the tested level"),
                Line2D([], [], color="k", ls="--", label="trained at the cleanest level")]
    ax[0, -1].legend(handles=handles, fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
    fig.suptitle("Noise robustness")
    return fig


def confusion_figure(matrices: Mapping[str, pd.DataFrame]) -> Figure:
    """Confusion matrices as heat maps, rows normalised to the true class.

    Parameters
    ----------
    matrices : mapping of str to DataFrame
        Panel title -> square count table (index: true class, columns: predicted class).
    """
    n = len(matrices)
    ncols = min(n, 4)
    nrows = math.ceil(n / ncols)
    fig, ax = figure_grid(nrows, ncols, 3.6 * ncols, 3.9 * nrows)
    for a in ax.flat[n:]:
        a.set_visible(False)
    for a, (title, m) in zip(ax.flat, matrices.items()):
        counts = m.to_numpy(dtype=float)
        totals = counts.sum(axis=1, keepdims=True)
        frac = np.divide(counts, totals, out=np.zeros_like(counts), where=totals > 0)
        im = a.imshow(frac, vmin=0.0, vmax=1.0, cmap="Blues")
        for (i, j), v in np.ndenumerate(frac):
            a.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=7,
                   color="white" if v > 0.6 else "black")
        a.set_xticks(range(m.shape[1]), [str(c) for c in m.columns], fontsize=7, rotation=45)
        a.set_yticks(range(m.shape[0]), [str(c) for c in m.index], fontsize=7)
        a.set_xlabel("predicted", fontsize=8)
        a.set_ylabel("true", fontsize=8)
        a.set_title(title, fontsize=9)
    fig.colorbar(im, ax=ax.ravel().tolist(), shrink=0.8, label="fraction of the true class [-]")
    fig.suptitle("Confusion matrices (summed over folds)")
    return fig


def message_figure(text: str) -> Figure:
    """A figure of one sentence, where a page's figure has nothing to show (the workflow declares the
    figure either way)."""
    fig, ax = figure_grid(1, 1, 6.0, 1.6)
    ax[0, 0].set_axis_off()
    ax[0, 0].text(0.5, 0.5, text, ha="center", va="center", fontsize=10, wrap=True)
    return fig


def leakage_figure(scores: pd.DataFrame, metrics: Mapping[str, str],
                   protocols: Sequence[str]) -> Figure:
    """Random-window split against group split: the same models, one panel per task.

    ``scores`` holds the rows of the compared ``protocols`` (first the leaky one) at one noise
    level and channel set; tasks scored under only some of them are left out.
    """
    tasks = [t for t in metrics
             if set(protocols) <= set(scores.loc[scores["task"] == t, "protocol"])]
    fig, ax = figure_grid(1, len(tasks), 4.8 * len(tasks), 3.8)
    for a, task in zip(ax[0], tasks):
        metric = metrics[task]
        sub = scores[(scores["task"] == task) & scores["protocol"].isin(protocols)]
        g = sub.groupby(["model", "protocol"])[metric]
        order = {"index": list(pd.unique(sub["model"])), "columns": list(protocols)}
        _bars(a, g.mean().unstack("protocol").reindex(**order),
              g.std(ddof=0).unstack("protocol").reindex(**order))
        a.set_ylabel(METRIC_LABELS.get(metric, metric), fontsize=8)
        a.set_title(f"task: {task}", fontsize=9)
        a.grid(axis="y", alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle("Leakage: windows split at random against runs kept together")
    return fig


def _detector_label(row) -> str:
    return (f"{row['detector']} · {row['channel_set']} · {row['baseline']} ({row['protocol']}; "
            f"{row['features']} features, {row['folds']} folds)")


def pod_figure(chosen: pd.DataFrame, pods: pd.DataFrame, curves: pd.DataFrame) -> Figure:
    """Probability of detection against crack depth, one panel per variant and noise level.

    Parameters
    ----------
    chosen : DataFrame
        Rows of ``detection_metrics.parquet`` (the detectors drawn, one target false-alarm
        rate): their ``recall_<q>mm`` columns are the hit fractions drawn as points.
    pods : DataFrame
        ``pod.parquet``: the fitted curve (``b0``, ``b1``, ``link``, ``scale``), ``a90_mm``,
        ``a90_95_mm`` of each.
    curves : DataFrame
        ``pod_curves.parquet``: the lower 95 % confidence band (``pod`` against ``depth_95_mm``).
    """
    keys = [*DETECTOR_KEYS, "fa_target"]
    cells, ncols = _variant_level_cells(chosen)
    variants = list(pd.unique(chosen["variant"]))
    fig, ax = figure_grid(len(variants), ncols, 4.6 * ncols, 4.0 * len(variants))
    rec = recall_columns(chosen)
    depths = np.array([float(c[len("recall_"):-2]) for c in rec])
    grid = np.linspace(depths.min(), depths.max(), 200) if depths.size else np.array([])
    labels = list(pd.unique(chosen.apply(_detector_label, axis=1)))
    color = {lab: colormaps["tab10"](i % 10) for i, lab in enumerate(labels)}
    merged = chosen.merge(pods, on=keys, how="left")
    for (variant, lv), a in _cell_axes(cells, ax):
        for _, r in merged[(merged["noise_level"] == lv) & (merged["variant"] == variant)].iterrows():
            c = color[_detector_label(r)]
            a.plot(depths, r[rec].to_numpy(float), "o", color=c, ms=4)
            if r["status"] in FITTED:
                a.plot(grid, pod_curve(grid, r["b0"], r["b1"], r["link"], r["scale"]), "-", color=c, lw=1.2)
                band = curves
                for k in keys:
                    band = band[band[k] == r[k]]
                # drawn inside the tested depths only: beyond them it would be extrapolation
                band = band[np.isfinite(band["depth_95_mm"]) & (band["depth_95_mm"] <= depths.max())]
                a.plot(band["depth_95_mm"], band["pod"], ":", color=c, lw=1.0)
            if r["status"] == "fitted":
                a.axvline(r["a90_mm"], color=c, ls="--", lw=0.8)
                if np.isfinite(r["a90_95_mm"]):
                    a.plot([r["a90_95_mm"]], [0.9], "v", color=c, ms=6)
        a.axhline(0.9, color="0.5", lw=0.6)
        a.set_ylim(-0.03, 1.03)
        a.set_xlabel("crack depth q [mm]")
        a.set_ylabel("probability of detection [-]")
        a.set_title(f"{variant}: {lv}, target false-alarm rate {chosen['fa_target'].iloc[0]:.0%}",
                    fontsize=9)
        a.grid(alpha=0.3)
    handles = [Line2D([], [], color=color[lab], marker="o", ms=4, label=lab) for lab in labels]
    handles += [Line2D([], [], color="k", ls="-", label="fitted POD (hit/miss, MLE)"),
                Line2D([], [], color="k", ls=":", label="95 % lower confidence band"),
                Line2D([], [], color="k", ls="--", label="a90"),
                Line2D([], [], color="k", marker="v", ls="", label="a90/95")]
    fig.legend(handles=handles, fontsize=7, loc="outside lower center", ncols=2)
    fig.suptitle("Probability of detection against crack depth (points: fraction of windows detected)")
    return fig


def roc_figure(detections: pd.DataFrame, chosen: pd.DataFrame, alphas: Sequence[float]) -> Figure:
    """ROC curves of the ``chosen`` detectors, one panel per variant and noise level.

    ``detections`` is ``detections.parquet`` (``score`` per test window); each curve pools the
    test windows of every fold (``sklearn.metrics.roc_curve``). Vertical lines mark the target
    false-alarm rates ``alphas``.
    """
    cells, ncols = _variant_level_cells(chosen)
    variants = list(pd.unique(chosen["variant"]))
    fig, ax = figure_grid(len(variants), ncols, 4.6 * ncols, 4.0 * len(variants))
    labels = list(pd.unique(chosen.apply(_detector_label, axis=1)))
    color = {lab: colormaps["tab10"](i % 10) for i, lab in enumerate(labels)}
    sel = detections.merge(chosen[DETECTOR_KEYS].drop_duplicates(), on=DETECTOR_KEYS)
    for (variant, lv), a in _cell_axes(cells, ax):
        for key, g in sel[(sel["noise_level"] == lv) & (sel["variant"] == variant)].groupby(DETECTOR_KEYS, sort=False):
            fpr, tpr, _ = roc_curve(g["crack_depth_mm"] > 0, g["score"])
            lab = _detector_label(dict(zip(DETECTOR_KEYS, key)))
            a.plot(fpr, tpr, color=color[lab], lw=1.2, label=lab)
        for alpha in alphas:
            a.axvline(alpha, color="0.5", ls="--", lw=0.6)
        chance = np.linspace(0.0, 1.0, 401)  # many points: the diagonal is curved on this axis
        a.plot(chance, chance, color="0.7", lw=0.6)
        a.set_xscale("symlog", linthresh=0.01)
        a.set_xlim(0, 1)
        a.set_xlabel("false-alarm rate [-] (linear below 0.01, log above)")
        a.set_ylabel("detection rate [-]")
        a.set_title(f"{variant}: {lv}", fontsize=9)
        a.grid(alpha=0.3)
    legend = {}
    for a in ax.ravel():
        legend.update(zip(*reversed(a.get_legend_handles_labels())))
    fig.legend(list(legend.values()), list(legend), fontsize=7, loc="outside lower center", ncols=2)
    fig.suptitle("ROC curves (test windows of every fold; dashed: target false-alarm rates)")
    return fig


def a90_revolutions_figure(curves: pd.DataFrame, depth_range_mm: tuple[float, float]) -> Figure:
    """a90 against the revolutions averaged N, on log axes: one row per variant, one column per
    detector (the reference, the best on the standard features, the best on the specimen-baseline
    ones), one line per noise level, with the 1/√N expectation from its first fitted a90 (dotted).

    Parameters
    ----------
    curves : DataFrame
        ``averaging_a90.parquet`` (:func:`gearlib.ml.averaging.a90_by_revolutions`), one folds scheme.
    depth_range_mm : (float, float)
        The shallowest and deepest tested crack depths [mm]: a90 is only known inside them. A bound
        (every crack found, or a90 between two tested depths) is drawn as an open triangle at it,
        a90 beyond the deepest depth as a triangle at the top.
    """
    panels = [("reference", "standard"), ("best", "standard"), ("best", "specimen_baseline")]
    panels = [p for p in panels if ((curves["choice"] == p[0]) & (curves["features"] == p[1])).any()]
    variants = list(pd.unique(curves["variant"]))
    per_variant = {v: clean_first(curves.loc[curves["variant"] == v, "noise_level"]) for v in variants}
    # the i-th cleanest level of every variant in one colour
    color = {lv: colormaps["viridis"](i / max(len(lvs) - 1, 1) * 0.85)
             for lvs in per_variant.values() for i, lv in enumerate(lvs)}
    fig, ax = figure_grid(len(variants), len(panels), 4.4 * len(panels), 3.8 * len(variants))
    low, high = depth_range_mm
    top = high * 1.25
    for (variant, (choice, features)), a in zip(product(variants, panels), ax.ravel()):
        sel = curves[(curves["variant"] == variant) & (curves["choice"] == choice) & (curves["features"] == features)]
        for lv in per_variant[variant]:
            g = sel[sel["noise_level"] == lv].sort_values("revolutions_averaged")
            if not len(g):
                continue
            n = g["revolutions_averaged"].to_numpy(float)
            upper = g["a90_upper_mm"].to_numpy(float)
            fitted = (g["status"] == "fitted").to_numpy()
            shown = np.where(np.isfinite(upper), upper, top)
            a.plot(n, shown, "-", color=color[lv], lw=1.2, label=lv)
            a.plot(n[fitted], shown[fitted], "o", color=color[lv], ms=4)
            a.plot(n[~fitted & np.isfinite(upper)], shown[~fitted & np.isfinite(upper)], "v", mfc="none",
                   color=color[lv], ms=6)
            a.plot(n[~np.isfinite(upper)], shown[~np.isfinite(upper)], "^", color=color[lv], ms=6)
            if fitted.any():  # from the first fitted a90: what falling sensor noise alone would give
                k = int(np.argmax(fitted))
                a.plot(n[k:], upper[k] * np.sqrt(n[k] / n[k:]), ":", color=color[lv], lw=1.0)
        a.axhspan(low * 0.5, low, color="0.9", zorder=0)
        a.axhline(high, color="0.6", lw=0.6)
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_ylim(low * 0.5, top * 1.1)
        ladder = sorted(pd.unique(curves["revolutions_averaged"]))
        a.set_xticks(ladder, [f"{int(v)}" for v in ladder])
        a.set_yticks([v for v in (0.2, 0.3, 0.5, 0.7, 1.0) if low * 0.5 <= v <= top],
                     [f"{v:g}" for v in (0.2, 0.3, 0.5, 0.7, 1.0) if low * 0.5 <= v <= top])
        a.minorticks_off()
        a.set_xlabel("revolutions averaged N")
        a.set_ylabel("a90 [mm]")
        a.set_title(f"{variant}: {choice} detector, {features} features", fontsize=9)
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=7, title="noise level", title_fontsize=7)
    handles = [Line2D([], [], color="k", marker="o", ls="-", ms=4, label="a90 (fitted)"),
               Line2D([], [], color="k", marker="v", mfc="none", ls="", label="a90 at or below (a bound)"),
               Line2D([], [], color="k", marker="^", ls="", label="not reached at the deepest depth"),
               Line2D([], [], color="k", ls=":", label="1/√N from the first fitted a90")]
    fig.legend(handles=handles, fontsize=7, loc="outside lower center", ncols=4)
    fig.suptitle("a90 against the revolutions averaged (grey band: below the shallowest tested depth)")
    return fig
