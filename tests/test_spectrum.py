"""Spectra, mesh lines and sidebands on signals whose lines are known exactly."""

import math

import numpy as np
import pytest

from gearlib.signals import spectrum
from gearlib.core.parameters import ParameterError

FS = 20_000.0
SPEED = 1000.0  # rpm: f_s = 16.667 Hz, f_m = 600 Hz for 36 teeth
Z1 = 36
MODULATION = {1: 0.30, 2: 0.12, 3: 0.05}  # shaft order k -> relative modulation depth m_k


def am_gear_signal(revolutions=6, speed=SPEED, z1=Z1, fs=FS, amplitude=2.0, phase=0.4):
    """A (1 + sum_k m_k cos(2 pi k f_s t + k phase)) sin(2 pi f_m t), a whole number of revolutions.

    Its lines: A at f_m and A m_k / 2 at f_m +- k f_s.
    """
    f_s = speed / 60.0
    n = int(round(revolutions * fs / f_s))
    t = np.arange(n) / fs
    mod = 1.0 + sum(m * np.cos(2 * np.pi * k * f_s * t + k * phase) for k, m in MODULATION.items())
    return t, amplitude * mod * np.sin(2 * np.pi * z1 * f_s * t)


def test_frequencies_from_speed_and_teeth():
    assert spectrum.shaft_frequency_hz(1000.0) == pytest.approx(16.6667, rel=1e-4)
    assert spectrum.mesh_frequency_hz(1000.0, 36) == pytest.approx(600.0, rel=1e-12)
    np.testing.assert_allclose(spectrum.harmonic_frequencies_hz(1500.0, 25, 3), [625.0, 1250.0, 1875.0])
    sb = spectrum.sideband_frequencies_hz(1500.0, 25, harmonic=2, orders=2)
    np.testing.assert_allclose(sb, [1250 - 50, 1250 - 25, 1250 + 25, 1250 + 50])
    assert spectrum.mesh_band_hz(1000.0, 36) == pytest.approx((300.0, 900.0))


@pytest.mark.parametrize("window", ["hann", "boxcar", "flattop"])
def test_amplitude_spectrum_reads_sine_amplitude_and_offset(window):
    n, k = 4000, 120  # the sine sits on bin 120 (600 Hz)
    t = np.arange(n) / FS
    x = 0.7 + 3.0 * np.sin(2 * np.pi * k * FS / n * t + 0.3)
    f, a = spectrum.amplitude_spectrum(x, FS, window=window)
    assert f[k] == pytest.approx(600.0)
    assert a[k] == pytest.approx(3.0, rel=1e-9)
    assert a[0] == pytest.approx(0.7, rel=1e-9)


def test_hann_scalloping_loss_half_a_bin():
    n = 4000
    t = np.arange(n) / FS
    f0 = 120.5 * FS / n  # midway between two bins
    _, a = spectrum.amplitude_spectrum(np.sin(2 * np.pi * f0 * t), FS)
    # Hann window's normalised response d bins off: sinc(d) / (1 - d^2); at d = 1/2: 8 / (3 pi)
    assert a[120] == pytest.approx(8 / (3 * math.pi), rel=2e-3)


def test_welch_psd_integrates_to_variance():
    rng = np.random.default_rng(3)
    x = 0.5 * rng.standard_normal(200_000)
    f, p = spectrum.welch_psd(x, FS, nperseg=1024)
    assert np.trapezoid(p, f) == pytest.approx(0.25, rel=0.02)
    t = np.arange(200_000) / FS
    f, p = spectrum.welch_psd(2.0 * np.sin(2 * np.pi * 600.0 * t), FS, nperseg=2000)
    assert np.sum(p) * (f[1] - f[0]) == pytest.approx(2.0, rel=1e-3)  # A^2 / 2
    assert f[np.argmax(p)] == pytest.approx(600.0)


@pytest.mark.parametrize("speed, z1", [(1000.0, 36), (1500.0, 25), (720.0, 41)])
def test_am_signal_sidebands_found_with_right_amplitudes(speed, z1):
    _, x = am_gear_signal(speed=speed, z1=z1)
    f, a = spectrum.amplitude_spectrum(x, FS)
    f_sb, a_sb = spectrum.sideband_amplitudes(f, a, speed, z1, orders=4)
    f_m, f_s = z1 * speed / 60.0, speed / 60.0
    np.testing.assert_allclose(f_sb, f_m + f_s * np.array([-4, -3, -2, -1, 1, 2, 3, 4]))
    expected = 2.0 * np.array([MODULATION.get(abs(k), 0.0) / 2 for k in (-4, -3, -2, -1, 1, 2, 3, 4)])
    np.testing.assert_allclose(a_sb, expected, atol=1e-9)
    assert spectrum.sideband_energy_ratio(f, a, speed, z1) == pytest.approx(sum(MODULATION.values()), rel=1e-9)


def test_ser_of_pure_mesh_tone_is_zero():
    t = np.arange(6000) / FS
    f, a = spectrum.amplitude_spectrum(np.sin(2 * np.pi * 600.0 * t), FS)
    assert spectrum.sideband_energy_ratio(f, a, SPEED, Z1) == pytest.approx(0.0, abs=1e-12)


def test_envelope_recovers_modulation():
    t, x = am_gear_signal(revolutions=6)
    f_s = SPEED / 60.0
    band = spectrum.mesh_band_hz(SPEED, Z1)
    expected = 2.0 * (1.0 + sum(m * np.cos(2 * np.pi * k * f_s * t + k * 0.4) for k, m in MODULATION.items()))
    exact = spectrum.envelope(x, FS, band, periodic=True)
    np.testing.assert_allclose(exact, expected, atol=1e-9)
    # Butterworth + filtfilt: edge transients, but the middle of the record matches
    butter = spectrum.envelope(x, FS, band)
    middle = slice(t.size // 4, 3 * t.size // 4)
    np.testing.assert_allclose(butter[middle], expected[middle], rtol=0.02)
    f, a = spectrum.envelope_spectrum(x, FS, band, periodic=True)
    for k, m in MODULATION.items():
        assert spectrum.line_amplitudes(f, a, k * f_s)[0] == pytest.approx(2.0 * m, rel=1e-6)


def test_bad_input_raises():
    _, x = am_gear_signal()
    f, a = spectrum.amplitude_spectrum(x, FS)
    with pytest.raises(ParameterError, match="speed_rpm"):
        spectrum.mesh_frequency_hz(0.0, 36)
    with pytest.raises(ParameterError, match="speed_rpm"):
        spectrum.sideband_energy_ratio(f, a, -5.0, 36)
    with pytest.raises(ParameterError, match="teeth_pinion"):
        spectrum.mesh_frequency_hz(1000.0, 36.5)
    with pytest.raises(ParameterError, match="orders"):
        spectrum.sideband_frequencies_hz(1000.0, 36, orders=18)
    with pytest.raises(ParameterError, match="fs_hz"):
        spectrum.check_resolved(900.0, 1500.0, "mesh band")
    with pytest.raises(ParameterError, match="fs_hz"):
        spectrum.envelope(x, 1500.0, spectrum.mesh_band_hz(SPEED, Z1))
    with pytest.raises(ParameterError, match="band-pass needs more than"):
        spectrum.envelope(x[:20], FS, spectrum.mesh_band_hz(SPEED, Z1))
    with pytest.raises(ParameterError, match="band_hz"):
        spectrum.envelope(x, FS, (900.0, 300.0))
    with pytest.raises(ParameterError, match="outside the spectrum"):
        spectrum.line_amplitudes(f, a, 15_000.0)
    with pytest.raises(ParameterError, match="revolution"):  # 0.03 s: bins 33 Hz apart > f_s
        spectrum.sideband_amplitudes(*spectrum.amplitude_spectrum(x[:600], FS), SPEED, Z1)
    with pytest.raises(ParameterError, match="non-finite"):
        spectrum.amplitude_spectrum(np.r_[x, np.nan], FS)
    with pytest.raises(ParameterError, match="nperseg"):
        spectrum.welch_psd(x, FS, nperseg=10 * x.size)
    # 50 Hz, 15 whole periods, rectangular window: nothing at all at 600 Hz
    tone = spectrum.amplitude_spectrum(np.sin(2 * np.pi * 50.0 * np.arange(6000) / FS), FS, "boxcar")
    with pytest.raises(ParameterError, match="mesh"):
        spectrum.sideband_energy_ratio(*tone, SPEED, Z1)


def test_order_amplitudes_read_lines_of_whole_periods_exactly():
    """Sinusoids at orders 0.4 and 36 over 5 revolutions at 1000 rpm, 20 kHz: read without leakage."""
    fs, speed = 20000.0, 1000.0
    t = np.arange(int(5 * 60 / speed * fs)) / fs
    x = 0.3 * np.sin(2 * np.pi * 0.4 * speed / 60 * t + 0.2) + 2.0 * np.cos(2 * np.pi * 36 * speed / 60 * t)
    np.testing.assert_allclose(spectrum.order_amplitudes(x, fs, speed, [0.4, 36.0, 1.0]), [0.3, 2.0, 0.0],
                               atol=1e-12)
    with pytest.raises(ParameterError, match="no whole number of periods"):
        spectrum.order_amplitudes(x[:-100], fs, speed, [0.4])


def test_order_spectrum_reads_a_known_line():
    """A sine of amplitude 0.7 at shaft order 36 over two whole revolutions reads 0.7 at order 36."""
    n_rpm, fs = 1200.0, 8000.0
    t = np.arange(int(2 * fs * 60 / n_rpm)) / fs
    x = 0.7 * np.sin(2 * np.pi * 36 * n_rpm / 60 * t) + 0.2 * np.cos(2 * np.pi * 5 * n_rpm / 60 * t)
    spec = spectrum.order_spectrum(x, fs, n_rpm, 40)
    assert spec[35] == pytest.approx(np.log10(0.7), abs=1e-9)
    assert spec[4] == pytest.approx(np.log10(0.2), abs=1e-9)
    others = np.delete(spec, [4, 35])
    assert np.all(others < np.log10(0.7) - 9)  # floor, not leakage: whole revolutions
    with pytest.raises(ParameterError):
        spectrum.order_spectrum(x, fs, n_rpm, 1000)
