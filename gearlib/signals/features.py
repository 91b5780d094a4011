"""Every condition indicator of one signal window, and the ``gearlib features`` report.

:func:`compute_features` is what the dataset pipeline calls per window and channel: the
time-domain indices of the raw window (:mod:`gearlib.signals.indices`), then the mesh line, the sideband
energy ratio and the TSA-based indicators (:mod:`gearlib.signals.spectrum`,
:mod:`gearlib.signals.condition_indicators`) from the time-synchronous average of its whole pinion
revolutions.

Given a :class:`BaselineReference` (the same gearbox's healthy record at the same operating
point, noise level and phase of the hunting period) it adds the baseline-relative features of
:data:`BASELINE_FEATURE_UNITS`, as condition monitoring compares a gear with its own earlier
record: NA4* and NB4* (the window's residual and envelope normalised by the baseline's
variances), indicators of the residual and difference signals of TSA - TSA_base
(:func:`gearlib.signals.condition_indicators.baseline_residual_difference`), in which what the two
records share (manufacturing errors, runout) cancels, and each indicator's change from its
baseline value.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

from gearlib.signals import condition_indicators as ci
from gearlib.signals.indices import NULL_RTOL, TIME_DOMAIN_UNITS, as_signal, time_domain_indices
from gearlib.core.channels import NOT_VIBRATION
from gearlib.core.io import read_metadata, read_units
from gearlib.core.parameters import ParameterError, check_range
from gearlib.signals.spectrum import (
    amplitude_spectrum,
    check_resolved,
    check_teeth,
    line_amplitudes,
    mesh_band_hz,
    mesh_frequency_hz,
    shaft_frequency_hz,
    sideband_energy_ratio,
)
from gearlib.signals import tacho_pulses
from gearlib.signals.order_tracking import tacho_revolutions

#: Unit of every feature: "1" dimensionless, "[x]" the unit of the input signal (m/s^2 for the
#: ``acc_*`` channels, m for ``dte``, N for ``mesh_force``), "[x]^2" its square.
FEATURE_UNITS: dict[str, str] = {
    **TIME_DOMAIN_UNITS,
    "mesh_amplitude": "[x]",
    "ser": "1",
    "fm0": "1",
    "fm4": "1",
    "m6a": "1",
    "m8a": "1",
    "na4": "1",
    "nb4": "1",
    "er": "1",
    "residual_variance": "[x]^2",
    "envelope_variance": "[x]^2",
}

#: Names of the features :func:`compute_features` returns, in a fixed order.
FEATURE_NAMES: tuple[str, ...] = tuple(FEATURE_UNITS)

#: Baseline-relative features (:func:`compute_features` with a ``baseline``) and their units;
#: r_b, d_b are the residual and difference signals of TSA - TSA_base, V_r, V_d, V_e the
#: baseline's mean residual, difference-signal and envelope variances.
BASELINE_FEATURE_UNITS: dict[str, str] = {
    "na4_star": "1",                # NA4* = mean((r - rbar)^4) / V_r^2
    "nb4_star": "1",                # NB4* = mean((e - ebar)^4) / V_e^2, e the mesh-band envelope
    "residual_bl_kurtosis": "1",    # normalised 4th moment of r_b
    "difference_bl_kurtosis": "1",  # FM4 of d_b
    "residual_bl_energy": "1",      # var(r_b) / V_r
    "difference_bl_energy": "1",    # var(d_b) / V_d
    **{f"delta_{name}": unit for name, unit in FEATURE_UNITS.items()},   # f - f_base
}

#: Names of the baseline-relative features, in a fixed order.
BASELINE_FEATURE_NAMES: tuple[str, ...] = tuple(BASELINE_FEATURE_UNITS)

BASELINE_FEATURE_DESCRIPTIONS: dict[str, str] = {
    "na4_star": "NA4*: fourth moment of the window's residual signal over the square of the mean residual "
                "variance of its specimen's baseline windows (same channel and noise level)",
    "nb4_star": "NB4*: NA4*'s formula on the mesh-band envelope of the TSA, normalised by the baseline's mean "
                "envelope variance",
    "residual_bl_kurtosis": "normalised fourth moment of the residual signal of TSA minus the baseline's TSA "
                            "(same specimen, operating point, noise level and phase of the hunting period)",
    "difference_bl_kurtosis": "FM4 of the difference signal of TSA minus the baseline's TSA",
    "residual_bl_energy": "variance of the residual signal of TSA minus the baseline's TSA over the baseline's "
                          "mean residual variance",
    "difference_bl_energy": "variance of the difference signal of TSA minus the baseline's TSA over the "
                            "baseline's mean difference-signal variance",
    **{f"delta_{name}": f"change of {name} from its value on the baseline window at the same phase of the "
                        "hunting period" for name in FEATURE_UNITS},
}
"""What each baseline-relative feature is (the dataset card's field table)."""


@dataclass(frozen=True)
class BaselineReference:
    """What one monitored window is compared with: its specimen's healthy baseline record.

    Attributes
    ----------
    tsa : ndarray
        TSA of the baseline's windows at the window's phase of the hunting period [x]
        (their mean if several), on the window's angular grid.
    features : dict
        Each of :data:`FEATURE_NAMES` on those baseline windows (mean) [unit of the feature].
    residual_variance, difference_variance, envelope_variance : float
        V_r, V_d, V_e: mean variance of the residual signal, the difference signal and the
        mesh-band envelope over all the baseline's windows [x^2] (the M reference records of
        NA4* and NB4*).
    """

    tsa: np.ndarray
    features: dict[str, float]
    residual_variance: float
    difference_variance: float
    envelope_variance: float


def in_signal_unit(unit: str, signal_unit: str) -> str:
    """A unit of `FEATURE_UNITS` ("1", "[x]" or "[x]^2") for a signal in ``signal_unit`` (e.g. m/s^2)."""
    compound = any(c in signal_unit for c in "/^·* ")
    squared = f"({signal_unit})^2" if compound else f"{signal_unit}^2"
    return unit.replace("[x]^2", squared).replace("[x]", signal_unit)


#: Metadata keys a signal file from ``gearlib simulate`` must carry for ``gearlib features``.
_SIGNAL_METADATA = ("speed_rpm", "teeth_pinion", "teeth_gear", "fs_hz")


def compute_features(x, fs_hz: float, speed_rpm: float, teeth_pinion: int, teeth_gear: int,
                     na4_baseline_variance: float | None = None,
                     nb4_baseline_variance: float | None = None,
                     samples_per_revolution: int = ci.SAMPLES_PER_REVOLUTION,
                     pulse_times_s=None, baseline: BaselineReference | None = None) -> dict[str, float]:
    """Every indicator of one window of a vibration (or force, or transmission error) signal.

    Parameters
    ----------
    x : array_like
        The window, sampled uniformly [x]; at least one whole pinion revolution.
    fs_hz : float
        Sampling rate [Hz]; its Nyquist frequency must exceed the top of the mesh band,
        f_m + floor(z1/2) f_s.
    speed_rpm : float
        Pinion speed n [rpm] (> 0), constant over the window.
    teeth_pinion, teeth_gear : int
        Tooth counts z1 and z2. The analysis is synchronous with the pinion (the cracked member),
        so z2 is only checked (f_m = z1 n / 60 = z2 n_gear / 60).
    na4_baseline_variance, nb4_baseline_variance : float, optional
        Reference variances [x^2] of the residual signal and of the mesh-band envelope (the
        mean ``residual_variance`` and ``envelope_variance`` of healthy training windows).
        ``None``: each window's own variance (see
        :func:`gearlib.signals.condition_indicators.rescale_to_baseline` to apply a baseline later).
    samples_per_revolution : int
        Angular resolution of the time-synchronous average.
    pulse_times_s : array_like, optional
        Times [s, from the window's first sample] of the tacho pulses around the window's
        revolutions: the TSA is then driven by them
        (:func:`gearlib.signals.condition_indicators.tacho_synchronous_average`) and the time-domain
        indices cover the samples from the first to the last pulse it averages. Default: the
        TSA assumes ``speed_rpm`` exact and the window whole revolutions.
    baseline : BaselineReference, optional
        The window's baseline (:func:`baseline_reference`): adds
        :data:`BASELINE_FEATURE_NAMES`.

    Returns
    -------
    dict
        ``{name: value}`` for every name in :data:`FEATURE_NAMES` (units in
        :data:`FEATURE_UNITS`), then with a baseline every name in
        :data:`BASELINE_FEATURE_NAMES`; time-domain indices on the raw window, the rest on its
        TSA. Every value is finite.

    Raises
    ------
    ParameterError
        For an empty, constant, non-finite or shorter-than-one-revolution window, a speed that
        is not positive, a sampling rate below twice the top of the mesh band, or a window with
        no content at the mesh frequency (wrong speed or tooth count).

    Notes
    -----
    Round-off floor: a window holding only regular meshing components (a noise-free healthy
    response) has a residual, difference signal and envelope variation that are zero to
    round-off, for which FM4, M6A, M8A, NA4 and NB4 are 0/0. Their variance is therefore
    floored at (1e-10 x rms of the TSA)^2 (``indices.NULL_RTOL``, 200 dB down): such a window
    gets the well-defined limit 0, while any real content (noise included) is unaffected.
    The baseline-relative kurtoses and energies of a window equal to its baseline get the
    same limit 0.
    """
    analysed = _analyse(x, fs_hz, speed_rpm, teeth_pinion, teeth_gear, na4_baseline_variance,
                        nb4_baseline_variance, samples_per_revolution, pulse_times_s)
    return finished_features(analysed, teeth_pinion, baseline)


def finished_features(analysed, teeth_pinion: int, baseline: BaselineReference | None = None) -> dict[str, float]:
    """:func:`compute_features`'s result from an :func:`analyse_average` output: the baseline-relative
    features added, every value checked finite."""
    features, signals = analysed
    features = dict(features)
    if baseline is not None:
        features.update(_baseline_features(features, signals, baseline, check_teeth(teeth_pinion)))
    bad = [name for name, value in features.items() if not math.isfinite(value)]
    if bad:
        raise ParameterError(f"features {bad} are not finite for this signal")
    names = FEATURE_NAMES + (BASELINE_FEATURE_NAMES if baseline is not None else ())
    return {name: features[name] for name in names}


def check_analysis(fs_hz: float, speed_rpm: float, teeth_pinion: int, teeth_gear: int) -> tuple[float, int]:
    """The sampling rate [Hz] and z1 of an analysis, checked: fs positive, both tooth counts valid
    and the mesh band (f_m + floor(z1/2) f_s) below the Nyquist frequency."""
    fs = check_range("fs_hz", fs_hz, 0.0, low_open=True, unit="Hz")
    z1 = check_teeth(teeth_pinion)
    check_teeth(teeth_gear, "teeth_gear")
    check_resolved(mesh_band_hz(speed_rpm, z1)[1], fs, "mesh band (f_m + floor(z1/2) f_s)")
    return fs, z1


def _analyse(x, fs_hz, speed_rpm, teeth_pinion, teeth_gear, na4_baseline_variance, nb4_baseline_variance,
             samples_per_revolution, pulse_times_s) -> tuple[dict[str, float], dict[str, np.ndarray | float]]:
    """:data:`FEATURE_NAMES` of a window, and its TSA, residual, difference signal, envelope and
    the variance floor of :func:`compute_features` [x, x, x, x, x^2]."""
    arr = as_signal(x)
    fs, z1 = check_analysis(fs_hz, speed_rpm, teeth_pinion, teeth_gear)
    if pulse_times_s is None:
        raw = arr
        tsa = ci.time_synchronous_average(arr, fs, speed_rpm, samples_per_revolution)
    else:
        pulses = np.asarray(pulse_times_s, dtype=float)
        first, last = tacho_revolutions(arr.size, fs, pulses)
        raw = arr[math.ceil(pulses[first] * fs):math.ceil(pulses[last] * fs)]
        tsa = ci.tacho_synchronous_average(arr, fs, pulses, samples_per_revolution)
    return analyse_average(raw, tsa, speed_rpm, z1, na4_baseline_variance, nb4_baseline_variance,
                           samples_per_revolution)


def analyse_average(raw: np.ndarray, tsa: np.ndarray, speed_rpm: float, teeth_pinion: int,
                    na4_baseline_variance: float | None = None, nb4_baseline_variance: float | None = None,
                    samples_per_revolution: int = ci.SAMPLES_PER_REVOLUTION):
    """:data:`FEATURE_NAMES` from the raw samples of some whole revolutions (the time-domain indices)
    and their TSA (the rest), with the TSA's residual, difference signal, envelope and variance
    floor: what :func:`compute_features` and :func:`baseline_window` report, for a TSA however
    made (:mod:`gearlib.signals.records` averages a record's first N revolutions)."""
    z1 = check_teeth(teeth_pinion)
    f_s = shaft_frequency_hz(speed_rpm)
    features = time_domain_indices(raw)
    tsa_ac = tsa - tsa.mean()
    tsa_rms = float(np.sqrt(np.mean(tsa_ac * tsa_ac)))
    floor = (NULL_RTOL * tsa_rms) ** 2
    # The TSA is one period of the synchronous signal: a rectangular window is exact there.
    freqs, amp = amplitude_spectrum(tsa, samples_per_revolution * f_s, window="boxcar")
    f_m = mesh_frequency_hz(speed_rpm, z1)
    mesh_amplitude = float(line_amplitudes(freqs, amp, f_m)[0])
    if not mesh_amplitude > NULL_RTOL * tsa_rms:
        raise ParameterError(
            f"the signal has no content at the mesh frequency f_m = {f_m:g} Hz; "
            f"check speed_rpm = {speed_rpm:g} and teeth_pinion = {z1}"
        )
    regular = ci.regular_signal(tsa, z1)
    residual = ci.residual_signal(tsa, z1)
    difference = ci.difference_signal(tsa, z1)
    env = ci.mesh_envelope(tsa, z1)
    features.update(
        mesh_amplitude=mesh_amplitude,
        ser=sideband_energy_ratio(freqs, amp, speed_rpm, z1),
        fm0=ci.fm0(tsa, z1),
        fm4=ci.fm4(difference, floor),
        m6a=ci.m6a(difference, floor),
        m8a=ci.m8a(difference, floor),
        na4=ci.na4(residual, na4_baseline_variance, floor),
        nb4=ci.nb4(env, nb4_baseline_variance, floor),
        er=ci.energy_ratio(difference, regular),
        residual_variance=float(np.var(residual)),
        envelope_variance=float(np.var(env)),
    )
    return features, {"tsa": tsa, "residual": residual, "difference": difference, "envelope": env,
                      "floor": floor}


def _baseline_features(features: dict[str, float], signals: dict, baseline: BaselineReference,
                       z1: int) -> dict[str, float]:
    """:data:`BASELINE_FEATURE_NAMES` of a window from its :func:`_analyse` output."""
    if baseline.tsa.shape != signals["tsa"].shape:
        raise ParameterError(f"the baseline's TSA has {baseline.tsa.size} samples per revolution, the "
                             f"window's {signals['tsa'].size}: both need the same samples_per_revolution")
    r_b, d_b = ci.baseline_residual_difference(signals["tsa"], baseline.tsa, z1)
    floor = signals["floor"]
    return {
        "na4_star": ci.na4(signals["residual"], baseline.residual_variance, floor),
        "nb4_star": ci.nb4(signals["envelope"], baseline.envelope_variance, floor),
        "residual_bl_kurtosis": ci.na4(r_b, None, floor),
        "difference_bl_kurtosis": ci.fm4(d_b, floor),
        "residual_bl_energy": float(np.var(r_b)) / baseline.residual_variance,
        "difference_bl_energy": float(np.var(d_b)) / baseline.difference_variance,
        **{f"delta_{name}": features[name] - baseline.features[name] for name in FEATURE_NAMES},
    }


def baseline_window(x, fs_hz: float, speed_rpm: float, teeth_pinion: int, teeth_gear: int,
                    samples_per_revolution: int = ci.SAMPLES_PER_REVOLUTION,
                    pulse_times_s=None) -> dict[str, float | np.ndarray]:
    """One window of a baseline record: its :data:`FEATURE_NAMES`, ``difference_variance``
    [x^2] and ``tsa`` [x] (arguments as :func:`compute_features`), for :func:`baseline_reference`."""
    return finished_baseline(_analyse(x, fs_hz, speed_rpm, teeth_pinion, teeth_gear, None, None,
                                      samples_per_revolution, pulse_times_s))


def finished_baseline(analysed) -> dict[str, float | np.ndarray]:
    """:func:`baseline_window`'s result from an :func:`analyse_average` output."""
    features, signals = analysed
    bad = [name for name, value in features.items() if not math.isfinite(value)]
    if bad:
        raise ParameterError(f"features {bad} are not finite for this baseline window")
    return {**{name: features[name] for name in FEATURE_NAMES},
            "difference_variance": float(np.var(signals["difference"])), "tsa": signals["tsa"]}


def baseline_reference(windows: Sequence[dict], matching: Sequence[bool]) -> BaselineReference:
    """The reference of a monitored window from its baseline record's windows.

    Parameters
    ----------
    windows : sequence of dict
        Every window of the baseline record at one channel and noise level
        (:func:`baseline_window`).
    matching : sequence of bool
        Which of them sit at the monitored window's phase of the hunting period (the same
        pinion and gear teeth in mesh): their TSA and features are averaged into the reference.
        The variances V_r, V_d, V_e average over every window.

    Raises
    ------
    ParameterError
        If no window matches, or a variance is at round-off of the windows' rms (a baseline
        without residual content cannot normalise NA4*).
    """
    chosen = [w for w, m in zip(windows, matching, strict=True) if m]
    if not chosen:
        raise ParameterError("the baseline record has no window at the monitored window's phase of the hunting "
                             "period: record it over at least one hunting period")
    # a variance at round-off (below the floor of compute_features) would blow NA4* up
    floor = (NULL_RTOL * float(np.mean([w["rms"] for w in windows]))) ** 2
    variances = {}
    for name in ("residual_variance", "difference_variance", "envelope_variance"):
        variances[name] = float(np.mean([w[name] for w in windows]))
        if not variances[name] > floor:
            raise ParameterError(f"the baseline's mean {name} is {variances[name]!r}, at round-off of its rms: "
                                 "a baseline without residual content cannot normalise NA4* and NB4*")
    return BaselineReference(
        tsa=np.mean([w["tsa"] for w in chosen], axis=0),
        features={name: float(np.mean([w[name] for w in chosen])) for name in FEATURE_NAMES},
        **variances,
    )




def _signal_channels(df: pd.DataFrame) -> list[str]:
    return [c for c in df.columns if c not in NOT_VIBRATION]


def features_report(path: str | Path, channel: str | None = None, as_json: bool = False) -> str:
    """Every feature of every channel (or one) of a file written by ``gearlib simulate``.

    Speed, tooth counts and sampling rate come from the file's metadata (keys ``speed_rpm``,
    ``teeth_pinion``, ``teeth_gear``, ``fs_hz``); each channel's whole record is one window. A
    ``tacho`` channel (``sensor.tachometer``) is not analysed itself: its pulses drive the TSA.

    Parameters
    ----------
    path : str or Path
        Signal Parquet file.
    channel : str, optional
        Only this column.
    as_json : bool
        Return JSON ``{channel: {feature: value}}`` instead of a text table.

    Returns
    -------
    str
        The report.
    """
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"signal file {str(path)!r} does not exist")
    meta = read_metadata(path)
    missing = [k for k in _SIGNAL_METADATA if k not in meta]
    if missing:
        raise ParameterError(f"{str(path)!r} lacks metadata {missing}: not a file written by `gearlib simulate`")
    df = pd.read_parquet(path)
    channels = _signal_channels(df)
    if channel is not None:
        if channel not in channels:
            raise ParameterError(f"channel {channel!r} is not in {str(path)!r}; available: {', '.join(channels)}")
        channels = [channel]
    pulses = None
    if "tacho" in df.columns:
        pulses = tacho_pulses.pulse_times_s(df["tacho"].to_numpy(), meta["fs_hz"])
    table = {
        ch: compute_features(df[ch].to_numpy(), meta["fs_hz"], meta["speed_rpm"],
                             meta["teeth_pinion"], meta["teeth_gear"], pulse_times_s=pulses)
        for ch in channels
    }
    if as_json:
        return json.dumps(table, indent=2)
    # the channels' own units in place of [x] when they share one, else a key below the table
    units = read_units(path)
    signal_units = {units.get(ch, "[x]") for ch in channels}
    shared = signal_units.pop() if len(signal_units) == 1 else "[x]"
    out = pd.DataFrame(table)
    out.insert(0, "unit", [in_signal_unit(FEATURE_UNITS[name], shared) for name in out.index])
    text = out.to_string(float_format=lambda v: f"{v:.6g}")
    if shared == "[x]":
        text += "\n[x]: the channel's unit (" + ", ".join(f"{ch} {units.get(ch, '?')}" for ch in channels) + ")"
    return text
