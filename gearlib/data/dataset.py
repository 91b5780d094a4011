"""The published dataset: windows of whole pinion revolutions, sensor noise, features, card.

A run is one simulation of one specimen (a manufactured gear pair, :mod:`gearlib.dynamics.variation`) of
one dataset variant at one grid point (crack depth q, input torque T_p, speed n_p). Its recorded signals are cut into consecutive windows of whole pinion revolutions;
each channel receives white Gaussian sensor noise at every configured signal-to-noise ratio; the
condition indicators of :mod:`gearlib.signals.features` are computed on every noisy window. The dataset
folder then holds the features table, the raw (noisy) windows, one row per run with its
specimen's physical variation, a Frictionless ``datapackage.json`` with the sha256 of every
file, Croissant metadata ``croissant.json`` and a dataset card ``README.md`` whose YAML front
matter follows the Hugging Face convention. The three descriptions of the tables' columns are
rendered from one (:func:`table_fields`).

Noise: for a channel x of a run, sensor noise n ~ N(0, sigma^2) with
``sigma^2 = var(x) / 10^(SNR / 10)``, var(x) over the samples that the windows cover, so all
windows of a run share one noise floor, as a real sensor would. The variance (not the mean
square) is the signal power, so a channel with a large static part (the mesh force) is not
drowned in noise far larger than its fluctuation.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import yaml

from gearlib import __version__
from gearlib.core.io import atomic_path, package_versions, read_metadata, read_units, sha256, write_parquet
from gearlib.core.parameters import ParameterError, check_range
from gearlib.core.channels import channel_description, channel_unit
from gearlib.core.seeds import noise_rng

#: Key columns shared by the features and the windows tables, with their units.
KEY_UNITS: dict[str, str] = {
    "run_id": "",
    "window_id": "1",
    "variant": "",
    "crack_depth_mm": "mm",
    "input_torque_Nm": "N·m",
    "speed_rpm": "rpm",
    "specimen": "1",
    "snr_db": "dB",
    "channel": "",
    "label": "1",
    "label_name": "",
}

KEY_DESCRIPTIONS: dict[str, str] = {
    "run_id": "run identifier: variant, grid point and specimen (<variant>-q<mm>-T<N·m>-n<rpm>-s<specimen>)",
    "window_id": "index of the window within its run (0 = earliest)",
    "variant": "dataset variant (config/variants/<variant>.yaml): which gear errors the specimens carry",
    "crack_depth_mm": "crack depth q at the pinion's pitch circle (0 = healthy)",
    "input_torque_Nm": "nominal input torque T_p of the grid point (the run's drawn torque is in runs.parquet)",
    "speed_rpm": "pinion speed n_p",
    "specimen": "specimen (gear pair) index: the same specimen at every crack depth, torque and speed",
    "snr_db": "signal-to-noise ratio of the added sensor noise",
    "channel": "signal channel (see the dataset card)",
    "label": "class index: crack depths of the grid in ascending order, 0 = healthy",
    "label_name": "class name: healthy or crack_<q>mm",
}

# ---- windows -----------------------------------------------------------------------------------


# What the dataset card says about each crack model (stiffness.method); the README gives the evidence.
_STIFFNESS_METHOD_NOTE = {
    "pem": "The cracked pair's stiffness is the source paper's potential-energy crack model (the section "
           "between c and g narrowed to h_c1 + h_x). gearlib.physics.fem checks it against a finite-element model "
           "of the cracked tooth; the README's section on the FE crack model gives the comparison and why "
           "this is the default.",
    "fem": "The cracked pair's stiffness is 1 / (1/k_healthy(s) + dC_FE(s, q)): the healthy potential-energy "
           "pair plus the crack's added compliance from the finite-element model of gearlib.physics.fem (a slit "
           "crack with contacting faces); the README gives the comparison with the paper's model.",
}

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
        from gearlib.signals.condition_indicators import TACHO_MARGIN

        return (revolutions_per_window * windows_per_run + 1) * 60.0 / speed_rpm + (2.0 * TACHO_MARGIN + 2.0) / fs_hz
    return revolutions_per_window * windows_per_run * 60.0 / speed_rpm + 2.0 / fs_hz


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
        Pulse times [s] from the record's first sample (:func:`gearlib.signals.tachometer.pulse_times_s`).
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
    from gearlib.signals.condition_indicators import TACHO_MARGIN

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


def noise_std(x: np.ndarray, snr_db: float) -> float:
    """Standard deviation of white noise giving ``snr_db`` [dB] against the variance of ``x``."""
    snr = check_range("snr_db", snr_db, -20.0, 100.0, unit="dB")
    variance = float(np.var(x))
    if not variance > 0.0:
        raise ParameterError("cannot add noise at a finite SNR to a constant signal (variance 0)")
    return math.sqrt(variance / 10.0 ** (snr / 10.0))


def run_id(variant: str, crack_depth_mm: float, input_torque_Nm: float, speed_rpm: float, specimen: int) -> str:
    """Identifier of a run, e.g. ``realistic-q0.3-T40.0-n1000.0-s2``."""
    return f"{variant}-q{crack_depth_mm}-T{input_torque_Nm}-n{speed_rpm}-s{int(specimen)}"


def baseline_id(variant: str, input_torque_Nm: float, speed_rpm: float, specimen: int) -> str:
    """Identifier of a baseline record, e.g. ``realistic-baseline-T40.0-n1000.0-s2``."""
    return f"{variant}-baseline-T{input_torque_Nm}-n{speed_rpm}-s{int(specimen)}"


def run_key(run: dict[str, Any]) -> str:
    """:func:`run_id` of a run's metadata (``variant``, grid point, ``specimen``), or
    :func:`baseline_id` for a baseline record (``baseline: true``)."""
    if run.get("baseline"):
        return baseline_id(run["variant"], run["input_torque_Nm"], run["speed_rpm"], run["specimen"])
    return run_id(run["variant"], run["crack_depth_mm"], run["input_torque_Nm"], run["speed_rpm"], run["specimen"])


def hunting_phase(window_id, revolutions_per_window: int, teeth_pinion: int, teeth_gear: int) -> np.ndarray:
    """Phase of windows in the hunting period: pinion revolutions from the record's start modulo
    lcm(z1, z2) / z1 [revolutions] (an integer array).

    Every record starts at pinion angle 0 after the same whole-revolution transient, so windows
    of two records of one specimen at one speed with the same phase have the same pinion and gear
    teeth in mesh: the same manufacturing errors in their TSA.
    """
    period = math.lcm(int(teeth_pinion), int(teeth_gear)) // int(teeth_pinion)
    return (np.asarray(window_id, dtype=np.int64) * int(revolutions_per_window)) % period


def labels(crack_depths_mm: Iterable[float]) -> dict[float, tuple[int, str]]:
    """Class index and name of each crack depth [mm]: ascending order, 0 mm is ``healthy``."""
    out = {}
    for index, q in enumerate(sorted(set(float(q) for q in crack_depths_mm))):
        out[q] = (index, "healthy" if q == 0.0 else f"crack_{q}mm")
    return out


# ---- one run -----------------------------------------------------------------------------------

def _noisy_windows(signals: pd.DataFrame, run: dict[str, Any], config: dict[str, Any],
                   channels: Sequence[str] | None):
    """Each noise level's, channel's and window's noisy window of a run (see :func:`run_tables`):
    ``(snr_db, channel, window index, start sample, window, its tacho pulse times or None)``."""
    from gearlib.signals.adc import quantise
    from gearlib.signals.sensor import sensor_config
    from gearlib.signals.tachometer import pulse_times_s

    feat_cfg = config["features"]
    dtype = np.dtype(config["dataset"]["window_dtype"])
    fs = float(run["fs_hz"])
    speed = float(run["speed_rpm"])
    sensor = sensor_config(config)
    channels = [c for c in signals.columns if c not in ("time_s", "tacho")] if channels is None else list(channels)
    if sensor.tachometer:
        starts, stops, pulses = tacho_windows(pulse_times_s(signals["tacho"].to_numpy(), fs), len(signals), fs,
                                              feat_cfg["revolutions_per_window"], feat_cfg["windows_per_run"])
    else:
        starts, length = window_starts(len(signals), fs, speed, feat_cfg["revolutions_per_window"],
                                       feat_cfg["windows_per_run"])
        stops, pulses = starts + length, [None] * len(starts)
    adc = sensor.adc.full_scale if sensor.adc else {}
    missing = sorted(set(adc) - set(channels))
    if missing:
        raise ParameterError(f"sensor.adc.range names channels {missing} the run does not have; it has {channels}")
    stop = int(stops[-1])
    for snr in feat_cfg["snr_db"]:
        for channel in channels:
            clean = signals[channel].to_numpy(dtype=float)[:stop]
            noisy = clean + noise_rng(config["seed"], run, channel, snr).normal(
                0.0, noise_std(clean, snr), size=stop)
            if channel in adc:
                noisy = quantise(noisy, sensor.adc.bits, adc[channel], channel)
            # Features are computed from the stored precision, so users recomputing them from
            # windows.parquet get the same numbers.
            noisy = noisy.astype(dtype)
            for w, (start, end, window_pulses) in enumerate(zip(starts, stops, pulses)):
                yield float(snr), channel, w, int(start), noisy[start:end], window_pulses


def run_tables(signals: pd.DataFrame, run: dict[str, Any], config: dict[str, Any],
               channels: Sequence[str] | None = None,
               baseline: pd.DataFrame | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Windows, noise and features of one run.

    Parameters
    ----------
    signals : DataFrame
        Simulated time series: ``time_s`` and one column per channel (:func:`gearlib.dynamics.simulate.simulate`).
    run : dict
        ``variant``, ``crack_depth_mm``, ``input_torque_Nm`` (nominal), ``speed_rpm``,
        ``specimen`` and ``fs_hz`` [Hz] of the run.
    config : dict
        The configuration (``seed``, ``features``, ``sensor``, ``dataset.window_dtype``, ``gear_pair``).
    channels : sequence of str, optional
        Channels to use; default every column but ``time_s`` and ``tacho``.
    baseline : DataFrame, optional
        The baseline record of the run's specimen at its operating point (:func:`baseline_record`):
        adds ``baseline_id`` and the baseline-relative features
        (:data:`gearlib.signals.features.BASELINE_FEATURE_NAMES`), each window against the baseline's
        windows of the same noise level, channel and :func:`hunting_phase`.

    Returns
    -------
    features : DataFrame
        One row per window, channel and noise level: the key columns (but the labels, which
        depend on the whole grid and are added by :func:`build_dataset`) and every feature.
    windows : DataFrame
        The same rows with the noisy window itself (``samples``, a list of ``dataset.window_dtype``
        values) and its position in the record.

    Raises
    ------
    ParameterError
        From :func:`gearlib.signals.features.compute_features`, for a window it cannot analyse, or
        for a baseline of another specimen, operating point or variant.
    """
    from gearlib.signals.features import BASELINE_FEATURE_NAMES, FEATURE_NAMES, baseline_reference, compute_features

    fs = float(run["fs_hz"])
    speed = float(run["speed_rpm"])
    time_s = signals["time_s"].to_numpy()
    rid = run_key(run)
    gears = config["gear_pair"]
    names = FEATURE_NAMES
    if baseline is not None:
        bid = baseline_id(run["variant"], run["input_torque_Nm"], speed, run["specimen"])
        found = set(baseline["run_id"])
        if found != {bid}:
            raise ParameterError(f"run {rid} needs the baseline record {bid}, got {sorted(found)}")
        records = {key: g.to_dict("records") for key, g in baseline.groupby(["snr_db", "channel"], sort=False)}
        names = FEATURE_NAMES + BASELINE_FEATURE_NAMES
    feature_rows, window_rows = [], []
    for snr, channel, w, start, window, window_pulses in _noisy_windows(signals, run, config, channels):
        keys = {"run_id": rid, "window_id": w, "variant": str(run["variant"]),
                "crack_depth_mm": float(run["crack_depth_mm"]),
                "input_torque_Nm": float(run["input_torque_Nm"]), "speed_rpm": speed,
                "specimen": int(run["specimen"]), "snr_db": snr, "channel": channel}
        reference = None
        if baseline is not None:
            rows = records[(snr, channel)]
            phase = hunting_phase(w, config["features"]["revolutions_per_window"], gears["teeth_pinion"],
                                  gears["teeth_gear"])
            reference = baseline_reference([{**r, "tsa": np.asarray(r["tsa"])} for r in rows],
                                           [r["hunting_phase"] == phase for r in rows])
        values = compute_features(window.astype(float), fs, speed, gears["teeth_pinion"], gears["teeth_gear"],
                                  pulse_times_s=window_pulses, baseline=reference)
        extra = {"baseline_id": bid} if baseline is not None else {}
        feature_rows.append({**keys, **extra, **{name: float(values[name]) for name in names}})
        tacho = {} if window_pulses is None else {"tacho_pulses_s": window_pulses}
        window_rows.append({**keys, "start_sample": start, "start_time_s": float(time_s[start]),
                            "fs_hz": fs, **tacho, "samples": window})
    features = _typed(pd.DataFrame(feature_rows))
    windows = _typed(pd.DataFrame(window_rows))
    return features, windows


def baseline_record(signals: pd.DataFrame, run: dict[str, Any], config: dict[str, Any],
                    channels: Sequence[str] | None = None) -> pd.DataFrame:
    """The record a baseline run leaves for the monitored runs of its specimen.

    The baseline's windows, cut, made noisy (and quantised) exactly as a monitored run's
    (:func:`run_tables`, with the baseline's own noise draws), each analysed by
    :func:`gearlib.signals.features.baseline_window`: one row per noise level, channel and
    window with ``run_id`` (:func:`baseline_id`), ``input_torque_Nm``, ``speed_rpm``,
    ``specimen``, ``snr_db``, ``channel``, ``window_id``, ``hunting_phase``, every indicator of
    :data:`gearlib.signals.features.FEATURE_NAMES`, ``difference_variance`` and ``tsa`` (list of
    float64 [x], ``features.samples_per_revolution`` default grid).
    """
    from gearlib.signals.features import baseline_window

    if not run.get("baseline"):
        raise ParameterError(f"run {run_key(run)} is not a baseline record (its metadata lacks baseline: true)")
    gears = config["gear_pair"]
    fs, speed = float(run["fs_hz"]), float(run["speed_rpm"])
    rows = []
    for snr, channel, w, _, window, window_pulses in _noisy_windows(signals, run, config, channels):
        values = baseline_window(window.astype(float), fs, speed, gears["teeth_pinion"], gears["teeth_gear"],
                                 pulse_times_s=window_pulses)
        rows.append({"run_id": run_key(run), "input_torque_Nm": float(run["input_torque_Nm"]), "speed_rpm": speed,
                     "specimen": int(run["specimen"]), "snr_db": snr, "channel": channel, "window_id": w,
                     "hunting_phase": int(hunting_phase(w, config["features"]["revolutions_per_window"],
                                                        gears["teeth_pinion"], gears["teeth_gear"])),
                     **values, "tsa": np.asarray(values["tsa"], dtype=np.float64)})
    return _typed(pd.DataFrame(rows))


def write_run_tables(signals_path: str | Path, features_path: str | Path, windows_path: str | Path,
                     config: dict[str, Any], baseline_path: str | Path | None = None) -> int:
    """Write one run's features and windows files from its signals file (see :func:`run_tables`).

    The signals file's metadata (written by the workflow's simulation rule) must hold ``run``,
    ``variation``, ``input_torque_Nm``, ``load_torque_Nm`` and ``dt_s``; they are carried into
    both files' metadata, with the channels' units. ``baseline_path``: the baseline record of
    the run's specimen and operating point (:func:`write_baselines`), for the baseline-relative
    features. Returns the number of feature rows.
    """
    meta = read_metadata(signals_path)
    baseline = pd.read_parquet(baseline_path) if baseline_path is not None else None
    features, windows = run_tables(pd.read_parquet(signals_path), meta["run"], config, baseline=baseline)
    provenance = {
        "run": meta["run"],
        "variation": meta["variation"],
        "applied_input_torque_Nm": meta["input_torque_Nm"],
        "applied_load_torque_Nm": meta["load_torque_Nm"],
        "dt_s": meta["dt_s"],
        "channel_units": {c: u for c, u in read_units(signals_path).items() if c != "time_s"},
    }
    write_parquet(windows, windows_path, metadata=provenance, units=WINDOW_UNITS,
                  write_options=window_write_options(windows))
    write_parquet(features, features_path, metadata=provenance, units=feature_units())
    return len(features)


def _typed(df: pd.DataFrame) -> pd.DataFrame:
    """Fix the integer key columns' width so every run's table has the same schema."""
    return df.astype({"window_id": "int32", "specimen": "int32"})


def with_labels(df: pd.DataFrame, crack_depths_mm: Iterable[float]) -> pd.DataFrame:
    """``df`` with ``label`` and ``label_name`` (see :func:`labels`) inserted after ``channel``."""
    classes = labels(crack_depths_mm)
    out = df.copy()
    at = out.columns.get_loc("channel") + 1
    out.insert(at, "label", out["crack_depth_mm"].map(lambda q: classes[q][0]).astype("int32"))
    out.insert(at + 1, "label_name", out["crack_depth_mm"].map(lambda q: classes[q][1]).astype(str))
    return out


def feature_units() -> dict[str, str]:
    """Units of the features table's columns (keys, ``baseline_id``, then
    :data:`gearlib.signals.features.FEATURE_UNITS` and
    :data:`gearlib.signals.features.BASELINE_FEATURE_UNITS`)."""
    from gearlib.signals.features import BASELINE_FEATURE_UNITS, FEATURE_NAMES, FEATURE_UNITS

    return {**KEY_UNITS, "baseline_id": "", **{name: FEATURE_UNITS[name] for name in FEATURE_NAMES},
            **BASELINE_FEATURE_UNITS}


BASELINE_RECORD_UNITS: dict[str, str] = {
    "run_id": "", "input_torque_Nm": "N·m", "speed_rpm": "rpm", "specimen": "1", "snr_db": "dB", "channel": "",
    "window_id": "1", "hunting_phase": "revolutions", "difference_variance": "[x]^2", "tsa": "[x]",
}
"""Units of a baseline record's columns besides the indicators ([x]: the channel's unit)."""


def window_write_options(windows: pd.DataFrame) -> dict[str, Any]:
    """Parquet options for a windows table: no dictionary for the samples.

    Noisy samples are nearly all distinct, so a dictionary only adds an index to each value
    (about 6 instead of 4 bytes per float32).
    """
    return {"use_dictionary": [c for c in windows.columns if c != "samples"]}


WINDOW_UNITS: dict[str, str] = {
    **KEY_UNITS,
    "start_sample": "1",
    "start_time_s": "s",
    "fs_hz": "Hz",
    "tacho_pulses_s": "s",
    "samples": "unit of the channel (see channel_units)",
}

WINDOW_DESCRIPTIONS: dict[str, str] = {
    "start_sample": "first sample of the window in the run's recorded signal",
    "start_time_s": "simulation time of the window's first sample",
    "fs_hz": "sampling rate",
    "tacho_pulses_s": "times of the tacho pulses that bound the window's revolutions, from its first sample, "
                      "with the pulses before and after where recorded (sensor.tachometer only; the TSA "
                      "is driven by them)",
}


# ---- the dataset -------------------------------------------------------------------------------

def _read_runs(feature_paths: Sequence[str | Path]) -> tuple[pd.DataFrame, dict[str, str]]:
    """One row per run from the features files' metadata, and the channels' units."""
    rows, channel_units = [], {}
    for path in feature_paths:
        meta = read_metadata(path)
        run, variation = meta["run"], meta["variation"]
        channel_units.update(meta.get("channel_units", {}))
        rows.append({
            "run_id": run_key(run),
            "variant": str(run["variant"]),
            "crack_depth_mm": float(run["crack_depth_mm"]),
            "input_torque_Nm": float(run["input_torque_Nm"]),
            "speed_rpm": float(run["speed_rpm"]),
            "specimen": int(run["specimen"]),
            "applied_input_torque_Nm": float(meta["applied_input_torque_Nm"]),
            "applied_load_torque_Nm": float(meta["applied_load_torque_Nm"]),
            **_error_columns(variation["errors"]),
            "static_error_rms_m": float(variation["static_error_rms_m"]),
            **{_factor_column(k): float(v) for k, v in sorted({**variation["stiffness_factors"],
                                                                **variation["damping_factors"]}.items())},
            "fs_hz": float(run["fs_hz"]),
            "dt_s": float(meta["dt_s"]),
        })
    runs = pd.DataFrame(rows).astype({"specimen": "int32"})
    return runs.sort_values(["variant", "crack_depth_mm", "input_torque_Nm", "speed_rpm", "specimen"],
                            kind="mergesort", ignore_index=True), channel_units


_GEARS = ("pinion", "gear")
_ERROR_SIZES = {
    "single_pitch_max_m": "largest single pitch deviation |f_pt| (on the reference circle, eccentricity included)",
    "cumulative_pitch_m": "total cumulative pitch deviation F_p (on the reference circle, eccentricity included)",
    "profile_slope_max_m": "largest profile slope deviation |f_Ha|",
    "profile_form_max_m": "largest profile form deviation f_fa",
    "total_profile_max_m": "largest total profile deviation F_a",
    "runout_m": "radial runout F_r = 2 x eccentricity",
}
_ERROR_LISTS = {
    "flank_position_m": "drawn flank position (pitch) deviation of each tooth along the line of action",
    "profile_slope_m": "drawn profile slope deviation f_Ha of each tooth",
    "profile_form_m": "drawn signed profile form deviation f_fa of each tooth",
}


def _error_columns(errors: dict[str, Any]) -> dict[str, Any]:
    """The runs table's columns of a specimen's drawn errors (:meth:`gearlib.physics.gear_errors.PairErrors.summary`)."""
    out: dict[str, Any] = {"errors_model": str(errors["model"]), "errors_grade": int(errors["grade"] or 0)}
    for gear in _GEARS:
        out.update({f"{gear}_{name}": float(errors[f"{gear}_sizes_m"][name]) for name in _ERROR_SIZES})
        out.update({f"{gear}_{name}": np.asarray(errors[f"{gear}_{name}"], dtype=float) for name in _ERROR_LISTS})
    return out


def _factor_column(key: str) -> str:
    """``pinion_shaft.bearing_stiffness_N_per_m`` -> ``factor_pinion_shaft_bearing_stiffness``."""
    shaft, field = key.split(".")
    return "factor_" + shaft + "_" + "_".join(field.split("_")[:2])


RUN_UNITS = {
    "run_id": "", "variant": "", "crack_depth_mm": "mm", "input_torque_Nm": "N·m", "speed_rpm": "rpm", "specimen": "1",
    "applied_input_torque_Nm": "N·m", "applied_load_torque_Nm": "N·m", "errors_model": "", "errors_grade": "1",
    **{f"{gear}_{name}": "m" for gear in _GEARS for name in (*_ERROR_SIZES, *_ERROR_LISTS)},
    "static_error_rms_m": "m", "fs_hz": "Hz", "dt_s": "s",
}


def run_units(columns: Iterable[str]) -> dict[str, str]:
    """Units of the runs table's ``columns`` (a DataFrame will do): :data:`RUN_UNITS`, ``1`` for the factors."""
    return {**RUN_UNITS, **{c: "1" for c in columns if c.startswith("factor_")}}


RUN_DESCRIPTIONS = {
    "applied_input_torque_Nm": "input torque T_p the run was simulated with (nominal times the drawn factor)",
    "applied_load_torque_Nm": "load torque T_e = T_p z2 / z1 the run was simulated with",
    "errors_model": "the specimen's gear errors model (gearlib.physics.gear_errors: ideal or iso1328)",
    "errors_grade": "ISO 1328-1:2013 flank tolerance class the errors were drawn at (0: none, the ideal model)",
    **{f"{gear}_{name}": f"{gear}: {text}" for gear in _GEARS for name, text in _ERROR_SIZES.items()},
    **{f"{gear}_{name}": f"{gear}: {text}, teeth 0..z-1 (pinion tooth 0 is the cracked one)"
       for gear in _GEARS for name, text in _ERROR_LISTS.items()},
    "static_error_rms_m": "standard deviation of the static transmission error over its period (one hunting period)",
    "fs_hz": "sampling rate of the signals",
    "dt_s": "integration time step",
}

_SORT = ["variant", "crack_depth_mm", "input_torque_Nm", "speed_rpm", "specimen", "snr_db", "channel", "window_id"]


def build_dataset(feature_paths: Sequence[str | Path], window_paths: Sequence[str | Path],
                  out_dir: str | Path, config: dict[str, Any]) -> dict[str, Path]:
    """Assemble the published tables from the per-run features and windows files.

    The card and the two descriptors, which report the benchmark of these tables, are written
    after it by :func:`write_card`.

    Parameters
    ----------
    feature_paths, window_paths : sequence of path
        Per-run files written by the workflow's simulate rule (same order).
    out_dir : path
        Destination folder; it receives ``features.parquet``, ``windows.parquet`` and
        ``runs.parquet`` (each atomically).
    config : dict
        The configuration the runs were made with.

    Returns
    -------
    dict
        Table name (:data:`TABLES`) -> path.
    """
    from gearlib.signals.features import FEATURE_NAMES

    out = Path(out_dir)
    runs, channel_units = _read_runs(feature_paths)
    crack_depths = config["grid"]["crack_depth_mm"]
    tables = {}
    for name, files in (("features", feature_paths), ("windows", window_paths)):
        df = pd.concat([pd.read_parquet(p) for p in files], ignore_index=True)
        tables[name] = with_labels(df.sort_values(_SORT, kind="mergesort", ignore_index=True), crack_depths)
    features, windows = tables["features"], tables["windows"]
    numeric = features[list(FEATURE_NAMES) + ["snr_db"]].to_numpy(dtype=float)
    if not np.isfinite(numeric).all():
        raise ValueError("features contain NaN or infinite values")
    provenance = {"config": config, "channel_units": channel_units, "package_versions": package_versions()}
    return {
        "features": write_parquet(features, out / "features.parquet", provenance, feature_units()),
        "windows": write_parquet(windows, out / "windows.parquet", provenance, WINDOW_UNITS,
                                 window_write_options(windows)),
        "runs": write_parquet(runs, out / "runs.parquet", provenance, run_units(runs)),
    }


def benchmark_findings(features_path: str | Path, detection_metrics_path: str | Path, pod_path: str | Path,
                       benchmark: dict[str, Any]) -> str:
    """The card's section on what the benchmark of these tables found.

    The detection-capability tables of the benchmark's ``summary.md``
    (:func:`gearlib.ml.findings.detection_markdown`), one heading level down.

    Raises
    ------
    ValueError
        If the detection tables were computed on another ``features.parquet`` (their recorded
        sha256 differs).
    """
    from gearlib.ml.config import DetectionConfig
    from gearlib.ml.findings import detection_markdown
    from gearlib.signals.features import FEATURE_NAMES

    digest = sha256(features_path)
    for path in (detection_metrics_path, pod_path):
        recorded = read_metadata(path).get("dataset_sha256")
        if recorded != digest:
            raise ValueError(f"{path} is the benchmark of features.parquet sha256 {recorded}, not of "
                             f"{features_path} ({digest}): rerun the benchmark")
    det = DetectionConfig.from_dict(benchmark.get("detection"), FEATURE_NAMES)
    section = detection_markdown(pd.read_parquet(detection_metrics_path), pd.read_parquet(pod_path),
                                 min(det.false_alarm_rates), det.reference, level=3)
    return "\n".join([
        "## What the benchmark found",
        "",
        f"gearlib's benchmark (`gearlib.ml.detection`, settings under `benchmark` in the configuration "
        f"below: {benchmark.get('outer_folds', 5)} outer folds by run, seed {benchmark.get('seed', 0)}) "
        "on exactly these tables; every classifier score is in `data/benchmark/summary.md` and "
        "`reports/benchmark.html` of the run that made them.",
        "",
        section.rstrip(),
        "",
    ])


def write_card(out_dir: str | Path, config: dict[str, Any], detection_metrics_path: str | Path,
               pod_path: str | Path, benchmark: dict[str, Any]) -> dict[str, Path]:
    """Write the card ``README.md`` (Hugging Face front matter), ``croissant.json`` and
    ``datapackage.json`` (last, with the sha256 of every other file) of the tables in ``out_dir``.

    Parameters
    ----------
    out_dir : path
        The folder :func:`build_dataset` wrote.
    config : dict
        The configuration the tables were made with (as given to :func:`build_dataset`).
    detection_metrics_path, pod_path : path
        The benchmark's ``detection_metrics.parquet`` and ``pod.parquet`` of these tables
        (:func:`benchmark_findings`).
    benchmark : dict
        The ``benchmark`` section of the configuration.

    Returns
    -------
    dict
        Name -> path of each file: the tables, ``card``, ``croissant``, ``datapackage``.
    """
    out = Path(out_dir)
    paths = {name: out / f"{name}.parquet" for name in TABLES}
    findings = benchmark_findings(paths["features"], detection_metrics_path, pod_path, benchmark)
    features, runs = pd.read_parquet(paths["features"]), pd.read_parquet(paths["runs"])
    windows = pd.read_parquet(paths["windows"], columns=["speed_rpm", "samples"])
    card = card_front_matter(paths, config) + dataset_card(
        features, windows, runs, {**config, "benchmark": benchmark}, read_metadata(paths["features"])["channel_units"],
        {name: path.stat().st_size for name, path in paths.items()}, findings)
    with atomic_path(out / "README.md") as tmp:
        tmp.write_text(card, encoding="utf-8")
    paths["card"] = out / "README.md"
    for name, file, describe in (("croissant", "croissant.json", croissant), ("datapackage", "datapackage.json", datapackage)):
        with atomic_path(out / file) as tmp:
            tmp.write_text(json.dumps(describe(paths, config), indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
        paths[name] = out / file
    return paths


# ---- the fields: one description for datapackage.json, croissant.json and the card's front matter

TABLES: dict[str, str] = {
    "features": "condition indicators, one row per window, channel and noise level",
    "windows": "the noisy windows themselves, one row per window, channel and noise level",
    "runs": "one row per simulated run: variant, grid point, specimen and its drawn physical variation",
}
"""The published tables (file ``<name>.parquet``) and what one row is."""

PRIMARY_KEYS: dict[str, list[str]] = {
    "features": ["run_id", "window_id", "channel", "snr_db"],
    "windows": ["run_id", "window_id", "channel", "snr_db"],
    "runs": ["run_id"],
}

KEYWORDS = ["gear", "crack", "vibration", "fault diagnosis", "simulation", "condition monitoring"]

LICENSES = {"CC-BY-4.0": ("https://creativecommons.org/licenses/by/4.0/",
                          "Creative Commons Attribution 4.0 International")}
"""URL and title of each licence the configuration allows (``dataset.license``)."""

DESCRIPTION = ("Simulated vibration of a spur pinion/gear pair (12-degree-of-freedom gear-rotor-bearing "
               "model) with a crack at the pinion's pitch circle, over crack depth, input torque and "
               "speed, on several specimens (gear pairs) of each dataset variant, with sensor noise levels. See README.md.")

LABEL = "label"
"""The classification target: crack-depth class (``crack_depth_mm`` is the regression target)."""


@dataclass(frozen=True)
class Field:
    """One column of a published table.

    Attributes
    ----------
    name : str
    arrow_type : pyarrow.DataType
        Its type as stored in the Parquet file.
    unit : str
        Its unit (``1`` dimensionless, empty for text).
    description : str
    """

    name: str
    arrow_type: pa.DataType
    unit: str
    description: str


BASELINE_ID_DESCRIPTION = ("the baseline record the row's baseline-relative features were computed against: a "
                           "healthy run of the same specimen at the same operating point with its own torque and "
                           "noise draws (<variant>-baseline-T<N·m>-n<rpm>-s<specimen>), never itself a row")
BASELINE_NULL = "; null in a variant built without baselines (baseline.enabled: false)"


def table_fields(table: str, schema: pa.Schema, config: dict[str, Any]) -> list[Field]:
    """The fields of one published table, from its stored Parquet ``schema``.

    The units and descriptions come from :data:`KEY_UNITS`, :data:`KEY_DESCRIPTIONS`,
    :data:`WINDOW_UNITS`, :data:`WINDOW_DESCRIPTIONS`, :data:`RUN_UNITS`,
    :data:`RUN_DESCRIPTIONS` and :mod:`gearlib.signals.features`; every rendering of the dataset's
    structure (:func:`table_schema`, :func:`croissant`, :func:`card_front_matter`) is built from
    these fields. A column without a description is an error, so none can go unexplained.
    """
    from gearlib.signals.features import BASELINE_FEATURE_DESCRIPTIONS, FEATURE_NAMES

    if table == "features":
        units = feature_units()
        descriptions = {**KEY_DESCRIPTIONS, "baseline_id": BASELINE_ID_DESCRIPTION,
                        **{n: f"condition indicator {n} of the window" for n in FEATURE_NAMES},
                        **{n: d + BASELINE_NULL for n, d in BASELINE_FEATURE_DESCRIPTIONS.items()}}
    elif table == "windows":
        units = WINDOW_UNITS
        descriptions = {**KEY_DESCRIPTIONS, **WINDOW_DESCRIPTIONS,
                        "samples": f"the noisy window ({config['dataset']['window_dtype']}), unit of the channel"}
    elif table == "runs":
        units = run_units(schema.names)
        descriptions = {**KEY_DESCRIPTIONS, **RUN_DESCRIPTIONS,
                        **{c: "drawn multiplier of the " + c.removeprefix("factor_").replace("_", " ")
                           for c in schema.names if c.startswith("factor_")}}
    else:
        raise ValueError(f"table = {table!r} must be one of {list(TABLES)}")
    missing = [n for n in schema.names if n not in descriptions]
    if missing:
        raise ValueError(f"columns {missing} of the {table} table have no description")
    return [Field(f.name, f.type, units.get(f.name, ""), descriptions[f.name]) for f in schema]


def _kind(t: pa.DataType) -> str:
    """The kind of an Arrow type: ``boolean``, ``integer``, ``number``, ``list`` or ``string``."""
    for kind, test in (("boolean", pa.types.is_boolean), ("integer", pa.types.is_integer),
                       ("number", pa.types.is_floating), ("list", pa.types.is_list)):
        if test(t):
            return kind
    return "string"


# Frictionless reads a Parquet list cell as a numpy array, which its "list"/"array" types
# reject, so a list field is "any"; its description says what it holds.
_FRICTIONLESS_TYPES = {"boolean": "boolean", "integer": "integer", "number": "number", "list": "any", "string": "string"}
_CROISSANT_TYPES = {"boolean": "sc:Boolean", "integer": "sc:Integer", "number": "sc:Float", "string": "sc:Text"}


def table_schema(fields: Sequence[Field], primary_key: list[str] | None = None) -> dict[str, Any]:
    """Frictionless Table Schema of a table: each field's type, unit and description."""
    out = []
    for f in fields:
        field = {"name": f.name, "type": _FRICTIONLESS_TYPES[_kind(f.arrow_type)], "description": f.description}
        if f.unit:
            field["unit"] = f.unit
        out.append(field)
    schema: dict[str, Any] = {"fields": out}
    if primary_key:
        schema["primaryKey"] = primary_key
    return schema


def _stored_fields(paths: dict[str, Path], config: dict[str, Any]) -> dict[str, list[Field]]:
    return {name: table_fields(name, pq.read_schema(paths[name]), config) for name in TABLES}


def datapackage(paths: dict[str, Path], config: dict[str, Any]) -> dict[str, Any]:
    """The Frictionless Data Package descriptor, with the sha256 of every file in ``paths``.

    ``paths`` holds the tables (:data:`TABLES`), ``card`` and ``croissant``.
    """
    resources = []
    for name, fields in _stored_fields(paths, config).items():
        path = paths[name]
        # No "bytes": frictionless reads Parquet through pyarrow, counts no bytes and would report
        # a mismatch; the size is in the card.
        resources.append({
            "name": name, "path": path.name, "title": TABLES[name], "format": "parquet",
            "mediatype": "application/vnd.apache.parquet", "hash": f"sha256:{sha256(path)}",
            "schema": table_schema(fields, PRIMARY_KEYS[name]),
        })
    for name, title, fmt, mediatype in (("card", "dataset card", "md", "text/markdown"),
                                        ("croissant", "Croissant 1.0 metadata", "json", "application/ld+json")):
        path = paths[name]
        resources.append({
            "name": name, "path": path.name, "title": title, "format": fmt, "mediatype": mediatype,
            "encoding": "utf-8", "bytes": path.stat().st_size, "hash": f"sha256:{sha256(path)}",
        })
    ds = config["dataset"]
    url, title = LICENSES[ds["license"]]
    return {
        "name": ds["name"],
        "title": ds["title"],
        "description": DESCRIPTION,
        "version": __version__,
        "licenses": [{"name": ds["license"], "path": url, "title": title}],
        "keywords": KEYWORDS,
        "sources": [{"title": f"gearlib {__version__} simulation"}],
        "resources": resources,
    }


# Croissant 1.0 (http://mlcommons.org/croissant/1.0): the JSON-LD context of the specification.
_CROISSANT_CONTEXT = {
    "@language": "en",
    "@vocab": "https://schema.org/",
    "citeAs": "cr:citeAs",
    "column": "cr:column",
    "conformsTo": "dct:conformsTo",
    "cr": "http://mlcommons.org/croissant/",
    "rai": "http://mlcommons.org/croissant/RAI/",
    "data": {"@id": "cr:data", "@type": "@json"},
    "dataType": {"@id": "cr:dataType", "@type": "@vocab"},
    "dct": "http://purl.org/dc/terms/",
    "equivalentProperty": "cr:equivalentProperty",
    "examples": {"@id": "cr:examples", "@type": "@json"},
    "extract": "cr:extract",
    "field": "cr:field",
    "fileProperty": "cr:fileProperty",
    "fileObject": "cr:fileObject",
    "fileSet": "cr:fileSet",
    "format": "cr:format",
    "includes": "cr:includes",
    "isLiveDataset": "cr:isLiveDataset",
    "jsonPath": "cr:jsonPath",
    "key": "cr:key",
    "md5": "cr:md5",
    "parentField": "cr:parentField",
    "path": "cr:path",
    "recordSet": "cr:recordSet",
    "references": "cr:references",
    "regex": "cr:regex",
    "repeated": "cr:repeated",
    "replace": "cr:replace",
    "samplingRate": "cr:samplingRate",
    "sc": "https://schema.org/",
    "separator": "cr:separator",
    "source": "cr:source",
    "subField": "cr:subField",
    "transform": "cr:transform",
}


def croissant(paths: dict[str, Path], config: dict[str, Any]) -> dict[str, Any]:
    """Croissant 1.0 metadata of the dataset: its files with sha256, record sets and fields.

    One record set per table (:data:`TABLES`), one field per column, typed from the stored
    Parquet schema; a list column (the windows' ``samples``) is a repeated field. Croissant 1.0
    has no unit property, so each field's unit ends its description in brackets. The
    classification target :data:`LABEL` carries the ``cr:Label`` data type.
    """
    ds = config["dataset"]
    distribution, record_sets = [], []
    for name, fields in _stored_fields(paths, config).items():
        path, file_id = paths[name], f"{name}-file"
        distribution.append({
            "@type": "cr:FileObject", "@id": file_id, "name": path.name, "description": TABLES[name],
            "contentUrl": path.name, "contentSize": f"{path.stat().st_size} B",
            "encodingFormat": "application/x-parquet", "sha256": sha256(path),
        })
        out = []
        for f in fields:
            repeated = pa.types.is_list(f.arrow_type)
            field = {
                "@type": "cr:Field", "@id": f"{name}/{f.name}", "name": f.name,
                "description": f.description + (f" [{f.unit}]" if f.unit else ""),
                "dataType": _CROISSANT_TYPES[_kind(f.arrow_type.value_type if repeated else f.arrow_type)],
                "source": {"fileObject": {"@id": file_id}, "extract": {"column": f.name}},
            }
            if f.name == LABEL:
                field["dataType"] = [field["dataType"], "cr:Label"]
            if repeated:
                field["repeated"] = True
            out.append(field)
        record_sets.append({
            "@type": "cr:RecordSet", "@id": name, "name": name, "description": TABLES[name],
            "key": [{"@id": f"{name}/{k}"} for k in PRIMARY_KEYS[name]], "field": out,
        })
    return {
        "@context": _CROISSANT_CONTEXT,
        "@type": "sc:Dataset",
        "conformsTo": "http://mlcommons.org/croissant/1.0",
        "name": ds["name"],
        "description": DESCRIPTION,
        "license": LICENSES[ds["license"]][0],
        "url": "README.md",
        "version": __version__,
        "keywords": KEYWORDS,
        "citeAs": _citation(config),
        "distribution": distribution,
        "recordSet": record_sets,
    }


def _citation(config: dict[str, Any]) -> str:
    ds = config["dataset"]
    return (f"gearlib contributors. {ds['title']} (dataset {ds['name']}), made with gearlib "
            f"{__version__}. {ds['license']}.")


def _hf_dtype(t: pa.DataType) -> dict[str, Any]:
    """A Hugging Face ``datasets`` feature of Arrow type ``t``, as the card's YAML writes it."""
    if pa.types.is_list(t):
        return {"list": _hf_dtype(t.value_type)["dtype"]}
    if pa.types.is_large_string(t):
        return {"dtype": "large_string"}
    names = {pa.float32(): "float32", pa.float64(): "float64", pa.bool_(): "bool", pa.string(): "string"}
    return {"dtype": names.get(t, str(t))}  # integers print as int32, int64...


def _size_category(rows: int) -> str:
    """The Hugging Face size bucket of a table of ``rows`` rows (n<1K, 1K<n<10K, ...)."""
    bounds = ["1K", "10K", "100K", "1M", "10M", "100M", "1B"]
    for i, bound in enumerate(bounds):
        if rows < 10 ** (3 + i):
            return f"n<{bound}" if i == 0 else f"{bounds[i - 1]}<n<{bound}"
    return "n>1B"


def card_front_matter(paths: dict[str, Path], config: dict[str, Any]) -> str:
    """The dataset card's YAML front matter in the Hugging Face convention.

    One config per table (:data:`TABLES`; ``features`` the default), each a single ``train``
    split of its Parquet file, with its features typed from the stored schema
    (``dataset_info``), the licence, task categories, tags and the size category of the
    features table.
    """
    ds = config["dataset"]
    fields = _stored_fields(paths, config)
    meta = {
        "pretty_name": ds["title"],
        "license": ds["license"].lower(),
        "task_categories": ["tabular-classification", "tabular-regression"],
        "tags": [k.replace(" ", "-") for k in KEYWORDS],
        "size_categories": [_size_category(pq.read_metadata(paths["features"]).num_rows)],
        "configs": [{"config_name": name, "data_files": [{"split": "train", "path": paths[name].name}],
                     **({"default": True} if name == "features" else {})} for name in TABLES],
        "dataset_info": [{"config_name": name,
                          "features": [{"name": f.name, **_hf_dtype(f.arrow_type)} for f in fields[name]]}
                         for name in TABLES],
    }
    return "---\n" + yaml.safe_dump(meta, sort_keys=False, allow_unicode=True) + "---\n\n"


def _table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _size(nbytes: int) -> str:
    return f"{nbytes / 1e6:.1f} MB"


def errors_description(errors: dict[str, Any]) -> str:
    """Plain words for a variant's ``errors`` section (the dataset card's variants table)."""
    if errors["model"] == "ideal":
        return (f"idealised: one profile offset per pinion tooth, normal with standard deviation "
                f"{errors['tooth_error_std_m']} m, zero mean over the teeth, applied as a displacement "
                "excitation along the line of action weighted by the stiffness of the pairs in contact; "
                "none on the gear, no runout. Far below real manufacturing errors (a micrometre or "
                "more), which would hide the small signature of a pitch-circle crack in this model "
                "(numbers in the `gearlib.dynamics.variation` documentation)")
    if errors["model"] == "iso1328":
        return (f"real gears at ISO 1328-1:2013 flank tolerance class {errors['grade']}: single pitch, profile "
                "slope and profile form deviations of every tooth of both gears and the runout (eccentricity) "
                f"of both, each normal with its tolerance at {errors['tolerance_sigmas']} standard deviations "
                "(gearlib.physics.gear_errors gives the tolerances and distributions); the mesh excitation spans the "
                "hunting period lcm(z1, z2) / z1 pinion revolutions. The drawn sizes of every specimen are in "
                "`runs.parquet`")
    raise ValueError(f"errors.model = {errors['model']!r} has no description")


def _baseline_card_section(features: pd.DataFrame, variants: dict[str, dict]) -> list[str]:
    """The card's lines on the baseline records and the baseline-relative feature columns."""
    from gearlib.signals.features import BASELINE_FEATURE_DESCRIPTIONS, BASELINE_FEATURE_UNITS

    if "baseline_id" not in features.columns:
        return []
    on = [v for v in variants if variants[v].get("baseline", {}).get("enabled", True)]
    changes = [n for n in BASELINE_FEATURE_UNITS if n.startswith("delta_")]
    return [
        "Baseline-relative features, as condition monitoring compares a gearbox with its own healthy "
        "record (variants " + ", ".join(f"`{v}`" for v in on) + "). Each specimen has, at each operating "
        "point, a **baseline record**: a healthy run of its own (the specimen's errors and scatter, its "
        "own torque and sensor-noise draws), recorded before the monitored history and never a row of "
        "these tables (`baseline_id` names it). Every window of every run of that specimen and point, "
        "healthy or cracked, is compared with the baseline's windows of the same channel and noise level "
        "at the same phase of the hunting period, lcm(z1, z2)/z1 pinion revolutions (the same pinion and "
        "gear teeth in mesh): what the two records share, the specimen's manufacturing errors and its "
        "runout, cancels in TSA − TSA_base, and the crack is what changed. No other run's data enters a "
        "row: the baseline of a held-out specimen comes from its own healthy record only.",
        "",
        _table(["column", "unit", "meaning"],
               [(f"`{n}`", BASELINE_FEATURE_UNITS[n], BASELINE_FEATURE_DESCRIPTIONS[n])
                for n in BASELINE_FEATURE_UNITS if not n.startswith("delta_")]
               + [("`delta_<f>`", "unit of `<f>`", f"`<f>` minus its value on the phase-matched baseline window, "
                   f"for each feature above ({len(changes)} columns)")]),
        "",
    ]


def dataset_card(features: pd.DataFrame, windows: pd.DataFrame, runs: pd.DataFrame,
                 config: dict[str, Any], channel_units: dict[str, str], sizes: dict[str, int],
                 findings: str) -> str:
    """The dataset card (``README.md``): content, what the benchmark found, columns and units,
    parameters, how it was made.

    ``windows`` needs ``speed_rpm`` and ``samples``; ``sizes`` gives the bytes of the
    ``features``, ``windows`` and ``runs`` files; ``findings`` is :func:`benchmark_findings`.
    """
    from gearlib.signals.features import FEATURE_NAMES, FEATURE_UNITS
    from gearlib.signals.sensor import describe, sensor_config

    ds, grid, feat, spec = config["dataset"], config["grid"], config["features"], config["specimens"]
    variants = config["variant_sections"]
    g = config["gear_pair"]
    channels = list(dict.fromkeys(features["channel"]))
    label_rows = [(index, name, q) for q, (index, name) in labels(grid["crack_depth_mm"]).items()]
    lengths = windows.groupby("speed_rpm")["samples"].first().map(len)
    shaft_rows = [(f"`{f}`", config["pinion_shaft"][f], config["gear_shaft"][f]) for f in config["pinion_shaft"]]
    versions = package_versions()
    config_yaml = yaml.safe_dump(config, sort_keys=False, allow_unicode=True)
    n_runs = len(runs)
    parts = [
        f"# {ds['title']}",
        "",
        f"`{ds['name']}` — made by gearlib {__version__}. Licence: **{ds['license']}**.",
        "",
        "Vibration of a spur pinion/gear pair with a crack at the pitch circle of one pinion "
        "tooth, simulated with a 12-degree-of-freedom gear-rotor-bearing model "
        "(bending-torsion coupling, backlash, time-varying mesh stiffness by the potential energy "
        "method, explicit Runge-Kutta integration). All signals are simulated; none is measured.",
        "",
        "## Content",
        "",
        _table(["file", "rows", "size", "what"], [
            ("`features.parquet`", len(features), _size(sizes["features"]),
             "condition indicators, one row per window × channel × noise level"),
            ("`windows.parquet`", len(windows), _size(sizes["windows"]),
             "the noisy windows themselves (same rows and keys as the features)"),
            ("`runs.parquet`", n_runs, _size(sizes["runs"]),
             "one row per run: variant, grid point, specimen, its drawn physical variation"),
            ("`datapackage.json`", "", "", "Frictionless Data Package: schemas and sha256 of every file"),
            ("`croissant.json`", "", "", "Croissant 1.0 metadata (MLCommons): files with sha256, record sets, fields"),
        ]),
        "",
        f"{n_runs} runs = {len(variants)} variant(s) ({', '.join(f'`{v}`' for v in variants)}) × "
        f"{len(grid['crack_depth_mm'])} crack depths × {len(grid['input_torque_Nm'])} "
        f"input torques × {len(grid['speed_rpm'])} speeds × {spec['count']} specimens; "
        f"{feat['windows_per_run']} windows per run, {len(channels)} channels, "
        f"{len(feat['snr_db'])} noise levels.",
        "",
        _table(["grid axis", "values"], [
            ("crack depth q [mm]", ", ".join(str(v) for v in grid["crack_depth_mm"])),
            ("input torque T_p [N·m]", ", ".join(str(v) for v in grid["input_torque_Nm"])),
            ("load torque T_e = T_p z2/z1 [N·m]",
             ", ".join(f"{v * g['teeth_gear'] / g['teeth_pinion']:g}" for v in grid["input_torque_Nm"])),
            ("pinion speed n_p [rpm]", ", ".join(str(v) for v in grid["speed_rpm"])),
            ("SNR of the sensor noise [dB]", ", ".join(str(v) for v in feat["snr_db"])),
        ]),
        "",
        "Read it with any Parquet reader, e.g. `pandas.read_parquet(\"features.parquet\")`, "
        "`polars.read_parquet(...)`, `duckdb.sql(\"SELECT * FROM 'features.parquet'\")`. Units of "
        "every column are also stored in each file's Parquet schema metadata (key `gearlib_units`, "
        "JSON), with the full configuration and package versions under `gearlib`.",
        "",
        findings,
        "## Columns",
        "",
        "Key columns (the same in `features.parquet` and `windows.parquet`; a row is identified by "
        "`run_id, window_id, channel, snr_db`):",
        "",
        _table(["column", "unit", "meaning"], [(f"`{k}`", KEY_UNITS[k] or "—", KEY_DESCRIPTIONS[k]) for k in KEY_UNITS]),
        "",
        "Features (unit `1` = dimensionless; `[x]` = the unit of the row's channel, listed under "
        "Channels below, and `[x]^2` its square):",
        "",
        _table(["column", "unit"], [(f"`{n}`", FEATURE_UNITS[n]) for n in FEATURE_NAMES]),
        "",
        *_baseline_card_section(features, variants),
        "`windows.parquet` adds `start_sample` (first sample of the window in the run's record), "
        "`start_time_s` [s] (its simulation time), `fs_hz` [Hz] and `samples`: the window as a "
        f"list of {ds['window_dtype']} values in the channel's unit. The features were computed "
        f"from exactly these {ds['window_dtype']} values, so they can be recomputed from the windows.",
        "",
        "`runs.parquet`: " + ", ".join(f"`{c}`" + (f" [{u}]" if (u := run_units(runs).get(c)) else "")
                                       for c in runs.columns) + ". Columns `factor_<shaft>_<element>` "
        "are the drawn multipliers [1] of each shaft and bearing stiffness and damping.",
        "",
        "## Channels",
        "",
        _table(["channel", "unit", "meaning"],
               [(f"`{c}`", channel_units.get(c, "?"), channel_description(c)) for c in channels]),
        "",
        "Disks 1..6: bearing/shaft stations 1 and 3 carry the pinion shaft with the pinion (2) "
        "between them; stations 4 and 6 carry the gear shaft with the gear (5). Transverse "
        "coordinates are along the line of action.",
        "",
        "## Gear, shaft and bearing parameters",
        "",
        _table(["gear pair", "value"], [(f"`{k}`", v) for k, v in g.items()]),
        "",
        f"Crack: on pinion tooth 0 at its pitch circle, crack angle alpha = "
        f"{config['crack']['angle_deg']}°, depth q as in the grid (reading of the crack's point g: "
        f"`{config['crack'].get('g_reading', 'n/a')}`). Mesh stiffness tabulated at "
        f"{config['stiffness']['positions_per_revolution']} pinion angles per revolution; load "
        "torque T_e = T_p z2 / z1 on the gear shaft.",
        "",
        f"Crack model (`stiffness.method`): **{config['stiffness'].get('method', 'pem')}**. "
        + _STIFFNESS_METHOD_NOTE[config["stiffness"].get("method", "pem")],
        "",
        _table(["disk", "mass [kg]", "inertia [kg·m²]"],
               [(i + 1, m, j) for i, (m, j) in enumerate(zip(config["disks"]["mass_kg"],
                                                              config["disks"]["inertia_kg_m2"]))]),
        "",
        _table(["shaft / bearing", "pinion shaft", "gear shaft"], shaft_rows),
        "",
        "## How the runs differ (variants and specimens)",
        "",
        "A specimen is one manufactured gear pair (gearlib.dynamics.variation): its gear errors and its "
        "shaft/bearing scatter are drawn once, from a seed derived from "
        f"`seed` = {config['seed']} and the specimen index only (numpy SeedSequence), so the same "
        "specimen runs at every crack depth, torque and speed: the crack grid is a growth history "
        "on each specimen. Specimen 0 is a draw like the others, not the nominal machine. Each "
        "specimen draws:",
        "",
        f"- every shaft and bearing stiffness multiplied by a log-normal factor (sigma "
        f"{spec['stiffness_scatter_rel']}), every damping by one of sigma {spec['damping_scatter_rel']} "
        "(the same in every variant);",
        "- its gear errors, which the variant sets (below).",
        "",
        f"Each run multiplies the input torque by a log-normal factor (sigma {spec['torque_scatter_rel']}), "
        "the load torque balancing it (T_e = T_p z2/z1); the torque and the sensor noise draws of a "
        "run do not depend on the variant.",
        "",
        _table(["variant (`variant`)", "what it is for", "gear errors (`errors` of config/variants/<variant>.yaml)"],
               [(f"`{name}`", sections.get("purpose", ""), errors_description(sections["errors"]))
                for name, sections in variants.items()]),
        "",
        "The drawn values of every run are in `runs.parquet`. The windows are not independent "
        "measurements of one machine: within a run they share one realisation, and the runs of a "
        "specimen share its errors and scatter.",
        "",
        "## How the windows were cut",
        "",
        f"Each run starts from static equilibrium; its first {config['simulation']['transient_s']} s, "
        "rounded up to whole pinion revolutions, are discarded. It is then recorded (low-pass "
        f"filtered against aliasing by gearlib.dynamics.simulate) at {config['simulation']['fs_hz']} Hz for {feat['windows_per_run']} × "
        f"{feat['revolutions_per_window']} pinion revolution(s). The record is cut into "
        f"{feat['windows_per_run']} consecutive, non-overlapping windows of "
        f"{feat['revolutions_per_window']} whole pinion revolution(s): window k starts at sample "
        "round(k R N_rev) and holds round(R N_rev) samples, N_rev = fs · 60 / n_p samples per "
        "revolution (boundaries off by at most half a sample). As the discarded start is a whole "
        "number of revolutions, every window starts at pinion angle 0, with tooth 0 (the cracked "
        "tooth) entering contact, and holds each tooth's meshing the same number of times. "
        "Window lengths by speed: "
        + ", ".join(f"{speed:g} rpm: {n} samples" for speed, n in lengths.items()) + ".",
        "",
        "Sensor noise: for every run, channel and SNR, white Gaussian noise of variance "
        "var(x) / 10^(SNR/10) is added to the recorded channel x, var(x) taken over the samples the "
        "windows cover (one noise floor per run and channel), each with its own seed from the "
        "configuration's seed; then the windows are cut and stored as "
        f"{ds['window_dtype']}. Every noise level is a finite SNR; there is no noise-free copy "
        "(the simulation can be rerun to get one).",
        "",
        "Sensor path (gearlib.signals.sensor) of each variant: "
        + " ".join(f"`{name}`: {describe(sensor_config(sections))}." for name, sections in variants.items()),
        "",
        "## Labels",
        "",
        "`label` is the crack-depth class in ascending order of depth; `crack_depth_mm` gives the "
        "depth itself for regression or a healthy/cracked split (`crack_depth_mm > 0`).",
        "",
        _table(["label", "label_name", "crack depth [mm]"], label_rows),
        "",
        "## Recommended splits",
        "",
        "Windows of one run share that run's physical variation: never put windows of one run "
        "on both sides of a split, or a model learns to recognise runs rather than cracks.",
        "",
        "- **by run**: group k-fold with `run_id` as the group (stratified by `label`), within "
        "one `variant`;",
        "- **by specimen**: `specimen` as the group, the analogue of a new gearbox (its errors "
        "appear in training at no crack depth);",
        "- **leave one load out**: train on two input torques, test on the third (`input_torque_Nm`);",
        "- **leave one speed out**: the same with `speed_rpm`;",
        "- **noise robustness**: train at the highest SNR, test at every SNR, with the folds above.",
        "",
        "A random split over windows leaks and overstates scores.",
        "",
        "## Licence",
        "",
        f"{ds['license']}: Creative Commons Attribution 4.0 International "
        "(https://creativecommons.org/licenses/by/4.0/). Use, share and adapt with attribution.",
        "",
        "## How to cite",
        "",
        f"> gearlib contributors. *{ds['title']}* (dataset `{ds['name']}`), made with gearlib "
        f"{__version__}. {ds['license']}.",
        "",
        "and the source paper of the model (a 12-degree-of-freedom gear-rotor-bearing model of a "
        "spur pinion/gear pair with a pitch-circle crack; see the gearlib README).",
        "",
        "## How to rebuild",
        "",
        "From a gearlib checkout at version " + __version__ + ", with the configuration below saved as "
        "`my.yaml`:",
        "",
        "```bash",
        "pip install -e . && snakemake --cores 2 data/dataset/datapackage.json --configfile my.yaml",
        "```",
        "",
        "The same configuration, seed and package versions give the same bytes.",
        "",
        _table(["package", "version"], list(versions.items())),
        "",
        "Configuration:",
        "",
        "```yaml",
        config_yaml.rstrip(),
        "```",
        "",
    ]
    return "\n".join(parts)


def _simulated(simulation_config: dict[str, Any], stiffness_table: pd.DataFrame, crack_depth_mm: float,
               runs: Sequence[tuple[float, float, int]], signal_paths: Sequence[str | Path], threads: int,
               baseline: bool = False):
    """Simulate ``runs`` (T_p, speed, specimen) and write each signals file: yields ``(run id, path)``."""
    from gearlib.dynamics.simulate import SimulationDiverged
    from gearlib.dynamics.variation import simulate_runs
    from gearlib.signals.sensor import sensor_config

    f, fs = simulation_config["features"], simulation_config["simulation"]["fs_hz"]
    tacho = sensor_config(simulation_config).tachometer
    full = [(crack_depth_mm, float(T), float(n), int(r),
             recorded_duration_s(fs, float(n), f["revolutions_per_window"], f["windows_per_run"], tacho), baseline)
            for T, n, r in runs]
    results = simulate_runs(simulation_config, stiffness_table, full, threads)
    variant = simulation_config["variant"]
    for run, signals_path in zip(full, signal_paths, strict=True):
        rid = baseline_id(variant, *run[1:4]) if baseline else run_id(variant, *run[:4])
        try:
            signals, metadata = next(results)
        except SimulationDiverged as err:
            raise SimulationDiverged(f"run {rid}: {err}") from err
        write_parquet(signals, signals_path, metadata=metadata, units={c: channel_unit(c) for c in signals.columns})
        yield rid, signals_path


def write_runs(simulation_config: dict[str, Any], features_config: dict[str, Any], stiffness_table: pd.DataFrame,
               crack_depth_mm: float, runs: Sequence[tuple[float, float, int]], signal_paths: Sequence[str | Path],
               feature_paths: Sequence[str | Path], window_paths: Sequence[str | Path], threads: int = 1,
               baseline_paths: Sequence[str | Path] | None = None):
    """Simulate runs of one crack depth and write each one's signals, features and windows files.

    The workflow's job: the runs are integrated ``threads`` at a time
    (:func:`gearlib.dynamics.variation.simulate_runs`); each run's features and windows come from its
    written signals file (:func:`write_run_tables`), as they would in a separate job.

    Parameters
    ----------
    simulation_config : dict
        A variant's configuration: the physics sections, ``seed``, ``specimens``, ``errors``,
        ``variant`` and ``features`` (recorded whole in each
        signals file's metadata, so nothing else belongs in it).
    features_config : dict
        ``gear_pair``, ``seed``, ``features`` and ``dataset.window_dtype``.
    stiffness_table : DataFrame
        Mesh stiffness over one pinion revolution at ``crack_depth_mm`` [mm].
    runs : sequence of (float, float, int)
        Nominal input torque T_p [N·m], speed [rpm] and specimen of each run.
    signal_paths, feature_paths, window_paths : sequence of path
        The three files of each run, in the order of ``runs``.
    threads : int
        Runs integrated at once.
    baseline_paths : sequence of path, optional
        The baseline record of each run's specimen and operating point (:func:`write_baselines`),
        in the order of ``runs``: the runs get the baseline-relative features.

    Yields
    ------
    (str, int)
        Each run's :func:`run_id` and feature rows, once its files are written.

    Raises
    ------
    gearlib.dynamics.simulate.SimulationDiverged
        If a run blows up; the message names the run.
    """
    if not len(runs) == len(signal_paths) == len(feature_paths) == len(window_paths) \
            or (baseline_paths is not None and len(baseline_paths) != len(runs)):
        raise ValueError(f"{len(runs)} runs need as many signal, feature, window (and baseline) paths")
    baselines = baseline_paths if baseline_paths is not None else [None] * len(runs)
    written = _simulated(simulation_config, stiffness_table, crack_depth_mm, runs, signal_paths, threads)
    for (rid, signals_path), features_path, windows_path, baseline_path in zip(written, feature_paths, window_paths,
                                                                               baselines):
        yield rid, write_run_tables(signals_path, features_path, windows_path, features_config, baseline_path)


def write_baselines(simulation_config: dict[str, Any], features_config: dict[str, Any], stiffness_table: pd.DataFrame,
                    runs: Sequence[tuple[float, float, int]], signal_paths: Sequence[str | Path],
                    record_paths: Sequence[str | Path], threads: int = 1):
    """Simulate the baseline record of each specimen and operating point, and write its signals
    and its :func:`baseline_record`.

    A baseline is a healthy run (``stiffness_table`` must be the healthy one) of its own, as a
    monitoring system records a gearbox before it watches it: the specimen's errors and scatter,
    but its own torque draw and sensor noise (:data:`gearlib.core.seeds.BASELINE_KEY`). It is never
    a row of the published tables. Arguments as :func:`write_runs` (``record_paths`` in place of
    the features and windows files); yields each record's :func:`baseline_id` and rows.
    """
    if not len(runs) == len(signal_paths) == len(record_paths):
        raise ValueError(f"{len(runs)} baseline runs need as many signal and record paths")
    for (rid, signals_path), record_path in zip(
            _simulated(simulation_config, stiffness_table, 0.0, runs, signal_paths, threads, baseline=True),
            record_paths):
        meta = read_metadata(signals_path)
        record = baseline_record(pd.read_parquet(signals_path), meta["run"], features_config)
        provenance = {"run": meta["run"], "variation": meta["variation"],
                      "applied_input_torque_Nm": meta["input_torque_Nm"],
                      "channel_units": {c: u for c, u in read_units(signals_path).items() if c != "time_s"}}
        write_parquet(record, record_path, metadata=provenance, units=baseline_record_units())
        yield rid, len(record)


def baseline_record_units() -> dict[str, str]:
    """Units of a baseline record's columns (:func:`baseline_record`)."""
    from gearlib.signals.features import FEATURE_UNITS

    return {**BASELINE_RECORD_UNITS, **FEATURE_UNITS}
