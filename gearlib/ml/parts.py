"""The benchmark stage's parts: each computed from the dataset tables alone, so each can be its own job.

The cut follows the stage's cost (the ``note`` lines of its log): what takes time and depends on
nothing else of the stage is a part; what combines parts and costs little is the gather's
(:func:`gearlib.ml.stage.gather_benchmark`: the detection metrics, POD fits and curves over every
variant, the crack-model band, the averaging's a90, the summary and ``summary.md``). By name
(:func:`part_names`):

- ``detection~<variant>``: the detection benchmark of one variant
  (:func:`gearlib.ml.detection.evaluate_detection`), table ``detections``;
- ``averaging~<variant>``: its detection against the revolutions averaged
  (:func:`gearlib.ml.averaging.evaluate_averaging`; a dataset with records), table ``averaged``;
- ``transfer``: the crack-model transfer between variants (:func:`gearlib.ml.crack_models.cross_model_detections`;
  empty for a dataset of one crack model), table ``cross``;
- ``classifiers``: the classifier experiments on ``benchmark.classifier_variant``
  (:func:`gearlib.ml.classifiers.evaluate`), tables ``scores`` and ``confusion``;
- ``faults``: the fault-type benchmark, detection per fault type of every variant included
  (:func:`gearlib.ml.fault_types.fault_benchmark`), its tables;
- ``speed_shift``: the cross-speed protocol (:func:`gearlib.ml.speed_shift.speed_shift_benchmark`), its
  tables and status.

The saved models (:func:`save_models`) are the stage's output as they are, not a part's tables.
:class:`Benchmark` builds each variant's inputs as the single job did, once a process, so a part
alone and the stage in one process compute the same tables.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence, TextIO

import pandas as pd

from gearlib.core.noise_levels import clean_first, cleanest
from gearlib.core.parameters import ParameterError
from gearlib.ml.averaging import averaging_config, evaluate_averaging
from gearlib.ml.classifiers import evaluate, plan
from gearlib.ml.config import (WINDOW_MODELS, BenchmarkConfig, DetectionConfig, FaultConfig, SpeedShiftConfig,
                               classifier_variant_of)
from gearlib.ml.crack_models import cross_model_detections, transfer_pairs, variant_crack_models
from gearlib.ml.detection import evaluate_detection
from gearlib.ml.fault_types import detect_faults, fault_benchmark
from gearlib.ml.inputs import (WideTable, constant_rows, other_faults, pitch_crack_rows, resampled_long_table,
                               spectrum_long_table, wide_table)
from gearlib.ml.models import SPECTRUM_MODELS
from gearlib.ml.persistence import models_readme, train_final_models
from gearlib.ml.speed_shift import speed_shift_benchmark
from gearlib.signals.features import BASELINE_FEATURE_NAMES, FEATURE_NAMES

Part = tuple[dict[str, pd.DataFrame], dict[str, Any]]
"""A part's tables by name and what the gather needs beside them (a checksum, a status)."""


def part_names(variants: Sequence[str], records: bool = True) -> list[str]:
    """Every part of the stage for a dataset of ``variants``, in the order the single job ran them
    (``records``: the dataset has a records table, hence the averaging parts)."""
    return [*(f"detection~{v}" for v in variants), "transfer", *(f"averaging~{v}" for v in variants if records),
            "classifiers", "faults", "speed_shift"]


@dataclass
class VariantInputs:
    """One variant's tables as the parts read them (:meth:`Benchmark.inputs`)."""

    rows: pd.DataFrame
    """Every row of the variant (constant-speed and profile, every fault)."""
    features: WideTable
    """Its healthy and pitch-crack rows at constant speed, made ``with_conditions``."""
    det_features: WideTable
    """The same with the baseline-relative columns where the variant has them (the detectors' input)."""
    spectra: WideTable | None
    windows_sha256: str | None
    """The windows table's checksum where the variant's spectra or raw windows were read from it."""


class Benchmark:
    """The stage's configuration, its dataset and each variant's inputs (built once a process).

    Parameters
    ----------
    tables : gearlib.ml.stage.DatasetTables
        Reads the dataset's tables (the one place that does).
    benchmark_config : dict
        The ``benchmark`` section of the config.
    feature_names : sequence of str, optional
        Default :data:`gearlib.signals.features.FEATURE_NAMES`.
    n_jobs : int
        Parallel jobs of each part; the results do not depend on it.
    log : file, optional
        Receives one line per step with its wall time.
    """

    def __init__(self, tables, benchmark_config: dict, feature_names: Sequence[str] | None = None,
                 n_jobs: int = 1, log: TextIO | None = None) -> None:
        self.tables, self.benchmark_config, self.n_jobs, self.log = tables, benchmark_config, n_jobs, log
        self.cfg = cfg = BenchmarkConfig.from_dict(benchmark_config)
        self.feature_names = list(FEATURE_NAMES if feature_names is None else feature_names)
        self.det_cfg = DetectionConfig.from_dict(cfg.detection, self.feature_names)
        self.fault_cfg = FaultConfig.from_dict(cfg.faults, cfg.detection, self.feature_names)
        self.shift_cfg = SpeedShiftConfig.from_dict(cfg.speed_shift, cfg.detection, self.feature_names)
        self._t = time.perf_counter()
        self.variants = [str(v) for v in pd.unique(tables.features["variant"])]
        self.classifier_variant = classifier_variant_of(cfg, self.variants)
        dataset_config = tables.config
        # a table recorded without its configuration has no crack models to compare
        self.models, self.families = (variant_crack_models(dataset_config) if "variant_sections" in dataset_config
                                      else ({}, {}))
        self.pairs = [(a, b) for a, b in transfer_pairs(self.models, self.families)
                      if a in self.variants and b in self.variants]
        self._inputs: dict[str, VariantInputs] = {}

    def note(self, msg: str) -> None:
        """A log line with the wall time since the previous one."""
        if self.log is not None:
            print(f"{msg} ({time.perf_counter() - self._t:.1f} s)", file=self.log, flush=True)
        self._t = time.perf_counter()

    def inputs(self, variant: str, raw: bool = False) -> tuple[VariantInputs, WideTable | None]:
        """A variant's inputs, and with ``raw`` its windows resampled to one length for the raw-window
        detectors (None where none is configured; not kept, only detection reads them)."""
        if variant in self._inputs and not raw:
            return self._inputs[variant], None
        cfg, det_cfg = self.cfg, self.det_cfg
        of_variant = self.tables.features[self.tables.features["variant"] == variant]
        sub = pitch_crack_rows(constant_rows(of_variant))
        # the baseline-relative columns of a variant built with baselines (null in one without)
        extra = [n for n in BASELINE_FEATURE_NAMES if n in sub.columns and sub[n].notna().all()]
        features = wide_table(sub, self.feature_names, with_conditions=True)
        det_features = wide_table(sub, [*self.feature_names, *extra], with_conditions=True) if extra else features
        self.note(f"{variant}: features {len(features.meta)} rows x {features.X.shape[1]} columns "
                  f"({det_features.X.shape[1]} with the baseline-relative ones)")
        levels = features.levels()
        spectrum_levels = set(levels) if set(det_cfg.supervised) & set(SPECTRUM_MODELS) else set()
        if variant == self.classifier_variant:
            spectrum_levels |= {lv for u in plan(cfg, levels, features.channels) if u.model in SPECTRUM_MODELS
                                for lv in (u.train_noise_level, *u.test_noise_levels)}
            if set(cfg.save_models.get("models", ())) & set(SPECTRUM_MODELS):
                spectrum_levels.add(cleanest(levels))
        spectrum_levels = clean_first(spectrum_levels)
        raw_levels = list(levels) if raw and set(det_cfg.supervised) & set(WINDOW_MODELS) else []
        spectra, resampled, windows_sha = None, None, None
        if spectrum_levels or raw_levels or set(det_cfg.supervised) & set(WINDOW_MODELS):
            if self.tables.windows_path is None:
                raise ParameterError("benchmark: a spectrum or raw-window model is configured but no windows file "
                                     "was given")
            windows_sha = self.tables.windows_sha256
        if spectrum_levels or raw_levels:
            windows = pitch_crack_rows(constant_rows(self.tables.windows(variant,
                                                                         clean_first({*spectrum_levels, *raw_levels}))))
            if spectrum_levels:
                spectra = wide_table(spectrum_long_table(windows[windows["noise_level"].isin(spectrum_levels)],
                                                         cfg.spectrum_orders),
                                     [f"order_{k}" for k in range(1, cfg.spectrum_orders + 1)])
                self.note(f"{variant}: spectra {len(spectra.meta)} rows x {spectra.X.shape[1]} columns")
            if raw_levels:
                resampled = wide_table(*resampled_long_table(windows))
                self.note(f"{variant}: resampled windows {len(resampled.meta)} rows x {resampled.X.shape[1]} columns")
            del windows
        self._inputs[variant] = VariantInputs(of_variant, features, det_features, spectra, windows_sha)
        return self._inputs[variant], resampled


def detection_part(bench: Benchmark, variant: str) -> Part:
    """``detection~<variant>``: every detector on the variant's windows."""
    inputs, raw = bench.inputs(variant, raw=True)
    detections = evaluate_detection(bench.det_cfg, bench.cfg, inputs.det_features, inputs.spectra,
                                    n_jobs=bench.n_jobs, log=bench.log, windows=raw, variant=variant)
    bench.note(f"{variant}: detection")
    return {"detections": detections}, {"windows_sha256": inputs.windows_sha256}


def transfer_part(bench: Benchmark) -> Part:
    """``transfer``: the supervised detectors trained on one crack model's variant, tested on another's."""
    tables = {}
    for variant in bench.variants:
        if any(variant in pair for pair in bench.pairs):
            inputs, _ = bench.inputs(variant)
            tables[variant] = {"features": inputs.det_features, "spectra": inputs.spectra}
    cross = cross_model_detections(bench.det_cfg, bench.cfg, tables, bench.pairs, n_jobs=bench.n_jobs, log=bench.log)
    if bench.pairs:
        bench.note(f"crack-model transfer: {len(bench.pairs)} pairs of variants")
    return {"cross": cross}, {}


def averaging_part(bench: Benchmark, variant: str) -> Part:
    """``averaging~<variant>``: the detectors on the variant's records, at each number of revolutions averaged."""
    cfg = bench.cfg
    avg_cfg = averaging_config(cfg.detection, cfg.averaging, bench.feature_names)
    records = pitch_crack_rows(constant_rows(bench.tables.records(variant)))
    averaged = evaluate_averaging(records, avg_cfg, cfg, bench.feature_names, variant, bench.tables.teeth_pinion,
                                  n_jobs=bench.n_jobs, log=bench.log)
    bench.note(f"{variant}: averaging")
    return {"averaged": averaged}, {}


def classifiers_part(bench: Benchmark) -> Part:
    """``classifiers``: every unit of the classifier plan on ``benchmark.classifier_variant``."""
    variant = bench.classifier_variant
    inputs, _ = bench.inputs(variant)
    scores, confusion = evaluate(bench.cfg, inputs.features, inputs.spectra, n_jobs=bench.n_jobs, log=bench.log)
    scores.insert(0, "variant", variant)
    confusion.insert(0, "variant", variant)
    bench.note(f"evaluate ({variant}): {len(scores)} score rows")
    return {"scores": scores, "confusion": confusion}, {}


def faults_part(bench: Benchmark) -> Part:
    """``faults``: detection per fault type on every constant-speed row of each variant with tooth faults,
    the fault-type classifiers and severity regression on the classifier variant's."""
    detections, features = [], None
    for variant in bench.variants:
        every = constant_rows(bench.tables.features[bench.tables.features["variant"] == variant])
        if not other_faults(every):
            continue
        every_extra = [n for n in BASELINE_FEATURE_NAMES if n in every.columns and every[n].notna().all()]
        every_det = wide_table(every, [*bench.feature_names, *every_extra], with_conditions=True)
        detections.append(detect_faults(bench.cfg, bench.fault_cfg, every_det, variant, n_jobs=bench.n_jobs,
                                        log=bench.log))
        bench.note(f"{variant}: detection per fault type, {len(every_det.meta)} rows")
        if variant == bench.classifier_variant:
            features = (wide_table(every, bench.feature_names, with_conditions=True) if every_extra
                        else every_det)
    faults = fault_benchmark(bench.cfg, bench.fault_cfg, detections, features, bench.classifier_variant,
                             bench.n_jobs, bench.log)
    bench.note(f"fault types: {len(faults['fault_detection_metrics'])} detector x fault rows, "
               f"{len(faults['fault_scores'])} classifier score rows")
    return faults, {}


def speed_shift_part(bench: Benchmark) -> Part:
    """``speed_shift``: the cross-speed protocol on the classifier variant's rows, and its status."""
    rows = bench.tables.features[bench.tables.features["variant"] == bench.classifier_variant]
    shift, status = speed_shift_benchmark(bench.cfg, bench.shift_cfg, rows, bench.classifier_variant,
                                          bench.n_jobs, bench.log)
    bench.note(f"speed shift ({status}): {len(shift['speed_shift_detection'])} detector rows, "
               f"{len(shift['speed_shift_classifiers'])} classifier rows")
    return shift, {"speed_shift_status": status}


def run_part(bench: Benchmark, name: str) -> Part:
    """The part ``name`` (one of :func:`part_names`)."""
    kind, _, variant = name.partition("~")
    if variant and variant not in bench.variants:
        raise ParameterError(f"benchmark part {name!r}: the dataset has no variant {variant!r} ({bench.variants})")
    by_variant = {"detection": detection_part, "averaging": averaging_part}
    alone = {"transfer": transfer_part, "classifiers": classifiers_part, "faults": faults_part,
             "speed_shift": speed_shift_part}
    if variant and kind in by_variant:
        return by_variant[kind](bench, variant)
    if not variant and kind in alone:
        return alone[kind](bench)
    raise ParameterError(f"benchmark part {name!r} is none of {part_names(bench.variants)}")


def save_models(bench: Benchmark, out_dir: str | Path) -> list[Path]:
    """Fit and save the models of ``benchmark.save_models`` on the classifier variant, with the folder's README."""
    inputs, _ = bench.inputs(bench.classifier_variant)
    out_dir = Path(out_dir)
    saved = train_final_models(bench.cfg, inputs.features, inputs.spectra, out_dir, bench.tables.features_sha256,
                               inputs.windows_sha256, n_jobs=bench.n_jobs)
    (out_dir / "README.md").write_text(models_readme())
    bench.note(f"models: {len(saved)} saved")
    return saved
