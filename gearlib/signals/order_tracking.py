"""Computed order tracking: a record resampled at equal shaft angles from its tacho pulses, and its order spectrum.

Method (computed order tracking, Fyfe & Munck, "Analysis of computed order tracking", Mech.
Syst. Signal Process. 11(2) (1997) 187-205). A once-per-revolution pulse marks the shaft angle
2 pi k at its time t_k (:mod:`gearlib.signals.tacho_pulses`); between pulses the angle is not
measured and must be interpolated. Fyfe & Munck fit theta(t) = b0 + b1 t + b2 t^2 through three
successive pulses (constant angular acceleration over two revolutions) and solve it for the
time of each wanted angle. Here the inverse function is interpolated directly: t(theta) by a
not-a-knot cubic spline through all the pulses (``scipy.interpolate.make_interp_spline`` of
degree min(3, pulses - 1); linear, i.e. constant speed, between two pulses), so no root is taken
and the speed 1 / t'(theta) and its derivative stay continuous across the pulses instead of
jumping from one quadratic to the next. Under a constant acceleration their quadratic is exact
and the spline is not (t(theta) is then a square root), but its error is of fourth order in the
pulse spacing: on a 15 % ramp in 0.3 s the tracked order waveform differs from the exact one by
4.8e-5 rms of 0.79 (``tests/test_tacho_pulses.py``). The second step, reading the signal at
those times, is what Fyfe & Munck found to set the accuracy: it improves with the sampling rate
and the order of the interpolation. The signal is interpolated band-limited: 4-fold polyphase
upsampling (``scipy.signal.resample_poly``, a Kaiser-windowed low-pass cut at the input's Nyquist
frequency), then a cubic interpolating spline of the upsampled signal
(``scipy.ndimage.map_coordinates``), which sits at a quarter of the new Nyquist frequency.

The angle samples: every whole revolution between the first and last pulses that lie
:data:`TACHO_MARGIN` samples or more inside the record, at M equally spaced angles each, M the
longest revolution's sample count rounded up to even (or more, if asked): the slowest
revolution's Nyquist order, the highest order the record holds, then lies below M / 2 and no
order folds. The synchronous average over the tacho pulses
(:func:`gearlib.signals.condition_indicators.tacho_synchronous_average`) is the mean of these
revolutions.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import scipy.signal
from scipy.interpolate import BSpline, make_interp_spline
from scipy.ndimage import map_coordinates

from gearlib.core.parameters import ParameterError, check_range
from gearlib.signals.indices import as_signal
from gearlib.signals.spectrum import amplitude_spectrum, shaft_frequency_hz

#: Upsampling factor and half length [input samples] of the band-limited interpolation: a
#: Kaiser-windowed (beta = 10) low-pass with its cutoff at the input's Nyquist frequency, then a
#: cubic spline at 1/4 of the new Nyquist frequency; a tone at 0.4 fs is interpolated to about
#: 5e-4 of its amplitude.
_INTERP_UPSAMPLING, _INTERP_HALF = 4, 16
#: Samples a revolution needs before its first and after its last tacho pulse to be resampled:
#: the interpolation filter's half length plus a sample each side.
TACHO_MARGIN = _INTERP_HALF + 2
#: Fewest angle samples per revolution accepted [samples per revolution].
MIN_SAMPLES_PER_REVOLUTION = 8


@dataclass(frozen=True)
class AngleRecord:
    """A record resampled at equal shaft angles (:func:`order_track`).

    Attributes
    ----------
    samples : ndarray
        The signal at angles 2 pi (first_pulse + j / samples_per_revolution), j = 0, 1, ... [x],
        a whole number of revolutions.
    samples_per_revolution : int
        Angle samples per revolution M (even) [samples per revolution].
    first_pulse : int
        Index of the pulse (of those given) at which sample 0 lies.
    """

    samples: np.ndarray
    samples_per_revolution: int
    first_pulse: int

    @property
    def revolutions(self) -> int:
        """Whole revolutions the record holds."""
        return self.samples.size // self.samples_per_revolution


def check_samples_per_revolution(samples_per_revolution) -> int:
    """Return an angular resolution as int after checking it is an even integer >= 8."""
    if isinstance(samples_per_revolution, bool) or int(samples_per_revolution) != samples_per_revolution \
            or samples_per_revolution < MIN_SAMPLES_PER_REVOLUTION or samples_per_revolution % 2:
        raise ParameterError(f"samples_per_revolution = {samples_per_revolution!r} must be an even integer "
                             f">= {MIN_SAMPLES_PER_REVOLUTION}")
    return int(samples_per_revolution)


def _check_pulses(pulse_times_s) -> np.ndarray:
    pulses = np.asarray(pulse_times_s, dtype=float)
    if pulses.ndim != 1 or pulses.size < 2 or not np.all(np.isfinite(pulses)) or not np.all(np.diff(pulses) > 0):
        raise ParameterError(f"pulse_times_s must hold at least 2 increasing finite times [s], got {pulses!r}")
    return pulses


@functools.cache
def _interpolation_filter() -> np.ndarray:
    taps = scipy.signal.firwin(2 * _INTERP_HALF * _INTERP_UPSAMPLING + 1, 1.0 / _INTERP_UPSAMPLING,
                               window=("kaiser", 10.0))
    taps.flags.writeable = False
    return taps


def tacho_revolutions(n_samples: int, fs_hz: float, pulse_times_s) -> tuple[int, int]:
    """Indices (first, last) of the pulses that bound the revolutions a record of ``n_samples`` can resample.

    The pulses [s, from sample 0] at least :data:`TACHO_MARGIN` samples inside the record; they
    must be consecutive pulses, increasing.

    Raises
    ------
    ParameterError
        Fewer than two pulses, not increasing or not finite, or fewer than two inside the record.
    """
    pulses = _check_pulses(pulse_times_s)
    inside = np.flatnonzero((pulses >= TACHO_MARGIN / fs_hz) & (pulses <= (n_samples - 1 - TACHO_MARGIN) / fs_hz))
    if inside.size < 2:
        raise ParameterError(f"no revolution between pulses {TACHO_MARGIN} samples or more inside the "
                             f"{n_samples}-sample record (pulses at {pulses} s, fs = {fs_hz:g} Hz)")
    return int(inside[0]), int(inside[-1])


def time_of_angle(pulse_times_s) -> BSpline:
    """The time [s] of each shaft angle [rad], angle 2 pi k at pulse k: the spline of the module doc."""
    pulses = _check_pulses(pulse_times_s)
    return make_interp_spline(2.0 * np.pi * np.arange(pulses.size), pulses, k=min(3, pulses.size - 1))


def instantaneous_speed_rpm(pulse_times_s, angle_rad) -> np.ndarray:
    """Shaft speed n = 60 / (2 pi t'(theta)) [rpm] at the shaft angles ``angle_rad`` [rad, 0 at the first pulse].

    The derivative of the spline t(theta) of :func:`time_of_angle`; the angles should lie
    between the first and last pulses (2 pi (pulses - 1)), beyond them the spline extrapolates.
    """
    seconds_per_rad = time_of_angle(pulse_times_s).derivative()(np.asarray(angle_rad, dtype=float))
    return 60.0 / (2.0 * np.pi * seconds_per_rad)


def nominal_pulse_times_s(n_samples: int, fs_hz: float, speed_rpm: float) -> np.ndarray:
    """The pulse times [s, from sample 0] of a constant speed, shaft angle 0 at sample 0: k 60 / n
    for every k within the ``n_samples`` record (the nominal angle of a run without a tacho)."""
    fs = check_range("fs_hz", fs_hz, 0.0, low_open=True, unit="Hz")
    period_s = 1.0 / shaft_frequency_hz(speed_rpm)
    return np.arange(math.floor((n_samples - 1) / fs / period_s) + 1) * period_s


def order_track(x, fs_hz: float, pulse_times_s,
                samples_per_revolution: int = MIN_SAMPLES_PER_REVOLUTION) -> AngleRecord:
    """Resample a record at equal shaft angles between its tacho pulses (module doc).

    Parameters
    ----------
    x : array_like
        Signal sampled uniformly in time, sample 0 at time 0 [x].
    fs_hz : float
        Sampling rate [Hz].
    pulse_times_s : array_like
        Increasing times [s] of consecutive once-per-revolution pulses (at least two), relative
        to sample 0; pulses outside the record only shape the angle.
    samples_per_revolution : int
        Fewest angle samples per revolution (even, >= 8); more are taken if the longest
        revolution holds more time samples, so that no order folds.

    Returns
    -------
    AngleRecord
        The whole revolutions between the first and last pulses :data:`TACHO_MARGIN` samples or
        more inside the record.

    Raises
    ------
    ParameterError
        Bad signal, sampling rate, resolution or pulse times, or no revolution inside the record.
    """
    arr = as_signal(x)
    fs = check_range("fs_hz", fs_hz, 0.0, low_open=True, unit="Hz")
    n = check_samples_per_revolution(samples_per_revolution)
    pulses = _check_pulses(pulse_times_s)
    first, last = tacho_revolutions(arr.size, fs, pulses)
    m = max(n, 2 * math.ceil(float(np.diff(pulses[first:last + 1]).max()) * fs / 2))
    grid_s = time_of_angle(pulses)(2.0 * np.pi * (first + np.arange((last - first) * m) / m))
    fine = scipy.signal.resample_poly(arr, _INTERP_UPSAMPLING, 1, window=_interpolation_filter())
    # the upsampled signal's cubic interpolating spline at the grid's times (in fine samples)
    values = map_coordinates(fine, [grid_s * (_INTERP_UPSAMPLING * fs)], order=3, mode="mirror")
    return AngleRecord(values, m, first)


def order_spectrum(record: AngleRecord, window: str = "hann") -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum of an order-tracked record over shaft orders.

    :func:`gearlib.signals.spectrum.amplitude_spectrum` with the angle samples per revolution as
    the sampling rate, so the bins are orders (bin spacing 1 / revolutions) and a line
    A cos(k theta) reads A at order k, as a constant-speed line A cos(2 pi f t) reads A at f.

    Parameters
    ----------
    record : AngleRecord
        From :func:`order_track`.
    window : str
        As :func:`gearlib.signals.spectrum.amplitude_spectrum` (default Hann).

    Returns
    -------
    orders : ndarray
        Bin orders j / revolutions [cycles per revolution].
    amplitude : ndarray
        Amplitude per bin [x].
    """
    return amplitude_spectrum(record.samples, float(record.samples_per_revolution), window=window)
