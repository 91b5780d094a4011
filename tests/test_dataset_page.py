"""Tests of gearlib.report.dataset_page: the dataset page holds every figure and table and refuses
a feature table without the channel or a column it shows."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gearlib.report.dataset_page import DATASET_FIGURES, DATASET_TABLES, PROFILE_FIGURE, dataset_report, write_dataset_report
from report_helpers import check_page, synthetic_features, write_tiny_inputs


def test_dataset_report_holds_every_figure_and_table():
    features = synthetic_features()
    rep = dataset_report(features, {"kurtosis": "1", "rms": "m/s²", "fm4": "1"},
                                ["kurtosis", "rms", "fm4"], "acc_y2")
    page = rep.render()
    check_page(page, DATASET_FIGURES, DATASET_TABLES)
    assert "288 rows: 72 windows from 24 runs" in page


def test_dataset_report_rejects_missing_channel_and_column():
    features = synthetic_features()
    with pytest.raises(ValueError, match="channel 'acc_y9' is not in the feature table"):
        dataset_report(features, {}, ["kurtosis"], "acc_y9")
    with pytest.raises(ValueError, match="no column 'na4'"):
        dataset_report(features, {}, ["na4"], "acc_y2")


def test_dataset_report_from_files(tmp_path):
    p = write_tiny_inputs(tmp_path)
    out = write_dataset_report(tmp_path / "dataset.html", p["features"], "acc_y2",
                                      ["kurtosis", "rms", "fm4"])
    page = out.read_text(encoding="utf-8")
    check_page(page, DATASET_FIGURES, DATASET_TABLES)


def _ramp_record():
    """A synthetic profile run: acc_y2 = cos(36 Phi) under 600 -> 1500 rpm over 1 s, its tacho from Phi."""
    from gearlib.dynamics.speed_profile import ramp
    from gearlib.sensors.tachometer import tacho_voltage

    profile = ramp(600.0, 1500.0, 0.0, 1.0)
    t = np.arange(0.0, 1.0, 1 / 20000.0)
    phi = profile.angle_rad(t)
    signals = pd.DataFrame({"time_s": t, "acc_y2": np.cos(36 * phi), "tacho": tacho_voltage(phi),
                            "speed_rpm_actual": profile.speed_rpm(t)})
    meta = {"fs_hz": 20000.0, "teeth_pinion": 36,
            "run": {"variant": "realistic", "profile": "ramp", "input_torque_Nm": 40.0, "specimen": 0,
                    "profile_parameters": {"kind": "ramp", "speed_rpm": 600.0, "end_rpm": 1500.0, "start_s": 0.0,
                                           "ramp_s": 1.0}}}
    return signals, meta


def test_the_page_shows_a_profile_runs_record_and_keeps_profile_rows_out_of_the_speed_panels():
    """With a profile run: the profile figure and its caption; the trend panels stay the constant conditions
    (a profile row's speed_rpm is its n(0), 600 rpm here, which must not join the 600 rpm panels)."""
    features = synthetic_features().assign(profile="constant")
    ramp_rows = features[features["speed_rpm"] == 600.0].assign(profile="ramp", kurtosis=1e3,
                                                                 run_id=lambda d: d["run_id"] + "-ramp")
    rep = dataset_report(pd.concat([features, ramp_rows], ignore_index=True),
                         {"kurtosis": "1", "rms": "m/s²", "fm4": "1"}, ["kurtosis", "rms", "fm4"], "acc_y2",
                         _ramp_record())
    page = rep.render()
    check_page(page, DATASET_FIGURES + (PROFILE_FIGURE,), DATASET_TABLES)
    assert "stands at order z1 = 36" in page and "from its tacho pulses" in page
    alone = dataset_report(features, {"kurtosis": "1", "rms": "m/s²", "fm4": "1"}, ["kurtosis", "rms", "fm4"],
                           "acc_y2")
    # the figures of the crack-depth view are drawn from the same rows with and without the profile rows
    for name in ("feature_distributions", "feature_trends"):
        assert rep.figures[name] == alone.figures[name]
