"""The benchmark stage: every dataset variant's detection benchmark, the classifiers, the summary, the models.

:func:`write_benchmark` is what ``gearlib benchmark`` and the workflow's benchmark rule run: it
reads ``data/dataset/features.parquet`` (and ``windows.parquet`` for the spectrum and raw-window
models), pivots each variant's tables (:mod:`gearlib.ml.inputs`), runs the detection benchmark
(:mod:`gearlib.ml.detection`) on every variant and the classifiers (:mod:`gearlib.ml.classifiers`)
on ``benchmark.classifier_variant``, and writes the tables, ``summary.md``
(:mod:`gearlib.ml.summary`, :mod:`gearlib.ml.findings`) and the saved models
(:mod:`gearlib.ml.persistence`). All of it runs on the dataset's healthy and pitch-crack rows
(:func:`gearlib.ml.inputs.pitch_crack_rows`) of its constant-speed grid points
(:func:`gearlib.ml.inputs.constant_rows`), so its outputs are those of the same dataset without its tooth
faults and speed profiles; a dataset with tooth faults adds the fault-type benchmark on every
constant-speed row (:mod:`gearlib.ml.fault_types`, :mod:`gearlib.ml.fault_findings`), one with speed-profile
rows the cross-speed protocol (:mod:`gearlib.ml.speed_shift`, :mod:`gearlib.ml.speed_shift_findings`; its
tables empty with the status ``no_profile_rows`` without them).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Sequence, TextIO

import pandas as pd

from gearlib.core.io import atomic_path, read_metadata, read_table, table_sha256, write_parquet
from gearlib.core.noise_levels import clean_first, cleanest
from gearlib.core.parameters import ParameterError
from gearlib.ml.averaging import (A90_TARGETS_MM, AVERAGING_KEYS, a90_by_revolutions, averaging_config,
                                  averaging_metrics, evaluate_averaging, revolutions_needed)
from gearlib.ml.classifiers import evaluate, plan
from gearlib.ml.crack_models import (crack_model_band, crack_model_markdown, crack_model_transfer,
                                     cross_model_detections, transfer_pairs, variant_crack_models)
from gearlib.ml.config import (WINDOW_MODELS, BenchmarkConfig, DetectionConfig, FaultConfig, SpeedShiftConfig,
                                classifier_variant_of)
from gearlib.ml.detection import (
    DETECTOR_KEYS,
    best_detectors,
    detection_metrics,
    evaluate_detection,
    pod_curves,
    pod_table,
)
from gearlib.ml.fault_findings import fault_markdown
from gearlib.ml.fault_types import UNITS as FAULT_UNITS, detect_faults, fault_benchmark
from gearlib.ml.findings import averaging_markdown, findings_markdown
from gearlib.ml.inputs import (constant_rows, other_faults, pitch_crack_rows, resampled_long_table, spectrum_long_table,
                                wide_table)
from gearlib.ml.models import SPECTRUM_MODELS
from gearlib.ml.persistence import models_readme, train_final_models
from gearlib.ml.speed_shift import DESCRIPTIONS as SHIFT_DESCRIPTIONS, speed_shift_benchmark
from gearlib.ml.speed_shift_findings import speed_shift_markdown
from gearlib.ml.summary import summarize, summary_markdown
from gearlib.signals.features import BASELINE_FEATURE_NAMES, FEATURE_NAMES


def dataset_crack_models(features_path) -> tuple[dict[str, str], dict[str, str]]:
    """Each variant's crack model and family (:func:`gearlib.ml.crack_models.variant_crack_models`)
    from the dataset's recorded configuration; none for a table recorded without it."""
    dataset_config = read_metadata(features_path).get("config", {})
    if "variant_sections" not in dataset_config:
        return {}, {}
    return variant_crack_models(dataset_config)


def crack_model_section(models: dict[str, str], families: dict[str, str], metrics: pd.DataFrame,
                        pods: pd.DataFrame, det_cfg: DetectionConfig, detections: pd.DataFrame,
                        cross: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame, str]:
    """The crack-model band and transfer (:mod:`gearlib.ml.crack_models`) of a dataset whose variants
    differ in their crack model, and its summary section; empty tables and no section otherwise."""
    empty = pd.DataFrame({"family": pd.Series(dtype=str)})
    alpha = min(det_cfg.false_alarm_rates)
    smallest = float(detections.loc[detections["crack_depth_mm"] > 0, "crack_depth_mm"].min())
    band = crack_model_band(metrics, pods, alpha, det_cfg.reference, models, families, smallest) if models else empty
    if not len(band):
        return empty, empty, ""
    transfer = crack_model_transfer(cross, metrics, pods, det_cfg, models, families, smallest)
    return band, transfer, crack_model_markdown(band, alpha, det_cfg.reference, transfer=transfer)


def write_benchmark(features_path: str | Path, out_dir: str | Path, benchmark_config: dict,
                    windows_path: str | Path | None = None, feature_names: Sequence[str] | None = None,
                    n_jobs: int = 1, log: TextIO | None = None,
                    records_path: str | Path | None = None) -> dict[str, Path]:
    """Run the whole benchmark and write its outputs under ``out_dir``.

    The detection benchmark runs on every dataset variant (the ``variant`` column), each with
    the baseline-relative features where the variant has them; the classifier experiments and
    the saved models on ``benchmark.classifier_variant`` only (their cost is most of the stage).

    Parameters
    ----------
    features_path : str or Path
        ``data/dataset/features.parquet``.
    out_dir : str or Path
        Receives ``scores.parquet``, ``confusion.parquet``, ``summary.parquet``, ``summary.md``,
        ``models/`` and the detection tables of :mod:`gearlib.ml.detection`: ``detections.parquet``
        (score and alarms per detector and test window), ``detection_metrics.parquet``,
        ``pod.parquet`` and ``pod_curves.parquet``; with ``records_path`` those of
        :mod:`gearlib.ml.averaging`: ``averaging_detections.parquet``, ``averaging_metrics.parquet``,
        ``averaging_pod.parquet`` (the POD of the detectors a90 against N follows) and
        ``averaging_a90.parquet`` (a90 against N); ``crack_models.parquet`` and
        ``crack_model_transfer.parquet`` (:mod:`gearlib.ml.crack_models`, empty for a dataset of one
        crack model); those of the fault-type benchmark (:mod:`gearlib.ml.fault_types`, empty with their
        columns for a dataset of the pitch crack only): ``fault_scores.parquet``, ``fault_confusion.parquet``
        and ``fault_recall.parquet`` (the fault-type classifiers), ``fault_severity.parquet`` (the
        severity regression per fault type), ``fault_detection_metrics.parquet``,
        ``fault_detection_recall.parquet`` and ``fault_pod.parquet`` (detection per fault type); a
        column whose unit is each row's ``severity_unit`` has the unit ``{severity_unit}``; those of the
        cross-speed protocol (:mod:`gearlib.ml.speed_shift`, on ``benchmark.classifier_variant``; empty
        with their columns, the metadata's ``speed_shift_status`` ``no_profile_rows``, for a dataset
        without speed-profile rows): ``speed_shift_detection.parquet``,
        ``speed_shift_classifiers.parquet`` and ``speed_shift_headline.parquet``.
    benchmark_config : dict
        The ``benchmark`` section of the config.
    windows_path : str or Path, optional
        ``data/dataset/windows.parquet``; needed if a spectrum model is configured.
    feature_names : sequence of str, optional
        Default :data:`gearlib.signals.features.FEATURE_NAMES`.
    n_jobs : int
        Parallel jobs; the results do not depend on it.
    log : file, optional
        Receives one line per stage with its wall time.
    records_path : str or Path, optional
        ``data/dataset/records.parquet``: adds detection against the revolutions averaged.

    Returns
    -------
    dict
        Output name -> path.
    """
    cfg = BenchmarkConfig.from_dict(benchmark_config)
    if feature_names is None:
        feature_names = FEATURE_NAMES
    det_cfg = DetectionConfig.from_dict(cfg.detection, feature_names)
    fault_cfg = FaultConfig.from_dict(cfg.faults, cfg.detection, feature_names)
    shift_cfg = SpeedShiftConfig.from_dict(cfg.speed_shift, cfg.detection, feature_names)

    def note(msg: str, since: float) -> float:
        if log is not None:
            print(f"{msg} ({time.perf_counter() - since:.1f} s)", file=log, flush=True)
        return time.perf_counter()

    t = time.perf_counter()
    dataset_sha = table_sha256(features_path)
    long = read_table(features_path)
    variants = [str(v) for v in pd.unique(long["variant"])]
    classifier_variant = classifier_variant_of(cfg, variants)
    models, families = dataset_crack_models(features_path)
    pairs = [(a, b) for a, b in transfer_pairs(models, families) if a in variants and b in variants]
    windows_sha, detections, inputs, transfer_tables = None, [], {}, {}
    fault_detections, fault_features, shift_rows = [], None, None
    for variant in variants:
        of_variant = long[long["variant"] == variant]
        every = constant_rows(of_variant)
        sub = pitch_crack_rows(every)
        # the baseline-relative columns of a variant built with baselines (null in one without)
        extra = [n for n in BASELINE_FEATURE_NAMES if n in sub.columns and sub[n].notna().all()]
        features = wide_table(sub, list(feature_names), with_conditions=True)
        det_features = wide_table(sub, [*feature_names, *extra], with_conditions=True) if extra else features
        t = note(f"{variant}: features {len(features.meta)} rows x {features.X.shape[1]} columns "
                 f"({det_features.X.shape[1]} with the baseline-relative ones)", t)
        levels = features.levels()
        classifiers = variant == classifier_variant
        spectrum_levels = set(levels) if set(det_cfg.supervised) & set(SPECTRUM_MODELS) else set()
        if classifiers:
            spectrum_levels |= {lv for u in plan(cfg, levels, features.channels) if u.model in SPECTRUM_MODELS
                                for lv in (u.train_noise_level, *u.test_noise_levels)}
            if set(cfg.save_models.get("models", ())) & set(SPECTRUM_MODELS):
                spectrum_levels.add(cleanest(levels))
        spectrum_levels = clean_first(spectrum_levels)
        raw_levels = list(levels) if set(det_cfg.supervised) & set(WINDOW_MODELS) else []
        spectra, raw = None, None
        if spectrum_levels or raw_levels:
            if windows_path is None:
                raise ParameterError("benchmark: a spectrum or raw-window model is configured but no windows file "
                                     "was given")
            windows_sha = windows_sha or table_sha256(windows_path)
            windows = pitch_crack_rows(constant_rows(read_table(
                windows_path, filters=[("variant", "==", variant),
                                       ("noise_level", "in", clean_first({*spectrum_levels, *raw_levels}))])))
            if spectrum_levels:
                spectra = wide_table(spectrum_long_table(windows[windows["noise_level"].isin(spectrum_levels)],
                                                         cfg.spectrum_orders),
                                     [f"order_{k}" for k in range(1, cfg.spectrum_orders + 1)])
                t = note(f"{variant}: spectra {len(spectra.meta)} rows x {spectra.X.shape[1]} columns", t)
            if raw_levels:
                raw = wide_table(*resampled_long_table(windows))
                t = note(f"{variant}: resampled windows {len(raw.meta)} rows x {raw.X.shape[1]} columns", t)
            del windows
        detections.append(evaluate_detection(det_cfg, cfg, det_features, spectra, n_jobs=n_jobs, log=log,
                                             windows=raw, variant=variant))
        t = note(f"{variant}: detection", t)
        if classifiers:
            inputs = {"features": features, "spectra": spectra}
            shift_rows = of_variant
        if any(variant in pair for pair in pairs):
            transfer_tables[variant] = {"features": det_features, "spectra": spectra}
        if other_faults(every):  # the fault-type benchmark, on every constant-speed row
            every_extra = [n for n in BASELINE_FEATURE_NAMES if n in every.columns and every[n].notna().all()]
            every_det = wide_table(every, [*feature_names, *every_extra], with_conditions=True)
            fault_detections.append(detect_faults(cfg, fault_cfg, every_det, variant, n_jobs=n_jobs, log=log))
            t = note(f"{variant}: detection per fault type, {len(every_det.meta)} rows", t)
            if classifiers:
                fault_features = (wide_table(every, list(feature_names), with_conditions=True) if every_extra
                                  else every_det)
    detections = pd.concat(detections, ignore_index=True)
    cross = cross_model_detections(det_cfg, cfg, transfer_tables, pairs, n_jobs=n_jobs, log=log)
    if pairs:
        t = note(f"crack-model transfer: {len(pairs)} pairs of variants", t)
    del transfer_tables
    features, spectra = inputs["features"], inputs["spectra"]
    alphas = det_cfg.false_alarm_rates
    det_metrics = detection_metrics(detections, alphas)
    pods = pod_table(detections, alphas, det_cfg.pod_link, det_cfg.pod_scale)
    chosen = pd.concat([best_detectors(det_metrics, a) for a in alphas])
    reference = det_metrics[(det_metrics["detector"] == det_cfg.reference[0])
                            & (det_metrics["channel_set"] == det_cfg.reference[1])]
    curves = pod_curves(detections, pods, pd.concat([chosen, reference]))
    t = note(f"detection: {detections.groupby(DETECTOR_KEYS).ngroups} detectors x levels", t)
    band, transfer, crack_section = crack_model_section(models, families, det_metrics, pods, det_cfg, detections,
                                                        cross)
    averaged = None
    if records_path is not None:
        avg_cfg = averaging_config(cfg.detection, cfg.averaging, feature_names)
        z1 = read_metadata(records_path)["config"]["gear_pair"]["teeth_pinion"]
        averaged = pd.concat([evaluate_averaging(pitch_crack_rows(constant_rows(read_table(
                                                     records_path, filters=[("variant", "==", v)]))),
                                                 avg_cfg, cfg, feature_names, v, z1, n_jobs=n_jobs, log=log)
                              for v in variants], ignore_index=True)
        avg_metrics = averaging_metrics(averaged, avg_cfg.false_alarm_rates)
        alpha = min(avg_cfg.false_alarm_rates)
        avg_curves, avg_pods = a90_by_revolutions(
            averaged, avg_metrics, alpha, avg_cfg.reference, avg_cfg.pod_link, avg_cfg.pod_scale,
            float(averaged.loc[averaged["crack_depth_mm"] > 0, "crack_depth_mm"].min()))
        averaging_section = averaging_markdown(avg_curves, revolutions_needed(avg_curves, A90_TARGETS_MM), alpha,
                                               avg_cfg.reference, A90_TARGETS_MM)
        t = note(f"averaging: {averaged.groupby(AVERAGING_KEYS).ngroups} detectors x levels x N", t)
    scores, confusion = evaluate(cfg, features, spectra, n_jobs=n_jobs, log=log)
    scores.insert(0, "variant", classifier_variant)
    confusion.insert(0, "variant", classifier_variant)
    t = note(f"evaluate ({classifier_variant}): {len(scores)} score rows", t)
    summary = summarize(scores)
    faults = fault_benchmark(cfg, fault_cfg, fault_detections, fault_features, classifier_variant, n_jobs, log)
    t = note(f"fault types: {len(faults['fault_detection_metrics'])} detector x fault rows, "
             f"{len(faults['fault_scores'])} classifier score rows", t)
    shift, shift_status = speed_shift_benchmark(cfg, shift_cfg, shift_rows, classifier_variant, n_jobs, log)
    t = note(f"speed shift ({shift_status}): {len(shift['speed_shift_detection'])} detector rows, "
             f"{len(shift['speed_shift_classifiers'])} classifier rows", t)
    out_dir = Path(out_dir)
    provenance = {"dataset_sha256": dataset_sha, "windows_sha256": windows_sha, "benchmark_config": benchmark_config}
    depth_units = {"crack_depth_mm": "mm", "speed_rpm": "rpm", "input_torque_Nm": "N m"}
    paths = {
        "detections": write_parquet(detections, out_dir / "detections.parquet", provenance, units=depth_units),
        "detection_metrics": write_parquet(det_metrics, out_dir / "detection_metrics.parquet", provenance),
        "pod": write_parquet(pods, out_dir / "pod.parquet", provenance,
                             units={"a90_mm": "mm", "a90_95_mm": "mm", "bracket_low_mm": "mm",
                                    "bracket_high_mm": "mm"}),
        "pod_curves": write_parquet(curves, out_dir / "pod_curves.parquet", provenance,
                                    units={"depth_mm": "mm", "depth_95_mm": "mm"}),
        "scores": write_parquet(scores, out_dir / "scores.parquet", provenance,
                                units={"mae_mm": "mm", "fit_time_s": "s", "predict_time_s": "s"}),
        "confusion": write_parquet(confusion, out_dir / "confusion.parquet", provenance),
        "crack_models": write_parquet(band, out_dir / "crack_models.parquet", provenance,
                                      units={"a90_upper_mm": "mm", "band_low_mm": "mm", "band_high_mm": "mm"}),
        "crack_model_transfer": write_parquet(transfer, out_dir / "crack_model_transfer.parquet", provenance,
                                              units={"a90_upper_mm": "mm"}),
        "summary": write_parquet(summary, out_dir / "summary.parquet", provenance,
                                 units={"mae_mm_mean": "mm", "mae_mm_std": "mm", "total_fit_time_s": "s",
                                        "total_predict_time_s": "s"}),
    }
    if averaged is not None:
        provenance_avg = {**provenance, "records_sha256": table_sha256(records_path)}
        n_units = {"revolutions_averaged": "revolutions"}
        paths.update({
            "averaging_detections": write_parquet(averaged, out_dir / "averaging_detections.parquet", provenance_avg,
                                                  units={**depth_units, **n_units}),
            "averaging_metrics": write_parquet(avg_metrics, out_dir / "averaging_metrics.parquet", provenance_avg,
                                               units={**n_units}),
            "averaging_pod": write_parquet(avg_pods, out_dir / "averaging_pod.parquet", provenance_avg,
                                           units={"a90_mm": "mm", "a90_95_mm": "mm",
                                                  "bracket_low_mm": "mm", "bracket_high_mm": "mm", **n_units}),
            "averaging_a90": write_parquet(avg_curves, out_dir / "averaging_a90.parquet", provenance_avg,
                                           units={"a90_mm": "mm", "a90_95_mm": "mm",
                                                  "bracket_low_mm": "mm", "bracket_high_mm": "mm",
                                                  "a90_upper_mm": "mm", **n_units}),
        })
    for name, frame in faults.items():
        paths[name] = write_parquet(frame, out_dir / f"{name}.parquet", provenance, units=FAULT_UNITS.get(name))
    for name, frame in shift.items():
        paths[name] = write_parquet(frame, out_dir / f"{name}.parquet",
                                    {**provenance, "speed_shift_status": shift_status,
                                     "descriptions": {c: d for c, d in SHIFT_DESCRIPTIONS.items() if c in frame}})
    with atomic_path(out_dir / "summary.md") as tmp:
        tmp.write_text(summary_markdown(summary, dataset_sha, findings_markdown(det_metrics, pods, det_cfg),
                                        classifier_variant, averaging_section if averaged is not None else "",
                                        crack_section, fault_markdown(faults, fault_cfg),
                                        speed_shift_markdown(shift, shift_status, shift_cfg)))
    paths["summary_md"] = out_dir / "summary.md"
    saved = train_final_models(cfg, features, spectra, out_dir / "models", dataset_sha, windows_sha, n_jobs=n_jobs)
    (out_dir / "models" / "README.md").write_text(models_readme())
    note(f"models: {len(saved)} saved", t)
    paths["models"] = out_dir / "models"
    return paths
