"""Detection against the revolutions averaged: the detection benchmark on the record-level table, for each N.

A monitoring system does not alarm on one revolution: it averages N revolutions of a record
(the time-synchronous average), in which the sensor noise falls as 1/N in variance while the
crack's once-per-revolution signature stays. The records table (``data/dataset/records/``) holds every indicator of the
average of each run's first N revolutions (:mod:`gearlib.signals.records`); here the detectors of
:mod:`gearlib.ml.detection` are trained, calibrated and scored on it at each N in turn, with the same
folds, false-alarm rates and POD model, one record (not one window) per run and channel.

The detectors are those of ``benchmark.detection`` with ``benchmark.averaging`` laid over
them (:func:`averaging_config`): the order-spectrum models have no input in this table, and the
raw-signal model (``minirocket``) sees the residual signal of each average, the TSA without its
mean, mesh harmonics and shaft orders (:func:`gearlib.signals.condition_indicators.residual_signal`),
in place of a raw window: where the crack's signature is. What the summary and the report read from it: a90 against N
(:func:`a90_by_revolutions`, for the pre-specified reference detector and for the best detector
at each N) and the fewest revolutions that reach a given a90 (:func:`revolutions_needed`).
"""

from __future__ import annotations

import math
from typing import Sequence, TextIO

import numpy as np
import pandas as pd

from gearlib.core.noise_levels import noise_sort_key
from gearlib.core.parameters import ParameterError
from gearlib.ml.config import WINDOW_MODELS, BenchmarkConfig, DetectionConfig
from gearlib.ml.detection import (DETECTOR_KEYS, best_detectors, detection_metrics, evaluate_detection,
                                  pod_table)
from gearlib.ml.inputs import resampled_long_table, wide_table
from gearlib.ml.models import SPECTRUM_MODELS
from gearlib.signals.condition_indicators import residual_signal
from gearlib.signals.features import BASELINE_FEATURE_NAMES

REVOLUTIONS = "revolutions_averaged"
"""The column of N, in every table of this module."""
AVERAGING_KEYS = [*DETECTOR_KEYS, REVOLUTIONS]
"""Columns that name one detector at one noise level and N."""
A90_TARGETS_MM = (0.5, 0.3)
"""The crack depths [mm] the summary and the report ask how many revolutions must be averaged to
reach (a90 at or below)."""


def averaging_config(detection: dict, averaging: dict, feature_names: Sequence[str]) -> DetectionConfig:
    """The detectors of the averaging benchmark: ``benchmark.detection`` with ``benchmark.averaging``
    laid over it; a spectrum or raw-window model left in ``supervised`` is refused (the record
    table has neither input)."""
    cfg = DetectionConfig.from_dict({**detection, **averaging}, feature_names)
    spectra = [m for m in cfg.supervised if m in SPECTRUM_MODELS]
    if spectra:
        raise ParameterError(f"benchmark.averaging.supervised: {spectra} need the order spectra of raw windows, "
                             "which the record-level table does not hold; allowed: the models of the indicators "
                             f"and {list(WINDOW_MODELS)} (on the residual of the average)")
    return cfg


def evaluate_averaging(records: pd.DataFrame, cfg: DetectionConfig, bench: BenchmarkConfig,
                       feature_names: Sequence[str], variant: str, teeth_pinion: int, n_jobs: int = 1,
                       log: TextIO | None = None) -> pd.DataFrame:
    """Every detector of ``cfg`` on one variant's records, at each N: one row per detector and test record.

    Parameters
    ----------
    records : DataFrame
        The variant's rows of the records table.
    cfg : DetectionConfig
        :func:`averaging_config`.
    bench : BenchmarkConfig
        Folds, seed and grids.
    feature_names : sequence of str
        The indicators of the table (the baseline-relative ones are added where present).
    variant : str
        The dataset variant.
    teeth_pinion : int
        z1, for the residual signal the raw-signal model sees.
    n_jobs : int
        Parallel jobs; the results do not depend on it.
    log : file, optional
        A progress line per finished job.

    Returns
    -------
    DataFrame
        :func:`gearlib.ml.detection.evaluate_detection`'s rows with :data:`REVOLUTIONS`.
    """
    extra = [n for n in BASELINE_FEATURE_NAMES if n in records.columns and records[n].notna().all()]
    out = []
    for n in sorted(pd.unique(records[REVOLUTIONS])):
        # one record per run and channel: window 0 of a table of one window per run
        sub = records[records[REVOLUTIONS] == n].assign(window_id=0)
        table = wide_table(sub, [*feature_names, *extra], with_conditions=True)
        residuals = None
        if set(cfg.supervised) & set(WINDOW_MODELS):
            signals = sub.assign(samples=[residual_signal(np.asarray(t, dtype=float), teeth_pinion) for t in sub["tsa"]])
            residuals = wide_table(*resampled_long_table(signals))
        detected = evaluate_detection(cfg, bench, table, n_jobs=n_jobs, log=log, variant=variant, windows=residuals)
        out.append(detected.assign(**{REVOLUTIONS: int(n)}))
    return pd.concat(out, ignore_index=True)


def averaging_metrics(detections: pd.DataFrame, alphas: Sequence[float]) -> pd.DataFrame:
    """Per N, :func:`gearlib.ml.detection.detection_metrics`, with :data:`REVOLUTIONS`."""
    return pd.concat([detection_metrics(g, alphas).assign(**{REVOLUTIONS: int(n)})
                      for n, g in detections.groupby(REVOLUTIONS, sort=True)], ignore_index=True)


def a90_upper_mm(row) -> float:
    """The depth [mm] at or below which a POD row puts a90: the fitted value, the shallowest tested
    depth for ``all_hit`` and ``below_grid``, the bracket's top for ``separated``; inf where a90 is
    not reached inside the tested depths (or not estimable)."""
    status = row["status"]
    if status == "fitted":
        return float(row["a90_mm"])
    if status == "all_hit":
        return float(row["bracket_high_mm"])
    if status == "below_grid":
        return float(row["smallest_depth_mm"])
    if status == "separated" and np.isfinite(row["bracket_high_mm"]):
        return float(row["bracket_high_mm"])
    return math.inf


def a90_by_revolutions(detections: pd.DataFrame, metrics: pd.DataFrame, alpha: float, reference: tuple[str, str],
                       link: str, scale: str, smallest_depth_mm: float) -> tuple[pd.DataFrame, pd.DataFrame]:
    """a90 against N per variant, folds, feature set and noise level, at false-alarm rate ``alpha``.

    Two detectors: ``reference`` (the pre-specified indicator and channel, global baseline, the
    ``standard`` features: no choice made on the test folds) and ``best`` (the highest balanced
    accuracy at each N, chosen on the folds it is scored on: optimistic). Their hit/miss POD is
    fitted (:func:`gearlib.ml.detection.pod_table`; the other detectors' metrics are in
    ``metrics``, a fit of each would be most of this section's cost).

    Returns
    -------
    curves : DataFrame
        The keys, ``choice``, the detector's name, channel set, baseline and family, the POD fit's
        ``status``, ``a90_mm``, ``a90_95_mm`` and brackets, ``a90_upper_mm`` (:func:`a90_upper_mm`)
        and ``balanced_accuracy``.
    pods : DataFrame
        The POD fits of those detectors (:func:`gearlib.ml.detection.pod_table` columns and
        :data:`REVOLUTIONS`).
    """
    keys = [*DETECTOR_KEYS, "fa_target", REVOLUTIONS]
    at = metrics[np.isclose(metrics["fa_target"], alpha)]
    best = best_detectors(at, alpha, ["variant", "folds", "features", "noise_level", REVOLUTIONS]).assign(choice="best")
    ref = at[(at["detector"] == reference[0]) & (at["channel_set"] == reference[1]) & (at["baseline"] == "global")
             & (at["features"] == "standard")].assign(choice="reference")
    chosen = pd.concat([ref, best], ignore_index=True)
    wanted = detections.merge(chosen[AVERAGING_KEYS].drop_duplicates(), on=AVERAGING_KEYS)
    pods = pd.concat([pod_table(g, [alpha], link, scale).assign(**{REVOLUTIONS: int(n)})
                      for n, g in wanted.groupby(REVOLUTIONS, sort=True)], ignore_index=True)
    rows = chosen.merge(pods, on=keys, how="left")
    rows["smallest_depth_mm"] = smallest_depth_mm
    rows["a90_upper_mm"] = [a90_upper_mm(r) for _, r in rows.iterrows()]
    cols = ["variant", "folds", "features", "noise_level", REVOLUTIONS, "choice", "detector", "channel_set", "baseline",
            "family", "status", "a90_mm", "a90_95_mm", "bracket_low_mm", "bracket_high_mm", "a90_upper_mm",
            "balanced_accuracy"]
    curves = rows[cols].sort_values(["variant", "folds", "features", "choice", "noise_level", REVOLUTIONS],
                                    ascending=[True, True, True, False, True, True], ignore_index=True,
                                    key=noise_sort_key)
    return curves, pods


def revolutions_needed(curves: pd.DataFrame, targets_mm: Sequence[float]) -> pd.DataFrame:
    """The fewest revolutions N whose a90 is at or below each target depth (:func:`a90_by_revolutions`
    rows): one row per variant, folds, feature set, choice and noise level, a column
    ``n_for_<target>mm`` each (0 where no N of the table reaches it)."""
    keys = ["variant", "folds", "features", "choice", "noise_level"]
    out = []
    for key, g in curves.groupby(keys, sort=False):
        row = dict(zip(keys, key))
        for target in targets_mm:
            ok = g.loc[g["a90_upper_mm"] <= target + 1e-12, REVOLUTIONS]
            row[f"n_for_{target:g}mm"] = int(ok.min()) if len(ok) else 0
        row["n_max"] = int(g[REVOLUTIONS].max())
        out.append(row)
    return pd.DataFrame(out)
