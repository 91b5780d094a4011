"""The housing transfer path against the analytic single-degree-of-freedom accelerance."""

import numpy as np
import pytest

from gearlib.sensors import housing
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.core.parameters import ParameterError, System, load_config
from gearlib.core.variants import variant_config
from gearlib.sensors.path import HousingPath, Resonance, sensor_config
from gearlib.dynamics.simulate import OVERSAMPLE, simulate

FS = 20_000.0
RATE = OVERSAMPLE * FS  # the internal grid the path runs on
BAND = np.linspace(1.0, 0.4 * FS, 4000)
REALISTIC = sensor_config(variant_config(load_config(), "realistic")).housing


@pytest.mark.parametrize("resonances", [
    (Resonance(500.0, 0.02, 1.0),), (Resonance(2400.0, 0.03, 10.0),), (Resonance(9000.0, 0.05, 2.0),),
    REALISTIC.resonances,
], ids=["500Hz", "2400Hz", "9000Hz", "realistic"])
def test_digital_path_follows_the_analytic_accelerance_up_to_0_4_fs(resonances):
    exact = housing.accelerance(resonances, BAND)
    digital = housing.digital_accelerance(resonances, RATE, BAND)
    # the bilinear transform's frequency warping at f / RATE <= 0.05: measured at most 2.1 %
    # and 1.1 degrees (9000 Hz mode; the realistic pair 1.5 % and 1.1 degrees)
    np.testing.assert_allclose(np.abs(digital) / np.abs(exact), 1.0, atol=0.03)
    assert np.max(np.abs(np.angle(digital / exact, deg=True))) < 1.5
    # the resonance is where it should be: prewarped exactly at f_n, peak 1 / (2 zeta m)
    for r in resonances[:1]:
        peak = housing.digital_accelerance([r], RATE, [r.natural_frequency_hz])[0]
        assert abs(peak) == pytest.approx(1 / (2 * r.damping_ratio * r.modal_mass_kg), rel=1e-6)


def test_static_gain_and_mass_line_of_the_digital_path():
    r = Resonance(500.0, 0.02, 3.0)
    wn = 2 * np.pi * r.natural_frequency_hz
    f0 = 0.05  # Hz: the receptance A / (-omega^2) tends to 1 / (m omega_n^2)
    receptance = housing.digital_accelerance([r], RATE, [f0])[0] / -(2 * np.pi * f0) ** 2
    assert receptance.real == pytest.approx(1 / (r.modal_mass_kg * wn**2), rel=2e-3)  # measured 6.7e-5
    # far above the mode the housing is its modal mass: |A| -> 1 / m (r^2 / (r^2 - 1) = 1.004 at 8 kHz)
    top = housing.digital_accelerance([r], RATE, [0.4 * FS])[0]
    assert abs(top) == pytest.approx(1 / r.modal_mass_kg * 256 / 255, rel=0.01)


def test_time_domain_response_to_a_sine_has_the_accelerance_as_gain_and_phase():
    res = REALISTIC.resonances
    f = 3125.0  # a whole number of cycles in the record at RATE
    t = np.arange(int(0.2 * RATE)) / RATE
    force = 100.0 + 10.0 * np.sin(2 * np.pi * f * t)  # a static part: the filter starts in equilibrium
    a = housing.housing_acceleration(force, RATE, res)
    tail = slice(t.size // 2, None)  # the modes have settled (exp(-zeta omega_n 0.1 s) < 1e-19)
    basis = np.exp(2j * np.pi * f * t[tail])
    measured = 2 * np.mean(a[tail] * basis.conj()) / (2 * np.mean(10 * np.sin(2 * np.pi * f * t[tail]) * basis.conj()))
    exact = housing.accelerance(res, [f])[0]
    assert abs(measured / exact) == pytest.approx(1.0, abs=0.03)
    assert abs(np.angle(measured / exact, deg=True)) < 1.5
    assert abs(a[0]) < 1e-9  # the static force accelerates nothing


def test_simulated_housing_channel_is_the_bearing_force_through_the_path():
    config = load_config()
    system = System.from_config(config)
    table = stiffness_table_from_config(config, 0.0)["mesh_stiffness_N_per_m"].to_numpy()
    path = HousingPath((1, 3), REALISTIC.resonances)
    channels = ("disp_y1", "vel_y1", "disp_y3", "vel_y3", "acc_y2")
    plain = simulate(system, table, 40.0, 1000.0, 0.36, FS, 0.12, channels=channels)
    sensed = simulate(system, table, 40.0, 1000.0, 0.36, FS, 0.12, channels=channels,
                      sensor=sensor_config({"sensor": {"housing": {"bearings": [1, 3],
                                                                   "resonances": [vars(r) for r in path.resonances]}}}))
    # the sensor path adds a column and changes nothing else
    assert list(sensed.columns) == list(plain.columns) + ["acc_housing"]
    for c in plain.columns:
        np.testing.assert_array_equal(sensed[c].to_numpy(), plain[c].to_numpy())
    ps = system.pinion_shaft
    force = (ps.bearing_stiffness_N_per_m * (plain["disp_y1"] + plain["disp_y3"])
             + ps.bearing_damping_N_s_per_m * (plain["vel_y1"] + plain["vel_y3"])).to_numpy()
    # six whole revolutions: the mesh harmonics h * 600 Hz are exact FFT bins
    freqs = np.fft.rfftfreq(force.size, 1 / FS)
    F, A = np.fft.rfft(force), np.fft.rfft(sensed["acc_housing"].to_numpy())
    # measured: within 0.7 % and 1.1 degrees at every harmonic
    for h in range(1, 12):  # up to 6.6 kHz, inside the anti-alias filter's flat band
        k = int(np.argmin(np.abs(freqs - 600.0 * h)))
        ratio = A[k] / F[k] / housing.accelerance(path.resonances, [freqs[k]])[0]
        assert abs(ratio) == pytest.approx(1.0, abs=0.03), h
        assert abs(np.angle(ratio, deg=True)) < 2.0, h


def test_resonances_above_nyquist_or_ringing_into_the_record_are_refused():
    with pytest.raises(ParameterError, match="natural_frequency_hz.*Nyquist"):
        housing.check_resonances([Resonance(10_000.0, 0.03, 1.0)], FS, 0.1)
    with pytest.raises(ParameterError, match=r"resonances\[0\].*transient"):
        housing.check_resonances([Resonance(300.0, 0.01, 1.0)], FS, 0.1)  # zeta f_n = 3 Hz < 18.3 Hz
    with pytest.raises(ParameterError, match=r"within the transient of 0 s; or a longer simulation.transient_s"):
        housing.check_resonances(REALISTIC.resonances, FS, 0.0)
    housing.check_resonances(REALISTIC.resonances, FS, 0.1)
