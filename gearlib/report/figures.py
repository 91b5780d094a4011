"""Figures of the paper reproduction, the dataset and the benchmark.

Every function takes DataFrames (the pipeline's tables, columns as documented in the project's
contracts) and returns a :class:`matplotlib.figure.Figure`. Figures are built with the
object-oriented API on the Agg canvas (no pyplot state, no display needed), with SI units on
every axis. :func:`figure_png` turns one into PNG bytes without a timestamp, so the same input
gives the same bytes.
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping, Sequence
from itertools import product

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from gearlib.core.channels import channel_label, channel_unit
from gearlib.signals.features import in_signal_unit

#: Axis label of each classification / regression score column.
METRIC_LABELS = {
    "accuracy": "accuracy [-]",
    "balanced_accuracy": "balanced accuracy [-]",
    "f1_macro": "macro F1 [-]",
    "mae_mm": "mean absolute error [mm]",
    "r2": "R² [-]",
}

FIGURE_DPI = 100


def figure_png(fig: Figure, dpi: int = FIGURE_DPI) -> bytes:
    """PNG bytes of ``fig``, without the software/date metadata so that output is reproducible."""
    buf = io.BytesIO()
    FigureCanvasAgg(fig)
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()


def _figure(nrows: int, ncols: int, width: float, height: float, **kw) -> tuple[Figure, np.ndarray]:
    fig = Figure(figsize=(width, height), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axes


def _depth_colors(depths: Sequence[float]) -> dict[float, tuple]:
    """One colour per crack depth, from healthy (dark blue) to deepest (orange)."""
    from matplotlib import colormaps

    cmap = colormaps["plasma"]
    depths = sorted(depths)
    n = max(len(depths) - 1, 1)
    return {q: cmap(0.85 * i / n) for i, q in enumerate(depths)}


def _q_label(q_mm: float) -> str:
    return f"q = {q_mm:g} mm" + (" (healthy)" if q_mm == 0 else "")


# --------------------------------------------------------------------------- paper: stiffness

def stiffness_figure(
    tables: Mapping[float, pd.DataFrame],
    single_pair: Mapping[float, pd.DataFrame],
    teeth_pinion: int,
    tooth_width_m: float,
) -> Figure:
    """Single-pair and total mesh stiffness for several crack depths.

    Parameters
    ----------
    tables : mapping of float to DataFrame
        Crack depth q [mm] -> mesh stiffness over one pinion revolution (columns
        ``pinion_angle_rad``, ``mesh_stiffness_N_per_m``).
    single_pair : mapping of float to DataFrame
        Crack depth q [mm] -> stiffness of the cracked tooth's pair while it is in contact
        (columns ``pinion_angle_rad``, ``single_pair_N_per_m``).
    teeth_pinion : int
        z1, to mark the mesh periods [-].
    tooth_width_m : float
        Calibrated face width L [m], stated in the title.

    Returns
    -------
    Figure
        (a) the cracked tooth's single-pair stiffness, (b) the mesh stiffness over the
        cracked tooth's contact, (c) the stiffness lost to the crack over a whole revolution
        (against the smallest depth in ``tables``, the healthy one).
    """
    colors = _depth_colors(list(tables))
    fig, ax = _figure(1, 3, 14.0, 4.2)
    mesh_deg = 360.0 / teeth_pinion
    healthy = tables[min(tables)]["mesh_stiffness_N_per_m"].to_numpy()
    for q in sorted(tables):
        t = tables[q]
        deg = np.degrees(t["pinion_angle_rad"].to_numpy())
        k = t["mesh_stiffness_N_per_m"].to_numpy()
        sp = single_pair[q]
        ax[0, 0].plot(np.degrees(sp["pinion_angle_rad"]), sp["single_pair_N_per_m"] * 1e-6,
                      color=colors[q], label=_q_label(q))
        ax[0, 0].set_xlim(0.0, np.degrees(sp["pinion_angle_rad"].max()))
        zoom = deg <= 3.0 * mesh_deg
        ax[0, 1].plot(deg[zoom], k[zoom] * 1e-6, color=colors[q], label=_q_label(q))
        ax[0, 2].plot(deg, (healthy - k) * 1e-6, color=colors[q], lw=1.0, label=_q_label(q))
    ax[0, 0].set_title("(a) single tooth pair, cracked tooth")
    ax[0, 1].set_title("(b) mesh stiffness, cracked tooth in mesh")
    ax[0, 2].set_title("(c) loss against healthy, one revolution")
    ax[0, 0].set_ylabel("single-pair stiffness [N/µm]")
    ax[0, 1].set_ylabel("mesh stiffness k_m [N/µm]")
    ax[0, 2].set_ylabel("k_m(q = 0) − k_m(q) [N/µm]")
    for a in ax[0, :2]:
        for k_m in range(4):
            a.axvline(k_m * mesh_deg, color="0.8", lw=0.6, zorder=0)
    for a in ax[0]:
        a.set_xlabel("pinion angle θ₁ [°]")
        a.grid(alpha=0.3)
    ax[0, 0].legend(loc="lower center", fontsize=8)
    fig.suptitle(f"Mesh stiffness, calibrated tooth width L = {tooth_width_m * 1e3:.3f} mm "
                 f"(grey lines: mesh periods of {mesh_deg:g}°)")
    return fig


def reading_figure(readings: pd.DataFrame, healthy: pd.DataFrame) -> Figure:
    """Stiffness lost to the crack under two readings of the crack point g.

    Parameters
    ----------
    readings : DataFrame
        Columns ``reading``, ``crack_depth_mm``, ``pinion_angle_rad``,
        ``mesh_stiffness_N_per_m``.
    healthy : DataFrame
        The q = 0 revolution table (``pinion_angle_rad``, ``mesh_stiffness_N_per_m``); the loss
        k_m(0) - k_m(q) is taken at the same angles.
    """
    k0 = healthy.set_index("pinion_angle_rad")["mesh_stiffness_N_per_m"]
    depths = sorted(readings["crack_depth_mm"].unique())
    fig, ax = _figure(1, len(depths), 4.6 * len(depths), 3.8, sharey=True)
    styles = ["-", "--", ":", "-."]
    for a, q in zip(ax[0], depths):
        sub = readings[readings["crack_depth_mm"] == q]
        for style, (name, grp) in zip(styles, sub.groupby("reading", sort=True)):
            loss = k0.reindex(grp["pinion_angle_rad"]).to_numpy() - grp["mesh_stiffness_N_per_m"].to_numpy()
            a.plot(np.degrees(grp["pinion_angle_rad"]), loss * 1e-6, style, lw=1.5, label=name)
        a.set_title(_q_label(q), fontsize=10)
        a.set_xlabel("pinion angle θ₁ [°]")
        a.grid(alpha=0.3)
    ax[0, 0].set_ylabel("k_m(q = 0) − k_m(q) [N/µm]")
    ax[0, 0].legend(fontsize=8, title="reading of g")
    fig.suptitle("Stiffness lost to the crack under two readings of the crack point g")
    return fig


def fem_crack_figure(curves: pd.DataFrame) -> Figure:
    """The crack's added compliance along the path by the potential-energy model and by FE.

    Parameters
    ----------
    curves : DataFrame
        `gearlib.physics.fem.pem_fem_comparison` curves: ``crack_depth_mm``, ``model``,
        ``s_minus_pitch_mm``, ``added_compliance_m_per_N``.
    """
    depths = sorted(curves["crack_depth_mm"].unique())
    fig, ax = _figure(1, len(depths), 3.4 * len(depths), 3.8, sharey=True)
    styles = {"fem": ("-", "k"), "pem:half_thickness": ("--", "C0"), "pem:crack_tip": (":", "C1")}
    for a, q in zip(ax[0], depths):
        sub = curves[curves["crack_depth_mm"] == q]
        for name, grp in sub.groupby("model", sort=True):
            style, colour = styles.get(name, ("-.", "C2"))
            a.plot(grp["s_minus_pitch_mm"], grp["added_compliance_m_per_N"] * 1e9, style, color=colour,
                   lw=1.5, marker="." if name == "fem" else None, ms=3, label=name)
        a.axvline(0.0, color="0.6", lw=0.8)
        a.set_title(_q_label(q), fontsize=10)
        a.set_xlabel("s − s_pitch [mm]")
        a.grid(alpha=0.3)
    ax[0, 0].set_ylabel("added compliance dC [µm/kN = 1e-9 m/N]")
    ax[0, 0].legend(fontsize=8)
    fig.suptitle("The crack's added compliance along the path: potential energy against finite elements")
    return fig


# --------------------------------------------------------------------------- paper: dynamics

def time_response_figure(
    signals: Mapping[float, pd.DataFrame],
    channel: str,
    speed_rpm: float,
    teeth_pinion: int,
    zoom_mesh_periods: float = 4.0,
) -> Figure:
    """Time response of one channel for several crack depths, the crack's part and a zoom.

    Parameters
    ----------
    signals : mapping of float to DataFrame
        Crack depth q [mm] -> simulated time series (``time_s`` and ``channel``), all on the
        same time grid; the smallest depth is the healthy reference.
    channel : str
        Column to plot, e.g. ``acc_y2``.
    speed_rpm : float
        Pinion speed n_p [rpm]; the pinion revolution period 60/n_p [s] is marked.
    teeth_pinion : int
        z1, for the mesh period of the zoom window [-].
    zoom_mesh_periods : float
        Width of the zoom window in mesh periods, centred where the deepest crack changes the
        response most.

    Returns
    -------
    Figure
        One row per crack depth: the whole record with the pinion revolutions marked and its
        zoom, then the difference from the healthy response (the part the crack adds) and its
        zoom; the zoom window is the same in every row.
    """
    depths = sorted(signals)
    colors = _depth_colors(depths)
    t_rev = 60.0 / speed_rpm
    t_mesh = t_rev / teeth_pinion
    ref = signals[depths[0]]
    t = ref["time_s"].to_numpy()
    x0 = ref[channel].to_numpy()
    for q in depths[1:]:
        if not np.array_equal(signals[q]["time_s"].to_numpy(), t):
            raise ValueError(f"the run for q = {q:g} mm is not on the healthy run's time grid")
    diff_deep = signals[depths[-1]][channel].to_numpy() - x0
    t_peak = float(t[np.argmax(np.abs(diff_deep))])
    lo, hi = t_peak - zoom_mesh_periods * t_mesh / 2, t_peak + zoom_mesh_periods * t_mesh / 2
    win = (t >= lo) & (t <= hi)
    revs = np.arange(math.ceil(t[0] / t_rev), int(t[-1] / t_rev) + 1) * t_rev
    d_max = float(np.abs(diff_deep).max()) or 1.0
    fig, ax = _figure(len(depths), 4, 17.0, 2.3 * len(depths) + 0.6,
                      gridspec_kw={"width_ratios": [1.5, 1, 1.5, 1]})
    for row, q in enumerate(depths):
        x = signals[q][channel].to_numpy()
        for col, y in ((0, x), (2, x - x0)):
            ax[row, col].plot(t, y, color=colors[q], lw=0.4 if col == 0 else 0.6)
            for r in revs:
                ax[row, col].axvline(r, color="0.4", ls=":", lw=0.8)
            ax[row, col].axvspan(lo, hi, color="0.85", zorder=0)
            ax[row, col + 1].plot(t[win] * 1e3, y[win], color=colors[q], lw=1.0)
        for col in (2, 3):
            ax[row, col].set_ylim(-1.1 * d_max, 1.1 * d_max)
        for a in ax[row]:
            a.set_ylabel(channel_label(channel), fontsize=7)
            a.grid(alpha=0.3)
        ax[row, 0].set_title(_q_label(q), loc="left", fontsize=9)
    for col, unit in enumerate(("s", "ms", "s", "ms")):
        ax[-1, col].set_xlabel(f"time t [{unit}]")
    ax[0, 0].set_title("response", fontsize=9)
    ax[0, 1].set_title(f"zoom: {zoom_mesh_periods:g} mesh periods (shaded)", fontsize=9)
    ax[0, 2].set_title("difference from the healthy response", fontsize=9)
    ax[0, 3].set_title("zoom of the difference", fontsize=9)
    fig.suptitle(f"Time response of {channel} at {speed_rpm:g} rpm "
                 f"(dotted: pinion revolutions, every {t_rev * 1e3:.1f} ms)")
    return fig


def spectrum_figure(
    spectra: Mapping[float, pd.DataFrame],
    channel: str,
    mesh_frequency_Hz: float,
    shaft_frequency_Hz: float,
    harmonics: int = 4,
    sidebands: int = 6,
    zoom_harmonic: int = 1,
) -> Figure:
    """Amplitude spectra for several crack depths: mesh harmonics and shaft-order sidebands.

    Parameters
    ----------
    spectra : mapping of float to DataFrame
        Crack depth q [mm] -> one-sided amplitude spectrum (columns ``frequency_Hz``,
        ``amplitude``, the amplitude in the channel's unit).
    channel : str
        Channel the spectra belong to (for the unit).
    mesh_frequency_Hz, shaft_frequency_Hz : float
        f_m = z1 f_s and the pinion shaft frequency f_s [Hz].
    harmonics : int
        Mesh harmonics shown in the overview.
    sidebands : int
        Sideband orders k marked in the zoom.
    zoom_harmonic : int
        The zoom shows h f_m ± (sidebands + 1) f_s for this harmonic h.

    Returns
    -------
    Figure
        One row per crack depth, logarithmic amplitude axes: (left) 0 to (harmonics + 0.5) f_m
        with the harmonics marked, (right) the zoom with the sidebands marked.
    """
    depths = sorted(spectra)
    colors = _depth_colors(depths)
    fig, ax = _figure(len(depths), 2, 13.0, 2.3 * len(depths) + 0.6,
                      gridspec_kw={"width_ratios": [1.6, 1]}, sharey="row")
    f_hi = (harmonics + 0.5) * mesh_frequency_Hz
    centre = zoom_harmonic * mesh_frequency_Hz
    z_lo = centre - (sidebands + 1) * shaft_frequency_Hz
    z_hi = centre + (sidebands + 1) * shaft_frequency_Hz
    unit = channel_unit(channel)
    tiny = np.finfo(float).tiny
    for row, q in enumerate(depths):
        s = spectra[q]
        f = s["frequency_Hz"].to_numpy()
        a = np.maximum(s["amplitude"].to_numpy(), tiny)
        band = (f > 0) & (f <= f_hi)
        ax[row, 0].semilogy(f[band], a[band], color=colors[q], lw=0.6)
        for h in range(1, harmonics + 1):
            ax[row, 0].axvline(h * mesh_frequency_Hz, color="0.5", ls="--", lw=0.7, zorder=0)
        ax[row, 0].axvspan(z_lo, z_hi, color="0.88", zorder=0)
        zoom = (f >= z_lo) & (f <= z_hi)
        ax[row, 1].semilogy(f[zoom], a[zoom], color=colors[q], lw=0.9, marker=".", ms=3)
        for k in range(-sidebands, sidebands + 1):
            ax[row, 1].axvline(centre + k * shaft_frequency_Hz,
                               color="0.3" if k == 0 else "0.7", ls="--" if k == 0 else ":",
                               lw=0.7, zorder=0)
        ax[row, 0].set_title(_q_label(q), loc="left", fontsize=9)
        ax[row, 0].set_ylabel(f"amplitude [{unit}]", fontsize=8)
        for a_ in ax[row]:
            a_.grid(alpha=0.3)
    ax[-1, 0].set_xlabel("frequency f [Hz]")
    ax[-1, 1].set_xlabel("frequency f [Hz]")
    ax[0, 0].set_title(f"dashed: mesh harmonics h·f_m, f_m = {mesh_frequency_Hz:g} Hz; "
                       "shaded: zoom", fontsize=9)
    ax[0, 1].set_title(f"zoom on {zoom_harmonic}·f_m, dotted: sidebands ± k·f_s, "
                       f"f_s = {shaft_frequency_Hz:.2f} Hz", fontsize=9)
    fig.suptitle(f"Amplitude spectrum of {channel}")
    return fig


def table3_figure(ours: pd.DataFrame, paper: pd.DataFrame, indices: Sequence[str]) -> Figure:
    """Trend of each Table 3 index with crack depth: ours per channel and the paper's.

    Each index is divided by its healthy (q = 0) value, so channels whose indices differ in size
    share an axis and the trend is what is compared (the absolute values are in the table).

    Parameters
    ----------
    ours : DataFrame
        Columns ``channel``, ``crack_depth_mm`` and one column per index.
    paper : DataFrame
        Columns ``crack_depth_mm`` and the same index columns (the published values).
    indices : sequence of str
        Index columns to plot, one panel each.
    """
    def relative(df: pd.DataFrame, name: str) -> pd.Series:
        df = df.sort_values("crack_depth_mm").set_index("crack_depth_mm")[name]
        return df / df.loc[0.0]

    fig, ax = _figure(2, len(indices), 3.1 * len(indices), 6.4, sharey="row")
    for j, name in enumerate(indices):
        for channel, grp in ours.groupby("channel", sort=True):
            r = relative(grp, name)
            ax[0, j].plot(r.index, r.to_numpy(), marker="o", ms=3, lw=1, label=channel)
            ax[1, j].plot(r.index, 100.0 * (r.to_numpy() - 1.0), marker="o", ms=3, lw=1)
        r = relative(paper, name)
        ax[0, j].plot(r.index, r.to_numpy(), "k--", marker="s", ms=5, lw=1.8, label="paper")
        ax[0, j].axhline(1.0, color="0.6", lw=0.7)
        ax[0, j].set_title(name.replace("_", " "), fontsize=9)
        ax[1, j].set_xlabel("crack depth q [mm]")
        for a in ax[:, j]:
            a.grid(alpha=0.3)
    ax[0, 0].set_ylabel("index / index at q = 0 [-]")
    ax[1, 0].set_ylabel("ours only: change from q = 0 [%]")
    ax[0, -1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.0))
    fig.suptitle("Table 3 indices relative to the healthy value: every channel and the paper "
                 "(top), ours magnified (bottom)")
    return fig


# --------------------------------------------------------------------------- dataset

def window_counts(features: pd.DataFrame) -> pd.DataFrame:
    """Number of windows per operating condition (rows) and label (columns, in label order).

    A window is one (``run_id``, ``window_id``); the feature table repeats it per channel and
    noise level, which are not counted again. Columns are named ``<label> <label_name>`` when
    the table has a ``label_name`` column.
    """
    windows = features.drop_duplicates(["run_id", "window_id"]).sort_values("label", kind="stable")
    names = windows["label"].astype(str)
    if "label_name" in windows.columns:
        names = names + " " + windows["label_name"].astype(str)
    counts = pd.crosstab([windows["input_torque_Nm"], windows["speed_rpm"]], names.rename("label"))
    return counts.reindex(columns=list(pd.unique(names)))


def counts_figure(features: pd.DataFrame) -> Figure:
    """Bar chart of the windows per operating condition and label."""
    counts = window_counts(features)
    fig, ax = _figure(1, 1, 10.0, 3.8)
    a = ax[0, 0]
    n_labels = counts.shape[1]
    width = 0.8 / n_labels
    x = np.arange(len(counts))
    for i, label in enumerate(counts.columns):
        a.bar(x + (i - (n_labels - 1) / 2) * width, counts[label], width, label=label)
    a.set_xticks(x, [f"{t:g} N·m\n{n:g} rpm" for t, n in counts.index], fontsize=8)
    a.set_xlabel("operating condition (input torque T_p, pinion speed n_p)")
    a.set_ylabel("windows [-]")
    a.legend(title="label", fontsize=8, loc="center left", bbox_to_anchor=(1.0, 0.5))
    a.grid(axis="y", alpha=0.3)
    fig.suptitle("Windows per label and operating condition")
    return fig


def feature_distribution_figure(features: pd.DataFrame, names: Sequence[str],
                                units: Mapping[str, str], channel_unit: str) -> Figure:
    """Box plots of features by crack depth (all conditions pooled).

    Parameters
    ----------
    features : DataFrame
        The dataset's feature table, already restricted to one channel and noise level.
    names : sequence of str
        Feature columns, one panel each.
    units : mapping of str to str
        Unit of each feature ("1" for dimensionless, "[x]" for the channel's unit).
    channel_unit : str
        SI unit of the channel the features were computed on, in place of "[x]".
    """
    depths = sorted(features["crack_depth_mm"].unique())
    ncols = min(len(names), 4)
    nrows = math.ceil(len(names) / ncols)
    fig, ax = _figure(nrows, ncols, 3.4 * ncols, 3.0 * nrows)
    for a in ax.flat[len(names):]:
        a.set_visible(False)
    for a, name in zip(ax.flat, names):
        data = [features.loc[features["crack_depth_mm"] == q, name].to_numpy() for q in depths]
        a.boxplot(data, tick_labels=[f"{q:g}" for q in depths], showfliers=False)
        unit = in_signal_unit(units.get(name, "1"), channel_unit)
        a.set_title(name, fontsize=9)
        a.set_ylabel(f"{name} [{'-' if unit == '1' else unit}]", fontsize=8)
        a.set_xlabel("crack depth q [mm]", fontsize=8)
        a.grid(alpha=0.3)
    return fig


def feature_trend_figure(features: pd.DataFrame, names: Sequence[str]) -> Figure:
    """Median of each feature against crack depth, relative to healthy, per operating condition.

    Parameters
    ----------
    features : DataFrame
        The feature table restricted to one channel and noise level.
    names : sequence of str
        Features to draw; each is divided by its median at q = 0 in the same condition so that
        features of different units share an axis.

    Returns
    -------
    Figure
        One panel per operating condition (rows: input torque, columns: speed).
    """
    torques = sorted(features["input_torque_Nm"].unique())
    speeds = sorted(features["speed_rpm"].unique())
    fig, ax = _figure(len(torques), len(speeds), 3.6 * len(speeds), 2.8 * len(torques) + 0.6,
                      sharex=True, sharey=True)
    for i, torque in enumerate(torques):
        for j, speed in enumerate(speeds):
            a = ax[i, j]
            cond = features[(features["input_torque_Nm"] == torque) & (features["speed_rpm"] == speed)]
            med = cond.groupby("crack_depth_mm")[list(names)].median().sort_index()
            if 0.0 in med.index:
                base = med.loc[0.0].replace(0.0, np.nan)
                rel = med / base
                for name in names:
                    a.plot(rel.index, rel[name], marker="o", ms=3, lw=1, label=name)
            a.axhline(1.0, color="0.6", lw=0.7)
            a.set_title(f"T_p = {torque:g} N·m, n_p = {speed:g} rpm", fontsize=9)
            a.grid(alpha=0.3)
            if i == len(torques) - 1:
                a.set_xlabel("crack depth q [mm]")
            if j == 0:
                a.set_ylabel("median / healthy median [-]", fontsize=8)
    ax[0, -1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.suptitle("Feature trends with crack depth, per operating condition")
    return fig


# --------------------------------------------------------------------------- benchmark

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
    fig, ax = _figure(len(tasks), 1, 12.0, 3.3 * len(tasks) + 0.4)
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
        Task -> metric column. Points are means over folds; the level is ``snr_db`` [dB].
    """
    from matplotlib import colormaps

    # only models scored at more than one level make a curve
    levels = same.groupby(["task", "model"])["snr_db"].transform("nunique")
    same = same[levels > 1]
    tasks = [t for t in metrics if t in set(same["task"]) | set(cross["task"])]
    models = list(pd.unique(pd.concat([same["model"], cross["model"]])))
    color = {m: colormaps["tab10"](i % 10) for i, m in enumerate(models)}
    fig, ax = _figure(1, max(len(tasks), 1), 4.5 * max(len(tasks), 1), 3.6)
    if not tasks:
        ax[0, 0].text(0.5, 0.5, "no scores at more than one noise level", ha="center",
                      va="center", transform=ax[0, 0].transAxes)
        ax[0, 0].set_axis_off()
        return fig
    for a, task in zip(ax[0], tasks):
        metric = metrics[task]
        for df, style in ((same, "-"), (cross, "--")):
            sub = df[df["task"] == task]
            mean = sub.groupby(["snr_db", "model"])[metric].mean().unstack("model").sort_index()
            for model in mean.columns:
                a.plot(mean.index, mean[model], style, color=color[model], marker="o", ms=3)
        a.set_xlabel("signal-to-noise ratio [dB]")
        a.set_ylabel(METRIC_LABELS.get(metric, metric), fontsize=8)
        a.set_title(f"task: {task}", fontsize=9)
        a.grid(alpha=0.3)
    from matplotlib.lines import Line2D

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
    fig, ax = _figure(nrows, ncols, 3.6 * ncols, 3.9 * nrows)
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


def leakage_figure(scores: pd.DataFrame, metrics: Mapping[str, str],
                   protocols: Sequence[str]) -> Figure:
    """Random-window split against group split: the same models, one panel per task.

    ``scores`` holds the rows of the compared ``protocols`` (first the leaky one) at one noise
    level and channel set; tasks scored under only some of them are left out.
    """
    tasks = [t for t in metrics
             if set(protocols) <= set(scores.loc[scores["task"] == t, "protocol"])]
    fig, ax = _figure(1, len(tasks), 4.8 * len(tasks), 3.8)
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
    from matplotlib import colormaps

    from gearlib.ml.detection import DETECTOR_KEYS, recall_columns
    from gearlib.ml.pod import FITTED, pod_curve

    keys = [*DETECTOR_KEYS, "fa_target"]
    levels = sorted(pd.unique(chosen["snr_db"]), reverse=True)
    variants = list(pd.unique(chosen["variant"]))
    fig, ax = _figure(len(variants), max(len(levels), 1), 4.6 * max(len(levels), 1), 4.0 * len(variants))
    rec = recall_columns(chosen)
    depths = np.array([float(c[len("recall_"):-2]) for c in rec])
    grid = np.linspace(depths.min(), depths.max(), 200) if depths.size else np.array([])
    labels = list(pd.unique(chosen.apply(_detector_label, axis=1)))
    color = {lab: colormaps["tab10"](i % 10) for i, lab in enumerate(labels)}
    merged = chosen.merge(pods, on=keys, how="left")
    for (variant, lv), a in zip(product(variants, levels), ax.ravel()):
        for _, r in merged[(merged["snr_db"] == lv) & (merged["variant"] == variant)].iterrows():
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
        a.set_title(f"{variant}: SNR {lv:g} dB, target false-alarm rate {chosen['fa_target'].iloc[0]:.0%}",
                    fontsize=9)
        a.grid(alpha=0.3)
    from matplotlib.lines import Line2D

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
    from matplotlib import colormaps
    from sklearn.metrics import roc_curve

    from gearlib.ml.detection import DETECTOR_KEYS

    levels = sorted(pd.unique(chosen["snr_db"]), reverse=True)
    variants = list(pd.unique(chosen["variant"]))
    fig, ax = _figure(len(variants), max(len(levels), 1), 4.6 * max(len(levels), 1), 4.0 * len(variants))
    labels = list(pd.unique(chosen.apply(_detector_label, axis=1)))
    color = {lab: colormaps["tab10"](i % 10) for i, lab in enumerate(labels)}
    sel = detections.merge(chosen[DETECTOR_KEYS].drop_duplicates(), on=DETECTOR_KEYS)
    for (variant, lv), a in zip(product(variants, levels), ax.ravel()):
        for key, g in sel[(sel["snr_db"] == lv) & (sel["variant"] == variant)].groupby(DETECTOR_KEYS, sort=False):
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
        a.set_title(f"{variant}: SNR {lv:g} dB", fontsize=9)
        a.grid(alpha=0.3)
    legend = {}
    for a in ax.ravel():
        legend.update(zip(*reversed(a.get_legend_handles_labels())))
    fig.legend(list(legend.values()), list(legend), fontsize=7, loc="outside lower center", ncols=2)
    fig.suptitle("ROC curves (test windows of every fold; dashed: target false-alarm rates)")
    return fig
