"""The published tables' columns: units and descriptions of every column, and the fields rendered from them.

Three tables are published (:data:`TABLES`): ``features`` and ``windows`` share the key
columns (:data:`KEY_UNITS`, :data:`KEY_DESCRIPTIONS`), ``runs`` holds one row per run with its
specimen's drawn variation. :func:`table_fields` joins a stored table's Parquet schema with these
units and descriptions; the three descriptions of the dataset (``datapackage.json``,
``croissant.json`` and the card's front matter, :mod:`gearlib.data.descriptors`) are rendered
from it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable

import numpy as np
import pandas as pd
import pyarrow as pa

from gearlib.core.channels import DRIVE_CHANNELS, channel_description, channel_unit
from gearlib.signals.features import (BASELINE_FEATURE_DESCRIPTIONS, BASELINE_FEATURE_UNITS, FEATURE_NAMES,
                                      FEATURE_UNITS)

#: Key columns shared by the features and the windows tables, with their units.
KEY_UNITS: dict[str, str] = {
    "run_id": "",
    "window_id": "1",
    "variant": "",
    "fault": "",
    "severity": "see severity_unit",
    "severity_unit": "",
    "crack_depth_mm": "mm",
    "input_torque_Nm": "N·m",
    "speed_rpm": "rpm",
    "profile": "",
    "window_speed_rpm": "rpm",
    "specimen": "1",
    "noise_level": "",
    "channel": "",
    "label": "1",
    "label_name": "",
    "adc_clipped_samples": "1",
}

KEY_DESCRIPTIONS: dict[str, str] = {
    "run_id": ("run identifier: variant, grid point and specimen (<variant>-q<mm>-T<N·m>-n<rpm>-s<specimen>; a tooth "
               "fault's run <variant>-<fault>_<severity><unit>-T<N·m>-n<rpm>-s<specimen>; at a profile point the "
               "point's name in place of n<rpm>, <variant>-q<mm>-T<N·m>-<profile>-s<specimen>)"),
    "window_id": "index of the window within its run (0 = earliest)",
    "variant": "dataset variant (config/variants/<variant>.yaml): which gear errors the specimens carry",
    "fault": ("the run's fault, on pinion tooth 0: healthy, pitch_crack (the crack at the pitch circle), tip_chip, "
              "spall, root_crack or missing_tooth (gearlib.physics.faults; the card gives each one's parameters)"),
    "severity": ("the fault's severity in the unit of severity_unit: 0 healthy; the crack depth q of pitch_crack; the "
                 "chip's radial depth from the tip circle; the spall's length up the profile; the root crack's depth; "
                 "1 for missing_tooth (one severity)"),
    "severity_unit": "unit of severity (mm, or empty for healthy and missing_tooth)",
    "crack_depth_mm": "crack depth q at the pinion's pitch circle (0 = no pitch crack: healthy, or another fault)",
    "input_torque_Nm": "nominal input torque T_p of the grid point (the run's drawn torque is in runs.parquet)",
    "speed_rpm": ("pinion speed n_p; at a profile point (profile not constant) the profile's n(0), its speed at the "
                  "start of the transient (the engine's convention; the row's own mean speed is window_speed_rpm)"),
    "profile": ("the run's speed: constant (the grid's constant speed speed_rpm), or the name of its profile point of "
                "grid.profiles, whose speed follows n(t) from n(0) = speed_rpm (the card lists each point's kind and "
                "parameters)"),
    "window_speed_rpm": ("mean pinion speed of the row's whole revolutions (in the records table: of the N averaged), "
                         "60 R / their duration between the pulses that bound them (the tacho's, or where the variant "
                         "has no tachometer an ideal encoder's at each whole revolution of the nominal angle); the "
                         "spectral features (mesh_amplitude, ser) are read at it. At constant speed it is speed_rpm "
                         "itself"),
    "specimen": "specimen (gear pair) index: the same specimen at every crack depth, torque and speed",
    "noise_level": ("sensor noise level, its model and unit in the label: 'SNR <x> dB' (white noise at that SNR "
                    "against the channel's variance) or 'floor <x> ug/rtHz' (sensor floors in physical units, labelled by "
                    "the accelerometers' density; the card gives every channel's noise)"),
    "channel": "signal channel (see the dataset card)",
    "label": ("class index of (fault, severity): 0 = healthy, the pitch crack's depths of the grid ascending, then "
              "each tooth fault's severities ascending (tip_chip, spall, root_crack, missing_tooth)"),
    "label_name": "class name: healthy, crack_<q>mm, or the tooth fault and its severity (tip_chip_<h>mm, missing_tooth)",
    "adc_clipped_samples": ("samples of the window (in the records table: of the channel's whole record at that noise "
                            "level) that the converter held at its rails (sensor.adc.overrange: clip, for a fault's "
                            "impacts beyond the range); 0 where none was, and for an unquantised channel"),
}


def feature_units() -> dict[str, str]:
    """Units of the features table's columns (keys, ``baseline_id``, then
    :data:`gearlib.signals.features.FEATURE_UNITS` and
    :data:`gearlib.signals.features.BASELINE_FEATURE_UNITS`)."""
    return {**KEY_UNITS, "baseline_id": "", **{name: FEATURE_UNITS[name] for name in FEATURE_NAMES},
            **BASELINE_FEATURE_UNITS}


BASELINE_RECORD_UNITS: dict[str, str] = {
    "run_id": "", "input_torque_Nm": "N·m", "speed_rpm": "rpm", "specimen": "1", "noise_level": "", "channel": "",
    "kind": "", "window_id": "1", "revolutions_averaged": "revolutions", "hunting_phase": "revolutions",
    "difference_variance": "[x]^2", "tsa": "[x]",
}
"""Units of a baseline record's columns besides the indicators ([x]: the channel's unit)."""


def record_units() -> dict[str, str]:
    """Units of the records table's columns: :func:`feature_units` without ``window_id``, with
    ``revolutions_averaged``."""
    units = {k: v for k, v in feature_units().items() if k != "window_id"}
    at = list(units).index("channel") + 1
    keys = list(units.items())
    return {**dict(keys[:at] + [("revolutions_averaged", "revolutions")] + keys[at:]),
            "tsa": "unit of the channel (see channel_units)"}


RECORD_DESCRIPTIONS: dict[str, str] = {
    "revolutions_averaged": "N: the row's indicators are those of the time-synchronous average of the run's first N "
                            "pinion revolutions (N = 1 is the run's first window); the sensor noise in it falls as 1/N "
                            "in variance",
    "tsa": "the time-synchronous average itself: one pinion revolution at 1024 equally spaced angles from angle 0 "
           "(the tacho pulse where there is one), in the channel's unit",
}


def baseline_record_units() -> dict[str, str]:
    """Units of a baseline record's columns (:func:`gearlib.data.runs.baseline_record`)."""
    return {**BASELINE_RECORD_UNITS, **FEATURE_UNITS}


def window_write_options(windows: pd.DataFrame) -> dict[str, Any]:
    """Parquet options for a table of signals (windows, records): no dictionary for the samples
    (``samples``, ``tsa``).

    Noisy samples are nearly all distinct, so a dictionary only adds an index to each value
    (about 6 instead of 4 bytes per float32).
    """
    return {"use_dictionary": [c for c in windows.columns if c not in ("samples", "tsa", *DRIVE_CHANNELS)]}


WINDOW_UNITS: dict[str, str] = {
    **KEY_UNITS,
    "start_sample": "1",
    "start_time_s": "s",
    "fs_hz": "Hz",
    "tacho_pulses_s": "s",
    **{c: channel_unit(c) for c in DRIVE_CHANNELS},
    "samples": "unit of the channel (see channel_units)",
}

WINDOW_DESCRIPTIONS: dict[str, str] = {
    "start_sample": "first sample of the window in the run's recorded signal",
    "start_time_s": "simulation time of the window's first sample",
    "fs_hz": "sampling rate",
    "tacho_pulses_s": "times of the pulses that bound the window's revolutions, from its first sample, with the "
                      "pulses before and after where recorded: the tacho's (sensor.tachometer), or at a profile point "
                      "without a tachometer an ideal encoder's at each whole revolution of the nominal angle; the TSA "
                      "is driven by them. Null for a constant-speed window without a tachometer (its revolutions are "
                      "the exact boundaries 60 fs_hz / speed_rpm samples apart from its first sample)",
    **{c: f"{channel_description(c)}, over the window's samples, as simulated (no sensor model): recorded at a profile "
          "point (grid.profiles), null at a constant speed and load" for c in DRIVE_CHANNELS},
}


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


def error_columns(errors: dict[str, Any]) -> dict[str, Any]:
    """The runs table's columns of a specimen's drawn errors (:meth:`gearlib.physics.gear_errors.PairErrors.summary`)."""
    out: dict[str, Any] = {"errors_model": str(errors["model"]), "errors_grade": int(errors["grade"] or 0)}
    for gear in _GEARS:
        out.update({f"{gear}_{name}": float(errors[f"{gear}_sizes_m"][name]) for name in _ERROR_SIZES})
        out.update({f"{gear}_{name}": np.asarray(errors[f"{gear}_{name}"], dtype=float) for name in _ERROR_LISTS})
    return out


def factor_column(key: str) -> str:
    """``pinion_shaft.bearing_stiffness_N_per_m`` -> ``factor_pinion_shaft_bearing_stiffness``."""
    shaft, field = key.split(".")
    return "factor_" + shaft + "_" + "_".join(field.split("_")[:2])


RUN_UNITS = {
    "run_id": "", "variant": "", "fault": "", "severity": "see severity_unit", "severity_unit": "", "crack_depth_mm": "mm",
    "input_torque_Nm": "N·m", "speed_rpm": "rpm", "profile": "", "specimen": "1",
    "applied_input_torque_Nm": "N·m", "applied_load_torque_Nm": "N·m", "errors_model": "", "errors_grade": "1",
    **{f"{gear}_{name}": "m" for gear in _GEARS for name in (*_ERROR_SIZES, *_ERROR_LISTS)},
    "static_error_rms_m": "m", "fs_hz": "Hz", "dt_s": "s", "record_revolutions": "revolutions", "record_method": "",
    "periodicity_error": "1",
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
    "record_revolutions": "whole pinion revolutions the run recorded after its transient (features.record_revolutions)",
    "record_method": "periodic: the steady-state period integrated once and repeated (exact to periodicity_error); "
                     "full: the whole record integrated (the period was not a whole number of samples, or did not "
                     "repeat to simulation.periodic_rtol, or the run is at a profile point: no period)",
    "periodicity_error": "largest difference over the channels between the record's last integrated revolution and "
                         "the one a period before, over the channel's standard deviation (NaN where not checked)",
}

TABLES: dict[str, str] = {
    "features": "condition indicators, one row per window, channel and noise level",
    "windows": "the noisy windows themselves, one row per window, channel and noise level",
    "runs": "one row per simulated run: variant, grid point (fault and severity, torque, speed), specimen and its drawn "
            "physical variation",
    "records": "condition indicators of the synchronous average of each run's first N revolutions, one row per "
               "run, channel, noise level and N",
}
"""The published tables (:data:`TABLE_PATHS`) and what one row is."""

PARTITION = "variant"
"""The column the large tables are partitioned by (hive folders ``variant=<name>/``)."""

TABLE_PATHS: dict[str, str] = {"features": "features", "windows": "windows", "runs": "runs.parquet",
                               "records": "records"}
"""Each table's path in the dataset folder: a folder partitioned by :data:`PARTITION` (one row per window or
average: they grow with the grid), or the one file of the runs."""

PRIMARY_KEYS: dict[str, list[str]] = {
    "features": ["run_id", "window_id", "channel", "noise_level"],
    "windows": ["run_id", "window_id", "channel", "noise_level"],
    "runs": ["run_id"],
    "records": ["run_id", "channel", "noise_level", "revolutions_averaged"],
}

LABEL = "label"
"""The classification target: the (fault, severity) class (``severity`` is the regression target)."""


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
    structure (:func:`gearlib.data.descriptors.table_schema`, :func:`gearlib.data.descriptors.croissant`,
    :func:`gearlib.data.descriptors.card_front_matter`) is built from these fields. A column without a
    description is an error, so none can go unexplained.
    """
    if table == "features":
        units = feature_units()
        descriptions = {**KEY_DESCRIPTIONS, "baseline_id": BASELINE_ID_DESCRIPTION,
                        **{n: f"condition indicator {n} of the window" for n in FEATURE_NAMES},
                        **{n: d + BASELINE_NULL for n, d in BASELINE_FEATURE_DESCRIPTIONS.items()}}
    elif table == "windows":
        units = WINDOW_UNITS
        descriptions = {**KEY_DESCRIPTIONS, **WINDOW_DESCRIPTIONS,
                        "samples": f"the noisy window ({config['dataset']['window_dtype']}), unit of the channel. Its "
                                   "length in samples is len(samples): equal within a constant-speed run without a "
                                   "tachometer; with pulses (tacho_pulses_s) the window runs from a few samples before "
                                   "its first pulse to a few after its last, so lengths differ by a sample or two at "
                                   "constant speed and follow the speed at a profile point (a revolution at 600 rpm "
                                   "holds 2000 samples at 20 kHz, at 1500 rpm 800)"}
    elif table == "records":
        units = record_units()
        descriptions = {**KEY_DESCRIPTIONS, **RECORD_DESCRIPTIONS, "baseline_id": BASELINE_ID_DESCRIPTION,
                        **{n: f"condition indicator {n} of the N-revolution synchronous average" for n in FEATURE_NAMES},
                        **{n: d + BASELINE_NULL for n, d in BASELINE_FEATURE_DESCRIPTIONS.items()}}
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

