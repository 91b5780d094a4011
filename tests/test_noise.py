"""Tests of gearlib.signals.noise: sensor noise at a signal-to-noise ratio and its random streams."""

import math

import numpy as np
import pytest

from gearlib.core.parameters import ParameterError
from gearlib.core.seeds import noise_rng
from gearlib.signals.noise import add_sensor_noise, noise_std


def test_noise_reaches_the_requested_snr():
    rng = np.random.default_rng(1)
    x = 3.0 + np.sin(np.linspace(0, 400 * np.pi, 200_000))  # variance 0.5, large mean
    for snr in (30.0, 10.0, 0.0):
        noise = rng.normal(0.0, noise_std(x, snr), x.size)
        measured = 10 * math.log10(np.var(x) / np.var(noise))
        # the sample variance of 2e5 normals has a relative std of 0.3 %, i.e. 0.014 dB
        assert measured == pytest.approx(snr, abs=0.1)


def test_noise_std_refuses_constant_signal():
    with pytest.raises(ParameterError, match="constant"):
        noise_std(np.ones(100), 20.0)


def test_noise_streams_are_deterministic_and_distinct():
    run = {"crack_depth_mm": 0.3, "input_torque_Nm": 40.0, "speed_rpm": 1000.0, "specimen": 1}
    draw = lambda r, ch, snr, seed=7: noise_rng(seed, r, ch, snr).normal(size=8)  # noqa: E731
    np.testing.assert_array_equal(draw(run, "acc_y2", 20.0), draw(run, "acc_y2", 20.0))
    others = [draw(run, "acc_y3", 20.0), draw(run, "acc_y2", 10.0), draw({**run, "specimen": 2}, "acc_y2", 20.0),
              draw({**run, "crack_depth_mm": 0.5}, "acc_y2", 20.0), draw(run, "acc_y2", 20.0, seed=8)]
    for other in others:
        assert not np.allclose(draw(run, "acc_y2", 20.0), other)


def test_add_sensor_noise_is_the_run_channel_and_level_stream():
    run = {"crack_depth_mm": 0.3, "input_torque_Nm": 40.0, "speed_rpm": 1000.0, "specimen": 1}
    clean = np.sin(np.linspace(0, 40 * np.pi, 4000))
    noisy = add_sensor_noise(clean, 7, run, "acc_y2", 20.0)
    expected = noise_rng(7, run, "acc_y2", 20.0).normal(0.0, noise_std(clean, 20.0), size=clean.size)
    np.testing.assert_array_equal(noisy, clean + expected)
    assert not np.allclose(add_sensor_noise(clean, 7, {**run, "baseline": True}, "acc_y2", 20.0), noisy)
