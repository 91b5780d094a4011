"""compute_features, its contract, its bad-input errors, and the `gearlib features` report."""

import json
import math

import numpy as np
import pandas as pd
import pytest

from gearlib import cli
from gearlib.core.io import write_parquet
from gearlib.signals import condition_indicators as ci
from gearlib.signals import indices
from gearlib.signals.features import (
    BASELINE_FEATURE_DESCRIPTIONS,
    BASELINE_FEATURE_NAMES,
    BASELINE_FEATURE_UNITS,
    FEATURE_NAMES,
    FEATURE_UNITS,
    baseline_reference,
    baseline_window,
    compute_features,
    features_report,
)
from gearlib.core.parameters import ParameterError

FS, SPEED, Z1, Z2 = 20_000.0, 1000.0, 36, 90
F_S = SPEED / 60.0
MOD = {1: 0.3, 2: 0.1}  # shaft order -> modulation depth


def gear_window(n=4000, noise=0.05, seed=0):
    """0.2 s of an amplitude-modulated mesh tone plus white noise (whole revolutions: 3)."""
    t = np.arange(n) / FS
    mod = 1 + sum(m * np.cos(2 * np.pi * k * F_S * t) for k, m in MOD.items())
    x = 2.0 * mod * np.sin(2 * np.pi * Z1 * F_S * t) + 0.5 * np.sin(2 * np.pi * 2 * Z1 * F_S * t)
    return x + noise * np.random.default_rng(seed).standard_normal(n)


def test_contract_names_units_and_finiteness():
    feats = compute_features(gear_window(), FS, SPEED, Z1, Z2)
    assert tuple(feats) == FEATURE_NAMES
    assert set(FEATURE_UNITS) == set(FEATURE_NAMES)
    for required in ("kurtosis", "margin_factor", "peak_factor", "waveform_factor", "impulse_factor",
                     "rms", "fm0", "fm4", "m6a", "m8a", "na4", "nb4", "er", "ser"):
        assert required in feats
        assert FEATURE_UNITS[required] in ("1", "[x]")
    assert all(isinstance(v, float) and math.isfinite(v) for v in feats.values())


def test_values_agree_with_the_closed_forms_they_come_from():
    x = gear_window(noise=0.0)
    feats = compute_features(x, FS, SPEED, Z1, Z2)
    for name in indices.TIME_DOMAIN_UNITS:
        assert feats[name] == pytest.approx(getattr(indices, name)(x), rel=1e-12)
    # SER of A (1 + sum m_k cos) sin: sum of the m_k; the mesh line has amplitude A = 2
    assert feats["ser"] == pytest.approx(sum(MOD.values()), rel=1e-9)
    assert feats["mesh_amplitude"] == pytest.approx(2.0, rel=1e-9)
    # the envelope 2 (1 + 0.3 cos + 0.1 cos 2 theta): variance 2^2 (0.3^2 + 0.1^2) / 2
    assert feats["envelope_variance"] == pytest.approx(4 * (0.09 + 0.01) / 2, rel=1e-6)


@pytest.mark.parametrize("scale, offset", [(1e-9, 0.0), (1e9, 0.0), (1.0, 50.0)])
def test_dimensionless_features_do_not_depend_on_units_and_stay_finite(scale, offset):
    """Same window in other units (m vs nm) or riding on a mean (a force): finite, and the
    dimensionless indicators that ignore the mean are unchanged."""
    x = gear_window()
    ref = compute_features(x, FS, SPEED, Z1, Z2)
    feats = compute_features(scale * (x + offset), FS, SPEED, Z1, Z2)
    assert all(math.isfinite(v) for v in feats.values())
    mean_free = ("skewness", "kurtosis", "ser", "fm4", "m6a", "m8a", "na4", "nb4", "er")
    for name in mean_free if offset else [n for n in FEATURE_NAMES if FEATURE_UNITS[n] == "1"]:
        assert feats[name] == pytest.approx(ref[name], rel=1e-9), name


def test_pure_noise_window_is_valid():
    feats = compute_features(np.random.default_rng(4).standard_normal(4000), FS, SPEED, Z1, Z2)
    assert all(math.isfinite(v) for v in feats.values())
    assert feats["fm4"] == pytest.approx(3.0, abs=0.6)  # 1024 Gaussian samples


def test_noise_free_regular_signal_gives_documented_limit():
    """Only mesh harmonics: residual and difference signal vanish; FM4..NB4 take the limit 0."""
    t = np.arange(4000) / FS
    x = np.sin(2 * np.pi * Z1 * F_S * t) + 0.3 * np.cos(2 * np.pi * 2 * Z1 * F_S * t)
    feats = compute_features(x, FS, SPEED, Z1, Z2)
    assert all(math.isfinite(v) for v in feats.values())
    for name in ("fm4", "m6a", "m8a", "na4", "nb4", "er", "ser"):
        assert feats[name] == pytest.approx(0.0, abs=1e-6), name


def test_baseline_variances_normalise_na4_and_nb4():
    x = gear_window()
    own = compute_features(x, FS, SPEED, Z1, Z2)
    base = compute_features(x, FS, SPEED, Z1, Z2, na4_baseline_variance=2 * own["residual_variance"],
                            nb4_baseline_variance=0.5 * own["envelope_variance"])
    assert base["na4"] == pytest.approx(own["na4"] / 4, rel=1e-6)
    assert base["nb4"] == pytest.approx(own["nb4"] * 4, rel=1e-6)
    assert base["fm4"] == own["fm4"]


def test_crack_like_impulse_raises_impulsive_indicators():
    """A once-per-revolution decaying burst (a cracked tooth's impact) raises the impulsive indices.

    The mesh tone dominates the raw window, so its kurtosis hardly moves; the difference and
    residual signals strip the mesh harmonics first, which is why FM4, NA4 and M6A see it.
    """
    healthy = gear_window(n=3600, noise=0.05)
    t = np.arange(3600) / FS
    phase = (t * F_S) % 1.0
    burst = 3.0 * np.exp(-phase / 0.01) * np.sin(2 * np.pi * 3000.0 * t)
    h = compute_features(healthy, FS, SPEED, Z1, Z2)
    c = compute_features(healthy + burst, FS, SPEED, Z1, Z2)
    for name in ("peak_factor", "impulse_factor", "margin_factor"):
        assert c[name] > 1.2 * h[name], name
    for name in ("fm4", "na4", "m6a"):
        assert c[name] > 2.0 * h[name], name
    assert c["fm4"] / h["fm4"] > c["kurtosis"] / h["kurtosis"] > 1.0


# One revolution of 2^14 samples (60 rpm, fs = 16384 Hz), TSA on the same grid: the TSA of a
# window is the window itself, and sample moments are tight.
PER_REV = 2**14
LONG = dict(fs_hz=float(PER_REV), speed_rpm=60.0, teeth_pinion=Z1, teeth_gear=Z2, samples_per_revolution=PER_REV)
ANGLE = 2 * np.pi * np.arange(PER_REV) / PER_REV


def test_baseline_features_of_noise_against_a_noisy_baseline():
    """Window and baseline: the same mesh pattern and manufacturing-like errors, each with its own
    white noise of standard deviation sigma. Residual and difference signals of noise are
    Gaussian: NA4* = 3 (the baseline's residual variance is the window's), r_b is Gaussian
    (kurtosis 3) and holds the two records' noise, so var(r_b) / V_r = 1 + 1/M for a baseline
    TSA averaged over M noisy windows. Tolerances: 5 standard errors for N = 2^14 samples
    (kurtosis sqrt(24/N), NA4* sqrt(96/N), a variance ratio sqrt(2/N) relative)."""
    rng = np.random.default_rng(17)
    errors = np.zeros(PER_REV)
    for k in range(3, 200):  # manufacturing-like content at low and mesh-sideband orders
        errors += 0.05 * rng.standard_normal() * np.cos(k * ANGLE + rng.uniform(0, 2 * np.pi))
    clean = np.sin(Z1 * ANGLE) + 0.3 * np.sin(2 * Z1 * ANGLE) + errors
    sigma = 0.2
    window = clean + sigma * rng.standard_normal(PER_REV)
    record = [baseline_window(clean + sigma * rng.standard_normal(PER_REV), **LONG) for _ in range(5)]
    n = PER_REV
    for matching, m in (([True, False, False, False, False], 1), ([True] * 5, 5)):
        f = compute_features(window, **LONG, baseline=baseline_reference(record, matching))
        assert tuple(f) == FEATURE_NAMES + BASELINE_FEATURE_NAMES
        assert f["residual_bl_kurtosis"] == pytest.approx(3.0, abs=5 * math.sqrt(24 / n))
        assert f["difference_bl_kurtosis"] == pytest.approx(3.0, abs=5 * math.sqrt(24 / n))
        # the noise-only residual against the baseline's residual variance, which also holds the errors
        v_noise = np.mean([np.var(ci.residual_signal(w["tsa"] - clean, Z1)) for w in record])
        v_r = np.mean([w["residual_variance"] for w in record])
        assert f["residual_bl_energy"] == pytest.approx((1 + 1 / m) * v_noise / v_r, rel=5 * math.sqrt(2 / n))
    # NA4*: the window's residual (errors + noise) over the baseline's mean residual variance
    r = ci.residual_signal(window, Z1)
    assert f["na4_star"] == pytest.approx(np.mean((r - r.mean()) ** 4) / v_r**2, rel=1e-12)
    # a baseline made of the window's own record: NA4* is the record's NA4
    own = compute_features(window, **LONG, baseline=baseline_reference([baseline_window(window, **LONG)], [True]))
    assert own["na4_star"] == pytest.approx(own["na4"], rel=1e-12)
    assert own["residual_bl_energy"] == own["difference_bl_kurtosis"] == 0.0
    assert all(own[f"delta_{name}"] == 0.0 for name in FEATURE_NAMES)


def test_baseline_features_see_a_crack_impulse_that_the_errors_hide():
    """Noise-free: errors 50 times the impulse's amplitude, shared by the window and its baseline
    (recorded at 3 % less torque: weaker mesh harmonics). The record's own FM4 stays Gaussian-like,
    the baseline-relative FM4 is the impulse's alone; each delta is the difference of the
    two records' own features."""
    rng = np.random.default_rng(5)
    errors = 0.5 * rng.standard_normal(PER_REV)
    mesh = np.sin(Z1 * ANGLE) + 0.3 * np.sin(2 * Z1 * ANGLE)
    impulse = 0.01 * (np.arange(PER_REV) == 999)
    window = mesh + errors + impulse
    base = baseline_window(0.97 * mesh + errors, **LONG)
    f = compute_features(window, **LONG, baseline=baseline_reference([base], [True]))
    alone = ci.fm4(ci.difference_signal(impulse - impulse.mean() + mesh, Z1))
    assert f["difference_bl_kurtosis"] == pytest.approx(alone, rel=1e-6)
    assert f["fm4"] < 4.0 < 1000.0 < f["difference_bl_kurtosis"]
    plain = compute_features(window, **LONG)
    for name in FEATURE_NAMES:
        assert f[f"delta_{name}"] == pytest.approx(plain[name] - base[name], rel=1e-12, abs=1e-15), name


def test_baseline_feature_contract_and_errors():
    assert set(BASELINE_FEATURE_UNITS) == set(BASELINE_FEATURE_DESCRIPTIONS) == set(BASELINE_FEATURE_NAMES)
    assert all(BASELINE_FEATURE_UNITS[f"delta_{n}"] == FEATURE_UNITS[n] for n in FEATURE_NAMES)
    record = [baseline_window(gear_window(seed=s), FS, SPEED, Z1, Z2) for s in range(2)]
    with pytest.raises(ParameterError, match="phase of the hunting"):
        baseline_reference(record, [False, False])
    with pytest.raises(ValueError):
        baseline_reference(record, [True])
    ref = baseline_reference(record, [True, False])
    with pytest.raises(ParameterError, match="samples per revolution"):
        compute_features(gear_window(), FS, SPEED, Z1, Z2, samples_per_revolution=512, baseline=ref)
    t = np.arange(4000) / FS
    regular = np.sin(2 * np.pi * Z1 * F_S * t)  # no residual content: cannot normalise NA4*
    with pytest.raises(ParameterError, match="residual_variance"):
        baseline_reference([baseline_window(regular, FS, SPEED, Z1, Z2)], [True])


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(x=[]), "samples"),
        (dict(x=np.full(4000, 3.0)), "constant"),
        (dict(x=np.r_[gear_window()[:-1], np.nan]), "non-finite"),
        (dict(x=np.r_[gear_window()[:-1], -np.inf]), "non-finite"),
        (dict(x=gear_window()[:1000]), "less than one pinion revolution"),
        (dict(speed_rpm=0.0), "speed_rpm"),
        (dict(speed_rpm=-1000.0), "speed_rpm"),
        (dict(fs_hz=1500.0), "cannot resolve the mesh band"),
        (dict(fs_hz=float("nan")), "fs_hz"),
        (dict(teeth_pinion=0), "teeth_pinion"),
        (dict(teeth_gear=2.5), "teeth_gear"),
        (dict(na4_baseline_variance=-1.0), "baseline"),
        (dict(x=np.sin(2 * np.pi * 10 * F_S * np.arange(4000) / FS)), "no content at the mesh frequency"),
    ],
)
def test_bad_input_raises_clear_error(kwargs, message):
    args = dict(x=gear_window(), fs_hz=FS, speed_rpm=SPEED, teeth_pinion=Z1, teeth_gear=Z2) | kwargs
    with pytest.raises(ParameterError, match=message):
        compute_features(**args)


@pytest.fixture
def signal_file(tmp_path):
    n = 6000
    df = pd.DataFrame({"time_s": np.arange(n) / FS, "acc_y2": gear_window(n, seed=1),
                       "dte": 1e-6 * (5 + gear_window(n, seed=2))})
    meta = {"speed_rpm": SPEED, "teeth_pinion": Z1, "teeth_gear": Z2, "fs_hz": FS, "crack_depth_m": 0.0}
    return write_parquet(df, tmp_path / "signals.parquet", meta, {"time_s": "s", "acc_y2": "m/s^2", "dte": "m"})


def test_features_report_json_and_text(signal_file):
    table = json.loads(features_report(signal_file, as_json=True))
    assert list(table) == ["acc_y2", "dte"]
    assert list(table["dte"]) == list(FEATURE_NAMES)
    x = pd.read_parquet(signal_file)["acc_y2"].to_numpy()
    assert table["acc_y2"]["kurtosis"] == pytest.approx(indices.kurtosis(x), rel=1e-12)
    one = json.loads(features_report(signal_file, channel="dte", as_json=True))
    assert list(one) == ["dte"]
    text = features_report(signal_file)
    assert "kurtosis" in text and "acc_y2" in text and "unit" in text


def test_features_report_leaves_out_the_drive_channels(tmp_path):
    """A file of `gearlib simulate` with a drive's speed and load: they are not vibration, so no indicators."""
    n = 6000
    df = pd.DataFrame({"time_s": np.arange(n) / FS, "acc_y2": gear_window(n, seed=1),
                       "speed_rpm_actual": np.full(n, SPEED), "load_torque_Nm": np.full(n, 100.0)})
    meta = {"speed_rpm": SPEED, "teeth_pinion": Z1, "teeth_gear": Z2, "fs_hz": FS, "crack_depth_m": 0.0}
    path = write_parquet(df, tmp_path / "drive.parquet", meta, {"time_s": "s", "acc_y2": "m/s^2",
                                                                 "speed_rpm_actual": "rpm", "load_torque_Nm": "N m"})
    assert list(json.loads(features_report(path, as_json=True))) == ["acc_y2"]


def test_features_report_gives_the_units_of_the_file(signal_file):
    """The channel's unit from the file (m/s^2 here) in place of [x]; a key when channels differ."""
    rows = {line.split()[0]: line.split()[1] for line in features_report(signal_file, channel="acc_y2").splitlines()[1:]}
    assert rows["rms"] == "m/s^2" and rows["residual_variance"] == "(m/s^2)^2" and rows["kurtosis"] == "1"
    rows = {line.split()[0]: line.split()[1] for line in features_report(signal_file, channel="dte").splitlines()[1:]}
    assert rows["mesh_amplitude"] == "m" and rows["envelope_variance"] == "m^2"
    both = features_report(signal_file).splitlines()
    assert both[-1] == "[x]: the channel's unit (acc_y2 m/s^2, dte m)"


def test_features_report_bad_input(signal_file, tmp_path):
    with pytest.raises(ParameterError, match="available: acc_y2, dte"):
        features_report(signal_file, channel="acc_y9")
    with pytest.raises(ParameterError, match="does not exist"):
        features_report(tmp_path / "missing.parquet")
    bare = write_parquet(pd.DataFrame({"x": gear_window()}), tmp_path / "bare.parquet")
    with pytest.raises(ParameterError, match="speed_rpm"):
        features_report(bare)


def test_cli_features(signal_file, capsys):
    assert cli.main(["features", str(signal_file), "--channel", "acc_y2", "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)["acc_y2"]) == set(FEATURE_NAMES)
    assert cli.main(["features", str(signal_file), "--channel", "nope"]) == 2
    assert "nope" in capsys.readouterr().err
