"""Tests of gearlib.signals.windows: windows of whole revolutions and their hunting phase."""

import numpy as np
import pytest

from gearlib.core.parameters import ParameterError
from gearlib.signals.windows import hunting_phase, recorded_duration_s, window_starts

FS = 20000.0


def test_window_starts_whole_revolutions_integer_samples():
    starts, length = window_starts(10_000, FS, 1000.0, 1, 5)
    assert length == 1200  # 20 kHz * 60 / 1000 rpm
    np.testing.assert_array_equal(starts, [0, 1200, 2400, 3600, 4800])


def test_window_starts_fractional_revolution_does_not_drift():
    # 900 rpm at 20 kHz: 1333.33 samples per revolution.
    n_rev = FS * 60 / 900.0
    starts, length = window_starts(40_000, FS, 900.0, 2, 10)
    assert length == round(2 * n_rev)
    exact = np.arange(10) * 2 * n_rev
    assert np.max(np.abs(starts - exact)) <= 0.5
    assert np.all(np.diff(starts) >= length - 1)  # consecutive, at most one sample overlap from rounding


def test_window_starts_refuses_short_record():
    with pytest.raises(ParameterError, match="record holds"):
        window_starts(5000, FS, 1000.0, 1, 5)
    with pytest.raises(ParameterError, match="windows_per_run"):
        window_starts(5000, FS, 1000.0, 1, 0)


@pytest.mark.parametrize("speed", [600.0, 900.0, 1000.0, 1500.0, 2345.6])
def test_recorded_duration_holds_the_windows(speed):
    duration = recorded_duration_s(FS, speed, 2, 4)
    window_starts(int(duration * FS), FS, speed, 2, 4)

def test_hunting_phase_counts_revolutions_modulo_the_hunting_period():
    # 36/90 teeth: a 5-revolution hunting period
    assert hunting_phase([0, 4, 5, 7], 1, 36, 90).tolist() == [0, 4, 0, 2]
    assert hunting_phase([1, 3], 2, 36, 90).tolist() == [2, 1]
