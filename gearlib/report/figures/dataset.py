"""Figures of the dataset page: windows per label and condition, feature distributions by crack
depth, and feature trends per operating condition (and the window count table they share)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from gearlib.report.figures.common import figure_grid
from gearlib.signals.features import in_signal_unit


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
    counts = pd.crosstab([windows["input_torque_Nm"], condition_speed(windows)], names.rename("label"))
    return counts.reindex(columns=list(pd.unique(names)))


def condition_speed(windows: pd.DataFrame) -> pd.Series:
    """The speed of each row's operating condition: ``<n> rpm`` at a constant speed, the profile point's name
    (``ramp``) at a profile point (``profile`` column; a table without it is all constant), constant speeds first."""
    speed = windows["speed_rpm"].map(lambda n: f"{n:g} rpm")
    if "profile" in windows.columns:
        speed = speed.where(windows["profile"] == "constant", windows["profile"])
    order = sorted(pd.unique(speed), key=lambda s: (not s.endswith(" rpm"), float(s[:-4]) if s.endswith(" rpm") else 0.0, s))
    return pd.Series(pd.Categorical(speed, categories=order, ordered=True), index=windows.index, name="speed")


def counts_figure(features: pd.DataFrame) -> Figure:
    """Bar chart of the windows per operating condition and label."""
    counts = window_counts(features)
    fig, ax = figure_grid(1, 1, 10.0, 3.8)
    a = ax[0, 0]
    n_labels = counts.shape[1]
    width = 0.8 / n_labels
    x = np.arange(len(counts))
    for i, label in enumerate(counts.columns):
        a.bar(x + (i - (n_labels - 1) / 2) * width, counts[label], width, label=label)
    a.set_xticks(x, [f"{t:g} N·m\n{n}" for t, n in counts.index], fontsize=8)
    a.set_xlabel("operating condition (input torque T_p, pinion speed n_p or speed profile)")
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
    fig, ax = figure_grid(nrows, ncols, 3.4 * ncols, 3.0 * nrows)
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
    fig, ax = figure_grid(len(torques), len(speeds), 3.6 * len(speeds), 2.8 * len(torques) + 0.6,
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


def profile_spectra_figure(frequency: pd.DataFrame, orders: pd.DataFrame, channel_unit: str, mesh_band_hz: tuple,
                           mesh_order: int, title: str) -> Figure:
    """A record under a varying speed, its amplitude spectrum beside its order spectrum.

    Parameters
    ----------
    frequency : DataFrame
        ``frequency_Hz`` and ``amplitude`` [channel unit] of the record in time.
    orders : DataFrame
        ``order`` and ``amplitude`` of the record order-tracked (:func:`gearlib.signals.order_tracking.order_spectrum`).
    channel_unit : str
        The amplitude's unit.
    mesh_band_hz : (float, float)
        z1 n_min / 60 and z1 n_max / 60 [Hz]: where the mesh frequency sweeps, shaded on the left.
    mesh_order : int
        z1, marked on the right.
    title : str
        What the record is.
    """
    fig, ax = figure_grid(1, 2, 10.0, 3.4)
    left, right = ax[0, 0], ax[0, 1]
    low, high = mesh_band_hz
    shown = frequency[frequency["frequency_Hz"] <= 2.5 * high]
    left.semilogy(shown["frequency_Hz"], shown["amplitude"], lw=0.6)
    left.axvspan(low, high, color="C1", alpha=0.15, label="z1 n(t) / 60 over the record")
    left.set_xlabel("frequency [Hz]")
    left.set_ylabel(f"amplitude [{channel_unit}]")
    left.legend(fontsize=7)
    shown = orders[orders["order"] <= 2.5 * mesh_order]
    right.semilogy(shown["order"], shown["amplitude"], lw=0.6)
    for h in (1, 2):
        right.axvline(h * mesh_order, color="C1", lw=0.7, ls="--")
    right.set_xlabel("shaft order [-]")
    right.set_ylabel(f"amplitude [{channel_unit}]")
    for a in (left, right):
        a.grid(alpha=0.3)
    left.set_title("in time: the mesh line smeared over the speed range", fontsize=9)
    right.set_title(f"order-tracked: the mesh line at order {mesh_order}", fontsize=9)
    fig.suptitle(title)
    return fig
