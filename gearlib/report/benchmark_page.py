"""The benchmark page (``reports/benchmark.html``): the detection capability and the classifier
benchmark, their tables and prose.

The page leads with what people would rather look at: the probability-of-detection figure, then
the a90 table; then how the detectors are built and scored, the best of them in detail (ROC
curves, detection rate per depth), a90 against the revolutions averaged, and the classifiers (scores, noise robustness, confusion
matrices, leakage); then the cross-speed protocol (:func:`speed_shift_section`); last, for a dataset with
tooth faults, the fault-type benchmark (:func:`fault_section`).
:func:`benchmark_report` builds the page from the benchmark's tables; :func:`write_benchmark_report` from
its Parquet files.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from gearlib.core.noise_levels import cleanest
from gearlib.ml import averaging, detection, findings
from gearlib.ml.config import PRIMARY_METRIC, TIME_COLUMNS
from gearlib.ml.fault_findings import (LOSO, best_model, classifier_table, confusion_counts, detection_verdicts,
                                       noise_table, severity_table)
from gearlib.ml.speed_shift import COLUMNS as SPEED_SHIFT_COLUMNS
from gearlib.ml.speed_shift_findings import headline_cells, headline_sentences
from gearlib.report.figures.benchmark import (a90_revolutions_figure, confusion_figure, leakage_figure, message_figure,
                                              noise_figure, pod_figure, roc_figure, scores_figure)
from gearlib.report.html import HtmlReport, plain_text

#: Figure names of the page, in page order (also the PNG file names, ``<name>.png``).
BENCHMARK_FIGURES = ("pod", "roc", "a90_vs_revolutions", "scores", "noise_robustness", "confusion", "leakage")

#: Table names of the page (``id`` of each ``<table>``).
BENCHMARK_TABLES = ("detection_headline", "detection_best", "detection_rate_vs_depth", "detectors", "revolutions_needed",
                    "a90_vs_revolutions", "summary_primary", "summary", "leakage")
#: Figures of the fault-type section (drawn whenever the page is given the fault tables, a dataset of
#: the pitch crack only saying so), and the tables of every dataset with tooth faults (``fault_severity``
#: needs a fault of two severities, ``fault_noise`` the train_clean_test_noisy protocol).
FAULT_FIGURES = ("fault_confusion",)
FAULT_TABLES = ("fault_detection", "fault_classifiers", "fault_detection_metrics")
#: The fault-type benchmark's tables the page reads (``<name>.parquet``, :mod:`gearlib.ml.fault_types`).
FAULT_INPUTS = ("fault_scores", "fault_confusion", "fault_recall", "fault_severity", "fault_detection_metrics",
                "fault_pod")
#: The cross-speed protocol's tables the page reads (``<name>.parquet``, :mod:`gearlib.ml.speed_shift`), and its
#: tables (the headline for a dataset with speed-profile rows).
SPEED_SHIFT_INPUTS = tuple(SPEED_SHIFT_COLUMNS)
SPEED_SHIFT_TABLES = ("speed_shift_headline", "speed_shift_detection")


def _clean_rows(scores: pd.DataFrame, channel_set: str | None = "all") -> pd.DataFrame:
    """Rows trained and tested at the cleanest noise level on ``channel_set``
    (``None``: every single-channel set, not ``"all"``)."""
    clean = cleanest(scores["noise_level"])
    sets = scores["channel_set"] != "all" if channel_set is None else scores["channel_set"] == channel_set
    keep = sets & (scores["noise_level"] == clean) & (scores["train_noise_level"] == clean)
    return scores[keep]


def primary_summary(scores: pd.DataFrame, metrics: Mapping[str, str],
                    column: str = "protocol") -> pd.DataFrame:
    """"mean ± std" over folds of each task's metric, rows (task, model), one column per value
    of ``column`` (in order of appearance)."""
    rows = []
    for task, metric in metrics.items():
        sub = scores[scores["task"] == task]
        g = sub.groupby(["model", column], sort=False)[metric].agg(["mean", "std"])
        for (model, key), r in g.iterrows():
            std = 0.0 if pd.isna(r["std"]) else r["std"]
            rows.append({"task": task, "metric": metric, "model": model, column: key,
                         "cell": f"{r['mean']:.3f} ± {std:.3f}"})
    if not rows:
        return pd.DataFrame(columns=["task", "metric", "model"])
    long = pd.DataFrame(rows)
    wide = long.pivot_table(index=["task", "metric", "model"], columns=column, values="cell",
                            aggfunc="first", sort=False)
    return wide.reindex(columns=list(pd.unique(long[column]))).rename_axis(columns=None).reset_index()


def confusion_tables(confusion: pd.DataFrame, protocol: str,
                     channel_set: str = "all") -> dict[str, pd.DataFrame]:
    """Square count tables (true × predicted) per task and model, summed over folds.

    ``confusion`` is ``confusion.parquet`` (long form: ``task``, ``model``, ``protocol``,
    ``channel_set``, ``train_noise_level``, ``noise_level``, ``fold``, ``true_class``, ``predicted_class``,
    ``count``); rows of ``protocol`` and ``channel_set`` at the cleanest level are used, and
    classes keep the order in which the table lists them.
    """
    sub = _clean_rows(confusion[confusion["protocol"] == protocol], channel_set)
    out = {}
    for (task, model), grp in sub.groupby(["task", "model"], sort=False):
        labels = list(pd.unique(pd.concat([grp["true_class"], grp["predicted_class"]])))
        m = grp.pivot_table(index="true_class", columns="predicted_class", values="count",
                            aggfunc="sum", fill_value=0)
        out[f"{task}: {model}"] = m.reindex(index=labels, columns=labels, fill_value=0)
    return out


def leakage_table(scores: pd.DataFrame, metrics: Mapping[str, str], leaky_protocol: str,
                  main_protocol: str) -> pd.DataFrame:
    """Mean score per task and model under the leaky and the honest split, and their gap
    (NaN for a model scored under only one; tasks scored under only one are left out)."""
    rows = []
    for task, metric in metrics.items():
        sub = scores[scores["task"] == task]
        mean = sub.groupby(["model", "protocol"])[metric].mean().unstack("protocol")
        if not {leaky_protocol, main_protocol} <= set(mean.columns):
            continue
        for model in mean.index:
            leaky = mean.loc[model, leaky_protocol]
            honest = mean.loc[model, main_protocol]
            rows.append({"task": task, "model": model, "metric": metric, leaky_protocol: leaky,
                         main_protocol: honest, "leaky − honest": leaky - honest})
    return pd.DataFrame(rows)


def detection_section(rep: HtmlReport, detections: pd.DataFrame, metrics: pd.DataFrame, pods: pd.DataFrame,
                      curves: pd.DataFrame, reference: tuple[str, str] = ("fm4", "dte")) -> None:
    """The detection-capability part of the benchmark page (tables of `gearlib.ml.detection`): the
    POD figure first, then a90 per variant, how the detectors are built and scored, and per variant
    the best detectors, their ROC curves and the tables."""
    alphas = sorted(pd.unique(metrics["fa_target"]))
    alpha = alphas[0]
    rec = detection.recall_columns(metrics)
    at = metrics[np.isclose(metrics["fa_target"], alpha)]
    best = pd.concat([detection.best_detectors(metrics[metrics["variant"] == v], alpha, findings.HEADLINE_KEYS)
                      for v in pd.unique(metrics["variant"])])
    ref = at[(at["detector"] == reference[0]) & (at["channel_set"] == reference[1]) & (at["baseline"] == "global")
             & (at["features"] == "standard") & (at["folds"] == at["folds"].iloc[0])]
    chosen = pd.concat([best, ref]).drop_duplicates(subset=detection.DETECTOR_KEYS)
    rep.heading("Detection capability")
    # what people come for first: the POD curves, then a90 per variant
    rep.figure("pod", pod_figure(chosen, pods, curves),
               f"Probability of detection against crack depth at a target false-alarm rate of {alpha:.0%}, one row "
               "per variant: fraction of test windows detected at each depth (points), the fitted hit/miss POD "
               "curve (logit in ln depth, solid), its lower 95 % confidence band (dotted: the upper bound on the "
               "depth a_p for each POD p), a90 (dashed) and a90/95 (triangle).")
    rep.table("detection_headline", findings.headline_table(metrics, pods, alpha),
              f"a90 per variant: the best detector of each variant, folds, feature set and noise level at a "
              f"target false-alarm rate of {alpha:.0%} (a90 and a90/95 [mm], balanced accuracy, ROC AUC).")
    sentence = findings.variants_sentence(metrics, pods, alpha)
    if sentence:
        rep.paragraph(plain_text(sentence))
    rep.paragraph(plain_text(findings.method_paragraph() + " " + findings.selection_sentence())
                  + f" The reference is {reference[0]} of {reference[1]}.")
    rep.table("detection_best", findings.capability_table(metrics, pods, chosen),
              f"Per variant, the best detector per folds, feature set and noise level, and the reference, at a "
              f"target false-alarm rate of {alpha:.0%}: balanced accuracy, realised false-alarm and detection "
              "rates on the test runs, ROC AUC, a90 and a90/95 [mm].")
    rep.figure("roc", roc_figure(detections, chosen, alphas),
               "ROC curves of the same detectors, one row per variant, test windows of every fold pooled; dashed "
               "lines at the target false-alarm rates.")
    rates = metrics.merge(chosen[detection.DETECTOR_KEYS], on=detection.DETECTOR_KEYS)
    rep.table("detection_rate_vs_depth",
              rates[["variant", "folds", "features", "protocol", "noise_level", "detector", "channel_set", "baseline",
                     "fa_target", "false_alarm_rate", *rec]].rename(columns={c: c[len("recall_"):] for c in rec}),
              "Detection rate per crack depth [mm] of the same detectors at each target false-alarm rate, "
              "with the realised false-alarm rate on the healthy test runs.")
    rep.table("detectors", findings.capability_table(metrics, pods, metrics),
              "Every detector at every target false-alarm rate and noise level (realised rates on the "
              "test runs; a90 and a90/95 [mm])", collapsed=True)


def averaging_section(rep: HtmlReport, curves: pd.DataFrame, depth_range_mm: tuple[float, float],
                      targets_mm=averaging.A90_TARGETS_MM) -> None:
    """The part of the benchmark page on detection against the revolutions averaged
    (``averaging_a90.parquet``, `gearlib.ml.averaging`): a90 against N, and the revolutions each
    target depth needs."""
    folds = "leave_one_specimen_out" if "leave_one_specimen_out" in set(curves["folds"]) else curves["folds"].iloc[0]
    sel = curves[curves["folds"] == folds]
    rep.heading("Revolutions averaged")
    rep.paragraph(f"The detectors on the record-level table: each run's indicators from the synchronous average of "
                  f"its first N revolutions ({folds} folds). The sensor noise in the average falls as 1/N in "
                  "variance; what repeats every revolution, the crack and each specimen's own gear errors, stays. "
                  "The reference detector is fixed in advance; the best one is chosen at each N on the folds it is "
                  "scored on (optimistic).")
    rep.figure("a90_vs_revolutions", a90_revolutions_figure(sel, depth_range_mm),
               "a90 against the revolutions averaged N (log axes), one line per noise level; dotted: the first "
               "fitted a90 falling as 1/√N, what the sensor noise's fall alone would give.")
    needed = averaging.revolutions_needed(sel, targets_mm)
    n_max = int(sel["revolutions_averaged"].max())
    for t in targets_mm:
        column = f"n_for_{t:g}mm"
        needed[column] = [str(v) if v else f"> {n_max}" for v in needed[column]]
    rep.table("revolutions_needed", needed.drop(columns="n_max"),
              "The fewest revolutions averaged whose a90 is at or below each depth (columns n_for_<depth>), per "
              "variant, feature set, detector and noise level.")
    rep.table("a90_vs_revolutions", sel, "a90 [mm] against N: every row of averaging_a90.parquet", collapsed=True)


def crack_model_section(rep: HtmlReport, band: pd.DataFrame, transfer: pd.DataFrame | None = None) -> None:
    """The part of the benchmark page on the crack model as an uncertainty (``crack_models.parquet``
    and ``crack_model_transfer.parquet``, `gearlib.ml.crack_models`); nothing for a dataset whose
    variants share one crack model."""
    if not len(band):
        return
    rep.heading("The crack model")
    rep.paragraph("The same gears, specimens, healthy runs and sensor noise under each crack model of the dataset "
                  f"({', '.join(sorted(pd.unique(band['crack_model'])))}). No measurement fixes which is right, so "
                  "the spread of a90 across them (band_low_mm to band_high_mm, inf: not reached inside the tested "
                  "depths) is an uncertainty of the figure, and models_reaching names the models under which "
                  "a90 ≤ 0.5 mm holds.")
    rep.table("crack_models", band, "a90 of the reference and the best detector under each crack model, per family "
              "of variants, folds, feature set and noise level (crack_models.parquet)")
    if transfer is not None and len(transfer):
        rep.paragraph("The supervised detectors trained under one crack model and tested under another, the same "
                      "folds (the healthy-only detectors see healthy runs only, the same under every model). "
                      "train_crack_model = test_crack_model is each model's own evaluation; an a90 that holds there "
                      "only is the model's signature learned, not a crack's.")
        rep.table("crack_model_transfer", transfer, "a90 and balanced accuracy of each supervised detector per "
                  "training and test crack model (crack_model_transfer.parquet)", collapsed=True)


def fault_section(rep: HtmlReport, faults: Mapping[str, pd.DataFrame]) -> None:
    """The fault-type benchmark's part of the page (the tables of :data:`FAULT_INPUTS`,
    `gearlib.ml.fault_types`): detection per fault type, the fault-type classifiers with their confusion
    matrices, the severity regression. For a dataset of the pitch crack only it says so (and the
    figure does: the workflow's report rule declares it either way)."""
    metrics, scores = faults["fault_detection_metrics"], faults["fault_scores"]
    rep.heading("Fault types")
    if not len(metrics) and not len(scores):
        rep.paragraph("This dataset has no tooth faults besides the pitch crack: no fault-type benchmark.")
        rep.figure("fault_confusion", message_figure("No tooth faults besides the pitch crack in this dataset:\n"
                                                     "no fault-type classifier."),
                   "The fault-type classifier's confusion matrices: none for this dataset.")
        return
    rep.paragraph("The benchmark above runs on the healthy and pitch-crack runs only. Here every run takes part: "
                  "the detectors run once on every run of a variant (thresholds from healthy training runs only, the "
                  "supervised detectors trained on every fault against healthy) and are scored per fault type "
                  "against the healthy test windows; classifiers name the fault type, regressors its severity in "
                  "its own unit.")
    if len(metrics):
        alpha = float(metrics["fa_target"].min())
        rep.table("fault_detection", detection_verdicts(metrics, faults["fault_pod"], alpha),
                  f"Per fault type at a target false-alarm rate of {alpha:.0%}: the best detector (chosen on the folds "
                  "it is scored on) and the reference, the detection rate with its Wilson 95 % interval (the run as "
                  "the unit), the false-alarm rate's upper bound, whether the fault is detected above chance (the "
                  "detection rate's interval above the false-alarm rate's) and a90 in the fault's unit.")
    matrices, model, chosen_under = {}, None, None
    if len(scores):
        rep.table("fault_classifiers", classifier_table(scores, faults["fault_recall"]),
                  "Fault-type classifiers at the cleanest noise level: balanced accuracy (mean ± std over folds) "
                  "and the recall of each fault class (windows of the folds pooled), per protocol and model.")
        protocols = list(pd.unique(scores["protocol"]))
        chosen_under = LOSO if LOSO in protocols else protocols[0]
        model = best_model(scores, chosen_under)
        matrices = {f"{p}: {model}": confusion_counts(faults["fault_confusion"], model, p) for p in protocols}
    rep.figure("fault_confusion", confusion_figure(matrices) if matrices else
               message_figure("No fault-type classifier: the classifier variant has no tooth faults."),
               f"Confusion matrices of the fault-type classifier {model} (the best under {chosen_under}, chosen on "
               "its test folds) under each protocol, all channels, cleanest noise level, counts summed over folds, "
               "each row normalised to its true class." if matrices else "No fault-type classifier.")
    noise = noise_table(scores) if len(scores) else pd.DataFrame()
    if len(noise):
        rep.table("fault_noise", noise, "Balanced accuracy of the fault-type classifiers trained at the cleanest "
                  "noise level and tested at each (train_clean_test_noisy).")
    if len(faults["fault_severity"]):
        rep.table("fault_severity", severity_table(faults["fault_severity"]),
                  "Severity regression per fault type (its runs and the healthy ones), cleanest noise level: MAE in "
                  "the fault's unit and R², mean ± std over folds.")
    if len(metrics):
        rep.table("fault_detection_metrics", metrics, "Every detector per fault type, noise level and target "
                  "false-alarm rate (fault_detection_metrics.parquet)", collapsed=True)


def speed_shift_section(rep: HtmlReport, tables: Mapping[str, pd.DataFrame]) -> None:
    """The cross-speed protocol's part of the page (the tables of :data:`SPEED_SHIFT_INPUTS`,
    `gearlib.ml.speed_shift`): the headline per direction and feature group, and every detector's figures."""
    rep.heading("Cross-speed protocol")
    headline = tables["speed_shift_headline"]
    if not len(tables["speed_shift_detection"]):
        rep.paragraph("This dataset has no speed-profile rows: the cross-speed protocol did not run.")
        return
    rep.paragraph("Trained on the constant-speed rows and tested on the speed-profile rows, and the reverse, one "
                  "specimen held out per fold (its rows of both domains tested, so the in-domain and cross-domain "
                  "figures come from the same fit). Thresholds are set on healthy windows of the train domain; the "
                  "false-alarm rate met across domains shows the shift. The best detector and classifier are chosen "
                  "by their in-domain balanced accuracy.")
    rep.table("speed_shift_headline", headline_cells(headline),
              "Per direction and feature group: the best detector at the smallest target false-alarm rate, the "
              "reference and the best classifier per task, balanced accuracy and false-alarm rate in and across "
              "domains.")
    for sentence in headline_sentences(headline):
        rep.paragraph(plain_text(sentence.lstrip("- ")))
    rep.table("speed_shift_detection", tables["speed_shift_detection"],
              "Every detector per feature group, train domain, test domain (and profile) and target false-alarm "
              "rate (speed_shift_detection.parquet)", collapsed=True)


def benchmark_report(
    scores: pd.DataFrame,
    summary: pd.DataFrame,
    confusion: pd.DataFrame,
    detection: Mapping[str, pd.DataFrame],
    main_protocol: str = "group_by_run",
    leaky_protocol: str = "random_window",
    noisy_protocol: str = "train_clean_test_noisy",
    faults: Mapping[str, pd.DataFrame] | None = None,
    speed_shift: Mapping[str, pd.DataFrame] | None = None,
) -> HtmlReport:
    """The detection and classifier benchmark.

    Parameters
    ----------
    scores, summary, confusion : DataFrame
        ``data/benchmark/scores.parquet``, ``summary.parquet`` and ``confusion.parquet``
        (columns of `gearlib.ml.classifiers` and `gearlib.ml.summary`).
    detection : mapping of str to DataFrame
        ``detections``, ``metrics``, ``pods`` and ``curves``: ``detections.parquet``,
        ``detection_metrics.parquet``, ``pod.parquet`` and ``pod_curves.parquet``
        (`gearlib.ml.detection`); optionally ``averaging_a90``: ``averaging_a90.parquet``
        (`gearlib.ml.averaging`), ``crack_models`` and ``crack_model_transfer``: ``crack_models.parquet``
        and ``crack_model_transfer.parquet`` (`gearlib.ml.crack_models`).
    main_protocol : str
        The honest protocol (runs kept together), used for the noise and confusion figures.
    leaky_protocol : str
        The random-window split it is compared with.
    noisy_protocol : str
        Trained at the cleanest level, tested at every level.
    faults : mapping of str to DataFrame, optional
        The tables of :data:`FAULT_INPUTS` (:func:`fault_section`).
    speed_shift : mapping of str to DataFrame, optional
        The tables of :data:`SPEED_SHIFT_INPUTS` (:func:`speed_shift_section`).
    """
    metrics = {t: PRIMARY_METRIC[t] for t in PRIMARY_METRIC if t in set(scores["task"])}
    clean = _clean_rows(scores)
    rep = HtmlReport("gearlib: the fault-detection and classifier benchmark")
    detection_section(rep, detection["detections"], detection["metrics"], detection["pods"], detection["curves"])
    if "crack_models" in detection:
        crack_model_section(rep, detection["crack_models"], detection.get("crack_model_transfer"))
    if "averaging_a90" in detection:
        depths = detection["detections"]["crack_depth_mm"]
        depths = depths[depths > 0]
        averaging_section(rep, detection["averaging_a90"], (float(depths.min()), float(depths.max())))
    rep.heading("Classifiers")
    rep.paragraph(
        f"{len(scores)} score rows: tasks {', '.join(metrics)}; models "
        f"{', '.join(pd.unique(scores['model']))}; protocols "
        f"{', '.join(pd.unique(scores['protocol']))}. Unless a figure varies them, figures show "
        f"all channels together, trained and tested at the cleanest noise level "
        f"({cleanest(scores['noise_level'])}). Classification is scored by balanced accuracy, the "
        "crack-depth regression by its mean absolute error."
    )
    rep.heading("Summary")
    rep.table("summary_primary", primary_summary(clean, metrics),
              "Primary score (balanced accuracy; MAE [mm] for the regression), mean ± standard "
              "deviation over folds, all channels, cleanest noise level.")
    # wall times are the only scores that change from run to run; leave them out of the page
    timing = [f"total_{c}" for c in TIME_COLUMNS]
    rep.table("summary", summary.drop(columns=timing, errors="ignore"),
              "Every score of summary.parquet: mean and standard deviation over folds, one row "
              "per task, model, protocol, channel set and noise level", collapsed=True)
    channels = _clean_rows(scores, channel_set=None)
    if len(channels):
        rep.table("channels", primary_summary(channels, metrics, column="channel_set"),
                  "Primary score per channel set (one sensor at a time), protocols pooled, "
                  "cleanest noise level: which sensor location carries the fault.")
    rep.heading("Scores per protocol and model")
    rep.figure("scores", scores_figure(clean[clean["protocol"] != noisy_protocol], metrics),
               "Mean score over folds per protocol and model (error bars: standard deviation "
               "over folds), all channels, cleanest noise level.")
    rep.heading("Noise robustness")
    allch = scores[scores["channel_set"] == "all"]
    same = allch[(allch["protocol"] == main_protocol) & (allch["noise_level"] == allch["train_noise_level"])]
    cross = allch[allch["protocol"] == noisy_protocol]
    rep.figure("noise_robustness", noise_figure(same, cross, metrics),
               f"Score against the sensor noise level, mean over the folds of "
               f"{main_protocol}: trained and tested at each level (solid), trained at the "
               f"cleanest level and tested at each ({noisy_protocol}, dashed).")
    rep.heading("Confusion matrices")
    rep.figure("confusion", confusion_figure(confusion_tables(confusion, main_protocol)),
               f"Confusion matrices of protocol {main_protocol} (all channels, cleanest level), "
               "counts summed over folds, each row normalised to its true class.")
    rep.heading("Leakage: random-window split against group split")
    rep.paragraph(
        "Windows cut from one run share that run's physical realisation (its tooth profile "
        "errors, load ripple, parameter scatter) and its operating point. A random split of "
        "windows puts windows of the same run in training and test, so a model can score by "
        "recognising the run rather than the crack; keeping each run on one side "
        f"({main_protocol}) removes that shortcut. The gap between the two is the leak."
    )
    rep.figure("leakage", leakage_figure(clean, metrics, [leaky_protocol, main_protocol]),
               f"The same models under {leaky_protocol} (windows split at random) and "
               f"{main_protocol} (runs kept together); mean and standard deviation over folds.")
    rep.table("leakage", leakage_table(clean, metrics, leaky_protocol, main_protocol),
              "Mean score per task and model under each split, and the difference.")
    if speed_shift is not None:
        speed_shift_section(rep, speed_shift)
    if faults is not None:
        fault_section(rep, faults)
    return rep


def write_benchmark_report(html_path: str | Path, scores_path: str | Path, summary_path: str | Path,
                           confusion_path: str | Path, detection_paths: Mapping[str, str | Path],
                           figure_dir: str | Path | None = None,
                           fault_paths: Mapping[str, str | Path] | None = None,
                           speed_shift_paths: Mapping[str, str | Path] | None = None) -> Path:
    """Build ``reports/benchmark.html`` from the benchmark's Parquet outputs.

    ``detection_paths`` maps ``detections``, ``metrics``, ``pods``, ``curves`` and optionally
    ``averaging_a90``, ``crack_models`` and ``crack_model_transfer`` to the detection tables,
    ``fault_paths`` each name of :data:`FAULT_INPUTS` to its table, ``speed_shift_paths`` each of
    :data:`SPEED_SHIFT_INPUTS` (see :func:`benchmark_report`).
    """
    rep = benchmark_report(pd.read_parquet(scores_path), pd.read_parquet(summary_path),
                           pd.read_parquet(confusion_path),
                           {k: pd.read_parquet(v) for k, v in detection_paths.items()},
                           faults={k: pd.read_parquet(v) for k, v in fault_paths.items()} if fault_paths else None,
                           speed_shift=({k: pd.read_parquet(v) for k, v in speed_shift_paths.items()}
                                        if speed_shift_paths else None))
    return rep.write(html_path, figure_dir)
