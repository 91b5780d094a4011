"""One run's tables: its identifiers and labels, its noisy windows and their features, its baseline record.

A run is one simulation of one specimen (a manufactured gear pair, :mod:`gearlib.dynamics.variation`) of
one dataset variant at one grid point (crack depth q, input torque T_p, speed n_p). Its recorded signals
are cut into consecutive windows of whole pinion revolutions (:mod:`gearlib.signals.windows`); each
channel receives white Gaussian sensor noise at every configured signal-to-noise ratio
(:mod:`gearlib.signals.noise`), then the converter's quantisation where one is configured
(:mod:`gearlib.signals.adc`); the condition indicators of :mod:`gearlib.signals.features` are computed
on every noisy window.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np
import pandas as pd

from gearlib.core.io import read_metadata, read_units, write_parquet
from gearlib.core.parameters import ParameterError
from gearlib.data.schema import WINDOW_UNITS, feature_units, window_write_options
from gearlib.signals.adc import quantise
from gearlib.signals.features import (BASELINE_FEATURE_NAMES, FEATURE_NAMES, baseline_reference, baseline_window,
                                      compute_features)
from gearlib.signals.noise import add_sensor_noise
from gearlib.sensors.path import sensor_config
from gearlib.signals.tacho_pulses import pulse_times_s
from gearlib.signals.windows import hunting_phase, tacho_windows, window_starts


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


def labels(crack_depths_mm: Iterable[float]) -> dict[float, tuple[int, str]]:
    """Class index and name of each crack depth [mm]: ascending order, 0 mm is ``healthy``."""
    out = {}
    for index, q in enumerate(sorted(set(float(q) for q in crack_depths_mm))):
        out[q] = (index, "healthy" if q == 0.0 else f"crack_{q}mm")
    return out


def with_labels(df: pd.DataFrame, crack_depths_mm: Iterable[float]) -> pd.DataFrame:
    """``df`` with ``label`` and ``label_name`` (see :func:`labels`) inserted after ``channel``."""
    classes = labels(crack_depths_mm)
    out = df.copy()
    at = out.columns.get_loc("channel") + 1
    out.insert(at, "label", out["crack_depth_mm"].map(lambda q: classes[q][0]).astype("int32"))
    out.insert(at + 1, "label_name", out["crack_depth_mm"].map(lambda q: classes[q][1]).astype(str))
    return out


# ---- one run -----------------------------------------------------------------------------------

def _noisy_windows(signals: pd.DataFrame, run: dict[str, Any], config: dict[str, Any],
                   channels: Sequence[str] | None):
    """Each noise level's, channel's and window's noisy window of a run (see :func:`run_tables`):
    ``(snr_db, channel, window index, start sample, window, its tacho pulse times or None)``."""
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
            noisy = add_sensor_noise(clean, config["seed"], run, channel, snr)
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
        depend on the whole grid and are added by :func:`gearlib.data.assembly.build_dataset`) and
        every feature.
    windows : DataFrame
        The same rows with the noisy window itself (``samples``, a list of ``dataset.window_dtype``
        values) and its position in the record.

    Raises
    ------
    ParameterError
        From :func:`gearlib.signals.features.compute_features`, for a window it cannot analyse, or
        for a baseline of another specimen, operating point or variant.
    """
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
    the run's specimen and operating point (:func:`gearlib.data.jobs.write_baselines`), for the
    baseline-relative features. Returns the number of feature rows.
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

