"""Figures of the paper reproduction: mesh stiffness, the readings of the crack point g, the crack
model against finite elements, time responses, spectra and the Table 3 trends."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from gearlib.core.channels import channel_label, channel_unit
from gearlib.report.figures.common import depth_colors, depth_label, figure_grid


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
    colors = depth_colors(list(tables))
    fig, ax = figure_grid(1, 3, 14.0, 4.2)
    mesh_deg = 360.0 / teeth_pinion
    healthy = tables[min(tables)]["mesh_stiffness_N_per_m"].to_numpy()
    for q in sorted(tables):
        t = tables[q]
        deg = np.degrees(t["pinion_angle_rad"].to_numpy())
        k = t["mesh_stiffness_N_per_m"].to_numpy()
        sp = single_pair[q]
        ax[0, 0].plot(np.degrees(sp["pinion_angle_rad"]), sp["single_pair_N_per_m"] * 1e-6,
                      color=colors[q], label=depth_label(q))
        ax[0, 0].set_xlim(0.0, np.degrees(sp["pinion_angle_rad"].max()))
        zoom = deg <= 3.0 * mesh_deg
        ax[0, 1].plot(deg[zoom], k[zoom] * 1e-6, color=colors[q], label=depth_label(q))
        ax[0, 2].plot(deg, (healthy - k) * 1e-6, color=colors[q], lw=1.0, label=depth_label(q))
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
    fig, ax = figure_grid(1, len(depths), 4.6 * len(depths), 3.8, sharey=True)
    styles = ["-", "--", ":", "-."]
    for a, q in zip(ax[0], depths):
        sub = readings[readings["crack_depth_mm"] == q]
        for style, (name, grp) in zip(styles, sub.groupby("reading", sort=True)):
            loss = k0.reindex(grp["pinion_angle_rad"]).to_numpy() - grp["mesh_stiffness_N_per_m"].to_numpy()
            a.plot(np.degrees(grp["pinion_angle_rad"]), loss * 1e-6, style, lw=1.5, label=name)
        a.set_title(depth_label(q), fontsize=10)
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
        `gearlib.physics.fem.comparison.pem_fem_comparison` curves: ``crack_depth_mm``, ``model``,
        ``s_minus_pitch_mm``, ``added_compliance_m_per_N``.
    """
    depths = sorted(curves["crack_depth_mm"].unique())
    fig, ax = figure_grid(1, len(depths), 3.4 * len(depths), 3.8, sharey=True)
    styles = {"fem": ("-", "k"), "pem:half_thickness": ("--", "C0"), "pem:crack_tip": (":", "C1")}
    for a, q in zip(ax[0], depths):
        sub = curves[curves["crack_depth_mm"] == q]
        for name, grp in sub.groupby("model", sort=True):
            style, colour = styles.get(name, ("-.", "C2"))
            a.plot(grp["s_minus_pitch_mm"], grp["added_compliance_m_per_N"] * 1e9, style, color=colour,
                   lw=1.5, marker="." if name == "fem" else None, ms=3, label=name)
        a.axvline(0.0, color="0.6", lw=0.8)
        a.set_title(depth_label(q), fontsize=10)
        a.set_xlabel("s − s_pitch [mm]")
        a.grid(alpha=0.3)
    ax[0, 0].set_ylabel("added compliance dC [µm/kN = 1e-9 m/N]")
    ax[0, 0].legend(fontsize=8)
    fig.suptitle("The crack's added compliance along the path: potential energy against finite elements")
    return fig


# --------------------------------------------------------------------------- dynamics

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
    colors = depth_colors(depths)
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
    fig, ax = figure_grid(len(depths), 4, 17.0, 2.3 * len(depths) + 0.6,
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
        ax[row, 0].set_title(depth_label(q), loc="left", fontsize=9)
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
    label: Callable[[float], str] = depth_label,
    orders: bool = False,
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
    label : callable
        Key -> panel title (default the crack depth's; the fault page passes a fault's severity).
    orders : bool
        Order spectra instead (columns ``order``, ``amplitude``; :func:`gearlib.signals.order_tracking.order_spectrum`):
        ``mesh_frequency_Hz`` and ``shaft_frequency_Hz`` are then the mesh order z1 and 1, and the
        axes read in orders.

    Returns
    -------
    Figure
        One row per crack depth, logarithmic amplitude axes: (left) 0 to (harmonics + 0.5) f_m
        with the harmonics marked, (right) the zoom with the sidebands marked.
    """
    depths = sorted(spectra)
    colors = depth_colors(depths)
    fig, ax = figure_grid(len(depths), 2, 13.0, 2.3 * len(depths) + 0.6,
                      gridspec_kw={"width_ratios": [1.6, 1]}, sharey="row")
    f_hi = (harmonics + 0.5) * mesh_frequency_Hz
    centre = zoom_harmonic * mesh_frequency_Hz
    z_lo = centre - (sidebands + 1) * shaft_frequency_Hz
    z_hi = centre + (sidebands + 1) * shaft_frequency_Hz
    unit = channel_unit(channel)
    tiny = np.finfo(float).tiny
    for row, q in enumerate(depths):
        s = spectra[q]
        f = s["order" if orders else "frequency_Hz"].to_numpy()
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
        ax[row, 0].set_title(label(q), loc="left", fontsize=9)
        ax[row, 0].set_ylabel(f"amplitude [{unit}]", fontsize=8)
        for a_ in ax[row]:
            a_.grid(alpha=0.3)
    if orders:
        x_label = "order [cycles per pinion revolution]"
        titles = (f"dashed: mesh orders h·z1, z1 = {mesh_frequency_Hz:g}; shaded: zoom",
                  f"zoom on order {zoom_harmonic}·z1, dotted: sidebands ± k")
    else:
        x_label = "frequency f [Hz]"
        titles = (f"dashed: mesh harmonics h·f_m, f_m = {mesh_frequency_Hz:g} Hz; shaded: zoom",
                  f"zoom on {zoom_harmonic}·f_m, dotted: sidebands ± k·f_s, f_s = {shaft_frequency_Hz:.2f} Hz")
    ax[-1, 0].set_xlabel(x_label)
    ax[-1, 1].set_xlabel(x_label)
    ax[0, 0].set_title(titles[0], fontsize=9)
    ax[0, 1].set_title(titles[1], fontsize=9)
    fig.suptitle(f"{'Order' if orders else 'Amplitude'} spectrum of {channel}")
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

    fig, ax = figure_grid(2, len(indices), 3.1 * len(indices), 6.4, sharey="row")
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
