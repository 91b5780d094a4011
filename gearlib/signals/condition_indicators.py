"""Gear condition indicators from the time-synchronous average (TSA) over pinion revolutions.

The TSA keeps what repeats once per pinion revolution (the pinion's own mesh pattern) and
averages out everything else: N revolutions of non-synchronous noise of standard deviation
sigma leave sigma / sqrt(N). From its order spectrum (bin k = shaft order k, k cycles per
revolution) three signals are built, with z1 the pinion tooth count:

- regular signal: the mesh harmonics only (orders h z1, h >= 1);
- residual signal r: the TSA without its mean, the mesh harmonics and the shaft orders
  1..``shaft_harmonics`` (once- and twice-per-revolution content: eccentricity, misalignment);
- difference signal d: the residual without the first-order sidebands h z1 +- 1 as well.

The indicators follow Zakrajsek, Townsend & Decker, "An analysis of gear fault detection
methods as applied to pitting fatigue failure data", NASA TM-105950 (1993), and the originals
they cite: FM0 and FM4 (Stewart, "Some useful data analysis techniques for gearbox
diagnostics", ISVR report MHM/R/10/77, University of Southampton, 1977), M6A and M8A (Martin,
"Statistical moment analysis as a means of surface damage detection", Proc. 7th International
Modal Analysis Conference, 1989), NA4 (Zakrajsek, Townsend & Decker 1993), NB4 (Zakrajsek,
Handschuh & Decker, NASA TM-106467, 1994) and the energy ratio ER (Swansson, Conference on
Friction and Wear in Engineering, Institution of Engineers Australia, 1980). All indicators
are dimensionless.
"""

from __future__ import annotations

import numpy as np
import scipy.fft
import scipy.signal

from gearlib.signals.indices import NULL_RTOL, as_signal
from gearlib.core.parameters import ParameterError, check_range
from gearlib.signals.order_tracking import check_samples_per_revolution, order_track
from gearlib.signals.spectrum import amplitude_spectrum, check_teeth, envelope, mesh_band_hz, shaft_frequency_hz

#: Default angular resolution of the TSA [samples per pinion revolution]: orders up to 511,
#: i.e. 14 mesh harmonics of a 36-tooth pinion.
SAMPLES_PER_REVOLUTION = 1024

#: Shaft orders 1..SHAFT_HARMONICS removed from the residual and difference signals.
SHAFT_HARMONICS = 2


def whole_revolutions(n_samples: int, fs_hz: float, speed_rpm: float) -> int:
    """Number of complete pinion revolutions in ``n_samples`` samples at ``fs_hz`` [-].

    A record at most half a sample short of N revolutions counts as N: a window cut to
    ``round(N fs 60 / n)`` samples holds N revolutions.
    """
    fs = check_range("fs_hz", fs_hz, 0.0, low_open=True, unit="Hz")
    per_rev = fs / shaft_frequency_hz(speed_rpm)
    return int(np.floor((n_samples + 0.5) / per_rev))


def time_synchronous_average(x, fs_hz: float, speed_rpm: float,
                             samples_per_revolution: int = SAMPLES_PER_REVOLUTION) -> np.ndarray:
    """TSA of ``x`` over its whole pinion revolutions, on a fixed angular grid.

    The first N whole revolutions (N = :func:`whole_revolutions`; their length rounded to whole
    samples when fs 60 / n is not an integer) are resampled by Fourier interpolation
    (``scipy.signal.resample``) to N x ``samples_per_revolution`` samples, which is exact for
    a band-limited signal periodic over the record and band-limits when downsampling; the N
    revolutions are then averaged. Sample j of the result is at pinion angle
    2 pi j / ``samples_per_revolution`` from the start of the record.

    Parameters
    ----------
    x : array_like
        Signal sampled uniformly in time [x].
    fs_hz : float
        Sampling rate [Hz].
    speed_rpm : float
        Constant pinion speed n [rpm].
    samples_per_revolution : int
        Samples of the result per revolution (even, >= 8).

    Returns
    -------
    ndarray
        One revolution of the average [x].
    """
    return synchronous_revolutions(x, fs_hz, speed_rpm, samples_per_revolution).mean(axis=0)


def synchronous_revolutions(x, fs_hz: float, speed_rpm: float,
                            samples_per_revolution: int = SAMPLES_PER_REVOLUTION) -> np.ndarray:
    """The whole revolutions of ``x`` on the fixed angular grid of :func:`time_synchronous_average`,
    one row each (their mean is the TSA; the mean of the first N rows the TSA of N revolutions)."""
    arr = as_signal(x)
    check_samples_per_revolution(samples_per_revolution)
    n_rev = whole_revolutions(arr.size, fs_hz, speed_rpm)
    per_rev = fs_hz / shaft_frequency_hz(speed_rpm)
    if n_rev < 1:
        raise ParameterError(
            f"the signal holds {arr.size} samples ({arr.size / fs_hz:g} s), less than one pinion revolution "
            f"({per_rev:g} samples, {60.0 / speed_rpm:g} s at {speed_rpm:g} rpm)"
        )
    n_used = min(arr.size, int(round(n_rev * per_rev)))
    grid = scipy.signal.resample(arr[:n_used], n_rev * int(samples_per_revolution))
    return grid.reshape(n_rev, int(samples_per_revolution))


def tacho_synchronous_average(x, fs_hz: float, pulse_times_s,
                              samples_per_revolution: int = SAMPLES_PER_REVOLUTION) -> np.ndarray:
    """TSA of ``x`` over the revolutions between consecutive tacho pulses (computed order tracking).

    Every revolution whose two pulses lie :data:`gearlib.signals.order_tracking.TACHO_MARGIN`
    samples or more inside the record is resampled at M equally spaced angles
    (:func:`gearlib.signals.order_tracking.order_track`: the time of each angle from a cubic
    spline through the pulse times, the signal read there by band-limited interpolation; M the
    longest revolution's samples rounded up to even, at least ``samples_per_revolution``, so no
    order below the Nyquist frequency folds); these revolutions are averaged, and the average is
    Fourier-resampled to ``samples_per_revolution`` (``scipy.signal.resample``, as
    :func:`time_synchronous_average` does, which drops the orders above the new Nyquist order).
    Pulses outside the record (the neighbours of a one-revolution window) only shape the angle.
    Sample j of the result is at angle 2 pi j / ``samples_per_revolution`` after a pulse. Unlike
    :func:`time_synchronous_average` nothing assumes the speed constant, or known.

    Parameters
    ----------
    x : array_like
        Signal sampled uniformly in time, sample 0 at time 0 [x].
    fs_hz : float
        Sampling rate [Hz].
    pulse_times_s : array_like
        Increasing times [s] of consecutive once-per-revolution pulses (at least two), relative
        to sample 0.
    samples_per_revolution : int
        Samples of the result per revolution (even, >= 8).

    Returns
    -------
    ndarray
        One revolution of the average [x].

    Raises
    ------
    ParameterError
        Bad pulse times, or no revolution inside the record.
    """
    n = check_samples_per_revolution(samples_per_revolution)
    return revolution_average(tacho_revolution_samples(x, fs_hz, pulse_times_s, samples_per_revolution), n)


def revolution_average(rows: np.ndarray, samples_per_revolution: int = SAMPLES_PER_REVOLUTION) -> np.ndarray:
    """The mean of revolutions resampled in angle (:func:`tacho_revolution_samples`), Fourier-resampled
    to ``samples_per_revolution`` (dropping the orders above its Nyquist order) [x]."""
    average = np.asarray(rows, dtype=float).mean(axis=0)
    n = int(samples_per_revolution)
    return average if average.size == n else scipy.signal.resample(average, n)


def tacho_revolution_samples(x, fs_hz: float, pulse_times_s,
                             samples_per_revolution: int = SAMPLES_PER_REVOLUTION) -> np.ndarray:
    """Every revolution of ``x`` between tacho pulses sampled at M equal angles, one row each [x].

    The angular resampling of :func:`tacho_synchronous_average` (which see) before the average:
    M is the longest revolution's samples rounded up to even, at least
    ``samples_per_revolution``; row k starts at the k-th pulse inside the record.
    """
    record = order_track(x, fs_hz, pulse_times_s, samples_per_revolution)
    return record.samples.reshape(record.revolutions, record.samples_per_revolution)


def _order_masks(n_samples: int, teeth_pinion: int, shaft_harmonics: int) -> dict[str, np.ndarray]:
    """Boolean masks over the rfft bins (shaft orders) of a one-revolution record."""
    z1 = check_teeth(teeth_pinion)
    if n_samples // 2 <= z1 + 1:
        raise ParameterError(
            f"the TSA has {n_samples} samples per revolution; more than {2 * (z1 + 1)} are needed "
            f"to hold the mesh order {z1} and its sidebands"
        )
    order = np.arange(n_samples // 2 + 1)
    mesh = (order > 0) & (order % z1 == 0)
    shaft = (order >= 1) & (order <= shaft_harmonics)
    sidebands = (order > 1) & ((order % z1 == 1) | (order % z1 == z1 - 1))
    return {"mesh": mesh, "shaft": shaft, "sidebands": sidebands, "dc": order == 0}


def _keep(tsa: np.ndarray, mask: np.ndarray) -> np.ndarray:
    spec = scipy.fft.rfft(tsa)
    spec[~mask] = 0.0
    return scipy.fft.irfft(spec, n=tsa.size)


def regular_signal(tsa, teeth_pinion: int) -> np.ndarray:
    """Regular signal: the mesh harmonics h z1 (h >= 1) of a one-revolution TSA [x]."""
    arr = as_signal(tsa, "tsa")
    return _keep(arr, _order_masks(arr.size, teeth_pinion, SHAFT_HARMONICS)["mesh"])


def residual_signal(tsa, teeth_pinion: int, shaft_harmonics: int = SHAFT_HARMONICS) -> np.ndarray:
    """Residual signal r: the TSA without mean, mesh harmonics and shaft orders 1..shaft_harmonics [x]."""
    arr = as_signal(tsa, "tsa")
    m = _order_masks(arr.size, teeth_pinion, shaft_harmonics)
    return _keep(arr, ~(m["dc"] | m["mesh"] | m["shaft"]))


def difference_signal(tsa, teeth_pinion: int, shaft_harmonics: int = SHAFT_HARMONICS) -> np.ndarray:
    """Difference signal d: the residual signal without the first-order sidebands h z1 +- 1 [x]."""
    arr = as_signal(tsa, "tsa")
    m = _order_masks(arr.size, teeth_pinion, shaft_harmonics)
    return _keep(arr, ~(m["dc"] | m["mesh"] | m["shaft"] | m["sidebands"]))


def baseline_residual_difference(tsa, baseline_tsa, teeth_pinion: int,
                                 shaft_harmonics: int = SHAFT_HARMONICS) -> tuple[np.ndarray, np.ndarray]:
    """Residual and difference signals of a TSA against its baseline's TSA [x].

    The change e = TSA - TSA_base from the same gearbox's healthy record (same specimen, same
    operating point, same angular grid) carries what is new since the baseline; whatever the
    two share (manufacturing errors, runout, the mesh pattern itself) cancels. The residual and
    difference filters are linear, so r_b and d_b are the TSA's residual and difference signals
    (:func:`residual_signal`, :func:`difference_signal`) minus the baseline's. The mesh harmonics stay removed:
    a different torque between the two records changes them without any damage.

    Parameters
    ----------
    tsa, baseline_tsa : array_like
        One-revolution TSAs of the monitored window and of the baseline, same length [x].
    teeth_pinion : int
        z1.
    shaft_harmonics : int
        Shaft orders 1..shaft_harmonics removed as well.

    Returns
    -------
    (ndarray, ndarray)
        r_b and d_b: residual and difference signals of TSA - TSA_base [x].
    """
    arr = as_signal(tsa, "tsa")
    base = as_signal(baseline_tsa, "baseline_tsa")
    if base.size != arr.size:
        raise ParameterError(f"baseline_tsa has {base.size} samples per revolution, the tsa {arr.size}: "
                             "both must be on the same angular grid")
    # e may be zero (a record equal to its baseline): filtered directly, as it need not vary
    change = arr - base
    m = _order_masks(arr.size, teeth_pinion, shaft_harmonics)
    removed = m["dc"] | m["mesh"] | m["shaft"]
    return _keep(change, ~removed), _keep(change, ~(removed | m["sidebands"]))


def _normalised_moment(x, order: int, variance: float | None, variance_floor: float) -> float:
    """mean((x - mean)^order) / v^(order/2), v the given variance or the signal's own.

    ``variance_floor`` [x^2] is added to the signal's own variance so that a signal that is
    zero to round-off relative to its reference gives the limit 0, not 0/0.
    """
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim != 1 or arr.size < 2 or not np.all(np.isfinite(arr)):
        raise ParameterError("the signal must be a finite 1-D array of at least 2 samples")
    dev2 = (arr - arr.mean()) ** 2
    if variance is None:
        v = float(np.mean(dev2)) + float(variance_floor)
        if not v > 0.0:
            raise ParameterError("the signal is constant: its normalised moments are undefined")
    else:
        v = check_range("baseline variance", variance, 0.0, low_open=True, unit="[x]^2")
    return float(np.mean(dev2 ** (order // 2)) / v ** (order // 2))


def fm0(tsa, teeth_pinion: int) -> float:
    """FM0 = PP / sum_h P_h (Stewart 1977) [-].

    PP is the peak-to-peak value of the TSA and P_h the amplitude of its h-th mesh harmonic
    (orders h z1), summed over all harmonics up to the TSA's Nyquist order. Heavy wear or a
    tooth defect raises the peak-to-peak value more than the mesh amplitudes.
    """
    arr = as_signal(tsa, "tsa")
    # rectangular window: exact for the whole revolution a TSA holds
    amp = amplitude_spectrum(arr, 1.0, window="boxcar")[1]
    mesh_sum = float(amp[_order_masks(arr.size, teeth_pinion, SHAFT_HARMONICS)["mesh"]].sum())
    if not mesh_sum > NULL_RTOL * float(np.ptp(arr)):
        raise ParameterError("the TSA has no mesh-harmonic content: FM0 is undefined")
    return float(np.ptp(arr) / mesh_sum)


def fm4(d, variance_floor: float = 0.0) -> float:
    """FM4 = N sum (d - dbar)^4 / [sum (d - dbar)^2]^2 (Stewart 1977) [-].

    The normalised kurtosis of the difference signal d: about 3 when d is Gaussian (a healthy
    gear), higher when one or two teeth carry a local defect. ``variance_floor`` [x^2], see
    :func:`_normalised_moment`.
    """
    return _normalised_moment(d, 4, None, variance_floor)


def m6a(d, variance_floor: float = 0.0) -> float:
    """M6A = N^2 sum (d - dbar)^6 / [sum (d - dbar)^2]^3 (Martin 1989) [-]; 15 for a Gaussian."""
    return _normalised_moment(d, 6, None, variance_floor)


def m8a(d, variance_floor: float = 0.0) -> float:
    """M8A = N^3 sum (d - dbar)^8 / [sum (d - dbar)^2]^4 (Martin 1989) [-]; 105 for a Gaussian."""
    return _normalised_moment(d, 8, None, variance_floor)


def na4(r, baseline_variance: float | None = None, variance_floor: float = 0.0) -> float:
    """NA4 = mean((r - rbar)^4) / V^2, V the mean residual variance of reference records [-].

    Zakrajsek, Townsend & Decker (1993): the fourth moment of the residual signal r
    divided by the square of its variance averaged over M reference records, so that NA4 keeps growing as
    damage spreads instead of normalising itself away like FM4. Here the reference is
    ``baseline_variance`` [x^2], the mean residual variance of healthy records fitted on
    training data only; ``None`` uses the record's own variance (NA4 then equals the kurtosis
    of r).
    """
    return _normalised_moment(r, 4, baseline_variance, variance_floor)


def nb4(envelope, baseline_variance: float | None = None, variance_floor: float = 0.0) -> float:
    """NB4: NA4's formula applied to the envelope of the TSA band around the mesh frequency [-].

    Zakrajsek, Handschuh & Decker (1994): the band-passed TSA is Hilbert-demodulated
    (:func:`mesh_envelope`); local tooth damage makes the envelope peaky. ``baseline_variance``
    [x^2] is the mean envelope variance of healthy training records (``None``: the record's own).
    """
    return _normalised_moment(envelope, 4, baseline_variance, variance_floor)


def energy_ratio(d, regular) -> float:
    """Energy ratio ER = rms(d) / rms(regular) (Swansson 1980) [-].

    Heavy, distributed wear moves energy from the mesh harmonics into the difference signal.
    """
    d = np.asarray(d, dtype=np.float64)
    reg = np.asarray(regular, dtype=np.float64)
    rms_reg = float(np.sqrt(np.mean(reg * reg)))
    if not rms_reg > 0.0:
        raise ParameterError("the regular signal is zero: ER is undefined")
    return float(np.sqrt(np.mean(d * d)) / rms_reg)


def mesh_envelope(tsa, teeth_pinion: int) -> np.ndarray:
    """Envelope of a one-revolution TSA in the band :func:`gearlib.signals.spectrum.mesh_band_hz` [x].

    The band runs from order z1 - floor(z1/2) to z1 + floor(z1/2): the first mesh harmonic and
    all its sidebands. Computed in the angle domain (1 revolution per second, so Hz = orders)
    with an exact FFT band-pass.
    """
    arr = as_signal(tsa, "tsa")
    _order_masks(arr.size, teeth_pinion, SHAFT_HARMONICS)
    band = mesh_band_hz(60.0, teeth_pinion)  # at 60 rpm, f_s = 1 Hz: frequencies in orders
    if not band[1] < arr.size / 2:
        raise ParameterError(
            f"the TSA has {arr.size} samples per revolution; more than {2 * band[1]:g} are needed "
            f"to hold the mesh band up to order {band[1]:g}"
        )
    return envelope(arr, float(arr.size), band, periodic=True)


def rescale_to_baseline(value: float, own_variance: float, baseline_variance: float) -> float:
    """Turn a self-normalised NA4 or NB4 into one normalised by a baseline variance [-].

    NA4 = m4 / v_own^2 computed with the record's own variance v_own becomes
    m4 / v_base^2 = NA4 (v_own / v_base)^2; lets a benchmark fit v_base on training data from
    the ``residual_variance`` and ``envelope_variance`` features without recomputing them.
    """
    check_range("baseline_variance", baseline_variance, 0.0, low_open=True, unit="[x]^2")
    return float(value * (own_variance / baseline_variance) ** 2)
