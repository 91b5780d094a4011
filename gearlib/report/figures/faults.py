"""Figures of the tooth-fault page: a fault's mesh stiffness against the healthy one."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from gearlib.report.figures.common import depth_colors, figure_grid


def fault_stiffness_figure(tables: Mapping[float, pd.DataFrame], label: Callable[[float], str], teeth_pinion: int,
                           marks_deg: Mapping[float, Sequence[float]], title: str) -> Figure:
    """Mesh stiffness of one fault type at each severity against the healthy pair.

    Parameters
    ----------
    tables : mapping of float to DataFrame
        Severity (0: healthy) -> mesh stiffness over one pinion revolution (``pinion_angle_rad``,
        ``mesh_stiffness_N_per_m``; angle 0 is where the faulty tooth 0 enters contact).
    label : callable
        Severity -> legend label.
    teeth_pinion : int
        z1, to mark the mesh periods.
    marks_deg : mapping of float to sequence of float
        Severity -> pinion angles [°] the closed-form check predicts (drawn dashed in its colour).
    title : str
        The figure's title.

    Returns
    -------
    Figure
        (a) the mesh stiffness over the first three mesh periods, where tooth 0 is in contact,
        with the predicted angles; (b) the stiffness lost against healthy over one revolution.
    """
    colors = depth_colors(list(tables))
    fig, ax = figure_grid(1, 2, 13.0, 4.2)
    mesh_deg = 360.0 / teeth_pinion
    healthy = tables[0.0]["mesh_stiffness_N_per_m"].to_numpy()
    for s in sorted(tables):
        t = tables[s]
        deg = np.degrees(t["pinion_angle_rad"].to_numpy())
        k = t["mesh_stiffness_N_per_m"].to_numpy()
        zoom = deg <= 3.0 * mesh_deg
        ax[0, 0].plot(deg[zoom], k[zoom] * 1e-6, color=colors[s], lw=1.0, label=label(s))
        ax[0, 1].plot(deg, (healthy - k) * 1e-6, color=colors[s], lw=1.0, label=label(s))
        for m in marks_deg.get(s, ()):
            ax[0, 0].axvline(m, color=colors[s], ls="--", lw=0.8)
    for k_m in range(4):
        ax[0, 0].axvline(k_m * mesh_deg, color="0.85", lw=0.6, zorder=0)
    ax[0, 0].set_title("(a) mesh stiffness, faulty tooth in mesh (dashed: closed form)")
    ax[0, 1].set_title("(b) loss against healthy, one revolution")
    ax[0, 0].set_ylabel("mesh stiffness k_m [N/µm]")
    ax[0, 1].set_ylabel("k_m(healthy) − k_m [N/µm]")
    for a in ax[0]:
        a.set_xlabel("pinion angle θ₁ [°]")
        a.grid(alpha=0.3)
    ax[0, 0].legend(loc="lower left", fontsize=8)
    fig.suptitle(title)
    return fig
