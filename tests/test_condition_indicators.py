"""TSA and gear condition indicators against closed forms."""

import math

import numpy as np
import pytest

from gearlib.signals import condition_indicators as ci
from gearlib.core.parameters import ParameterError

Z1 = 36
NS = 1024
THETA = 2 * np.pi * np.arange(NS) / NS  # pinion angle of each TSA sample [rad]


def synchronous(t, f_s):
    """A band-limited signal periodic in one revolution: mesh harmonics, sidebands, low orders."""
    w = 2 * np.pi * f_s * t
    return (np.sin(Z1 * w) + 0.4 * np.cos(2 * Z1 * w + 0.3) + 0.2 * np.sin((Z1 + 1) * w)
            + 0.3 * np.cos(w) + 0.1 * np.sin(10 * w + 1.0))


@pytest.mark.parametrize("fs_hz, bandwidth_kept", [(NS * 1000 / 60, 1.0), (20_000.0, NS / 1200)])
def test_tsa_keeps_synchronous_and_reduces_noise_by_sqrt_n(fs_hz, bandwidth_kept):
    speed, f_s, sigma = 1000.0, 1000 / 60, 0.5
    rng = np.random.default_rng(7)
    for n_rev in (16, 64):
        n = int(round(n_rev * fs_hz / f_s))
        t = np.arange(n) / fs_hz
        clean = synchronous(t, f_s)
        tsa_clean = ci.time_synchronous_average(clean, fs_hz, speed)
        # Fourier resampling of a band-limited periodic record is exact
        np.testing.assert_allclose(tsa_clean, synchronous(THETA / (2 * np.pi * f_s), f_s), atol=1e-9)
        noise = sigma * rng.standard_normal(n)
        tsa = ci.time_synchronous_average(clean + noise, fs_hz, speed)
        # white noise over the kept band (NS / samples-per-rev of it when downsampling), / sqrt(N)
        expected = sigma * math.sqrt(bandwidth_kept) / math.sqrt(n_rev)
        assert np.std(tsa - tsa_clean) == pytest.approx(expected, rel=0.08)  # 8 x the 2.2 % std error


def test_tsa_uses_whole_revolutions_only():
    fs, speed = 20_000.0, 1000.0
    t = np.arange(4000) / fs  # 3.33 revolutions
    x = synchronous(t, speed / 60)
    assert ci.whole_revolutions(x.size, fs, speed) == 3
    # a window rounded to the nearest sample still counts: 2 x 1090.2 samples -> 2180
    assert ci.whole_revolutions(2180, fs, 20_000 * 60 / 1090.2) == 2
    assert ci.whole_revolutions(2179, fs, 20_000 * 60 / 1090.2) == 1
    np.testing.assert_allclose(ci.time_synchronous_average(x, fs, speed),
                               ci.time_synchronous_average(x[:3600], fs, speed), atol=1e-12)


def test_regular_residual_difference_split_the_orders():
    mesh = np.sin(Z1 * THETA) + 0.5 * np.cos(2 * Z1 * THETA)
    shaft = 0.3 * np.cos(THETA) + 0.2 * np.sin(2 * THETA)
    sidebands = 0.2 * np.sin((Z1 - 1) * THETA) + 0.1 * np.cos((2 * Z1 + 1) * THETA)
    other = 0.1 * np.sin(10 * THETA + 1.0) + 0.05 * np.cos(3 * THETA)
    tsa = 1.5 + mesh + shaft + sidebands + other
    np.testing.assert_allclose(ci.regular_signal(tsa, Z1), mesh, atol=1e-12)
    np.testing.assert_allclose(ci.residual_signal(tsa, Z1), sidebands + other, atol=1e-12)
    np.testing.assert_allclose(ci.difference_signal(tsa, Z1), other, atol=1e-12)


def test_fm4_m6a_m8a_gaussian_long_record():
    """Gaussian noise through TSA and difference signal: 3, 15 and 105 (moments of a normal)."""
    per_rev = 2**18
    x = np.random.default_rng(11).standard_normal(4 * per_rev)
    tsa = ci.time_synchronous_average(x, fs_hz=per_rev, speed_rpm=60.0, samples_per_revolution=per_rev)
    d = ci.difference_signal(tsa, Z1)
    # tolerances: 5 standard errors of the sample moments for N = 2^18
    assert ci.fm4(d) == pytest.approx(3.0, abs=0.05)
    assert ci.m6a(d) == pytest.approx(15.0, abs=1.0)
    assert ci.m8a(d) == pytest.approx(105.0, abs=14.0)


def test_moments_of_a_sine_difference_signal():
    d = 0.7 * np.sin(10 * THETA)  # mean sin^4 = 3/8, sin^6 = 5/16, sin^8 = 35/128
    assert ci.fm4(d) == pytest.approx(1.5, rel=1e-12)
    assert ci.m6a(d) == pytest.approx(2.5, rel=1e-12)
    assert ci.m8a(d) == pytest.approx(35 / 8, rel=1e-12)


def test_fm0_and_energy_ratio_closed_forms():
    tsa = 2.0 * np.sin(Z1 * THETA) + 0.2 * np.sin(10 * THETA)
    # PP of the sum, one mesh harmonic of amplitude 2
    assert ci.fm0(tsa, Z1) == pytest.approx(np.ptp(tsa) / 2.0, rel=1e-12)
    assert ci.fm0(2.0 * np.sin(Z1 * THETA), Z1) == pytest.approx(2.0, rel=1e-12)
    d, reg = ci.difference_signal(tsa, Z1), ci.regular_signal(tsa, Z1)
    assert ci.energy_ratio(d, reg) == pytest.approx(0.1, rel=1e-12)


def test_na4_with_and_without_baseline():
    r = np.random.default_rng(5).standard_normal(NS) ** 3
    own = float(np.var(r))
    m4 = float(np.mean((r - r.mean()) ** 4))
    assert ci.na4(r) == pytest.approx(m4 / own**2, rel=1e-12)
    assert ci.na4(r, baseline_variance=0.5 * own) == pytest.approx(4 * m4 / own**2, rel=1e-12)
    assert ci.rescale_to_baseline(ci.na4(r), own, 0.5 * own) == pytest.approx(
        ci.na4(r, baseline_variance=0.5 * own), rel=1e-12)


def test_mesh_envelope_and_nb4_of_amplitude_modulation():
    m = 0.4
    tsa = 3.0 * (1 + m * np.cos(THETA)) * np.sin(Z1 * THETA)
    env = ci.mesh_envelope(tsa, Z1)
    np.testing.assert_allclose(env, 3.0 * (1 + m * np.cos(THETA)), atol=1e-10)
    assert ci.nb4(env) == pytest.approx(1.5, rel=1e-9)  # kurtosis of a cosine
    v = float(np.var(env))
    assert ci.nb4(env, baseline_variance=2 * v) == pytest.approx(1.5 / 4, rel=1e-9)


def test_variance_floor_gives_limit_zero_for_null_signal():
    tiny = 1e-14 * np.sin(10 * THETA)  # a round-off level difference signal
    assert ci.fm4(tiny, variance_floor=1e-20) == pytest.approx(0.0, abs=1e-12)
    assert ci.fm4(tiny) == pytest.approx(1.5)  # without floor: scale-free, as defined


def test_bad_input_raises():
    fs, speed = 20_000.0, 1000.0
    x = synchronous(np.arange(4000) / fs, speed / 60)
    with pytest.raises(ParameterError, match="less than one pinion revolution"):
        ci.time_synchronous_average(x[:1000], fs, speed)
    with pytest.raises(ParameterError, match="speed_rpm"):
        ci.time_synchronous_average(x, fs, 0.0)
    with pytest.raises(ParameterError, match="fs_hz"):
        ci.time_synchronous_average(x, -1.0, speed)
    with pytest.raises(ParameterError, match="samples_per_revolution"):
        ci.time_synchronous_average(x, fs, speed, samples_per_revolution=1023)
    with pytest.raises(ParameterError, match="constant"):
        ci.time_synchronous_average(np.ones(4000), fs, speed)
    with pytest.raises(ParameterError, match="non-finite"):
        ci.time_synchronous_average(np.r_[x, np.inf], fs, speed)
    with pytest.raises(ParameterError, match="samples per revolution"):
        ci.regular_signal(np.sin(np.arange(64)), Z1)
    with pytest.raises(ParameterError, match="samples per revolution"):
        ci.mesh_envelope(np.sin(Z1 * 2 * np.pi * np.arange(100) / 100), Z1)
    with pytest.raises(ParameterError, match="baseline"):
        ci.na4(np.sin(THETA), baseline_variance=0.0)
    with pytest.raises(ParameterError, match="constant"):
        ci.fm4(np.zeros(NS))
    with pytest.raises(ParameterError, match="mesh"):
        ci.fm0(np.sin(10 * THETA), Z1)
    with pytest.raises(ParameterError, match="regular"):
        ci.energy_ratio(np.sin(10 * THETA), np.zeros(NS))


def _filtered_impulse(n, j0, removed_orders):
    """A unit impulse at sample j0 of an n-sample revolution without the orders ``removed_orders``
    (0 and positive orders below n/2), written as a cosine sum in the time domain (no FFT):
    delta_{j,j0} - (1/n) [1 + 2 sum_k cos(2 pi k (j - j0) / n)], k over the removed orders > 0."""
    j = np.arange(n)
    removed = np.ones(n) / n
    for k in removed_orders:
        if k > 0:
            removed += 2.0 * np.cos(2 * np.pi * k * (j - j0) / n) / n
    return (j == j0).astype(float) - removed


def _removed_orders(n, with_sidebands):
    orders = np.arange(n // 2)
    mesh = (orders > 0) & (orders % Z1 == 0)
    shaft = (orders >= 1) & (orders <= ci.SHAFT_HARMONICS)
    side = (orders > 1) & ((orders % Z1 == 1) | (orders % Z1 == Z1 - 1))
    return orders[mesh | shaft | (side if with_sidebands else False) | (orders == 0)]


def test_baseline_change_of_a_record_equal_to_its_baseline_is_zero():
    errors = np.random.default_rng(3).standard_normal(NS)  # content at every order
    tsa = np.sin(Z1 * THETA) + errors
    r_b, d_b = ci.baseline_residual_difference(tsa, tsa.copy(), Z1)
    assert np.all(r_b == 0.0) and np.all(d_b == 0.0)
    # their kurtosis with the variance floor is the limit 0 (compute_features' convention)
    assert ci.fm4(d_b, variance_floor=1e-20) == 0.0


def test_baseline_change_cancels_what_the_records_share_and_keeps_an_added_impulse():
    """Baseline: mesh pattern + shaft orders + manufacturing-like errors at every order. The
    monitored record: the same with its mesh harmonics 5 % stronger (another torque) and an
    impulse of amplitude A at one tooth. r_b, d_b are exactly the impulse without the removed
    orders (a cosine sum, independent of the FFT masks), whose variance is given by Parseval,
    A^2 K / N^2 with K = N - n_removed the kept bins, and whose kurtosis is that of the filtered
    impulse: to leading order its peak sample A K / N alone, (A K / N)^4 / N / (A^2 K / N^2)^2 =
    K^2 / N (N - 3 + 3 / (N - 1) exactly for the unfiltered impulse, K = N - 1)."""
    a, j0 = 0.3, 123
    errors = 0.5 * np.random.default_rng(8).standard_normal(NS)
    mesh = np.sin(Z1 * THETA) + 0.4 * np.cos(2 * Z1 * THETA + 0.2)
    base = 2.0 + mesh + 0.3 * np.cos(THETA) + errors
    tsa = 2.0 + 1.05 * mesh + 0.3 * np.cos(THETA) + errors + a * (np.arange(NS) == j0)
    r_b, d_b = ci.baseline_residual_difference(tsa, base, Z1)
    for signal, with_sidebands in ((r_b, False), (d_b, True)):
        removed = _removed_orders(NS, with_sidebands)
        expected = a * _filtered_impulse(NS, j0, removed)
        np.testing.assert_allclose(signal, expected, atol=1e-12)
        kept = NS - (2 * removed.size - 1)  # +-k of every removed order, 0 once
        assert np.var(signal) == pytest.approx(a**2 * kept / NS**2, rel=1e-10)
        kurt = float(np.mean((expected - expected.mean()) ** 4) / np.var(expected) ** 2)
        assert ci.fm4(signal) == pytest.approx(kurt, rel=1e-9)
        assert kurt == pytest.approx(kept**2 / NS, rel=0.01)
    # the record's own difference signal is dominated by the errors: a kurtosis near Gaussian
    assert ci.fm4(ci.difference_signal(tsa, Z1)) < 5.0 < ci.fm4(d_b)


def test_na4_star_of_pure_noise_and_of_a_stronger_residual():
    """NA4* = m4(r) / V^2 with V the baseline's residual variance: 3 for a Gaussian residual of
    the baseline's variance, 3 x 4 = 12 when the residual variance doubled (damage spreading),
    where the self-normalised NA4 stays at 3. Tolerance: 5 standard errors, sqrt(96 / N) for
    N samples (var(x^4) = 105 - 9 for a standard normal), 4 x that for the doubled variance."""
    n = 2**18
    r = np.random.default_rng(21).standard_normal(n)
    se = math.sqrt(96 / n)
    assert ci.na4(r, baseline_variance=1.0) == pytest.approx(3.0, abs=5 * se)
    doubled = math.sqrt(2.0) * r
    assert ci.na4(doubled, baseline_variance=1.0) == pytest.approx(12.0, abs=20 * se)
    assert ci.na4(doubled) == pytest.approx(3.0, abs=5 * se)


def test_baseline_change_needs_the_same_angular_grid():
    with pytest.raises(ParameterError, match="same angular grid"):
        ci.baseline_residual_difference(np.sin(Z1 * THETA), np.sin(Z1 * THETA[::2]), Z1)
