"""Tachometer pulses and the tacho-driven TSA against closed forms of a known, varying speed."""

import numpy as np
import pytest

from gearlib.core.parameters import ParameterError
from gearlib.sensors import tachometer as tc
from gearlib.signals import condition_indicators as ci
from gearlib.signals import tacho_pulses as tp
from gearlib.signals.order_tracking import TACHO_MARGIN

FS = 20_000.0
NS = ci.SAMPLES_PER_REVOLUTION
ANGLE = 2 * np.pi * np.arange(NS) / NS  # shaft angle of each TSA sample after a pulse [rad]


def ramp(speed_rpm, rise_rel, duration_s, offset_samples=0.0):
    """A linear speed ramp from ``speed_rpm``, up by ``rise_rel`` over 0.3 s: times [s], angle
    phi(t) [rad] and the exact instants t_k where phi = 2 pi k (k = 1, 2, ...)."""
    f0 = speed_rpm / 60.0
    beta = rise_rel * f0 / 0.3  # d(speed)/dt [rev/s^2]
    t = np.arange(int(duration_s * FS)) / FS
    tau = t + offset_samples / FS
    phi = 2 * np.pi * (f0 * tau + 0.5 * beta * tau**2)
    k = np.arange(1, int(phi[-1] / (2 * np.pi)) + 1)
    exact = (-f0 + np.sqrt(f0**2 + 2 * beta * k)) / beta - offset_samples / FS
    return t, phi, exact


def order_waveform(phi):
    """A shaft-synchronous waveform: order 7 and the mesh order 36 of the pinion."""
    return np.cos(7 * phi) + 0.5 * np.cos(36 * phi + 0.4)


@pytest.mark.parametrize("speed_rpm", [600.0, 1000.0, 1500.0])
@pytest.mark.parametrize("offset", [0.0, 0.37])
def test_pulse_times_match_the_exact_crossings_of_a_speed_ramp(speed_rpm, offset):
    t, phi, exact = ramp(speed_rpm, 0.15, 0.42, offset)
    pulses = tp.pulse_times_s(tc.tacho_voltage(phi), FS, t[0])
    assert pulses.size == exact.size
    # measured: at most 0.0027, 0.0076, 0.017 sample periods at 600, 1000, 1500 rpm (the edge
    # spans fewer samples as the speed rises); 0.03 samples is 1.5 us at 20 kHz
    np.testing.assert_allclose(pulses, exact, rtol=0, atol=0.03 / FS)


def test_tacho_tsa_recovers_the_order_waveform_the_nominal_speed_tsa_smears():
    # the speed rises 15 % in 0.3 s; six revolutions between the pulses 1 .. 7
    t, phi, exact = ramp(1000.0, 0.15, 0.42)
    x = order_waveform(phi)
    pulses = tp.pulse_times_s(tc.tacho_voltage(phi), FS)[:7]
    reference = order_waveform(ANGLE)
    tacho = ci.tacho_synchronous_average(x, FS, pulses)
    # the nominal TSA at the mean speed of the same six revolutions, from the first pulse
    mean_rpm = 60 * 6 / (pulses[-1] - pulses[0])
    start = int(round(pulses[0] * FS))
    nominal = ci.time_synchronous_average(x[start:start + int(round(6 * FS * 60 / mean_rpm))], FS, mean_rpm)
    # measured: rms error 4.8e-5 (max 1.9e-4) against 0.98 (max 1.9) of a waveform of rms 0.79
    assert np.sqrt(np.mean((tacho - reference) ** 2)) < 5e-4
    assert np.sqrt(np.mean((nominal - reference) ** 2)) > 0.5


def test_one_revolution_window_takes_its_angle_from_the_neighbouring_pulses():
    t, phi, exact = ramp(1000.0, 0.15, 0.42)
    x = order_waveform(phi)
    lo, hi = int(exact[1] * FS) - TACHO_MARGIN, int(np.ceil(exact[2] * FS)) + TACHO_MARGIN + 1
    window, pulses = x[lo:hi], exact - lo / FS
    reference = order_waveform(ANGLE)
    # constant speed between its own two pulses: the ramp's 3 % within the revolution shows
    own = ci.tacho_synchronous_average(window, FS, pulses[1:3])
    # with the pulses before and after (outside the window) the cubic follows the ramp
    neighbours = ci.tacho_synchronous_average(window, FS, pulses[0:4])
    assert np.max(np.abs(own - reference)) > 0.3  # measured 0.48
    assert np.max(np.abs(neighbours - reference)) < 3e-3  # measured 9.4e-4


def test_tacho_tsa_equals_the_nominal_tsa_at_constant_speed():
    speed = 1500.0
    f_s = speed / 60
    t = np.arange(int(0.3 * FS)) / FS
    phi = 2 * np.pi * f_s * t
    x = order_waveform(phi) + 0.2 * np.sin(200 * phi)  # order 200: 5 kHz, 0.25 fs
    pulses = np.arange(1, 7) / f_s
    start = int(round(pulses[0] * FS))
    nominal = ci.time_synchronous_average(x[start:start + int(round(5 * FS / f_s))], FS, speed)
    tacho = ci.tacho_synchronous_average(x, FS, pulses)
    np.testing.assert_allclose(tacho, nominal, atol=2e-4)  # measured 1.6e-5


def test_tacho_tsa_refuses_pulses_it_cannot_use():
    x = np.sin(np.arange(4000) / 10)
    with pytest.raises(ParameterError, match="at least 2 increasing"):
        ci.tacho_synchronous_average(x, FS, [0.05])
    with pytest.raises(ParameterError, match="at least 2 increasing"):
        ci.tacho_synchronous_average(x, FS, [0.1, 0.05])
    with pytest.raises(ParameterError, match="no revolution"):
        ci.tacho_synchronous_average(x, FS, [0.0001, 0.1])  # the first pulse is 2 samples in
    with pytest.raises(ParameterError, match="never rises"):
        tp.pulse_times_s(np.linspace(tc.PULSE_HIGH_V, 0.0, 100), FS)
