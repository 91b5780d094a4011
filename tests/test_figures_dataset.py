"""Tests of gearlib.report.figures.dataset on a small synthetic feature table."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gearlib.report.figures import dataset as figures
from report_helpers import synthetic_features


def test_window_counts_count_windows_not_rows():
    df = synthetic_features()
    counts = figures.window_counts(df)
    # 2 runs × 3 windows per (condition, depth); channels and SNR levels are not counted again
    assert counts.shape == (4, 3)
    assert (counts.to_numpy() == 6).all()
    assert list(counts.columns) == ["0 healthy", "1 crack_0.7mm", "2 crack_1.1mm"]


def test_dataset_figures_have_labels_with_units():
    df = synthetic_features()
    view = df[(df["channel"] == "acc_y2") & (df["noise_level"] == "SNR 40 dB")]
    fig = figures.feature_distribution_figure(view, ["kurtosis", "rms", "fm4"],
                                              {"kurtosis": "1", "rms": "[x]", "fm4": "1"}, "m/s^2")
    assert [a.get_ylabel() for a in fig.axes if a.get_visible()] == \
        ["kurtosis [-]", "rms [m/s^2]", "fm4 [-]"]
    trend = figures.feature_trend_figure(view, ["kurtosis", "fm4"])
    assert len(trend.axes) == 4
    first = trend.axes[0].get_lines()[0]
    # divided by the healthy median: the q = 0 point is exactly 1
    assert first.get_xdata()[0] == 0.0 and first.get_ydata()[0] == pytest.approx(1.0)
    assert figures.counts_figure(df).axes[0].get_ylabel() == "windows [-]"


def _with_profile_rows(df):
    """The table with its 600 rpm rows repeated as the runs of a profile point ``ramp`` (n(0) = 600 rpm)."""
    ramp = df[df["speed_rpm"] == 600.0].assign(profile="ramp", run_id=lambda d: d["run_id"] + "-ramp")
    return pd.concat([df.assign(profile="constant"), ramp], ignore_index=True)


def test_window_counts_keep_a_profile_point_apart_from_the_constant_speed_of_its_n0():
    counts = figures.window_counts(_with_profile_rows(synthetic_features()))
    assert list(counts.index) == [(20.0, "600 rpm"), (20.0, "1000 rpm"), (20.0, "ramp"),
                                  (40.0, "600 rpm"), (40.0, "1000 rpm"), (40.0, "ramp")]
    assert (counts.to_numpy() == 6).all()
    assert figures.counts_figure(_with_profile_rows(synthetic_features())).axes[0].get_xticklabels()[2].get_text() \
        == "20 N·m\nramp"


def test_profile_spectra_figure_draws_both_domains():
    """Two panels: the frequency axis with the mesh band shaded, the order axis with z1 and 2 z1 marked."""
    f = pd.DataFrame({"frequency_Hz": np.linspace(0, 2000, 201), "amplitude": np.full(201, 1e-3)})
    o = pd.DataFrame({"order": np.linspace(0, 100, 201), "amplitude": np.full(201, 1e-3)})
    fig = figures.profile_spectra_figure(f, o, "m/s^2", (360.0, 900.0), 36, "a ramp")
    left, right = fig.axes
    assert left.get_xlabel() == "frequency [Hz]" and right.get_xlabel() == "shaft order [-]"
    assert [line.get_xdata()[0] for line in right.get_lines()[1:]] == [36, 72]
    band = left.patches[0]  # the shaded sweep of the mesh frequency
    assert (band.get_x(), band.get_x() + band.get_width()) == (360.0, 900.0)
