"""Record-level synchronous averages: the indicators of the TSA over the first N revolutions of a record.

Condition monitoring averages a record's revolutions before it looks at the gear: the
time-synchronous average (TSA) of N revolutions keeps what repeats every revolution and divides
the variance of what does not (sensor noise, other shafts' components) by N (McFadden 1987;
Hochmann and Sadok 2004). :func:`average_ladder` is the N of the record-level table, powers of 4
and the whole record; :func:`averaged_features` computes every indicator
(:func:`gearlib.signals.features.compute_features`) of each N from one angular resampling of the
whole record, and :func:`averaged_baseline` the baseline record's rows that the
baseline-relative ones are measured against.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from gearlib.core.parameters import ParameterError, check_range
from gearlib.signals import condition_indicators as ci
from gearlib.signals.order_tracking import tacho_revolutions
from gearlib.signals.features import (BaselineReference, analyse_average, baseline_reference, check_analysis,
                                      finished_baseline, finished_features)
from gearlib.signals.windows import window_speed_rpm

#: Ratio of successive N of :func:`average_ladder`.
LADDER_RATIO = 4


def average_ladder(record_revolutions: int) -> tuple[int, ...]:
    """Revolutions N averaged by the record-level table: 1, 4, 16, ... below ``record_revolutions``,
    and ``record_revolutions`` itself (e.g. 1, 4, 16, 64, 100)."""
    record = int(check_range("features.record_revolutions", record_revolutions, 1, None))
    ladder = []
    n = 1
    while n < record:
        ladder.append(n)
        n *= LADDER_RATIO
    return (*ladder, record)


def _averages(record: np.ndarray, fs_hz: float, speed_rpm: float, teeth_pinion: int, teeth_gear: int,
              averaged: Sequence[int], pulse_times_s: np.ndarray | None, varying_speed: bool = False):
    """Per N of ``averaged``: :func:`gearlib.signals.features.analyse_average` of the record's first N
    revolutions, from one angular resampling of the whole record (at their mean speed between the
    pulses, :func:`gearlib.signals.windows.window_speed_rpm`, if ``varying_speed``)."""
    arr = np.asarray(record, dtype=float)
    n = ci.SAMPLES_PER_REVOLUTION
    fs, _ = check_analysis(fs_hz, speed_rpm, teeth_pinion, teeth_gear)
    if pulse_times_s is None:
        rows = ci.synchronous_revolutions(arr, fs, speed_rpm, n)
        per_rev = fs * 60.0 / speed_rpm
        bounds = [0] + [int(round(k * per_rev)) for k in range(1, rows.shape[0] + 1)]
    else:
        pulses = np.asarray(pulse_times_s, dtype=float)
        first, last = tacho_revolutions(arr.size, fs, pulses)
        rows = ci.tacho_revolution_samples(arr, fs, pulses, n)
        bounds = [math.ceil(t * fs) for t in pulses[first:last + 1]]
    for count in averaged:
        if count > rows.shape[0]:
            raise ParameterError(f"an average of {count} revolutions needs a record of as many; this one holds "
                                 f"{rows.shape[0]}")
        tsa = ci.revolution_average(rows[:count], n)
        speed = window_speed_rpm(pulse_times_s, arr.size, fs, count) if varying_speed else speed_rpm
        yield count, analyse_average(arr[bounds[0]:bounds[count]], tsa, speed, teeth_pinion)


def averaged_features(record: np.ndarray, fs_hz: float, speed_rpm: float, teeth_pinion: int, teeth_gear: int,
                      averaged: Sequence[int], pulse_times_s: np.ndarray | None = None,
                      baselines: dict[int, BaselineReference] | None = None, varying_speed: bool = False
                      ) -> dict[int, tuple[dict[str, float], np.ndarray]]:
    """Every indicator of the synchronous average of the record's first N revolutions, per N.

    The TSA of N revolutions is the mean of the first N rows of the record's angular resampling
    (:func:`gearlib.signals.condition_indicators.synchronous_revolutions`, or
    :func:`gearlib.signals.condition_indicators.tacho_revolution_samples` from the tacho pulses); the
    time-domain indices are those of the raw samples of the same N revolutions, as in
    :func:`gearlib.signals.features.compute_features`.

    Parameters
    ----------
    record : ndarray
        One channel's (noisy) record [x], sample 0 at time 0.
    fs_hz, speed_rpm, teeth_pinion, teeth_gear
        As :func:`gearlib.signals.features.compute_features`.
    averaged : sequence of int
        The N (:func:`average_ladder`).
    pulse_times_s : ndarray, optional
        The record's tacho pulse times [s]: the averages follow them. Default: the constant speed.
    baselines : dict, optional
        Per N, the reference from the baseline record's average of as many revolutions
        (:func:`reference_at` of :func:`averaged_baseline`).
    varying_speed : bool
        The speed varies (a speed profile, ``pulse_times_s`` required): each N's spectral lines are read
        at its revolutions' mean speed between the pulses (:func:`gearlib.signals.windows.window_speed_rpm`),
        not at ``speed_rpm``.

    Returns
    -------
    dict
        Per N, the indicators of :func:`gearlib.signals.features.compute_features` and the TSA
        itself (``SAMPLES_PER_REVOLUTION`` samples from the first pulse, or angle 0) [x].
    """
    return {count: (finished_features(analysed, teeth_pinion, None if baselines is None else baselines[count]),
                    analysed[1]["tsa"])
            for count, analysed in _averages(record, fs_hz, speed_rpm, teeth_pinion, teeth_gear, averaged,
                                             pulse_times_s, varying_speed)}


def averaged_baseline(record: np.ndarray, fs_hz: float, speed_rpm: float, teeth_pinion: int, teeth_gear: int,
                      averaged: Sequence[int], pulse_times_s: np.ndarray | None = None,
                      varying_speed: bool = False) -> dict[int, dict[str, float | np.ndarray]]:
    """Per N, what :func:`gearlib.signals.features.baseline_window` gives for a baseline record's first N
    revolutions, averaged as :func:`averaged_features` does (same arguments)."""
    return {count: finished_baseline(analysed)
            for count, analysed in _averages(record, fs_hz, speed_rpm, teeth_pinion, teeth_gear, averaged,
                                             pulse_times_s, varying_speed)}


def reference_at(rows: Sequence[dict]) -> BaselineReference:
    """The reference of a record-level average from the baseline's average of the same N revolutions
    (``rows``: that one row of :func:`averaged_baseline`): its TSA, features and variances, as the
    monitored average's noise is divided by N as the baseline's is. Both start at the record's
    first revolution, so the same teeth are in mesh."""
    return baseline_reference(list(rows), [True] * len(rows))
