"""The detection findings: a90 texts, the headline and capability tables, the sentences, and the section they make.

:func:`detection_markdown` renders ``gearlib/templates/detection_findings.md.j2``: the section of
the benchmark's ``summary.md`` and, one heading level down, of the dataset card;
:func:`findings_markdown` gives it for the benchmark's settings. The HTML benchmark page shows
the same tables (:func:`headline_table`, :func:`capability_table`), sentence
(:func:`variants_sentence`) and method paragraph (:func:`method_paragraph`, :func:`selection_sentence`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from gearlib.core.noise_levels import noise_sort_key
from gearlib.core.templates import render
from gearlib.ml.config import DetectionConfig
from gearlib.ml.detection import DETECTOR_KEYS, best_detectors, recall_columns


@dataclass(frozen=True)
class Sizes:
    """How the a90 texts name what a POD is fitted against: its unit, the ending of the POD table's
    columns in that unit, the size (singular, plural) and the fault."""

    unit: str = "mm"
    suffix: str = "_mm"
    size: str = "depth"
    sizes: str = "depths"
    fault: str = "crack"


CRACK_DEPTH = Sizes()
"""The pitch crack's depth [mm] (:func:`gearlib.ml.detection.pod_table`'s default columns)."""


def a90_text(row, sizes: Sizes = CRACK_DEPTH) -> str:
    """a90 of a POD row as a table cell, never extrapolated (see :data:`gearlib.ml.pod.STATUSES`)."""
    depths, u, x = f"tested {sizes.sizes}", f" {sizes.unit}" if sizes.unit else "", sizes.suffix
    if row["status"] == "fitted":
        return f"{row['a90' + x]:.3f}"
    if row["status"] == "separated":
        if not np.isfinite(row["bracket_high" + x]):
            return f"not reached inside the {depths} (hits and misses separate)"
        if not np.isfinite(row["bracket_low" + x]):  # 90 % found already at the shallowest depth
            return f"≤ {row['bracket_high' + x]:g}{u}, the smallest tested {sizes.size} (hits and misses separate)"
        return f"in ({row['bracket_low' + x]:g}, {row['bracket_high' + x]:g}]{u} (hits and misses separate)"
    if row["status"] == "all_hit":
        return f"≤ smallest tested {sizes.size} (every {sizes.fault} found)"
    if row["status"] == "below_grid":
        return f"< smallest tested {sizes.size}"
    if row["status"] == "beyond_grid":
        return f"not reached inside the {depths}"
    if row["status"] == "not_increasing":
        return f"POD does not rise with {sizes.size}"
    return f"no {sizes.fault} found"


def a90_95_text(row, sizes: Sizes = CRACK_DEPTH) -> str:
    """a90/95 of a POD row as a table cell."""
    if row["status"] in ("fitted", "below_grid"):
        bound = row["a90_95" + sizes.suffix]
        return f"{bound:.3f}" if np.isfinite(bound) else f"beyond the tested {sizes.sizes}"
    return "—"


def capability_table(metrics: pd.DataFrame, pods: pd.DataFrame, rows: pd.DataFrame) -> pd.DataFrame:
    """Readable table of ``rows`` (metric rows) with their a90 and a90/95 cells."""
    keys = [*DETECTOR_KEYS, "fa_target"]
    m = rows.merge(pods, on=keys, how="left")
    out = m[["variant", "folds", "features", "protocol", "noise_level", "detector", "channel_set", "baseline",
             "balanced_accuracy", "false_alarm_rate", "detection_rate", "roc_auc"]].copy()
    out["a90 [mm]"] = [a90_text(r) for _, r in m.iterrows()]
    out["a90/95 [mm]"] = [a90_95_text(r) for _, r in m.iterrows()]
    return out


def _cell(v) -> str:
    """A table cell: a float with 3 decimals, anything else as ``str``."""
    return f"{v:.3f}" if isinstance(v, (float, np.floating)) else str(v)


def _cells(df: pd.DataFrame) -> dict[str, list]:
    """``df`` formatted for the ``markdown_table`` filter: its header and rows of :func:`_cell` texts."""
    return {"header": [str(c) for c in df.columns],
            "rows": [[_cell(v) for v in r] for r in df.itertuples(index=False)]}


HEADLINE_KEYS = ["variant", "folds", "features", "noise_level"]
"""The headline table's rows: the best detector over both training protocols for each."""


def headline_table(metrics: pd.DataFrame, pods: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """a90 per variant: the best detector of each variant, folds, feature set and noise level at ``alpha``."""
    best = best_detectors(metrics, alpha, HEADLINE_KEYS)
    order = {v: i for i, v in enumerate(pd.unique(metrics["variant"]))}
    best = (best.assign(_order=best["variant"].map(order))
            .sort_values(["_order", "folds", "features", "noise_level"], key=noise_sort_key)
            .drop(columns="_order"))
    t = capability_table(metrics, pods, best)
    return t[["variant", "folds", "features", "noise_level", "a90 [mm]", "a90/95 [mm]", "balanced_accuracy", "roc_auc",
              "detector", "channel_set", "baseline", "protocol"]]


def variants_sentence(metrics: pd.DataFrame, pods: pd.DataFrame, alpha: float) -> str:
    """What the variants' difference (realistic errors against idealised gears) does to detection:
    the best balanced accuracy and a90 of each variant, per feature set and noise level, on the
    ``leave_one_specimen_out`` folds if present (a new gearbox), as Markdown bullets."""
    best = best_detectors(metrics, alpha, HEADLINE_KEYS)
    variants = list(pd.unique(metrics["variant"]))
    if len(variants) < 2:
        return ""
    folds = "leave_one_specimen_out" if "leave_one_specimen_out" in set(best["folds"]) else best["folds"].iloc[0]
    best = best.merge(pods, on=[*DETECTOR_KEYS, "fa_target"], how="left")
    lines = [f"What the variants do to detection (best detector, {alpha:.0%} false alarms, {folds} folds; "
             "balanced accuracy and a90 [mm] at each of the variant's noise levels, the cleanest first):", ""]
    for fset in pd.unique(best["features"]):
        sel = best[(best["folds"] == folds) & (best["features"] == fset)]
        cells = []
        for v in variants:
            at = sel[sel["variant"] == v].sort_values("noise_level", key=noise_sort_key)
            cells.append(f"{v} " + (", ".join(f"{r['noise_level']} {r['balanced_accuracy']:.3f} (a90 {a90_text(r)})"
                                              for _, r in at.iterrows()) or "— (no such features)"))
        lines.append(f"- `{fset}` features: " + "; ".join(cells))
    return "\n".join(lines)


def method_paragraph() -> str:
    """How the detectors are built and scored (Markdown, one paragraph): the findings' first paragraph."""
    return render("detection_method.md.j2")


def selection_sentence() -> str:
    """The caveat that the best detector is chosen on the folds it is scored on (Markdown)."""
    return render("detection_selection.md.j2")


def detection_markdown(metrics: pd.DataFrame, pods: pd.DataFrame, alpha: float,
                       reference: tuple[str, str], level: int = 2) -> str:
    """The detection-capability section of ``summary.md`` (and of the dataset card), from
    ``gearlib/templates/detection_findings.md.j2``.

    It leads with a90 per variant (:func:`headline_table`) and what the variants' difference
    does to detection, then per variant the best detector per protocol, the reference, the best
    of each family and the detection rate per crack depth.

    Parameters
    ----------
    metrics, pods : DataFrame
        :func:`gearlib.ml.detection.detection_metrics` and :func:`gearlib.ml.detection.pod_table`.
    alpha : float
        Target false-alarm rate of the headline tables.
    reference : (detector, channel)
        The pre-specified textbook detector reported beside the best.
    level : int
        Markdown level of the section's heading; its sub-headings are one level below.
    """
    h, sub, subsub = "#" * level, "#" * (level + 1), "#" * (level + 2)
    at = metrics[np.isclose(metrics["fa_target"], alpha)]
    rec = recall_columns(metrics)
    variants = []
    for variant in pd.unique(metrics["variant"]):
        m = metrics[metrics["variant"] == variant]
        best = best_detectors(m, alpha)
        va = at[at["variant"] == variant]
        ref = va[(va["detector"] == reference[0]) & (va["channel_set"] == reference[1])
                 & (va["baseline"] == "global") & (va["features"] == "standard")]
        per_family = (va.sort_values(["balanced_accuracy", "roc_auc"], ascending=False)
                      .groupby(["family", "noise_level"], sort=False).head(1)
                      .sort_values(["noise_level", "balanced_accuracy"], ascending=[True, False], key=noise_sort_key))
        rates = (best[["folds", "features", "protocol", "noise_level", "detector", "channel_set", "false_alarm_rate", *rec]]
                 .rename(columns={c: c[len("recall_"):].replace("mm", " mm") for c in rec}))
        variants.append({
            "name": variant,
            "best": _cells(capability_table(m, pods, best)),
            "reference": (_cells(capability_table(m, pods, ref.sort_values(["folds", "noise_level"], key=noise_sort_key)))
                          if len(ref) else None),
            "family": _cells(capability_table(m, pods, per_family)),
            "rates": _cells(rates),
            "gap": _gap_sentence(best, rec),
        })
    return render("detection_findings.md.j2", h=h, sub=sub, subsub=subsub, rate=f"{alpha:.0%}",
                  headline=_cells(headline_table(metrics, pods, alpha)),
                  sentence=variants_sentence(metrics, pods, alpha), variants=variants, reference=reference)


def averaging_markdown(curves: pd.DataFrame, needed: pd.DataFrame, alpha: float, reference: tuple[str, str],
                       targets_mm, level: int = 2) -> str:
    """The section of ``summary.md`` on detection against the revolutions averaged, from
    ``gearlib/templates/averaging_findings.md.j2``.

    Parameters
    ----------
    curves, needed : DataFrame
        :func:`gearlib.ml.averaging.a90_by_revolutions` and :func:`gearlib.ml.averaging.revolutions_needed`.
    alpha : float
        Their target false-alarm rate.
    reference : (detector, channel)
        The pre-specified detector.
    targets_mm : sequence of float
        The depths of ``needed``'s columns.
    level : int
        Markdown level of the section's heading.
    """
    folds = "leave_one_specimen_out" if "leave_one_specimen_out" in set(curves["folds"]) else curves["folds"].iloc[0]
    ladder = sorted(pd.unique(curves["revolutions_averaged"]))
    cols = [f"n_for_{t:g}mm" for t in targets_mm]
    n_max = int(max(ladder))
    table = needed[needed["folds"] == folds].sort_values(["variant", "features", "choice", "noise_level"],
                                                         ascending=[True, True, False, True], key=noise_sort_key)
    rows = [[r["variant"], r["features"], r["choice"], r["noise_level"],
             *[str(int(r[c])) if r[c] else f"> {n_max}" for c in cols]] for _, r in table.iterrows()]
    sel = curves[curves["folds"] == folds]
    wide = (sel.assign(a90=[a90_text(r) for _, r in sel.iterrows()])
            .pivot_table(index=["variant", "features", "choice", "noise_level"], columns="revolutions_averaged",
                         values="a90", aggfunc="first", sort=False))
    wide = wide.reset_index().sort_values(["variant", "features", "choice", "noise_level"],
                                          ascending=[True, True, False, True], key=noise_sort_key)
    curve_rows = [[r["variant"], r["features"], r["choice"], r["noise_level"], *[r[n] for n in ladder]]
                  for _, r in wide.iterrows()]
    h = "#" * level
    return render("averaging_findings.md.j2", h=h, sub="#" * (level + 1), rate=f"{alpha:.0%}",
                  ladder=", ".join(str(int(n)) for n in ladder), reference=reference,
                  targets=[f"{t:g}" for t in targets_mm], folds=folds,
                  needed={"header": ["variant", "features", "detector", "noise level",
                                     *[f"N for a90 ≤ {t:g} mm" for t in targets_mm]], "rows": rows},
                  curves={"header": ["variant", "features", "detector", "noise level", *[f"N = {int(n)}" for n in ladder]],
                          "rows": curve_rows})


def findings_markdown(metrics: pd.DataFrame, pods: pd.DataFrame, cfg: DetectionConfig, level: int = 2) -> str:
    """The detection findings as the benchmark's settings define them: :func:`detection_markdown` at
    the smallest target false-alarm rate of ``cfg``, with its reference detector.

    This is the one text ``summary.md`` (``level=2``) and the dataset card (``level=3``) show.

    Parameters
    ----------
    metrics, pods : DataFrame
        ``detection_metrics.parquet`` and ``pod.parquet`` of the benchmark.
    cfg : DetectionConfig
        The ``benchmark.detection`` settings the tables were made with.
    level : int
        Markdown level of the section's heading.
    """
    return detection_markdown(metrics, pods, min(cfg.false_alarm_rates), cfg.reference, level=level)


def _gap_sentence(best: pd.DataFrame, rec: list[str]) -> str:
    """What keeps the best detector from perfect detection, from its own numbers."""
    if not len(best) or not rec:
        return ""
    per_level = (best.sort_values("balanced_accuracy", ascending=False).groupby("noise_level").head(1)
                 .sort_values("noise_level", key=noise_sort_key))
    top = per_level.iloc[0]
    weak = [c[len("recall_"):-2] for c in rec if top[c] < 0.5]
    parts = [f"At {top['noise_level']} the best detector ({top['detector']}, {top['channel_set']}, "
             f"{top['protocol']}, {top['features']} features, {top['folds']} folds) finds {top[rec[-1]]:.0%} of the {rec[-1][len('recall_'):-2]} mm windows but "
             f"{top[rec[0]]:.0%} of the {rec[0][len('recall_'):-2]} mm ones"]
    if weak:
        parts.append(f"cracks of {', '.join(weak)} mm are found in fewer than half of the windows: the gap to "
                     "perfect detection is the small cracks, whose signature stays inside the healthy scatter "
                     "(variation between runs and sensor noise) at this false-alarm rate")
    if len(per_level) > 1:
        low = per_level.iloc[-1]
        parts.append(f"at {low['noise_level']} the best balanced accuracy falls to {low['balanced_accuracy']:.3f} "
                     f"(from {top['balanced_accuracy']:.3f}): noise buries more of the signature")
    return "; ".join(parts) + "."
