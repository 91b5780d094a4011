"""The benchmark stage: every dataset variant's detection benchmark, the classifiers, the summary, the models.

:func:`write_benchmark`, the library's entry point (and the tests'), runs every part of the stage
(:mod:`gearlib.ml.parts`) and the gather in one process. The workflow runs each part as its own job
(:func:`write_part`, into ``data/benchmark/parts/<part>/``), the saved models as another
(:func:`gearlib.ml.parts.save_models`), and the gather (:func:`gather_benchmark`) on the parts' tables
(:func:`read_part`); the gathered outputs are those of :func:`write_benchmark`, byte for byte.

The stage reads the dataset's features table ``data/dataset/features/`` (and ``windows/`` for the spectrum and
raw-window models, ``records/`` for the averaging), through :class:`DatasetTables` only; pivots each
variant's tables (:mod:`gearlib.ml.inputs`), runs the detection benchmark (:mod:`gearlib.ml.detection`) on
every variant and the classifiers (:mod:`gearlib.ml.classifiers`) on ``benchmark.classifier_variant``, and
writes the tables, ``summary.md`` (:mod:`gearlib.ml.summary`, :mod:`gearlib.ml.findings`) and the saved models
(:mod:`gearlib.ml.persistence`). All of it runs on the dataset's healthy and pitch-crack rows
(:func:`gearlib.ml.inputs.pitch_crack_rows`) of its constant-speed grid points
(:func:`gearlib.ml.inputs.constant_rows`), so its outputs are those of the same dataset without its tooth
faults and speed profiles; a dataset with tooth faults adds the fault-type benchmark on every
constant-speed row (:mod:`gearlib.ml.fault_types`, :mod:`gearlib.ml.fault_findings`), one with speed-profile
rows the cross-speed protocol (:mod:`gearlib.ml.speed_shift`, :mod:`gearlib.ml.speed_shift_findings`; its
tables empty with the status ``no_profile_rows`` without them).
"""

from __future__ import annotations

from functools import cached_property
from pathlib import Path
from typing import Mapping, Sequence, TextIO

import pandas as pd

from gearlib.core.io import atomic_path, read_metadata, read_table, table_sha256, write_parquet
from gearlib.ml.averaging import (A90_TARGETS_MM, AVERAGING_KEYS, a90_by_revolutions, averaging_config,
                                  averaging_metrics, revolutions_needed)
from gearlib.ml.config import DetectionConfig
from gearlib.ml.crack_models import crack_model_band, crack_model_markdown, crack_model_transfer
from gearlib.ml.detection import DETECTOR_KEYS, best_detectors, detection_metrics, pod_curves, pod_table
from gearlib.ml.fault_findings import fault_markdown
from gearlib.ml.fault_types import UNITS as FAULT_UNITS
from gearlib.ml.findings import averaging_markdown, findings_markdown
from gearlib.ml.parts import Benchmark, Part, part_names, run_part, save_models
from gearlib.ml.speed_shift import DESCRIPTIONS as SHIFT_DESCRIPTIONS
from gearlib.ml.speed_shift_findings import speed_shift_markdown
from gearlib.ml.summary import summarize, summary_markdown


def dataset_rows(path: str | Path, variant: str | None = None,
                 noise_levels: Sequence[str] | None = None) -> pd.DataFrame:
    """A dataset table (a file or a partitioned folder, :func:`gearlib.core.io.read_table`): every row, or one
    variant's (at the given noise levels only)."""
    filters = [("variant", "==", variant)] if variant is not None else []
    if noise_levels is not None:
        filters.append(("noise_level", "in", list(noise_levels)))
    return read_table(path, filters=filters or None)


class DatasetTables:
    """The dataset's tables and checksums, read (each once) as the stage needs them.

    Parameters
    ----------
    features_path : str or Path
        The features table, ``data/dataset/features/`` (a partitioned folder or a file).
    windows_path, records_path : str or Path, optional
        The windows table (the spectrum and raw-window models), the records table (the averaging).
    """

    def __init__(self, features_path: str | Path, windows_path: str | Path | None = None,
                 records_path: str | Path | None = None) -> None:
        self.features_path, self.windows_path, self.records_path = features_path, windows_path, records_path

    @cached_property
    def features(self) -> pd.DataFrame:
        return dataset_rows(self.features_path)

    @cached_property
    def features_sha256(self) -> str:
        return table_sha256(self.features_path)

    @cached_property
    def windows_sha256(self) -> str:
        return table_sha256(self.windows_path)

    @cached_property
    def records_sha256(self) -> str:
        return table_sha256(self.records_path)

    @cached_property
    def config(self) -> dict:
        """The configuration the dataset recorded (empty for a table recorded without it)."""
        return read_metadata(self.features_path).get("config", {})

    @cached_property
    def teeth_pinion(self) -> int:
        return read_metadata(self.records_path)["config"]["gear_pair"]["teeth_pinion"]

    def windows(self, variant: str, noise_levels: Sequence[str]) -> pd.DataFrame:
        return dataset_rows(self.windows_path, variant, noise_levels)

    def records(self, variant: str) -> pd.DataFrame:
        return dataset_rows(self.records_path, variant)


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


def write_part(bench: Benchmark, name: str, out_dir: str | Path) -> Path:
    """Run the part ``name`` (:func:`gearlib.ml.parts.run_part`) and write its tables to ``out_dir``, one
    Parquet file each, with what the gather needs beside them in their metadata."""
    tables, info = run_part(bench, name)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    for table, frame in tables.items():
        write_parquet(frame, out_dir / f"{table}.parquet", {"part": name, "tables": list(tables), "info": info})
    return out_dir


def read_part(out_dir: str | Path) -> Part:
    """A part's tables (in the order the part made them) and information, as :func:`write_part` wrote them."""
    out_dir = Path(out_dir)
    meta = read_metadata(next(out_dir.glob("*.parquet")))
    return {t: pd.read_parquet(out_dir / f"{t}.parquet") for t in meta["tables"]}, meta["info"]


def gather_benchmark(bench: Benchmark, parts: Mapping[str, Part], out_dir: str | Path) -> dict[str, Path]:
    """Combine the parts (:func:`gearlib.ml.parts.part_names`, by name) and write the stage's outputs but
    the saved models under ``out_dir``: the detection metrics, POD fits and curves over every variant, the
    crack-model band and transfer, the averaging's a90, the summary, every table and ``summary.md``
    (:func:`write_benchmark` lists them)."""
    cfg, det_cfg, variants = bench.cfg, bench.det_cfg, bench.variants
    detections = pd.concat([parts[f"detection~{v}"][0]["detections"] for v in variants], ignore_index=True)
    windows_sha = next((parts[f"detection~{v}"][1]["windows_sha256"] for v in variants
                        if parts[f"detection~{v}"][1]["windows_sha256"] is not None), None)
    alphas = det_cfg.false_alarm_rates
    det_metrics = detection_metrics(detections, alphas)
    pods = pod_table(detections, alphas, det_cfg.pod_link, det_cfg.pod_scale)
    chosen = pd.concat([best_detectors(det_metrics, a) for a in alphas])
    reference = det_metrics[(det_metrics["detector"] == det_cfg.reference[0])
                            & (det_metrics["channel_set"] == det_cfg.reference[1])]
    curves = pod_curves(detections, pods, pd.concat([chosen, reference]))
    bench.note(f"detection: {detections.groupby(DETECTOR_KEYS).ngroups} detectors x levels")
    band, transfer, crack_section = crack_model_section(bench.models, bench.families, det_metrics, pods, det_cfg,
                                                        detections, parts["transfer"][0]["cross"])
    averaged = None
    if bench.tables.records_path is not None:
        avg_cfg = averaging_config(cfg.detection, cfg.averaging, bench.feature_names)
        averaged = pd.concat([parts[f"averaging~{v}"][0]["averaged"] for v in variants], ignore_index=True)
        avg_metrics = averaging_metrics(averaged, avg_cfg.false_alarm_rates)
        alpha = min(avg_cfg.false_alarm_rates)
        avg_curves, avg_pods = a90_by_revolutions(
            averaged, avg_metrics, alpha, avg_cfg.reference, avg_cfg.pod_link, avg_cfg.pod_scale,
            float(averaged.loc[averaged["crack_depth_mm"] > 0, "crack_depth_mm"].min()))
        averaging_section = averaging_markdown(avg_curves, revolutions_needed(avg_curves, A90_TARGETS_MM), alpha,
                                               avg_cfg.reference, A90_TARGETS_MM)
        bench.note(f"averaging: {averaged.groupby(AVERAGING_KEYS).ngroups} detectors x levels x N")
    scores, confusion = (parts["classifiers"][0][t] for t in ("scores", "confusion"))
    summary = summarize(scores)
    faults = parts["faults"][0]
    shift, shift_status = parts["speed_shift"][0], parts["speed_shift"][1]["speed_shift_status"]
    out_dir = Path(out_dir)
    dataset_sha = bench.tables.features_sha256
    provenance = {"dataset_sha256": dataset_sha, "windows_sha256": windows_sha,
                  "benchmark_config": bench.benchmark_config}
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
        provenance_avg = {**provenance, "records_sha256": bench.tables.records_sha256}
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
                                        bench.classifier_variant, averaging_section if averaged is not None else "",
                                        crack_section, fault_markdown(faults, bench.fault_cfg),
                                        speed_shift_markdown(shift, shift_status, bench.shift_cfg)))
    paths["summary_md"] = out_dir / "summary.md"
    return paths


def write_benchmark(features_path: str | Path, out_dir: str | Path, benchmark_config: dict,
                    windows_path: str | Path | None = None, feature_names: Sequence[str] | None = None,
                    n_jobs: int = 1, log: TextIO | None = None,
                    records_path: str | Path | None = None) -> dict[str, Path]:
    """Run the whole benchmark in one process and write its outputs under ``out_dir``.

    The detection benchmark runs on every dataset variant (the ``variant`` column), each with
    the baseline-relative features where the variant has them; the classifier experiments and
    the saved models on ``benchmark.classifier_variant`` only (their cost is most of the stage).
    Every part (:mod:`gearlib.ml.parts`) runs in turn, then the gather (:func:`gather_benchmark`)
    and the saved models; nothing is written before every part has run.

    Parameters
    ----------
    features_path : str or Path
        The features table, ``data/dataset/features/`` (a folder or a file).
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
        The windows table, ``data/dataset/windows/``; needed if a spectrum model is configured.
    feature_names : sequence of str, optional
        Default :data:`gearlib.signals.features.FEATURE_NAMES`.
    n_jobs : int
        Parallel jobs; the results do not depend on it.
    log : file, optional
        Receives one line per stage with its wall time.
    records_path : str or Path, optional
        The records table, ``data/dataset/records/``: adds detection against the revolutions averaged.

    Returns
    -------
    dict
        Output name -> path.
    """
    bench = Benchmark(DatasetTables(features_path, windows_path, records_path), benchmark_config, feature_names,
                      n_jobs, log)
    parts = {name: run_part(bench, name) for name in part_names(bench.variants, records_path is not None)}
    paths = gather_benchmark(bench, parts, out_dir)
    save_models(bench, Path(out_dir) / "models")
    paths["models"] = Path(out_dir) / "models"
    return paths
