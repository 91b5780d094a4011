"""The fault-type findings: the tables and the summary section of the fault-type benchmark.

:func:`fault_markdown` renders ``gearlib/templates/fault_types.md.j2``, the section of the
benchmark's ``summary.md`` (none for a dataset of the pitch crack only), from the tables of
:mod:`gearlib.ml.fault_types`; the HTML benchmark page shows the same tables
(:func:`detection_verdicts`, :func:`classifier_table`, :func:`confusion_counts`, :func:`severity_table`).
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import pandas as pd

from gearlib.core.noise_levels import clean_first, cleanest, noise_sort_key
from gearlib.core.templates import render
from gearlib.ml.config import FaultConfig
from gearlib.ml.detection import DETECTOR_KEYS
from gearlib.ml.fault_types import ONE_SEVERITY
from gearlib.ml.findings import Sizes, a90_text
from gearlib.physics.faults import FAULT_CLASSES

LOSO = "leave_one_specimen_out"


def _folds(frame: pd.DataFrame, column: str = "folds") -> str:
    """``leave_one_specimen_out`` where the table has it (a new gearbox), else its first."""
    return LOSO if LOSO in set(frame[column]) else str(frame[column].iloc[0])


def _mean_std(values: pd.Series) -> str:
    std = values.std()
    return f"{values.mean():.3f} ± {0.0 if np.isnan(std) else std:.3f}"


def _rate(rate: float, low: float, high: float) -> str:
    return f"{rate:.3f} [{low:.3f}, {high:.3f}]"


def pod_text(row) -> str:
    """a90 of a ``fault_pod`` row as a cell in the fault's unit, or why there is none."""
    if row["status"] == ONE_SEVERITY:
        return "one severity: no POD fit"
    unit = row["severity_unit"]
    text = a90_text(row, Sizes(unit=unit, suffix="", size="severity", sizes="severities", fault="fault"))
    return f"{text} {unit}".rstrip() if row["status"] == "fitted" else text


def detection_verdicts(metrics: pd.DataFrame, pods: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """Per variant, feature set, noise level and fault, on the ``leave_one_specimen_out`` folds if
    present: the detectors ``fault_pod`` fitted at ``alpha`` (the best and the reference,
    :func:`gearlib.ml.fault_types.chosen_detectors`), their balanced accuracy, detection rate with its
    Wilson 95 % interval (the run as the unit), the false-alarm rate's upper bound, whether the fault
    is detected above chance, and a90 in the fault's unit (from ``fault_detection_metrics`` rows)."""
    folds = _folds(metrics)
    keys = [*DETECTOR_KEYS, "fault", "severity_unit", "fa_target"]
    chosen = pods[np.isclose(pods["fa_target"], alpha) & (pods["folds"] == folds)]
    rows = chosen.merge(metrics, on=keys)
    cells = rows.assign(
        detector=(rows["detector"] + " of " + rows["channel_set"] + " (" + rows["baseline"] + ", " + rows["family"]
                  + ")"),
        rate=[_rate(r.detection_rate, r.detection_rate_low, r.detection_rate_high) for r in rows.itertuples()],
        far=[f"{r.false_alarm_rate:.3f} (≤ {r.false_alarm_rate_high:.3f})" for r in rows.itertuples()],
        verdict=np.where(rows["above_chance"], "yes", "no"), a90_text=[pod_text(r) for _, r in rows.iterrows()])
    index = ["variant", "features", "noise_level", "fault"]
    best = cells[cells["choice"] == "best"].set_index(index)
    ref = cells[cells["choice"] == "reference"].set_index(index)
    out = pd.DataFrame({
        "severity unit": best["severity_unit"], "best detector": best["detector"],
        "balanced accuracy": best["balanced_accuracy"], "detection rate [95 %]": best["rate"],
        "false-alarm rate (95 % upper)": best["far"], "above chance": best["verdict"], "a90": best["a90_text"],
        "reference: balanced accuracy": ref["balanced_accuracy"], "reference: above chance": ref["verdict"],
        "reference: a90": ref["a90_text"]}).reset_index()
    # the reference is of the standard features: no reference cell for the specimen_baseline set
    out = out.fillna({c: "—" for c in out.columns if c.startswith("reference: ")})
    out["_fault"] = out["fault"].map(FAULT_CLASSES.index)
    out = out.sort_values(["variant", "features", "_fault", "noise_level"], key=noise_sort_key)
    return out.drop(columns="_fault").reset_index(drop=True)


def verdict_sentences(verdicts: pd.DataFrame) -> list[str]:
    """Per fault: in how many of the verdict table's cells the best detector and the reference detect
    it above chance, and for a fault never detected above chance, what that means."""
    lines = []
    for fault in sorted(pd.unique(verdicts["fault"]), key=FAULT_CLASSES.index):
        v = verdicts[verdicts["fault"] == fault]
        n = len(v)
        best, ref = int((v["above chance"] == "yes").sum()), int((v["reference: above chance"] == "yes").sum())
        line = f"`{fault}`: above chance in {best} of {n} cells for the best detector, {ref} of {n} for the reference"
        if best == 0:
            line += ("; never: the detection rate's interval reaches down to the false-alarm rate's in every cell, so "
                     "these indicators do not separate the fault's windows from the healthy scatter at this "
                     "false-alarm rate")
        lines.append(line)
    return lines


def clean_scores(scores: pd.DataFrame) -> pd.DataFrame:
    """Rows of a fault score table trained and tested at the cleanest level."""
    clean = cleanest(scores["noise_level"])
    return scores[(scores["noise_level"] == clean) & (scores["train_noise_level"] == clean)]


def classifier_table(scores: pd.DataFrame, recall: pd.DataFrame) -> pd.DataFrame:
    """Per protocol and model at the cleanest level: balanced accuracy over folds (mean ± std) and
    the recall of each fault class (folds pooled) (``fault_scores`` and ``fault_recall`` rows)."""
    ba = clean_scores(scores).groupby(["protocol", "model"], sort=False)["balanced_accuracy"].agg(_mean_std)
    rec = clean_scores(recall).pivot_table(index=["protocol", "model"], columns="fault", values="recall", sort=False)
    rec = rec[sorted(rec.columns, key=FAULT_CLASSES.index)].rename(columns=lambda f: f"recall {f}")
    return pd.concat([ba.rename("balanced accuracy"), rec], axis=1).reset_index()


def noise_table(scores: pd.DataFrame) -> pd.DataFrame:
    """Balanced accuracy (mean ± std over folds) of each model trained at the cleanest level and
    tested at each (``train_clean_test_noisy`` rows), one column per test level; empty without them."""
    sel = scores[scores["protocol"] == "train_clean_test_noisy"]
    if not len(sel):
        return pd.DataFrame()
    cells = sel.groupby(["model", "noise_level"], sort=False)["balanced_accuracy"].agg(_mean_std).unstack("noise_level")
    return cells[clean_first(cells.columns)].reset_index()


def best_model(scores: pd.DataFrame, protocol: str) -> str:
    """The model of the highest mean balanced accuracy under ``protocol`` at the cleanest level (chosen on
    the folds it is scored on)."""
    mean = clean_scores(scores[scores["protocol"] == protocol]).groupby("model")["balanced_accuracy"].mean()
    return str(mean.sort_values(ascending=False, kind="stable").index[0])


def confusion_counts(confusion: pd.DataFrame, model: str, protocol: str) -> pd.DataFrame:
    """True × predicted fault counts of ``model`` under ``protocol``, summed over folds, at the cleanest
    level, classes in :data:`gearlib.physics.faults.FAULT_CLASSES` order."""
    sel = clean_scores(confusion[(confusion["model"] == model) & (confusion["protocol"] == protocol)])
    counts = sel.pivot_table(index="true_class", columns="predicted_class", values="count", aggfunc="sum", fill_value=0)
    order = sorted(set(counts.index) | set(counts.columns), key=FAULT_CLASSES.index)
    return counts.reindex(index=order, columns=order, fill_value=0).rename_axis(index="true", columns="predicted")


def severity_table(severity: pd.DataFrame) -> pd.DataFrame:
    """Per fault, protocol and model at the cleanest level: MAE in the fault's unit and R², mean ± std
    over folds (``fault_severity`` rows)."""
    g = clean_scores(severity).groupby(["fault", "severity_unit", "protocol", "model"], sort=False)
    out = pd.concat([g["mae"].agg(_mean_std).rename("MAE"), g["r2"].agg(_mean_std).rename("R²")], axis=1)
    return out.reset_index().rename(columns={"severity_unit": "unit"})


def _cells(df: pd.DataFrame, index: bool = False) -> dict[str, list]:
    """``df`` as header and rows of text for the ``markdown_table`` filter."""
    df = df.reset_index() if index else df

    def cell(v):
        return f"{v:.3f}" if isinstance(v, (float, np.floating)) else str(v)
    return {"header": [str(c) for c in df.columns], "rows": [[cell(v) for v in r] for r in df.itertuples(index=False)]}


def fault_markdown(tables: Mapping[str, pd.DataFrame], cfg: FaultConfig, level: int = 2) -> str:
    """The fault-type section of ``summary.md`` (``gearlib/templates/fault_types.md.j2``); empty for a
    dataset of the pitch crack only.

    Parameters
    ----------
    tables : mapping of str to DataFrame
        :func:`gearlib.ml.fault_types.fault_benchmark`.
    cfg : FaultConfig
        The settings they were made with (the smallest target false-alarm rate, the reference).
    level : int
        Markdown level of the section's heading.
    """
    metrics, scores = tables["fault_detection_metrics"], tables["fault_scores"]
    if not len(metrics) and not len(scores):
        return ""
    det = cfg.detection
    alpha = min(det.false_alarm_rates)
    context = {"h": "#" * level, "sub": "#" * (level + 1), "rate": f"{alpha:.0%}", "reference": det.reference,
               "detection": None, "classifiers": None, "severity": None}
    if len(metrics):
        verdicts = detection_verdicts(metrics, tables["fault_pod"], alpha)
        n_detectors = metrics[metrics["folds"] == _folds(metrics)].groupby(
            ["variant", "features", "noise_level", "fault"]).size().max() // len(det.false_alarm_rates)
        context["detection"] = {"folds": _folds(metrics), "table": _cells(verdicts), "n_detectors": int(n_detectors),
                                "sentences": "\n".join(f"- {line}" for line in verdict_sentences(verdicts))}
    if len(scores):
        model = best_model(scores, LOSO) if LOSO in set(scores["protocol"]) else None
        classes = sorted(pd.unique(tables["fault_recall"]["fault"]), key=FAULT_CLASSES.index)
        noise = noise_table(scores)
        context["classifiers"] = {
            "variant": scores["variant"].iloc[0], "level": cleanest(scores["noise_level"]),
            "classes": ", ".join(f"`{c}`" for c in classes), "chance": f"{1 / len(classes):.3f}",
            "table": _cells(classifier_table(scores, tables["fault_recall"])), "model": model,
            "confusion": (_cells(confusion_counts(tables["fault_confusion"], model, LOSO), index=True) if model
                          else None),
            "noise": _cells(noise) if len(noise) else None}
    if len(tables["fault_severity"]):
        context["severity"] = _cells(severity_table(tables["fault_severity"]))
    return render("fault_types.md.j2", **context)
