"""The source paper's Table 3: five dimensionless indices versus crack depth, ours beside theirs.

The paper reports kurtosis, margin, peak, waveform and impulse factors for q = 0, 0.7 and
1.1 mm at 40 N·m and 1000 rpm without saying which signal they were computed on. Its numbers
cannot all come from one signal: with the standard definitions (:mod:`gearlib.signals.indices`),
impulse = peak x waveform and margin >= impulse >= peak for any signal, while the table gives
1.399 x 1.014 = 1.419 for an impulse factor of 1.389, and a margin factor below both. What a
reproduction can show are its trends (four indices rise with depth, the waveform factor stays
flat), channel by channel; :func:`table3` computes the indices for every channel and
:func:`table3_trends` says which channels show them. :func:`table3_consistency` checks the
identities on the published values, and :func:`table3_side_by_side` puts their rows and ours in
one table.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gearlib.signals.indices import time_domain_indices

#: The five indices of Table 3, in the paper's column order.
TABLE3_INDICES = ("kurtosis", "margin_factor", "peak_factor", "waveform_factor", "impulse_factor")

#: Table 3 of the source paper (``shared/seed/000_959ccb7a87ffd0a8.txt``), rows q = 0, 0.7,
#: 1.1 mm, columns :data:`TABLE3_INDICES`; 40 N·m input torque, 1000 rpm.
PAPER_TABLE3 = pd.DataFrame(
    [[2.867, 1.369, 1.399, 1.014, 1.389],
     [3.065, 1.467, 1.499, 1.015, 1.489],
     [3.116, 1.477, 1.500, 1.015, 1.490]],
    index=pd.Index([0.0, 0.7, 1.1], name="crack_depth_mm"),
    columns=list(TABLE3_INDICES),
)

#: Largest relative spread (max - min) / min of the waveform factor over the depths that still
#: counts as "nearly flat": ten times the paper's own 0.1 %, a seventh of its 7 % peak-factor rise.
WAVEFORM_FLAT_RTOL = 0.01


def table3(signals_by_depth: dict[float, pd.DataFrame], channels=None) -> pd.DataFrame:
    """Table 3's indices for every channel and crack depth, next to the paper's values.

    Parameters
    ----------
    signals_by_depth : dict
        ``{crack depth q [m]: DataFrame}`` of simulated responses (``gearlib.dynamics.simulate.simulate``
        output: ``time_s`` plus one column per channel); each channel's whole record is used.
    channels : sequence of str, optional
        Channels to evaluate; default every column but ``time_s``.

    Returns
    -------
    DataFrame
        Index (``channel``, ``crack_depth_mm``), sorted; for each index of
        :data:`TABLE3_INDICES` a column with our value and one ``<index>_paper`` with the
        paper's (NaN at depths the paper does not report). All dimensionless.
    """
    rows = []
    for depth_m, df in sorted(signals_by_depth.items()):
        depth_mm = round(float(depth_m) * 1e3, 6)
        paper = PAPER_TABLE3.loc[depth_mm] if depth_mm in PAPER_TABLE3.index else None
        for channel in channels or [c for c in df.columns if c != "time_s"]:
            values = time_domain_indices(df[channel].to_numpy())
            row = {"channel": channel, "crack_depth_mm": depth_mm}
            for name in TABLE3_INDICES:
                row[name] = values[name]
                row[f"{name}_paper"] = np.nan if paper is None else float(paper[name])
            rows.append(row)
    return pd.DataFrame(rows).set_index(["channel", "crack_depth_mm"]).sort_index()


def table3_trends(table: pd.DataFrame) -> pd.DataFrame:
    """Which channels show the paper's trends, from a :func:`table3` result.

    Returns
    -------
    DataFrame
        One row per channel: ``<index>_rises`` (strictly increasing with depth) for kurtosis,
        margin, peak and impulse factors; ``waveform_spread`` ((max - min) / min over the
        depths) and ``waveform_flat`` (spread below :data:`WAVEFORM_FLAT_RTOL`);
        ``<index>_change`` (relative change from the smallest to the largest depth) for all
        five; ``paper_trends`` (all four rise and the waveform factor is flat); and
        ``paper_rms_log_ratio``, the RMS of ln(ours / paper) over the indices and depths the
        paper reports (0 for a perfect match), to see which channel's numbers come closest.
    """
    out = {}
    for channel, group in table.groupby(level="channel"):
        g = group.droplevel("channel").sort_index()
        row = {}
        for name in TABLE3_INDICES:
            v = g[name].to_numpy()
            row[f"{name}_change"] = float(v[-1] / v[0] - 1.0)
            if name != "waveform_factor":
                row[f"{name}_rises"] = bool(np.all(np.diff(v) > 0))
        w = g["waveform_factor"].to_numpy()
        row["waveform_spread"] = float((w.max() - w.min()) / w.min())
        row["waveform_flat"] = row["waveform_spread"] < WAVEFORM_FLAT_RTOL
        row["paper_trends"] = row["waveform_flat"] and all(
            row[f"{n}_rises"] for n in TABLE3_INDICES if n != "waveform_factor")
        ours = g[list(TABLE3_INDICES)].to_numpy()
        paper = g[[f"{n}_paper" for n in TABLE3_INDICES]].to_numpy()
        known = np.isfinite(paper)
        row["paper_rms_log_ratio"] = (float(np.sqrt(np.mean(np.log(ours[known] / paper[known]) ** 2)))
                                      if known.any() else np.nan)
        out[channel] = row
    return pd.DataFrame.from_dict(out, orient="index").rename_axis("channel")


def table3_consistency(paper: pd.DataFrame = PAPER_TABLE3) -> pd.DataFrame:
    """Check the identities every signal satisfies on the paper's Table 3.

    For any signal, impulse factor = peak factor × waveform factor, and margin factor >=
    impulse factor >= peak factor (standard definitions, `gearlib.signals.indices`).

    Parameters
    ----------
    paper : DataFrame
        Index ``crack_depth_mm``, columns the Table 3 indices (`gearlib.report.table3.PAPER_TABLE3`).

    Returns
    -------
    DataFrame
        Per crack depth: peak × waveform, the published impulse factor, their difference,
        whether the ordering holds, and which of the three factors is the smallest.
    """
    out = pd.DataFrame({"crack_depth_mm": paper.index.to_numpy()})
    p = paper.reset_index(drop=True)
    out["peak × waveform"] = p["peak_factor"] * p["waveform_factor"]
    out["published impulse"] = p["impulse_factor"]
    out["difference"] = out["peak × waveform"] - out["published impulse"]
    out["margin ≥ impulse ≥ peak"] = (
        (p["margin_factor"] >= p["impulse_factor"]) & (p["impulse_factor"] >= p["peak_factor"])
    ).map({True: "holds", False: "violated"})
    out["smallest of margin, impulse, peak"] = (
        p[["margin_factor", "impulse_factor", "peak_factor"]].idxmin(axis=1))
    return out


def table3_side_by_side(ours: pd.DataFrame) -> pd.DataFrame:
    """The paper's Table 3 rows, then ours for each channel.

    Parameters
    ----------
    ours : DataFrame
        `gearlib.report.table3.table3` output with its index as columns (``channel``,
        ``crack_depth_mm``, the indices).

    Returns
    -------
    DataFrame
        Columns ``source`` ("paper" or the channel), ``crack_depth_mm`` and the indices.
    """
    p = PAPER_TABLE3.reset_index().assign(source="paper")
    o = ours.rename(columns={"channel": "source"})
    cols = ["source", "crack_depth_mm", *TABLE3_INDICES]
    return pd.concat([p[cols], o[cols]], ignore_index=True)
