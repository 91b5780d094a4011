"""Windows of whole pinion revolutions: where they start and end in a record, and their phase in the hunting period.

A run's record is cut into consecutive windows of whole pinion revolutions, either at the exact
(possibly fractional) revolution boundaries of a constant speed (:func:`window_starts`) or from
tacho pulse to tacho pulse (:func:`tacho_windows`); :func:`recorded_duration_s` is the record a
run needs for its windows, :func:`hunting_phase` the phase of a window in the hunting period.
"""

from __future__ import annotations

import math

import numpy as np

from gearlib.core.parameters import ParameterError, check_range
from gearlib.dynamics.speed_profile import SpeedProfile
from gearlib.signals.order_tracking import TACHO_MARGIN, tacho_revolutions


def samples_per_revolution(fs_hz: float, speed_rpm: float) -> float:
    """Samples per pinion revolution at sampling rate ``fs_hz`` [Hz] and speed ``speed_rpm`` [rpm]."""
    return fs_hz * 60.0 / speed_rpm


def recorded_duration_s(fs_hz: float, speed_rpm: float, revolutions_per_window: int, windows_per_run: int,
                        tachometer: bool = False) -> float:
    """Recorded duration [s] a run needs for its windows, with two samples to spare for rounding.

    With the ``tachometer`` the windows run from pulse to pulse with a margin each side
    (:func:`tacho_windows`): one more revolution (the first pulse may fall just before the
    record) and the margins.
    """
    if tachometer:
        return (revolutions_per_window * windows_per_run + 1) * 60.0 / speed_rpm + (2.0 * TACHO_MARGIN + 2.0) / fs_hz
    return revolutions_per_window * windows_per_run * 60.0 / speed_rpm + 2.0 / fs_hz


def record_spans_s(fs_hz: float, speed_rpm: float, features: dict, tachometer: bool = False) -> tuple[float, float]:
    """The record a run keeps and the part of it its published windows cover [s].

    ``features.record_revolutions`` whole revolutions make the record (the record-level
    synchronous averages read it); its first ``windows_per_run`` windows of
    ``revolutions_per_window`` revolutions are published. Both as :func:`recorded_duration_s`.

    Raises
    ------
    ParameterError
        If the windows need more revolutions than the record holds.
    """
    revs, count = int(features["revolutions_per_window"]), int(features["windows_per_run"])
    record = int(features["record_revolutions"])
    if revs * count > record:
        raise ParameterError(f"features.windows_per_run x revolutions_per_window = {count} x {revs} = {count * revs} "
                             f"revolutions must fit in features.record_revolutions = {record}")
    return (recorded_duration_s(fs_hz, speed_rpm, 1, record, tachometer),
            recorded_duration_s(fs_hz, speed_rpm, revs, count, tachometer))


def profile_record_s(profile: SpeedProfile, transient_end_s: float, revolutions: int, fs_hz: float) -> float:
    """The record [s] a run under a speed ``profile`` keeps after its transient's end ``transient_end_s`` [s]
    (at a whole revolution): ``revolutions`` whole nominal revolutions after the first pulse inside it,
    so one more, and the margins of :func:`tacho_windows` with two samples to spare, as
    :func:`recorded_duration_s` with the tachometer at constant speed."""
    revolutions = int(check_range("features.record_revolutions", revolutions, 1, None))
    start = float(profile.angle_rad(np.array([transient_end_s]))[0])
    end = float(profile.time_at_angle_s(start + 2.0 * math.pi * (revolutions + 1))[0])
    return end - transient_end_s + (2.0 * TACHO_MARGIN + 2.0) / fs_hz


def window_speed_rpm(pulse_times_s, n_samples: int, fs_hz: float, revolutions: int | None = None) -> float:
    """Mean pinion speed [rpm] of a window's (or a record's first ``revolutions``) whole revolutions
    between its pulses: 60 R / (p_(a+R) - p_a), p_a the first pulse
    :data:`gearlib.signals.order_tracking.TACHO_MARGIN` samples inside its ``n_samples``
    (:func:`gearlib.signals.order_tracking.tacho_revolutions`; all of them by default)."""
    pulses = np.asarray(pulse_times_s, dtype=float)
    first, last = tacho_revolutions(n_samples, fs_hz, pulses)
    count = last - first if revolutions is None else int(revolutions)
    return 60.0 * count / float(pulses[first + count] - pulses[first])


def window_starts(n_samples: int, fs_hz: float, speed_rpm: float, revolutions_per_window: int,
                  windows_per_run: int) -> tuple[np.ndarray, int]:
    """Start samples and common length of consecutive windows of whole pinion revolutions.

    Window k covers revolutions ``k R .. (k + 1) R`` of the record (R = ``revolutions_per_window``):
    it starts at sample ``round(k R N_rev)`` and holds ``round(R N_rev)`` samples, N_rev being the
    (possibly fractional) samples per revolution. Rounding each start from the exact revolution
    boundary keeps the windows' phase from drifting; each boundary is off by at most half a sample.

    Parameters
    ----------
    n_samples : int
        Length of the recorded signal.
    fs_hz : float
        Sampling rate [Hz].
    speed_rpm : float
        Pinion speed [rpm].
    revolutions_per_window, windows_per_run : int
        Whole revolutions per window, windows per run.

    Returns
    -------
    starts : numpy.ndarray of int
    length : int
    """
    revs = int(check_range("revolutions_per_window", revolutions_per_window, 1, None))
    count = int(check_range("windows_per_run", windows_per_run, 1, None))
    n_rev = samples_per_revolution(fs_hz, speed_rpm)
    length = int(round(revs * n_rev))
    starts = np.round(np.arange(count) * revs * n_rev).astype(np.int64)
    if length < 16:
        raise ParameterError(f"a window of {revs} revolution(s) holds only {length} samples at "
                             f"fs = {fs_hz:g} Hz and {speed_rpm:g} rpm; at least 16 are needed")
    if starts[-1] + length > n_samples:
        raise ParameterError(f"{count} windows of {revs} revolution(s) need {starts[-1] + length} "
                             f"samples but the record holds {n_samples}")
    return starts, length


def tacho_windows(pulse_times_s: np.ndarray, n_samples: int, fs_hz: float, revolutions_per_window: int,
                  windows_per_run: int) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
    """Windows of whole revolutions from tacho pulse to tacho pulse.

    Window k spans pulses p_(a + kR) .. p_(a + (k+1)R) (R = ``revolutions_per_window``, p_a the
    first pulse at least ``TACHO_MARGIN`` samples into the record) and holds the samples from
    ``TACHO_MARGIN`` before its first pulse to ``TACHO_MARGIN`` after its last, which the
    band-limited interpolation of the TSA reads
    (:func:`gearlib.signals.condition_indicators.tacho_synchronous_average`). Its lengths differ by a
    sample or two as the speed varies. Its pulse times are given relative to its first sample,
    with the pulse before and the pulse after, where the record has them, which shape the angle.

    Parameters
    ----------
    pulse_times_s : ndarray
        Pulse times [s] from the record's first sample (:func:`gearlib.signals.tacho_pulses.pulse_times_s`).
    n_samples : int
        Length of the record.
    fs_hz : float
        Sampling rate [Hz].
    revolutions_per_window, windows_per_run : int
        Whole revolutions per window, windows per run.

    Returns
    -------
    starts, stops : ndarray of int
        First sample and one past the last of each window.
    pulses : list of ndarray
        Each window's pulse times [s] from its first sample.

    Raises
    ------
    ParameterError
        If the record holds too few pulses.
    """
    revs = int(check_range("revolutions_per_window", revolutions_per_window, 1, None))
    count = int(check_range("windows_per_run", windows_per_run, 1, None))
    pulses = np.asarray(pulse_times_s, dtype=float)
    sample = pulses * fs_hz
    a = int(np.searchsorted(sample, TACHO_MARGIN))
    ends = a + revs * np.arange(count + 1)
    if ends[-1] >= pulses.size or math.ceil(sample[ends[-1]]) + TACHO_MARGIN + 1 > n_samples:
        raise ParameterError(f"{count} windows of {revs} revolution(s) need {count * revs + 1} tacho pulses "
                             f"{TACHO_MARGIN} samples inside the record; its {n_samples} samples hold "
                             f"{max(pulses.size - a, 0)} after the first {TACHO_MARGIN}")
    starts = np.floor(sample[ends[:-1]]).astype(np.int64) - TACHO_MARGIN
    stops = np.ceil(sample[ends[1:]]).astype(np.int64) + TACHO_MARGIN + 1
    window_pulses = [pulses[max(lo - 1, 0):hi + 2] - start / fs_hz
                     for lo, hi, start in zip(ends[:-1], ends[1:], starts)]
    return starts, stops, window_pulses


def hunting_phase(window_id, revolutions_per_window: int, teeth_pinion: int, teeth_gear: int) -> np.ndarray:
    """Phase of windows in the hunting period: pinion revolutions from the record's start modulo
    lcm(z1, z2) / z1 [revolutions] (an integer array).

    Every record starts at pinion angle 0 after the same whole-revolution transient, so windows
    of two records of one specimen at one speed with the same phase have the same pinion and gear
    teeth in mesh: the same manufacturing errors in their TSA.
    """
    period = math.lcm(int(teeth_pinion), int(teeth_gear)) // int(teeth_pinion)
    return (np.asarray(window_id, dtype=np.int64) * int(revolutions_per_window)) % period

