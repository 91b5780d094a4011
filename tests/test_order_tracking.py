"""Computed order tracking: the order spectrum of a known order content under a known varying speed
(closed forms), issue 21's ramp tracked to the mesh order, and the crack's signature under a ramp
against the constant-speed one."""

from functools import lru_cache

import numpy as np
import pytest

from gearlib.core.parameters import ParameterError, System, load_config
from gearlib.dynamics import speed_profile
from gearlib.dynamics.simulate import simulate
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.sensors import tachometer as tc
from gearlib.sensors.path import SensorPath
from gearlib.signals import condition_indicators as ci
from gearlib.signals import order_tracking as ot
from gearlib.signals import tacho_pulses as tp
from gearlib.signals.spectrum import amplitude_spectrum

FS = 20_000.0
CONFIG = load_config()
SYSTEM = System.from_config(CONFIG)
Z1 = SYSTEM.gears.teeth_pinion
TORQUE = 40.0
CHANNELS = ("dte", "acc_y2")


def run_up(f0_hz, beta_hz_per_s, duration_s):
    """A constant angular acceleration: times [s], angle phi = 2 pi (f0 t + beta t^2 / 2) [rad] and the
    exact pulse instants t_k, phi(t_k) = 2 pi k (k = 0, 1, ...)."""
    t = np.arange(int(duration_s * FS)) / FS
    phi = 2 * np.pi * (f0_hz * t + 0.5 * beta_hz_per_s * t**2)
    k = np.arange(int(phi[-1] / (2 * np.pi)) + 1)
    return t, phi, (-f0_hz + np.sqrt(f0_hz**2 + 2 * beta_hz_per_s * k)) / beta_hz_per_s


def line(orders, amplitude, order):
    """The amplitude-weighted centroid [order] and the largest amplitude of the bins within +-2 orders."""
    near = np.abs(orders - order) <= 2.0
    energy = amplitude[near] ** 2
    return float(np.sum(orders[near] * energy) / energy.sum()), float(amplitude[near].max())


def spread(axis, amplitude, centre, half_width):
    """The line's spread: the second moment sqrt(sum (o - c)^2 A^2 / sum A^2) of its energy within
    +-``half_width`` of ``centre`` (in the axis' unit, orders or Hz)."""
    near = np.abs(axis - centre) <= half_width
    energy = amplitude[near] ** 2
    return float(np.sqrt(np.sum((axis[near] - centre) ** 2 * energy) / energy.sum()))


# --- closed forms -----------------------------------------------------------------------------------

def test_order_spectrum_puts_a_chirps_orders_at_their_order_and_amplitude():
    """x = 0.8 cos(7 phi) + 0.3 cos(36 phi + 0.4) while the speed rises from 900 to 1710 rpm in 0.9 s
    (a chirp from 540 to 1026 Hz at order 36): tracked from pulses timed off the tacho voltage, every
    line falls on its order's bin (whole revolutions) and the Hann window reads its amplitude: measured
    relative errors 7e-7 (order 7) and 1.1e-6 (order 36), centroids within 9e-6 and 4.6e-5 orders (the
    leakage of the other line); the largest other
    bin 2e-6 of the mesh line. The untracked spectrum spreads the mesh line over 540-1026 Hz: its largest
    bin there reads 0.029 (measured)."""
    t, phi, _ = run_up(15.0, 15.0, 0.9)
    x = 0.8 * np.cos(7 * phi) + 0.3 * np.cos(36 * phi + 0.4)
    pulses = tp.pulse_times_s(tc.tacho_voltage(phi), FS)
    record = ot.order_track(x, FS, pulses)
    assert record.samples.size == record.revolutions * record.samples_per_revolution
    # the first revolution is the slowest: its 1333 samples, rounded up to even
    assert record.samples_per_revolution == 2 * np.ceil(np.diff(pulses[record.first_pulse:]).max() * FS / 2)
    orders, amplitude = ot.order_spectrum(record)
    assert orders[1] == pytest.approx(1.0 / record.revolutions)
    for order, a in ((7, 0.8), (36, 0.3)):
        centroid, peak = line(orders, amplitude, order)
        assert centroid == pytest.approx(order, abs=2e-4)
        assert peak == pytest.approx(a, rel=1e-5)
    far = (np.abs(orders - 7) > 2) & (np.abs(orders - 36) > 2)
    assert amplitude[far].max() < 1e-5 * 0.3
    f, a_time = amplitude_spectrum(x, FS)
    assert a_time[(f > 540) & (f < 1026)].max() < 0.05


def test_a_constant_speed_line_reads_the_same_amplitude_in_the_order_and_the_frequency_spectrum():
    """At 1000 rpm, A cos(36 phi) from the nominal pulses k 0.06 s: tracked over the 10 revolutions
    between the pulses inside the 0.72 s record, the order spectrum's line at order 36 and the same 10
    revolutions' at 600 Hz read A alike (both Hann, whole periods: measured difference 4.2e-6 of A, the
    interpolation's)."""
    n = int(0.72 * FS) + 1
    t = np.arange(n) / FS
    x = 0.25 * np.cos(2 * np.pi * 600.0 * t)
    pulses = ot.nominal_pulse_times_s(n, FS, 1000.0)
    np.testing.assert_allclose(pulses, np.arange(13) * 0.06, rtol=0, atol=1e-15)
    record = ot.order_track(x, FS, pulses)
    orders, amplitude = ot.order_spectrum(record)
    assert record.revolutions == 10
    assert line(orders, amplitude, 36)[1] == pytest.approx(0.25, rel=2e-5)
    f, a_time = amplitude_spectrum(x[int(0.06 * FS): int(0.66 * FS)], FS)
    assert a_time[np.argmin(np.abs(f - 600.0))] == pytest.approx(0.25, rel=1e-12)


def test_instantaneous_speed_follows_a_constant_acceleration():
    """60 (f0 + beta t) at the pulses' angles from the exact pulse times of a run-up from 900 rpm by
    900 rpm/s (the derivative of the spline t(theta): measured 5.3e-4 relative at the first pulse and
    1.4e-4 at the second, where the not-a-knot end conditions act; 4.6e-5 from the third pulse on)."""
    f0, beta = 15.0, 15.0
    _, _, exact = run_up(f0, beta, 0.9)
    angle = 2 * np.pi * np.arange(exact.size)
    speed = ot.instantaneous_speed_rpm(exact, angle)
    np.testing.assert_allclose(speed, 60 * (f0 + beta * exact), rtol=1e-3)
    np.testing.assert_allclose(speed[2:], 60 * (f0 + beta * exact[2:]), rtol=1e-4)


@pytest.mark.parametrize("kwargs, name", [
    ({"pulse_times_s": [0.1]}, "pulse_times_s"),
    ({"pulse_times_s": [0.2, 0.1, 0.3]}, "pulse_times_s"),
    ({"pulse_times_s": [0.1, np.nan, 0.3]}, "pulse_times_s"),
    ({"pulse_times_s": [0.0, 0.06]}, "no revolution"),
    ({"samples_per_revolution": 7}, "samples_per_revolution"),
    ({"samples_per_revolution": 4}, "samples_per_revolution"),
    ({"fs_hz": -1.0}, "fs_hz"),
    ({"x": np.full(4000, np.inf)}, "x"),
])
def test_bad_input_is_refused(kwargs, name):
    args = {"x": np.random.default_rng(0).normal(size=4000), "fs_hz": FS, "pulse_times_s": [0.01, 0.07, 0.13, 0.19],
            "samples_per_revolution": 8, **kwargs}
    with pytest.raises(ParameterError, match=name):
        ot.order_track(**args)


# --- issue 21's ramp, 600 -> 1500 rpm over 1 s --------------------------------------------------------

@lru_cache
def run(crack_depth_mm, profile):
    """1 s after a 0.1 s transient at the actual angle with the tacho (a ramp profile starts at 0.1 s,
    so the record spans it), 40 N·m; the crack at the pinion's pitch circle."""
    k = stiffness_table_from_config(CONFIG, crack_depth_mm * 1e-3)["mesh_stiffness_N_per_m"].to_numpy()
    return simulate(SYSTEM, k, TORQUE, profile, 1.0, FS, 0.1, channels=CHANNELS, mesh_angle="actual",
                    sensor=SensorPath(tachometer=True))


RAMP = speed_profile.ramp(600.0, 1500.0, 0.1, 1.0)
MEAN_RPM = 1050.0  # the ramp's mean speed


def tracked(df, channel, revolutions=None):
    pulses = tp.pulse_times_s(df["tacho"].to_numpy(), FS)
    return ot.order_track(df[channel].to_numpy(), FS, pulses if revolutions is None else pulses[:revolutions + 1])


def test_ramp_tracks_the_mesh_line_to_order_36_with_a_constant_speeds_spread():
    """Tracked, dte's mesh line over the ramp sits at order 36: its largest bin is order 36 and its centroid
    (within +-2 orders) 35.9984 (measured; tolerance 3e-3 orders: the response's phase against the shaft
    angle drifts by 2 pi 1.6e-3 16 = 0.16 rad over the ramp as the mesh frequency moves, against 7e-6
    orders at constant speed). Its spread (the second moment of its energy within +-2 orders, Hann
    window) is that of a constant-speed record of the same 16 revolutions at the mean speed within 3 %
    (measured 0.03662 against 0.03608 orders, +1.5 %: the line's amplitude changes by up to 7 % from one
    revolution to the next over the ramp; the window alone gives sqrt(1/3) / 16 = 0.03608). Its
    amplitude is the constant-speed one within 1 % (measured 1.738e-6 against 1.745e-6 m). Untracked,
    the line is smeared over the ramp's mesh frequencies, 360-900 Hz: the second moment of the spectrum's
    energy there about 630 Hz is 77.0 Hz (measured), what a uniform smear over 540 Hz weighted by the
    Hann window's square gives, 540 sqrt(int (u - 1/2)^2 sin^4(pi u) du / int sin^4(pi u) du) = 76.4 Hz
    (the window weights the middle of the ramp); that is 4.4 orders of the mean speed, 120 times the
    tracked line's spread, and its largest bin reads 0.087 of the tracked line (measured)."""
    ramp = tracked(run(0.0, RAMP), "dte")
    const = tracked(run(0.0, MEAN_RPM), "dte", revolutions=ramp.revolutions)
    assert ramp.revolutions == const.revolutions == 16
    o_r, a_r = ot.order_spectrum(ramp)
    o_c, a_c = ot.order_spectrum(const)
    centroid, peak = line(o_r, a_r, Z1)
    near = np.abs(o_r - Z1) <= 2.0
    assert o_r[near][np.argmax(a_r[near])] == Z1
    assert centroid == pytest.approx(36.0, abs=3e-3)
    assert line(o_c, a_c, Z1)[0] == pytest.approx(36.0, abs=1e-4)
    s_ramp, s_const = spread(o_r, a_r, Z1, 2.0), spread(o_c, a_c, Z1, 2.0)
    assert s_const == pytest.approx(np.sqrt(1 / 3) / 16, rel=1e-3)
    assert s_ramp == pytest.approx(s_const, rel=0.03)
    assert peak == pytest.approx(line(o_c, a_c, Z1)[1], rel=0.01)

    x = run(0.0, RAMP)["dte"].to_numpy()
    f, a = amplitude_spectrum(x - x.mean(), FS)
    u = np.linspace(0.0, 1.0, 100_001)
    hann_smear = 540.0 * np.sqrt(np.trapezoid((u - 0.5) ** 2 * np.sin(np.pi * u) ** 4, u)
                                 / np.trapezoid(np.sin(np.pi * u) ** 4, u))
    assert hann_smear == pytest.approx(76.4, abs=0.05)
    assert spread(f, a, 630.0, 270.0) == pytest.approx(hann_smear, rel=0.05)
    band = (f > 340.0) & (f < 920.0)
    assert a[band].max() < 0.15 * peak


# --- the crack's signature under a ramp ----------------------------------------------------------------

def signature(crack_depth_mm, profile, channel):
    """The crack's signature: the residual r_b of the tacho TSA against the healthy TSA of the same
    profile (:func:`gearlib.signals.condition_indicators.baseline_residual_difference`) [channel unit]."""
    def tsa(q):
        df = run(q, profile)
        return ci.tacho_synchronous_average(df[channel].to_numpy(), FS, tp.pulse_times_s(df["tacho"].to_numpy(), FS))
    return ci.baseline_residual_difference(tsa(crack_depth_mm), tsa(0.0), Z1)[0]


def compare(ramp_signature, const_signature):
    """(peak ratio, peak index shift [TSA samples], rms of the difference / rms of the constant-speed one)."""
    i, j = np.argmax(np.abs(ramp_signature)), np.argmax(np.abs(const_signature))
    rms = lambda v: np.sqrt(np.mean(v**2))  # noqa: E731
    return (ramp_signature[i] / const_signature[j], int(i - j),
            rms(ramp_signature - const_signature) / rms(const_signature))


@pytest.mark.parametrize("channel, peak_tol, shape_tol", [("dte", 0.05, 0.06), ("acc_y2", 0.08, 0.12)])
def test_crack_signature_under_a_slow_ramp_matches_the_constant_speed_one(channel, peak_tol, shape_tol):
    """q = 0.9 mm, 1000 -> 1100 rpm over 1 s (+-4.8 % about 1050 rpm: quasi-stationary) against 1050 rpm.
    Measured: dte's peak 1.021 of the constant-speed one at the same angle, the difference 3.2 % of its
    rms; acc_y2's peak 0.962, the difference 7.5 %. The tolerances are about twice these: what is left
    is the crack's ringing, which keeps its frequency in time and so moves in angle with the speed, more
    in an acceleration than in the quasi-static dte."""
    ramp = signature(0.9, speed_profile.ramp(1000.0, 1100.0, 0.1, 1.0), channel)
    const = signature(0.9, MEAN_RPM, channel)
    peak, shift, shape = compare(ramp, const)
    assert peak == pytest.approx(1.0, abs=peak_tol)
    assert shift == 0
    assert shape < shape_tol


def test_crack_signature_under_issue_21s_ramp_keeps_its_angle_but_its_ringing_blurs():
    """q = 0.9 mm under issue 21's ramp, 600 -> 1500 rpm in 1 s (+-43 % about 1050 rpm), against 1050 rpm.
    The dte signature, mostly the quasi-static loss of stiffness, keeps its angle and its size: peak
    1.101, the difference 20 % of its rms (measured; tolerance 15 % and 30 %). acc_y2's, mostly the
    ringing the impact excites at the modes' fixed frequencies, falls to 0.474 of the constant-speed peak
    at the same angle (measured): in angle that ringing's order 60 f_n / n changes by a factor of 2.5
    over the ramp, so the average over the revolutions cancels it except near the impact."""
    dte_peak, dte_shift, dte_shape = compare(signature(0.9, RAMP, "dte"), signature(0.9, MEAN_RPM, "dte"))
    assert dte_peak == pytest.approx(1.0, abs=0.15)
    assert dte_shift == 0
    assert dte_shape < 0.3
    acc_peak, acc_shift, _ = compare(signature(0.9, RAMP, "acc_y2"), signature(0.9, MEAN_RPM, "acc_y2"))
    assert 0.3 < acc_peak < 0.65
    assert acc_shift == 0
