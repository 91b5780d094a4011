"""The fault-type benchmark: which tooth fault a window shows, how severe it is, and whether each is detected.

A dataset with tooth faults besides the pitch crack (its ``fault`` column, :data:`gearlib.physics.faults.FAULT_CLASSES`)
gets, beside the crack-depth benchmark of its healthy and pitch-crack rows, three studies on every row
(``benchmark.faults``, :class:`gearlib.ml.config.FaultConfig`):

Fault-type classification (:func:`classify_fault_types`)
    The classifiers of :mod:`gearlib.ml.classifiers` on the task ``fault_type`` (one class per fault
    type, severities pooled), under ``benchmark.faults.protocols`` (leave one specimen, speed or load
    out: a new gearbox, an unseen operating condition), on ``benchmark.classifier_variant``; scored by
    balanced accuracy, the recall of each class and the confusion matrix.
Severity regression per fault type (:func:`regress_severity`)
    For each fault of two severities or more, on its rows and the healthy ones: the task
    ``fault_severity``, the severity in the fault's unit, scored by MAE in that unit and R².
Detection per fault type (:func:`detect_faults`, :func:`per_fault_metrics`, :func:`per_fault_pod`)
    The detectors of :mod:`gearlib.ml.detection` run once on every row of a variant: thresholds at the
    target false-alarm rates from healthy training runs only, the supervised detectors trained on
    every fault against healthy. Then for each fault type, on its test windows and the healthy
    ones: detection rate, balanced accuracy, ROC AUC, the recall of each severity, and the hit/miss
    POD against severity (:mod:`gearlib.ml.pod`, a90 in the fault's unit) of the best detector and of
    the reference. A fault of one severity has no POD curve (status ``one_severity``).

Whether a fault is detected above chance: a detector that ignores the fault alarms on its windows
as often as on healthy ones. The detection rate's Wilson 95 % interval is set with the run as the
unit (:func:`wilson_interval`; the windows of one run share its realisation, so counting them as
independent draws would narrow the interval), and a fault counts as detected above chance where
its lower end lies above the upper end of the false-alarm rate's (``above_chance``).

The tables are written by :func:`gearlib.ml.stage.write_benchmark` (``fault_*.parquet``), empty with
their columns for a dataset of the pitch crack only; :mod:`gearlib.ml.fault_findings` turns them into
the summary's section.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Mapping, Sequence, TextIO

import numpy as np
import pandas as pd
from scipy import stats

from gearlib.ml.classifiers import evaluate
from gearlib.ml.config import BenchmarkConfig, Experiment, FaultConfig
from gearlib.ml.detection import DETECTOR_KEYS, best_detectors, detection_metrics, evaluate_detection, pod_table
from gearlib.ml.findings import HEADLINE_KEYS
from gearlib.ml.inputs import FAULT_COLUMNS, WideTable, fault_columns
from gearlib.physics.faults import FAULT_CLASSES, HEALTHY

Z95 = float(stats.norm.ppf(0.975))
"""Standard normal quantile of a two-sided 95 % interval."""
ONE_SEVERITY = "one_severity"
"""POD status of a fault tested at one severity: no curve can be fitted."""
CHOICE_KEYS = [*HEADLINE_KEYS, "fault"]
"""What the best detector of the fault tables is chosen for."""

_RUN = ["variant", "model", "protocol", "channel_set", "train_noise_level", "noise_level"]
_FOLD = ["fold", "held_out", "n_train", "n_test"]
_FIT = ["best_params", "fit_time_s", "predict_time_s"]
COLUMNS: dict[str, list[str]] = {
    "fault_scores": [*_RUN, *_FOLD, "accuracy", "balanced_accuracy", "f1_macro", *_FIT],
    "fault_confusion": [*_RUN, "fold", "true_class", "predicted_class", "count"],
    "fault_recall": [*_RUN, "fault", "n_windows", "recall"],
    "fault_severity": ["variant", "fault", "severity_unit", "model", "protocol", "channel_set", "train_noise_level",
                       "noise_level", *_FOLD, "mae", "r2", *_FIT],
    "fault_detection_metrics": [*DETECTOR_KEYS, "fault", "severity_unit", "fa_target", "false_alarm_rate",
                                "detection_rate", "balanced_accuracy", "roc_auc", "n_healthy_runs", "n_faulty_runs",
                                "n_healthy_windows", "n_faulty_windows", "false_alarm_rate_high",
                                "detection_rate_low", "detection_rate_high", "above_chance"],
    "fault_detection_recall": [*DETECTOR_KEYS, "fault", "severity", "severity_unit", "fa_target", "recall"],
    "fault_pod": [*DETECTOR_KEYS, "fault", "severity_unit", "fa_target", "choice", "status", "a90", "a90_95",
                  "bracket_low", "bracket_high", "b0", "b1", "link", "scale"],
}
"""The columns of each table of the fault-type benchmark, in order."""
SEVERITY_UNIT = "{severity_unit}"
"""The unit recorded for a column in each row's ``severity_unit`` (severities of different faults)."""
UNITS: dict[str, dict[str, str]] = {
    "fault_scores": {"fit_time_s": "s", "predict_time_s": "s"},
    "fault_severity": {"mae": SEVERITY_UNIT, "fit_time_s": "s", "predict_time_s": "s"},
    "fault_detection_recall": {"severity": SEVERITY_UNIT},
    "fault_pod": {c: SEVERITY_UNIT for c in ("a90", "a90_95", "bracket_low", "bracket_high")},
}
"""The units of the tables' columns that have one (the metadata :func:`gearlib.ml.stage.write_benchmark` writes)."""
_COUNTS = ("fold", "n_train", "n_test", "count", "n_windows", "n_healthy_runs", "n_faulty_runs", "n_healthy_windows",
           "n_faulty_windows")
_STRINGS = ("variant", "model", "protocol", "channel_set", "train_noise_level", "noise_level", "held_out", "true_class",
            "predicted_class", "fault", "severity_unit", "best_params", "choice", "status", "link", "scale",
            *DETECTOR_KEYS)
"""The integer and string columns of :data:`COLUMNS` (the others are float64, ``above_chance`` bool)."""


def table(name: str, rows: pd.DataFrame | None = None) -> pd.DataFrame:
    """Table ``name`` of :data:`COLUMNS`: ``rows`` in its column order, or empty with its columns typed."""
    columns = COLUMNS[name]
    if rows is not None and len(rows):
        return rows[columns].reset_index(drop=True)
    def dtype(column: str) -> str:
        return ("int64" if column in _COUNTS else "object" if column in _STRINGS
                else "bool" if column == "above_chance" else "float64")

    return pd.DataFrame({c: pd.Series(dtype=dtype(c)) for c in columns})


def severities(meta: pd.DataFrame) -> dict[str, tuple[str, list[float]]]:
    """Each fault of ``meta`` but healthy, in :data:`gearlib.physics.faults.FAULT_CLASSES` order: its
    severity unit and its severities ascending."""
    faults = fault_columns(meta)
    out = {}
    for fault in sorted(set(faults["fault"]) - {HEALTHY}, key=FAULT_CLASSES.index):
        rows = faults[faults["fault"] == fault]
        out[fault] = (str(rows["severity_unit"].iloc[0]), sorted(float(s) for s in pd.unique(rows["severity"])))
    return out


def wilson_interval(rate, n, z: float = Z95) -> tuple[np.ndarray, np.ndarray]:
    """Wilson score interval of a proportion ``rate`` observed in ``n`` trials (two-sided, ``z`` = 1.96:
    95 %); ``n`` may be an effective number of independent trials. Wilson (1927), JASA 22, 209."""
    p, n = np.asarray(rate, dtype=float), np.asarray(n, dtype=float)
    denominator = 1.0 + z ** 2 / n
    centre = (p + z ** 2 / (2.0 * n)) / denominator
    half = z * np.sqrt(p * (1.0 - p) / n + z ** 2 / (4.0 * n ** 2)) / denominator
    return centre - half, centre + half


# ---------------------------------------------------------------------------------------------
# Fault-type classification and severity regression
# ---------------------------------------------------------------------------------------------

def _experiment(cfg: BenchmarkConfig, fcfg: FaultConfig, name: str, task: str,
                protocols: Sequence[str]) -> BenchmarkConfig:
    """``cfg`` with one experiment, ``task`` for the models of ``fcfg`` under ``protocols`` with its grids,
    all channels, trained at the cleanest level (``train_clean_test_noisy`` tested at every level)."""
    experiment = Experiment(name, (task,), fcfg.models, tuple(protocols), ("all",), "clean")
    return replace(cfg, experiments=(experiment,), grids=fcfg.grids)


def classify_fault_types(cfg: BenchmarkConfig, fcfg: FaultConfig, features: WideTable, variant: str,
                         n_jobs: int = 1, log: TextIO | None = None) -> dict[str, pd.DataFrame]:
    """The fault-type classifiers of ``fcfg`` under its protocols (:func:`gearlib.ml.classifiers.evaluate`).

    Parameters
    ----------
    cfg : BenchmarkConfig
        Seed and folds.
    fcfg : FaultConfig
        Models, protocols and grids.
    features : WideTable
        Every row of the variant, made ``with_conditions``.
    variant : str
    n_jobs : int
        Parallel jobs; the results do not depend on it.
    log : file, optional

    Returns
    -------
    dict
        ``fault_scores`` (one row per model, protocol, fold and test level), ``fault_confusion``
        (true × predicted fault per fold) and ``fault_recall`` (per class, folds pooled).
    """
    scores, confusion = evaluate(_experiment(cfg, fcfg, "fault_types", "fault_type", fcfg.protocols),
                                 features, n_jobs=n_jobs, log=log)
    scores, confusion = scores.assign(variant=variant), confusion.assign(variant=variant)
    return {"fault_scores": table("fault_scores", scores), "fault_confusion": table("fault_confusion", confusion),
            "fault_recall": class_recall(confusion)}


def class_recall(confusion: pd.DataFrame) -> pd.DataFrame:
    """Recall of each true class (windows of it predicted as it), the folds' counts pooled
    (``fault_confusion`` rows; ``fault_recall``)."""
    if not len(confusion):
        return table("fault_recall")
    keys = [*_RUN, "true_class"]
    hit = confusion.assign(hit=np.where(confusion["true_class"] == confusion["predicted_class"], confusion["count"], 0))
    pooled = hit.groupby(keys, sort=False)[["count", "hit"]].sum().reset_index()
    pooled = pooled.assign(fault=pooled["true_class"], n_windows=pooled["count"].astype(np.int64),
                           recall=pooled["hit"] / pooled["count"])
    return table("fault_recall", pooled)


def regress_severity(cfg: BenchmarkConfig, fcfg: FaultConfig, features: WideTable, variant: str,
                     n_jobs: int = 1, log: TextIO | None = None) -> pd.DataFrame:
    """The severity regressors of ``fcfg`` per fault type of two severities or more, each on its rows
    and the healthy ones, under ``fcfg.severity_protocols`` (``fault_severity``: MAE and R² per fold,
    the MAE in the fault's ``severity_unit``)."""
    parts = []
    bench = _experiment(cfg, fcfg, "fault_severity", "fault_severity", fcfg.severity_protocols)
    for fault, (unit, values) in severities(features.meta).items():
        if len(values) < 2:
            continue
        scores, _ = evaluate(bench, features.of_faults([HEALTHY, fault]), n_jobs=n_jobs, log=log)
        # the scores' mae_mm is the MAE of the target, here the severity in the fault's unit
        parts.append(scores.rename(columns={"mae_mm": "mae"}).assign(variant=variant, fault=fault, severity_unit=unit))
    return table("fault_severity", pd.concat(parts, ignore_index=True) if parts else None)


# ---------------------------------------------------------------------------------------------
# Detection and POD per fault type
# ---------------------------------------------------------------------------------------------

def detect_faults(cfg: BenchmarkConfig, fcfg: FaultConfig, features: WideTable, variant: str,
                  n_jobs: int = 1, log: TextIO | None = None) -> pd.DataFrame:
    """The detectors of ``fcfg.detection`` on every row of a variant (at the cleanest noise level, or at each:
    ``fcfg.detection_noise_levels``; :func:`gearlib.ml.detection.evaluate_detection`), with each test
    window's :data:`gearlib.ml.inputs.FAULT_COLUMNS`."""
    if fcfg.detection_noise_levels == "clean":
        features = features.at_levels(features.levels()[:1])
    detections = evaluate_detection(fcfg.detection, cfg, features, n_jobs=n_jobs, log=log, variant=variant)
    faults = features.meta.drop_duplicates("run_id").set_index("run_id")[list(FAULT_COLUMNS)]
    return detections.join(faults, on="run_id")


def _fault_rows(detections: pd.DataFrame, units: Mapping[str, tuple[str, list[float]]]):
    """Per fault of ``units``: its test windows with the healthy ones."""
    faults = detections["fault"].to_numpy()
    for fault in units:
        yield fault, detections[(faults == fault) | (faults == HEALTHY)]


def per_fault_metrics(detections: pd.DataFrame, alphas: Sequence[float]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per detector, noise level, fault and target false-alarm rate: the metrics of
    :func:`gearlib.ml.detection.detection_metrics` on the fault's test windows and the healthy ones,
    with the test runs and windows counted and the Wilson intervals (the run as the unit) of the
    false-alarm and detection rates.

    Returns
    -------
    metrics : DataFrame
        ``fault_detection_metrics``.
    recall : DataFrame
        ``fault_detection_recall``: the detection rate of each severity.
    """
    units = severities(detections)
    # serial: in worker processes the faults' rows took as long to send as to score
    parts = [_fault_metrics(rows, fault, *units[fault], alphas) for fault, rows in _fault_rows(detections, units)]
    metrics, recall = [m for m, _ in parts], [r for _, r in parts]
    return (table("fault_detection_metrics", pd.concat(metrics, ignore_index=True) if metrics else None),
            table("fault_detection_recall", pd.concat(recall, ignore_index=True) if recall else None))


def _fault_metrics(rows: pd.DataFrame, fault: str, unit: str, values: Sequence[float],
                   alphas: Sequence[float]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`per_fault_metrics` of one fault's test windows and the healthy ones (``rows``)."""
    m = detection_metrics(rows, alphas, severity="severity", unit=unit)
    runs = (rows.assign(faulty=rows["severity"].to_numpy() > 0)
            .groupby([*DETECTOR_KEYS, "faulty"], sort=False)
            .agg(runs=("run_id", "nunique"), windows=("run_id", "size")).unstack("faulty"))
    counts = pd.DataFrame({"n_healthy_runs": runs[("runs", False)], "n_faulty_runs": runs[("runs", True)],
                           "n_healthy_windows": runs[("windows", False)],
                           "n_faulty_windows": runs[("windows", True)]}).reset_index()
    m = m.merge(counts, on=DETECTOR_KEYS).assign(fault=fault, severity_unit=unit)
    m["false_alarm_rate_high"] = wilson_interval(m["false_alarm_rate"], m["n_healthy_runs"])[1]
    m["detection_rate_low"], m["detection_rate_high"] = wilson_interval(m["detection_rate"], m["n_faulty_runs"])
    m["above_chance"] = m["detection_rate_low"] > m["false_alarm_rate_high"]
    columns = {f"recall_{s:g}{unit}": s for s in values}
    recall = (m.melt(id_vars=[*DETECTOR_KEYS, "fault", "severity_unit", "fa_target"], value_vars=list(columns),
                     var_name="severity", value_name="recall")
              .assign(severity=lambda d: d["severity"].map(columns)))
    return m, recall


def chosen_detectors(metrics: pd.DataFrame, alpha: float, reference: tuple[str, str]) -> pd.DataFrame:
    """At ``alpha``, per variant, folds, feature set, noise level and fault (:data:`CHOICE_KEYS`), the
    detector of the highest balanced accuracy (``choice`` best: chosen on the folds it is scored on,
    optimistic) and the pre-specified ``reference`` (indicator, channel; global baseline, standard
    features), as rows of ``fault_detection_metrics``."""
    at = metrics[np.isclose(metrics["fa_target"], alpha)]
    best = best_detectors(at, alpha, CHOICE_KEYS).assign(choice="best")
    ref = at[(at["detector"] == reference[0]) & (at["channel_set"] == reference[1]) & (at["baseline"] == "global")
             & (at["features"] == "standard")].assign(choice="reference")
    return pd.concat([best, ref], ignore_index=True)


def per_fault_pod(detections: pd.DataFrame, metrics: pd.DataFrame, alphas: Sequence[float],
                  reference: tuple[str, str], link: str, scale: str) -> pd.DataFrame:
    """Hit/miss POD against severity (:func:`gearlib.ml.detection.pod_table`, a90 in the fault's unit)
    of the :func:`chosen_detectors` at each target false-alarm rate (``fault_pod``); status
    :data:`ONE_SEVERITY` and no fit for a fault tested at one severity. A fit of every detector of
    every fault would be most of this benchmark's cost."""
    units = severities(detections)
    keys = [*DETECTOR_KEYS, "fault"]
    parts = []
    for alpha in alphas:
        chosen = chosen_detectors(metrics, alpha, reference)
        for fault, rows in _fault_rows(detections, units):
            unit, values = units[fault]
            mine = chosen[chosen["fault"] == fault]
            if len(values) < 2:
                parts.append(mine[[*keys, "choice"]].assign(fa_target=alpha, severity_unit=unit, status=ONE_SEVERITY,
                                                             link=link, scale=scale))
                continue
            wanted = rows.merge(mine[DETECTOR_KEYS].drop_duplicates(), on=DETECTOR_KEYS)
            fits = pod_table(wanted, [alpha], link, scale, severity="severity", suffix="")
            parts.append(mine[[*keys, "choice"]].merge(fits, on=DETECTOR_KEYS).assign(fa_target=alpha,
                                                                                      severity_unit=unit))
    pods = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()
    for column in COLUMNS["fault_pod"]:
        if column not in pods.columns:  # the one-severity rows carry no fit
            pods[column] = np.nan
    return table("fault_pod", pods)


def fault_benchmark(cfg: BenchmarkConfig, fcfg: FaultConfig, detections: Sequence[pd.DataFrame],
                    features: WideTable | None, variant: str, n_jobs: int = 1,
                    log: TextIO | None = None) -> dict[str, pd.DataFrame]:
    """Every table of the fault-type benchmark, by name (:data:`COLUMNS`).

    Parameters
    ----------
    cfg : BenchmarkConfig
    fcfg : FaultConfig
    detections : sequence of DataFrame
        :func:`detect_faults` of each variant with tooth faults (none: a dataset of the pitch crack only).
    features : WideTable or None
        Every row of the classifier ``variant``, made ``with_conditions``; None without tooth faults.
    variant : str
        The classifier variant.
    n_jobs : int
    log : file, optional

    Returns
    -------
    dict
        Each table of :data:`COLUMNS`, empty with its columns where there is nothing to score.
    """
    out = {name: table(name) for name in COLUMNS}
    if features is not None:
        out.update(classify_fault_types(cfg, fcfg, features, variant, n_jobs, log))
        out["fault_severity"] = regress_severity(cfg, fcfg, features, variant, n_jobs, log)
    if len(detections):
        det = fcfg.detection
        every = pd.concat(detections, ignore_index=True)
        out["fault_detection_metrics"], out["fault_detection_recall"] = per_fault_metrics(every, det.false_alarm_rates)
        out["fault_pod"] = per_fault_pod(every, out["fault_detection_metrics"], det.false_alarm_rates, det.reference,
                                         det.pod_link, det.pod_scale)
    return out
