"""What every report figure shares: the figure grid on the Agg canvas, reproducible PNG bytes, and
one colour and label per crack depth.

Every figure function of `gearlib.report.figures` takes DataFrames (the pipeline's tables,
columns as documented in the project's contracts) and returns a
:class:`matplotlib.figure.Figure`. Figures are built with the object-oriented API on the Agg
canvas (no pyplot state, no display needed), with SI units on every axis. :func:`figure_png`
turns one into PNG bytes without a timestamp, so the same input gives the same bytes.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

#: Resolution of the PNG files [dots per inch].
FIGURE_DPI = 100


def figure_png(fig: Figure, dpi: int = FIGURE_DPI) -> bytes:
    """PNG bytes of ``fig``, without the software/date metadata so that output is reproducible."""
    buf = io.BytesIO()
    FigureCanvasAgg(fig)
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()


def figure_grid(nrows: int, ncols: int, width: float, height: float, **kw) -> tuple[Figure, np.ndarray]:
    """A constrained-layout figure of ``width`` × ``height`` inches and its ``nrows`` × ``ncols``
    axes, always as a 2-D array (``kw``: `matplotlib.figure.Figure.subplots` options)."""
    fig = Figure(figsize=(width, height), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axes


def depth_colors(depths: Sequence[float]) -> dict[float, tuple]:
    """One colour per crack depth, from healthy (dark blue) to deepest (orange)."""
    cmap = colormaps["plasma"]
    depths = sorted(depths)
    n = max(len(depths) - 1, 1)
    return {q: cmap(0.85 * i / n) for i, q in enumerate(depths)}


def depth_label(q_mm: float) -> str:
    """The legend or panel label of crack depth ``q_mm`` [mm]."""
    return f"q = {q_mm:g} mm" + (" (healthy)" if q_mm == 0 else "")
