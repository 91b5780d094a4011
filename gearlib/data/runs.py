"""One run's tables: its identifiers and labels, its noisy windows and their features, its baseline record.

A run is one simulation of one specimen (a manufactured gear pair, :mod:`gearlib.dynamics.variation`) of
one dataset variant at one grid point (its fault: the pitch crack's depth q, or a tooth fault of the
``faults`` section at a severity; input torque T_p, speed n_p). Its recorded signals
are cut into consecutive windows of whole pinion revolutions (:mod:`gearlib.signals.windows`); each
channel receives sensor noise at every level of the variant's noise model (an SNR, or a sensor's
floor in physical units, :mod:`gearlib.signals.noise`), then the converter's quantisation where one is configured
(:mod:`gearlib.signals.adc`); the condition indicators of :mod:`gearlib.signals.features` are computed
on every noisy window.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np
import pandas as pd

from gearlib.core.channels import DRIVE_CHANNELS, NOT_VIBRATION
from gearlib.core.io import read_metadata, read_units, write_parquet
from gearlib.core.parameters import ParameterError
from gearlib.data.schema import WINDOW_UNITS, feature_units, record_units, window_write_options
from gearlib.dynamics.profile_points import CONSTANT, ProfilePoint, revolution_times_s
from gearlib.dynamics.record import full_record
from gearlib.physics.faults import FAULT_CLASSES, HEALTHY, PITCH_CRACK, FaultCase, run_fault
from gearlib.signals.adc import clipped_quantise, quantise
from gearlib.signals.features import (BASELINE_FEATURE_NAMES, FEATURE_NAMES, baseline_reference, baseline_window,
                                      compute_features)
from gearlib.signals.noise import add_sensor_noise, noise_model
from gearlib.signals.records import average_ladder, averaged_baseline, averaged_features, reference_at
from gearlib.sensors.path import sensor_config
from gearlib.signals.tacho_pulses import pulse_times_s
from gearlib.signals.windows import hunting_phase, tacho_windows, window_speed_rpm, window_starts


def run_id(variant: str, crack_depth_mm: float, input_torque_Nm: float, speed_rpm: float, specimen: int,
           case: str | None = None, profile: str | None = None) -> str:
    """Identifier of a run, e.g. ``realistic-q0.3-T40.0-n1000.0-s2``; a run of a fault ``case`` of the
    ``faults`` section (its :class:`gearlib.physics.faults.FaultCase` name) in place of the crack depth,
    ``realistic-tip_chip_0.6mm-T40.0-n1000.0-s2``; a run at the profile point ``profile`` of
    ``grid.profiles`` its name in place of the speed, ``realistic-q0.3-T40.0-ramp-s2``."""
    fault = case if case is not None else f"q{crack_depth_mm}"
    return f"{variant}-{fault}-T{input_torque_Nm}-{_speed_part(speed_rpm, profile)}-s{int(specimen)}"


def baseline_id(variant: str, input_torque_Nm: float, speed_rpm: float, specimen: int,
                profile: str | None = None) -> str:
    """Identifier of a baseline record, e.g. ``realistic-baseline-T40.0-n1000.0-s2`` (at a profile point
    ``realistic-baseline-T40.0-ramp-s2``)."""
    return f"{variant}-baseline-T{input_torque_Nm}-{_speed_part(speed_rpm, profile)}-s{int(specimen)}"


def _speed_part(speed_rpm: float, profile: str | None) -> str:
    return f"n{speed_rpm}" if profile is None else profile


def run_key(run: dict[str, Any]) -> str:
    """:func:`run_id` of a run's metadata (``variant``, grid point, ``specimen``, its fault ``case`` and
    ``profile`` if any), or :func:`baseline_id` for a baseline record (``baseline: true``)."""
    if run.get("baseline"):
        return baseline_id(run["variant"], run["input_torque_Nm"], run["speed_rpm"], run["specimen"],
                           run.get("profile"))
    return run_id(run["variant"], run["crack_depth_mm"], run["input_torque_Nm"], run["speed_rpm"], run["specimen"],
                  run.get("case"), run.get("profile"))


def profile_of(run: dict[str, Any]) -> str:
    """A run's ``profile``: its profile point's name, or ``constant`` (:data:`gearlib.dynamics.profile_points.CONSTANT`)."""
    return str(run.get("profile", CONSTANT))


def fault_of(run: dict[str, Any]) -> dict[str, Any]:
    """The ``fault``, ``severity`` and ``severity_unit`` of a run's metadata; a run that does not give them is
    the pitch crack's of its ``crack_depth_mm`` (:func:`gearlib.physics.faults.run_fault`)."""
    if "fault" in run:
        return {"fault": str(run["fault"]), "severity": float(run["severity"]), "severity_unit": str(run["severity_unit"])}
    return run_fault(float(run["crack_depth_mm"]))


def labels(crack_depths_mm: Iterable[float], cases: Iterable[FaultCase] = ()) -> dict[tuple[str, float], tuple[int, str]]:
    """Class index and name of each (fault, severity) of a grid: healthy (index 0), the pitch crack's depths
    q [mm] ascending (``crack_<q>mm``), then the tooth faults of ``cases`` in the order of
    :data:`gearlib.physics.faults.FAULT_CLASSES`, each type's severities ascending (named by the case,
    ``tip_chip_0.6mm``)."""
    classes = [((HEALTHY, 0.0), "healthy")]
    classes += [((PITCH_CRACK, q), f"crack_{q}mm") for q in sorted(set(float(q) for q in crack_depths_mm)) if q > 0]
    classes += [((c.fault, c.severity), c.name)
                for c in sorted(set(cases), key=lambda c: (FAULT_CLASSES.index(c.fault), c.severity))]
    return {key: (index, name) for index, (key, name) in enumerate(classes)}


def check_classes(keys: Iterable[tuple[str, float]], classes: dict) -> None:
    """Every (fault, severity) of ``keys`` is one of the grid's ``classes`` (:func:`labels`), or ParameterError."""
    unknown = sorted(set(keys) - set(classes))
    if unknown:
        raise ParameterError(f"runs of (fault, severity) {unknown} are not classes of the grid: {list(classes)}")


def with_labels(df: pd.DataFrame, crack_depths_mm: Iterable[float], cases: Iterable[FaultCase] = ()) -> pd.DataFrame:
    """``df`` with ``label`` and ``label_name`` (see :func:`labels`, from its ``fault`` and ``severity``)
    inserted after ``channel``."""
    classes = labels(crack_depths_mm, cases)
    keys = list(zip(df["fault"], df["severity"].astype(float)))
    check_classes(keys, classes)
    out = df.copy()
    at = out.columns.get_loc("channel") + 1
    out.insert(at, "label", pd.Series([classes[k][0] for k in keys], index=out.index, dtype="int32"))
    out.insert(at + 1, "label_name", pd.Series([classes[k][1] for k in keys], index=out.index, dtype=str))
    return out


# ---- one run -----------------------------------------------------------------------------------

def _noisy_record(signals: pd.DataFrame, run: dict[str, Any], config: dict[str, Any],
                  channels: Sequence[str] | None):
    """A run's record with its sensor noise: the cuts of its published windows and of the
    record-level averages, and each noise level's and channel's noisy record.

    Returns ``(windows, ladder, pulses, noisy)``: the windows' ``(starts, stops, pulses)`` (from
    tacho pulse to tacho pulse, else at the exact revolution boundaries of the constant speed, or
    at a profile point from pulse to pulse of an ideal encoder on the nominal angle,
    :func:`gearlib.dynamics.profile_points.revolution_times_s`), the
    averaged revolutions N (:func:`gearlib.signals.records.average_ladder`), the record's tacho (or
    ideal encoder) pulse times (or ``None``), and an iterator of ``(noise_level, channel, noisy record, clipped)`` at
    the stored precision (``dataset.window_dtype``; the windows' span only, for a channel not in
    ``features.record_channels``), ``clipped`` marking the samples the converter held at its rails
    (``sensor.adc.overrange: clip``; none clipped otherwise). An SNR's noise is set by the span the published windows cover
    (:func:`gearlib.signals.noise.add_sensor_noise`); every sample of the record gets its own draw.
    """
    feat_cfg = config["features"]
    dtype = np.dtype(config["dataset"]["window_dtype"])
    fs = float(run["fs_hz"])
    speed = float(run["speed_rpm"])
    sensor = sensor_config(config)
    channels = ([c for c in signals.columns if c not in NOT_VIBRATION] if channels is None
                else list(channels))
    revolutions, count = feat_cfg["revolutions_per_window"], feat_cfg["windows_per_run"]
    if sensor.tachometer or "profile" in run:
        pulses = (pulse_times_s(signals["tacho"].to_numpy(), fs) if sensor.tachometer
                  else encoder_pulses_s(signals["time_s"].to_numpy(), run))
        windows = tacho_windows(pulses, len(signals), fs, revolutions, count)
    else:
        pulses = None
        starts, length = window_starts(len(signals), fs, speed, revolutions, count)
        windows = (starts, starts + length, [None] * len(starts))
    adc = sensor.adc.full_scale if sensor.adc else {}
    missing = sorted(set(adc) - set(channels))
    if missing:
        raise ParameterError(f"sensor.adc.range names channels {missing} the run does not have; it has {channels}")
    span = int(windows[1][-1])
    noise = noise_model(config)

    def noisy():
        for level in noise.levels:
            for channel in channels:
                # beyond the windows only the record-level table reads a record
                stop = None if channel in feat_cfg["record_channels"] else span
                clean = signals[channel].to_numpy(dtype=float)[:stop]
                record = add_sensor_noise(clean, config["seed"], run, channel, level, noise, span=span)
                clipped = np.zeros(record.size, dtype=bool)
                if channel in adc and sensor.adc.overrange == "clip":
                    record, clipped = clipped_quantise(record, sensor.adc.bits, adc[channel])
                elif channel in adc:
                    record = quantise(record, sensor.adc.bits, adc[channel], channel)
                # Features are computed from the stored precision, so users recomputing them from
                # the published windows get the same numbers.
                yield level.label, channel, record.astype(dtype), clipped

    return windows, average_ladder(feat_cfg["record_revolutions"]), pulses, noisy()


def encoder_pulses_s(time_s: np.ndarray, run: dict[str, Any]) -> np.ndarray:
    """The pulses [s from the record's first sample] of an ideal once-per-revolution encoder on the nominal
    angle of a profile run's record (``time_s`` [s] from the start of the integration): where Phi(t)
    passes 2 pi k (:func:`gearlib.dynamics.profile_points.revolution_times_s`)."""
    profile = ProfilePoint(run["profile"], run["profile_parameters"]).speed_profile()
    return revolution_times_s(profile, float(time_s[0]), float(time_s[-1])) - float(time_s[0])


def run_tables(signals: pd.DataFrame, run: dict[str, Any], config: dict[str, Any],
               channels: Sequence[str] | None = None,
               baseline: pd.DataFrame | None = None) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """Windows, noise, features and record-level averages of one run.

    Parameters
    ----------
    signals : DataFrame
        The run's record: ``time_s`` and one column per channel
        (:func:`gearlib.dynamics.record.full_record`).
    run : dict
        ``variant``, ``crack_depth_mm``, ``input_torque_Nm`` (nominal), ``speed_rpm``, ``specimen`` and
        ``fs_hz`` [Hz] of the run; its ``fault``, ``severity`` and ``severity_unit``
        (:func:`gearlib.physics.faults.run_fault`, that of the pitch crack where absent), ``case`` for
        a tooth fault of the ``faults`` section, and ``profile`` and ``profile_parameters`` at a profile
        point of ``grid.profiles`` (``speed_rpm`` its n(0)).
    config : dict
        The configuration (``seed``, ``features``, ``sensor``, ``dataset.window_dtype``, ``gear_pair``).
    channels : sequence of str, optional
        Channels to use; default every column but ``time_s`` and ``tacho``.
    baseline : DataFrame, optional
        The baseline record of the run's specimen at its operating point (:func:`baseline_record`):
        adds ``baseline_id`` and the baseline-relative features
        (:data:`gearlib.signals.features.BASELINE_FEATURE_NAMES`), each window against the baseline's
        windows of the same noise level, channel and :func:`hunting_phase`, each record-level
        average against the baseline's average of as many revolutions.

    Returns
    -------
    features : DataFrame
        One row per window, channel and noise level: the key columns (but the labels, which
        depend on the whole grid and are added by :func:`gearlib.data.assembly.build_dataset`) and
        every feature. ``profile`` is ``constant`` or the profile point's name; ``window_speed_rpm``
        is ``speed_rpm`` at constant speed, else the window's mean speed over its revolutions between
        its pulses (:func:`gearlib.signals.windows.window_speed_rpm`), the speed the features' spectral
        lines are read at.
    windows : DataFrame
        The same rows with the noisy window itself (``samples``, a list of ``dataset.window_dtype``
        values) and its position in the record.
    records : DataFrame
        One row per channel of ``features.record_channels``, noise level and ``revolutions_averaged`` N
        (:func:`gearlib.signals.records.average_ladder`): the key columns (``window_id`` omitted),
        every feature of the synchronous average of the record's first N revolutions, and the
        average itself (``tsa``, ``dataset.window_dtype``).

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
    z1, z2 = gears["teeth_pinion"], gears["teeth_gear"]
    dtype = np.dtype(config["dataset"]["window_dtype"])
    names = FEATURE_NAMES
    extra = {}
    if baseline is not None:
        bid = baseline_id(run["variant"], run["input_torque_Nm"], speed, run["specimen"], run.get("profile"))
        found = set(baseline["run_id"])
        if found != {bid}:
            raise ParameterError(f"run {rid} needs the baseline record {bid}, got {sorted(found)}")
        groups = {key: [{**r, "tsa": np.asarray(r["tsa"])} for r in g.to_dict("records")]
                  for key, g in baseline.groupby(["noise_level", "channel"], sort=False)}
        names = FEATURE_NAMES + BASELINE_FEATURE_NAMES
        extra = {"baseline_id": bid}
    fault = fault_of(run)
    (starts, stops, pulses), ladder, record_pulses, noisy = _noisy_record(signals, run, config, channels)
    # the drive's channels, where recorded, go with each window as measured (no sensor noise is modelled for them)
    drive = {c: signals[c].to_numpy(dtype=dtype) for c in DRIVE_CHANNELS if c in signals.columns}
    feature_rows, window_rows, record_rows = [], [], []
    for level, channel, record, clipped in noisy:
        rest = {"variant": str(run["variant"]), **fault, "crack_depth_mm": float(run["crack_depth_mm"]),
                "input_torque_Nm": float(run["input_torque_Nm"]), "speed_rpm": speed, "profile": profile_of(run),
                "specimen": int(run["specimen"]), "noise_level": level, "channel": channel}
        rows = groups[(level, channel)] if baseline is not None else []
        window_refs = [r for r in rows if r["kind"] == "window"]
        for w, (start, end, window_pulses) in enumerate(zip(starts, stops, pulses)):
            reference = None
            if baseline is not None:
                phase = hunting_phase(w, config["features"]["revolutions_per_window"], z1, z2)
                reference = baseline_reference(window_refs, [r["hunting_phase"] == phase for r in window_refs])
            window = record[start:end]
            at_speed = _window_speed(run, window_pulses, end - start, fs)
            values = compute_features(window.astype(float), fs, at_speed, z1, z2, pulse_times_s=window_pulses,
                                      baseline=reference)
            at_rails = {"window_speed_rpm": at_speed, "adc_clipped_samples": int(np.count_nonzero(clipped[start:end]))}
            feature_rows.append({"run_id": rid, "window_id": w, **rest, **at_rails, **extra,
                                 **{name: float(values[name]) for name in names}})
            tacho = {} if window_pulses is None else {"tacho_pulses_s": window_pulses}
            window_rows.append({"run_id": rid, "window_id": w, **rest, **at_rails,
                                "start_sample": int(start), "start_time_s": float(time_s[start]), "fs_hz": fs,
                                **tacho, **{c: drive[c][start:end] for c in drive}, "samples": window})
        if channel not in config["features"]["record_channels"]:
            continue
        references = None
        if baseline is not None:
            references = {n: reference_at([r for r in rows if r["kind"] == "record" and r["revolutions_averaged"] == n])
                          for n in ladder}
        varying = "profile" in run
        for n, (values, tsa) in averaged_features(record, fs, speed, z1, z2, ladder, record_pulses,
                                                  references, varying).items():
            at_speed = window_speed_rpm(record_pulses, record.size, fs, n) if varying else speed
            record_rows.append({"run_id": rid, **rest, "revolutions_averaged": n, "window_speed_rpm": at_speed,
                                "adc_clipped_samples": int(np.count_nonzero(clipped)), **extra,
                                **{name: float(values[name]) for name in names}, "tsa": tsa.astype(dtype)})
    features = _typed(pd.DataFrame(feature_rows))
    windows = _typed(pd.DataFrame(window_rows))
    records = pd.DataFrame(record_rows).astype({"specimen": "int32", "revolutions_averaged": "int32"})
    return features, windows, records


def _window_speed(run: dict[str, Any], pulses: np.ndarray | None, n_samples: int, fs_hz: float) -> float:
    """The speed [rpm] a window's features read their spectral lines at: the run's ``speed_rpm`` at constant
    speed (so that no value changes), its revolutions' mean between its pulses at a profile point."""
    return window_speed_rpm(pulses, n_samples, fs_hz) if "profile" in run else float(run["speed_rpm"])


def baseline_record(signals: pd.DataFrame, run: dict[str, Any], config: dict[str, Any],
                    channels: Sequence[str] | None = None) -> pd.DataFrame:
    """The record a baseline run leaves for the monitored runs of its specimen.

    The baseline's record, cut, made noisy (and quantised) exactly as a monitored run's
    (:func:`run_tables`, with the baseline's own noise draws): its windows, each analysed by
    :func:`gearlib.signals.features.baseline_window` (``kind`` ``window``), and its record-level
    averages (``kind`` ``record``, :func:`gearlib.signals.records.averaged_baseline`, of the
    ``features.record_channels``). One row per
    noise level, channel and window or average, with ``run_id`` (:func:`baseline_id`),
    ``input_torque_Nm``, ``speed_rpm``, ``specimen``, ``noise_level``, ``channel``, ``kind``,
    ``window_id`` (0 for the averages), ``revolutions_averaged`` (the window's revolutions, or N),
    ``hunting_phase``, every indicator of :data:`gearlib.signals.features.FEATURE_NAMES`,
    ``difference_variance`` and ``tsa`` (list of float64 [x], ``features.samples_per_revolution``
    default grid).
    """
    if not run.get("baseline"):
        raise ParameterError(f"run {run_key(run)} is not a baseline record (its metadata lacks baseline: true)")
    gears = config["gear_pair"]
    z1, z2 = gears["teeth_pinion"], gears["teeth_gear"]
    revolutions = int(config["features"]["revolutions_per_window"])
    fs, speed = float(run["fs_hz"]), float(run["speed_rpm"])
    (starts, stops, pulses), ladder, record_pulses, noisy = _noisy_record(signals, run, config, channels)
    rows = []
    for level, channel, record, _ in noisy:
        keys = {"run_id": run_key(run), "input_torque_Nm": float(run["input_torque_Nm"]), "speed_rpm": speed,
                "specimen": int(run["specimen"]), "noise_level": level, "channel": channel}
        for w, (start, end, window_pulses) in enumerate(zip(starts, stops, pulses)):
            at_speed = _window_speed(run, window_pulses, end - start, fs)
            values = baseline_window(record[start:end].astype(float), fs, at_speed, z1, z2, pulse_times_s=window_pulses)
            rows.append({**keys, "kind": "window", "window_id": w, "revolutions_averaged": revolutions,
                         "hunting_phase": int(hunting_phase(w, revolutions, z1, z2)),
                         **values, "tsa": np.asarray(values["tsa"], dtype=np.float64)})
        if channel not in config["features"]["record_channels"]:
            continue
        for n, values in averaged_baseline(record, fs, speed, z1, z2, ladder, record_pulses, "profile" in run).items():
            rows.append({**keys, "kind": "record", "window_id": 0, "revolutions_averaged": n, "hunting_phase": 0,
                         **values, "tsa": np.asarray(values["tsa"], dtype=np.float64)})
    return _typed(pd.DataFrame(rows)).astype({"revolutions_averaged": "int32"})


def write_run_tables(signals_path: str | Path, features_path: str | Path, windows_path: str | Path,
                     records_path: str | Path, config: dict[str, Any], baseline_path: str | Path | None = None) -> int:
    """Write one run's features, windows and records files from its signals file (see :func:`run_tables`).

    The signals file's metadata (written by the workflow's simulation rule) must hold ``run``,
    ``variation``, ``input_torque_Nm``, ``load_torque_Nm``, ``dt_s`` and ``record``
    (:func:`gearlib.dynamics.record.full_record` makes the record from the file); they are carried
    into the files' metadata, with the channels' units. ``baseline_path``: the baseline record of
    the run's specimen and operating point (:func:`gearlib.data.jobs.write_baselines`), for the
    baseline-relative features. Returns the number of feature rows.
    """
    meta = read_metadata(signals_path)
    baseline = pd.read_parquet(baseline_path) if baseline_path is not None else None
    features, windows, records = run_tables(read_record(signals_path), meta["run"], config, baseline=baseline)
    provenance = {
        "run": meta["run"],
        "variation": meta["variation"],
        "applied_input_torque_Nm": meta["input_torque_Nm"],
        "applied_load_torque_Nm": meta["load_torque_Nm"],
        "dt_s": meta["dt_s"],
        "record": {**meta["record"], "revolutions": int(config["features"]["record_revolutions"])},
        "channel_units": {c: u for c, u in read_units(signals_path).items() if c != "time_s"},
        "noise": config["noise"],
    }
    write_parquet(windows, windows_path, metadata=provenance, units=WINDOW_UNITS,
                  write_options=window_write_options(windows))
    write_parquet(features, features_path, metadata=provenance, units=feature_units())
    write_parquet(records, records_path, metadata=provenance, units=record_units(),
                  write_options=window_write_options(records))
    return len(features)


def read_record(signals_path: str | Path) -> pd.DataFrame:
    """A run's whole record from its signals file (:func:`gearlib.dynamics.record.full_record`)."""
    meta = read_metadata(signals_path)
    return full_record(pd.read_parquet(signals_path), meta["record"], float(meta["fs_hz"]))


def _typed(df: pd.DataFrame) -> pd.DataFrame:
    """Fix the integer key columns' width so every run's table has the same schema."""
    return df.astype({"window_id": "int32", "specimen": "int32"})

