"""Spectra of gear vibration: amplitude spectrum, Welch PSD, mesh lines, sidebands, envelope.

Frequencies follow from the operating point: the pinion shaft frequency f_s = n / 60 and the
mesh frequency f_m = z1 n / 60 (n the pinion speed [rpm], z1 its tooth count); a pinion defect
modulates the mesh at f_s and puts sidebands at h f_m +- k f_s around every mesh harmonic h.
The envelope of a band around f_m (Hilbert transform) demodulates them, which is how a
localised tooth crack is usually detected (Randall, *Vibration-based Condition Monitoring*,
Wiley 2011, ch. 5; McFadden, J. Vib. Acoust. 108 (1986) 165).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.fft
import scipy.signal

from gearlib.signals.indices import NULL_RTOL, as_signal
from gearlib.core.parameters import ParameterError, check_range

#: Sidebands each side of the mesh line summed in the sideband energy ratio (Hanna et al. 2011).
SER_SIDEBANDS = 6


def check_teeth(teeth: int, name: str = "teeth_pinion") -> int:
    """Return a tooth count as int after checking it is an integer >= 5 (as ``GearPair``)."""
    try:
        value = float(teeth)
    except (TypeError, ValueError):
        value = float("nan")
    if isinstance(teeth, bool) or not value.is_integer() or value < 5:
        raise ParameterError(f"{name} = {teeth!r} must be an integer >= 5")
    return int(value)


def shaft_frequency_hz(speed_rpm: float) -> float:
    """Pinion shaft frequency f_s = n / 60 [Hz] for the pinion speed n [rpm] (> 0)."""
    return check_range("speed_rpm", speed_rpm, 0.0, low_open=True, unit="rpm") / 60.0


def mesh_frequency_hz(speed_rpm: float, teeth_pinion: int) -> float:
    """Mesh frequency f_m = z1 n / 60 [Hz]: pinion teeth z1, pinion speed n [rpm]."""
    return check_teeth(teeth_pinion) * shaft_frequency_hz(speed_rpm)


def harmonic_frequencies_hz(speed_rpm: float, teeth_pinion: int, count: int) -> np.ndarray:
    """The first ``count`` mesh harmonics h f_m, h = 1..count [Hz]."""
    return mesh_frequency_hz(speed_rpm, teeth_pinion) * np.arange(1, int(count) + 1)


def sideband_frequencies_hz(speed_rpm: float, teeth_pinion: int, harmonic: int = 1,
                            orders: int = SER_SIDEBANDS) -> np.ndarray:
    """Sideband frequencies h f_m + k f_s for k = -orders..-1, 1..orders [Hz].

    ``orders`` must stay below z1 / 2, so that the sidebands of neighbouring harmonics do not
    overlap.
    """
    z1 = check_teeth(teeth_pinion)
    if not 1 <= orders < z1 / 2:
        raise ParameterError(f"orders = {orders!r} must be in [1, z1/2) = [1, {z1 / 2:g}) for z1 = {z1}")
    k = np.concatenate([np.arange(-orders, 0), np.arange(1, orders + 1)])
    return harmonic * mesh_frequency_hz(speed_rpm, z1) + k * shaft_frequency_hz(speed_rpm)


def mesh_band_hz(speed_rpm: float, teeth_pinion: int, harmonic: int = 1) -> tuple[float, float]:
    """The band around the mesh harmonic h f_m reaching half-way to its neighbours [Hz].

    It runs from (h z1 - floor(z1/2)) f_s to (h z1 + floor(z1/2)) f_s, so it holds every
    sideband of harmonic h and none of harmonics h - 1 or h + 1.
    """
    z1 = check_teeth(teeth_pinion)
    f_s = shaft_frequency_hz(speed_rpm)
    return ((harmonic * z1 - z1 // 2) * f_s, (harmonic * z1 + z1 // 2) * f_s)


def check_resolved(frequency_hz: float, fs_hz: float, what: str) -> None:
    """Raise ``ParameterError`` unless ``frequency_hz`` lies below the Nyquist frequency fs/2."""
    fs = check_range("fs_hz", fs_hz, 0.0, low_open=True, unit="Hz")
    if not frequency_hz < fs / 2:
        raise ParameterError(
            f"fs_hz = {fs:g} Hz cannot resolve the {what} at {frequency_hz:g} Hz: "
            f"fs_hz must exceed {2 * frequency_hz:g} Hz"
        )


def amplitude_spectrum(x, fs_hz: float, window: str = "hann") -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum, scaled so a sinusoid A sin(2 pi f t) reads A at f.

    Parameters
    ----------
    x : array_like
        Signal [x].
    fs_hz : float
        Sampling rate [Hz].
    window : str
        Any ``scipy.signal.get_window`` name. The default Hann window limits leakage from strong
        mesh lines; its scalloping loss is up to 1.4 dB for a line between bins, none for a line
        on a bin. Use ``"boxcar"`` for a record holding whole periods of every line (a
        time-synchronous average), where it is exact.

    Returns
    -------
    frequencies_hz : ndarray
        Bin frequencies k fs / N [Hz].
    amplitude : ndarray
        Amplitude per bin [x]: |X_k| * 2 / sum(w), not doubled at 0 Hz and at fs/2.
    """
    arr = as_signal(x)
    fs = check_range("fs_hz", fs_hz, 0.0, low_open=True, unit="Hz")
    w = scipy.signal.get_window(window, arr.size, fftbins=True)
    amp = np.abs(scipy.fft.rfft(arr * w)) * (2.0 / w.sum())
    amp[0] /= 2.0
    if arr.size % 2 == 0:
        amp[-1] /= 2.0
    return scipy.fft.rfftfreq(arr.size, d=1.0 / fs), amp


def welch_psd(x, fs_hz: float, nperseg: int | None = None, window: str = "hann") -> tuple[np.ndarray, np.ndarray]:
    """Welch power spectral density (``scipy.signal.welch``, 50 % overlap, density scaling).

    Parameters
    ----------
    x : array_like
        Signal [x].
    fs_hz : float
        Sampling rate [Hz].
    nperseg : int, optional
        Segment length [samples]; scipy's default (256, or the whole record if shorter).
    window : str
        Window of each segment.

    Returns
    -------
    frequencies_hz, psd : ndarray
        Frequencies [Hz] and one-sided PSD [x^2/Hz]; its integral over frequency is the variance.
    """
    arr = as_signal(x)
    fs = check_range("fs_hz", fs_hz, 0.0, low_open=True, unit="Hz")
    if nperseg is not None and not 2 <= nperseg <= arr.size:
        raise ParameterError(f"nperseg = {nperseg!r} must be in [2, {arr.size}] (the record length)")
    return scipy.signal.welch(arr, fs=fs, window=window, nperseg=nperseg, scaling="density")


def line_amplitudes(frequencies_hz: np.ndarray, amplitude: np.ndarray, targets_hz) -> np.ndarray:
    """Amplitude of the spectrum bin nearest each target frequency [x].

    Raises ``ParameterError`` if a target lies beyond the last bin (above the Nyquist frequency).
    """
    targets = np.atleast_1d(np.asarray(targets_hz, dtype=np.float64))
    df = frequencies_hz[1] - frequencies_hz[0]
    if np.any(targets < 0) or np.any(targets > frequencies_hz[-1] + df / 2):
        raise ParameterError(
            f"line frequencies {targets.min():g}..{targets.max():g} Hz lie outside the spectrum "
            f"(0..{frequencies_hz[-1]:g} Hz)"
        )
    return amplitude[np.rint(targets / df).astype(np.int64)]


def order_amplitudes(x, fs_hz: float, speed_rpm: float, orders) -> np.ndarray:
    """Amplitudes of the lines at pinion shaft ``orders`` of a record of whole periods [x].

    The record must hold a whole number of periods of every order asked for (e.g. 5 pinion
    revolutions for the gear's order z1/z2 = 0.4 of a 36/90 pair), so each line falls on a bin and
    the rectangular window reads it exactly, without leakage from the strong mesh lines.

    Parameters
    ----------
    x : array_like
        Signal [x].
    fs_hz : float
        Sampling rate [Hz].
    speed_rpm : float
        Pinion speed [rpm]: order 1 is speed_rpm / 60 Hz.
    orders : array_like
        Shaft orders (multiples of the pinion's rotation frequency) [-].

    Raises
    ------
    ParameterError
        If an order does not fall on a bin within 1e-6 of the bin spacing.
    """
    arr = as_signal(x)
    revolutions = arr.size / fs_hz * shaft_frequency_hz(speed_rpm)  # the bin spacing in orders is 1 / revolutions
    bins = np.atleast_1d(np.asarray(orders, dtype=np.float64)) * revolutions
    if np.any(np.abs(bins - np.rint(bins)) > 1e-6):
        raise ParameterError(f"the record of {revolutions:.6g} pinion revolutions holds no whole number of periods "
                             f"of every order of {np.atleast_1d(orders).tolist()}")
    frequencies, amplitude = amplitude_spectrum(arr, fs_hz, window="boxcar")
    return line_amplitudes(frequencies, amplitude, np.rint(bins) * (frequencies[1] - frequencies[0]))


def order_spectrum(x, fs_hz: float, speed_rpm: float, n_orders: int) -> np.ndarray:
    """Log10 amplitude spectrum of a window at pinion shaft orders 1..n_orders.

    Unlike :func:`order_amplitudes`, which refuses a record that is not a whole number of
    periods, this reads the bin nearest each order: the dataset's windows, cut from tacho pulse
    to pulse with a margin of a few samples each side (``tacho_windows``), hold a little more
    than their whole revolutions (up to 1.0475 revolutions in the tiny dataset), which
    :func:`order_amplitudes` would refuse; on a record of whole revolutions both read the same
    bin. The benchmark's spectrum model takes these values as its inputs.

    Parameters
    ----------
    x : ndarray
        One window of one channel [unit of the channel], a whole number of pinion revolutions.
    fs_hz : float
        Sampling rate [Hz].
    speed_rpm : float
        Pinion speed [rpm]; order k is the line at k * speed_rpm / 60 [Hz].
    n_orders : int
        Number of orders kept.

    Returns
    -------
    ndarray
        ``log10`` of the amplitude [unit of the channel] at the FFT bin nearest each order
        (:func:`amplitude_spectrum` with a rectangular window, exact for whole
        revolutions), floored at 1e-12 times the window's largest line so a zero line stays
        finite.
    """
    freqs, amplitude = amplitude_spectrum(np.asarray(x, dtype=float), fs_hz, window="boxcar")
    lines = line_amplitudes(freqs, amplitude, np.arange(1, n_orders + 1) * shaft_frequency_hz(speed_rpm))
    return np.log10(np.maximum(lines, 1e-12 * max(amplitude.max(), np.finfo(float).tiny)))


def sideband_amplitudes(frequencies_hz: np.ndarray, amplitude: np.ndarray, speed_rpm: float,
                        teeth_pinion: int, harmonic: int = 1,
                        orders: int = SER_SIDEBANDS) -> tuple[np.ndarray, np.ndarray]:
    """Sidebands h f_m + k f_s (k = -orders..-1, 1..orders) read off an amplitude spectrum.

    The bin spacing must not exceed f_s (the record must span at least one pinion revolution),
    or neighbouring sidebands would share a bin.

    Returns
    -------
    frequencies_hz, amplitudes : ndarray
        The sideband frequencies [Hz] and the spectrum's amplitude there [x].
    """
    f_s = shaft_frequency_hz(speed_rpm)
    df = frequencies_hz[1] - frequencies_hz[0]
    if df > f_s * (1 + 1e-9):
        raise ParameterError(
            f"the spectrum's bin spacing {df:g} Hz exceeds the shaft frequency {f_s:g} Hz: "
            f"the record must span at least one pinion revolution ({1 / f_s:g} s)"
        )
    f_sb = sideband_frequencies_hz(speed_rpm, teeth_pinion, harmonic, orders)
    return f_sb, line_amplitudes(frequencies_hz, amplitude, f_sb)


def sideband_energy_ratio(frequencies_hz: np.ndarray, amplitude: np.ndarray, speed_rpm: float,
                          teeth_pinion: int, harmonic: int = 1, orders: int = SER_SIDEBANDS) -> float:
    """Sideband energy ratio SER = sum of the 2 x ``orders`` sideband amplitudes / mesh amplitude.

    Hanna, Hatch, Kalb, Weiss & Luo, "Detection of wind turbine gear tooth defects using
    sideband energy ratio", China Wind Power 2011: the first six sidebands each side of h f_m.
    A healthy mesh gives SER near 0; a localised tooth defect raises it. Dimensionless.

    Raises ``ParameterError`` if the spectrum holds no mesh line (zero to round-off,
    ``indices.NULL_RTOL`` of the largest line).
    """
    _, a_sb = sideband_amplitudes(frequencies_hz, amplitude, speed_rpm, teeth_pinion, harmonic, orders)
    a_mesh = float(line_amplitudes(frequencies_hz, amplitude,
                                   harmonic * mesh_frequency_hz(speed_rpm, teeth_pinion))[0])
    if not a_mesh > NULL_RTOL * float(np.max(amplitude)):
        raise ParameterError("the spectrum has no line at the mesh frequency: SER is undefined")
    return float(a_sb.sum() / a_mesh)


@lru_cache(maxsize=64)
def _bandpass_sos(order: int, low_hz: float, high_hz: float, fs_hz: float) -> np.ndarray:
    return scipy.signal.butter(order, (low_hz, high_hz), btype="bandpass", fs=fs_hz, output="sos")


def _check_band(band_hz: tuple[float, float], fs_hz: float) -> tuple[float, float]:
    low, high = (float(b) for b in band_hz)
    if not 0.0 < low < high:
        raise ParameterError(f"band_hz = {band_hz!r} must satisfy 0 < low < high [Hz]")
    check_resolved(high, fs_hz, "upper band edge")
    return low, high


def envelope(x, fs_hz: float, band_hz: tuple[float, float], periodic: bool = False,
             filter_order: int = 4) -> np.ndarray:
    """Envelope |x_b + i H(x_b)| of the band-passed signal x_b (``scipy.signal.hilbert``) [x].

    Parameters
    ----------
    x : array_like
        Signal [x].
    fs_hz : float
        Sampling rate [Hz] (samples per revolution times f_s for an angle-domain record).
    band_hz : (float, float)
        Pass band [Hz], e.g. :func:`mesh_band_hz`.
    periodic : bool
        ``True`` for a record that is one period of a periodic signal (a time-synchronous
        average): the band-pass is then an ideal FFT mask, exact and free of edge effects.
        ``False``: a zero-phase Butterworth band-pass of order ``filter_order``
        (``scipy.signal.sosfiltfilt``).
    filter_order : int
        Butterworth order when ``periodic`` is False.
    """
    arr = as_signal(x)
    low, high = _check_band(band_hz, fs_hz)
    if periodic:
        spec = scipy.fft.rfft(arr)
        f = scipy.fft.rfftfreq(arr.size, d=1.0 / fs_hz)
        spec[(f < low) | (f > high)] = 0.0
        band = scipy.fft.irfft(spec, n=arr.size)
    else:
        sos = _bandpass_sos(int(filter_order), low, high, float(fs_hz))
        padlen = 3 * (2 * len(sos) + 1)  # sosfiltfilt's default edge padding
        if arr.size <= padlen:
            raise ParameterError(f"x has {arr.size} samples; the band-pass needs more than {padlen}")
        band = scipy.signal.sosfiltfilt(sos, arr)
    return np.abs(scipy.signal.hilbert(band))


def envelope_spectrum(x, fs_hz: float, band_hz: tuple[float, float], window: str = "hann",
                      periodic: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude spectrum of the envelope (mean removed) of a band of ``x``.

    A defect on the pinion shows as lines at f_s and its harmonics. Arguments as in
    :func:`envelope` and :func:`amplitude_spectrum`; returns frequencies [Hz] and amplitudes [x].
    """
    env = envelope(x, fs_hz, band_hz, periodic=periodic)
    return amplitude_spectrum(env - env.mean(), fs_hz, window=window)
