"""Tests of gearlib.data.runs: one run's windows, noise and features, and its baseline record.

Synthetic signals stand in for simulations here (a mesh-frequency tone with a once-per-revolution
pulse), so these tests do not depend on the dynamics (but the last, one real run of the sensor
path); tests/test_workflow.py runs the real thing.
"""

import math

import numpy as np
import pandas as pd
import pytest

from gearlib.core.parameters import ParameterError, load_config
from gearlib.core.variants import variant_config
from gearlib.core.seeds import noise_rng
from gearlib.data.runs import baseline_record, labels, run_tables
from gearlib.dynamics.variation import simulate_specimen
from gearlib.physics.faults import FaultCase
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.signals.adc import lsb
from gearlib.signals.order_tracking import TACHO_MARGIN
from gearlib.signals.features import FEATURE_NAMES, compute_features
from gearlib.signals.noise import floor_std, noise_model
from gearlib.sensors.path import sensor_config
from gearlib.signals.windows import recorded_duration_s

FS = 20000.0


def synthetic_signals(speed_rpm, duration_s, crack_pulse, channels=("acc_y2", "dte"), fs=FS):
    """A mesh tone (z1 = 36 per revolution) plus a pulse each revolution, sampled from t = 0."""
    t = np.arange(int(duration_s * fs)) / fs
    f_s = speed_rpm / 60.0
    phase = (t * f_s) % 1.0
    out = {"time_s": t}
    for i, c in enumerate(channels):
        out[c] = (1.0 + i) * (np.sin(2 * np.pi * 36 * f_s * t) + crack_pulse * np.exp(-((phase - 0.3) / 0.005) ** 2))
    return pd.DataFrame(out)


@pytest.fixture
def config():
    c = load_config()
    c["features"] = {"record_revolutions": 3, "record_channels": ["acc_y2", "dte"], "revolutions_per_window": 1,
                     "windows_per_run": 3}
    c["noise"]["snr_db"] = [30.0, 10.0]
    c["variant_sections"] = {name: {"errors": variant_config(c, name)["errors"]} for name in ("idealised", "realistic")}
    return c


def test_labels_ascending_healthy_first():
    assert labels([0.5, 0.0, 1.1]) == {("healthy", 0.0): (0, "healthy"), ("pitch_crack", 0.5): (1, "crack_0.5mm"),
                                       ("pitch_crack", 1.1): (2, "crack_1.1mm")}


def test_labels_put_the_tooth_faults_after_the_pitch_crack_in_their_order():
    cases = [FaultCase("missing_tooth", 1.0, ""), FaultCase("spall", 1.0, "mm"), FaultCase("tip_chip", 1.8, "mm"),
             FaultCase("tip_chip", 0.6, "mm")]
    assert list(labels([0.0, 0.3], cases).values()) == [
        (0, "healthy"), (1, "crack_0.3mm"), (2, "tip_chip_0.6mm"), (3, "tip_chip_1.8mm"), (4, "spall_1.0mm"),
        (5, "missing_tooth")]


def _run(q, specimen=0, speed=1000.0, variant="idealised"):
    return {"variant": variant, "crack_depth_mm": q, "input_torque_Nm": 40.0, "speed_rpm": speed, "specimen": specimen,
            "fs_hz": FS}


def test_run_tables_rows_noise_and_recomputable_features(config):
    run = _run(0.5)
    duration = recorded_duration_s(FS, 1000.0, 1, 3)
    signals = synthetic_signals(1000.0, duration, crack_pulse=0.5)
    features, windows, records = run_tables(signals, run, config)
    assert len(features) == len(windows) == 3 * 2 * 2  # windows x channels x SNR levels
    assert len(records) == 2 * 2 * 2 and set(records["revolutions_averaged"]) == {1, 3}  # N x channels x SNR
    assert set(features.columns) >= {"run_id", "window_id", "noise_level", "channel", *FEATURE_NAMES}
    assert np.isfinite(features[list(FEATURE_NAMES)].to_numpy()).all()
    # Noise: the stored window minus the clean one has the variance the SNR asks for.
    clean = signals["acc_y2"].to_numpy()[:3600]
    noisy = np.concatenate(list(windows.query("channel == 'acc_y2' and noise_level == 'SNR 10 dB'")["samples"]))
    measured = 10 * math.log10(np.var(clean) / np.var(noisy - clean))
    assert measured == pytest.approx(10.0, abs=0.5)  # 3600 samples: 0.1 dB std
    assert windows["samples"].iloc[0].dtype == np.float32
    # Each feature row is exactly compute_features of the stored float32 window.
    row = windows.iloc[5]
    expected = compute_features(row["samples"].astype(float), FS, 1000.0, 36, 90)
    got = features.iloc[5]
    assert (got["run_id"], got["window_id"], got["channel"], got["noise_level"]) == \
        (row["run_id"], row["window_id"], row["channel"], row["noise_level"])
    for name in FEATURE_NAMES:
        assert got[name] == expected[name]


def _baseline_and_run(config, q=1.1, specimen=0):
    """Synthetic baseline record (healthy) and a run of the same specimen and operating point."""
    duration = recorded_duration_s(FS, 1000.0, 1, 3)
    base_run = {**_run(0.0, specimen), "baseline": True}
    record = baseline_record(synthetic_signals(1000.0, duration, crack_pulse=0.0), base_run, config)
    return record, _run(q, specimen), synthetic_signals(1000.0, duration, crack_pulse=q)


def test_baseline_record_and_features_relative_to_it(config):
    """The record holds every window's indicators and TSA; a run's delta_<f> is its own f minus the
    record's at the same phase of the hunting period (recomputed here from the stored values), and
    its baseline-relative rows name the record. The baseline's noise is its own draw."""
    record, run, signals = _baseline_and_run(config)
    assert len(record) == (3 + 2) * 2 * 2 and set(record["run_id"]) == {"idealised-baseline-T40.0-n1000.0-s0"}
    assert record["kind"].tolist() == (["window"] * 3 + ["record"] * 2) * 4
    assert record["revolutions_averaged"].tolist() == [1, 1, 1, 1, 3] * 4
    assert record["hunting_phase"].tolist() == [0, 1, 2, 0, 0] * 4  # 36/90 teeth: 5-revolution hunting period
    features, _, records = run_tables(signals, run, config, baseline=record)
    plain, _, plain_records = run_tables(signals, run, config)
    pd.testing.assert_frame_equal(records[plain_records.columns], plain_records)
    assert set(features["baseline_id"]) == {"idealised-baseline-T40.0-n1000.0-s0"}
    pd.testing.assert_frame_equal(features[plain.columns], plain)  # the window's own features unchanged
    for _, row in features.iterrows():
        base = record[(record["noise_level"] == row["noise_level"]) & (record["channel"] == row["channel"])
                      & (record["kind"] == "window") & (record["hunting_phase"] == row["window_id"] % 5)]
        assert len(base) == 1
        for name in FEATURE_NAMES:
            assert row[f"delta_{name}"] == pytest.approx(row[name] - base[name].iloc[0], rel=1e-12, abs=1e-300)
    # the crack pulse is in the run, not in its healthy baseline: the change signals see it (at 30 dB)
    _, healthy_run, healthy_signals = _baseline_and_run(config, q=0.0)
    healthy = run_tables(healthy_signals, healthy_run, config, baseline=record)[0]
    # healthy: the two records' independent noise only, var(r_b) / V_r = 1 + 1/M with M = 1 baseline window
    # per phase (a 1024-sample variance ratio: 6 % standard error, 5 of them allowed)
    np.testing.assert_allclose(healthy["residual_bl_energy"], 2.0, atol=0.3 * 2.0)
    clean = features["noise_level"] == "SNR 30 dB"
    assert features.loc[clean, "residual_bl_energy"].min() > 4 * 2.0
    # its own noise: not the q = 0 run's draw with the same keys
    base_run = {**_run(0.0), "baseline": True}
    assert not np.allclose(noise_rng(1, base_run, "dte", 30.0).normal(size=8),
                           noise_rng(1, _run(0.0), "dte", 30.0).normal(size=8))


def test_baseline_of_another_specimen_or_point_is_refused(config):
    record, run, signals = _baseline_and_run(config)
    with pytest.raises(ParameterError, match="needs the baseline record idealised-baseline-T40.0-n1000.0-s1"):
        run_tables(signals, {**run, "specimen": 1}, config, baseline=record)
    with pytest.raises(ParameterError, match="not a baseline record"):
        baseline_record(signals, run, config)


def test_sensor_path_tables_tacho_windows_housing_channel_and_quantised_samples():
    """One real run of the realistic variant's sensor path (errors of the idealised one, to stay lean)."""
    base = load_config()
    base["features"] = {"record_revolutions": 3, "record_channels": ["acc_y2", "dte"], "revolutions_per_window": 1,
                        "windows_per_run": 3}
    base["noise"]["snr_db"] = [40.0]
    plain = variant_config(base, "idealised")
    sensed = {**plain, "sensor": variant_config(base, "realistic")["sensor"]}
    table = stiffness_table_from_config(plain, 1.1e-3)
    speed = 1500.0
    per_rev = FS * 60 / speed  # 800 samples
    duration = recorded_duration_s(FS, speed, 1, 3, tachometer=True)
    assert duration * FS == pytest.approx(4 * per_rev + 2 * TACHO_MARGIN + 2)
    signals, meta = simulate_specimen(sensed, table, 1.1, 60.0, speed, 0, duration)
    assert list(signals.columns[-2:]) == ["acc_housing", "tacho"]
    features, windows, _ = run_tables(signals, meta["run"], sensed)
    assert "tacho" not in set(features["channel"]) and "acc_housing" in set(features["channel"])
    assert np.isfinite(features[list(FEATURE_NAMES)].to_numpy()).all()
    # windows from pulse to pulse with the interpolation's margin each side
    lengths = windows["samples"].map(len)
    assert set(lengths) <= {int(per_rev) + 2 * TACHO_MARGIN + k for k in (1, 2)}
    row = windows.query("channel == 'acc_y2'").iloc[1]
    pulses = row["tacho_pulses_s"]
    assert pulses.size == 4  # the window's two, the one before and the one after (the middle window)
    assert pulses[1] * FS == pytest.approx(TACHO_MARGIN, abs=1.0)
    assert (pulses[2] - pulses[1]) * speed / 60 == pytest.approx(1.0, abs=1e-4)
    # quantised after the noise: every stored value is a level of the 16-bit converter (float32)
    adc = sensor_config(sensed).adc
    step = lsb(adc.bits, adc.full_scale["acc_housing"])
    samples = windows.query("channel == 'acc_housing'")["samples"].iloc[0].astype(float)
    np.testing.assert_allclose(samples / step, np.round(samples / step), atol=1e-3)
    assert np.unique(np.round(windows.query("channel == 'dte'")["samples"].iloc[0] / 1e-12)).size > 100  # not quantised
    # the features are those of the stored window and its pulses, as a user would recompute them
    expected = compute_features(row["samples"].astype(float), FS, speed, 36, 90, pulse_times_s=pulses)
    got = features.query("channel == 'acc_y2'").iloc[1]
    for name in FEATURE_NAMES:
        assert got[name] == expected[name]
    # the idealised variant's sensor section (all off) is the same as none
    off_signals, off_meta = simulate_specimen(plain, table, 1.1, 60.0, speed, 0, duration)
    for c in off_signals.columns:
        np.testing.assert_array_equal(off_signals[c].to_numpy(), signals[c].to_numpy())
    no_section = {k: v for k, v in plain.items() if k != "sensor"}
    off = run_tables(off_signals, off_meta["run"], plain)
    pd.testing.assert_frame_equal(off[0], run_tables(off_signals, off_meta["run"], no_section)[0],
                                  check_exact=True)
    assert "tacho_pulses_s" not in off[1].columns


def test_floor_noise_of_a_run_is_the_same_whatever_the_gears_do(config):
    """The floor model's noise in the stored windows does not change when the signal (here, a
    tenfold larger tone, as larger gear errors would give) changes; labels carry the density."""
    config["noise"]["model"] = "floor"
    config["dataset"]["window_dtype"] = "float64"  # float32 rounding would hide dte's nm-scale noise
    run = _run(0.5)
    duration = recorded_duration_s(FS, 1000.0, 1, 3)
    quiet = synthetic_signals(1000.0, duration, crack_pulse=0.5)
    loud = quiet.assign(**{c: 10.0 * quiet[c] for c in ("acc_y2", "dte")})
    model = noise_model(config)
    noise = {}
    for name, signals in (("quiet", quiet), ("loud", loud)):
        _, windows, _ = run_tables(signals, run, config)
        assert set(windows["noise_level"]) == {f"floor {d:g} ug/rtHz"
                                               for d in config["noise"]["floor"]["accelerometer_density_ug_per_rthz"]}
        noise[name] = {(r.noise_level, r.channel): r.samples.astype(float) - signals[r.channel].to_numpy()[
            r.start_sample:r.start_sample + len(r.samples)] for r in windows.itertuples()}
    for key, n in noise["quiet"].items():
        scale = np.abs(loud[key[1]]).max()
        np.testing.assert_allclose(noise["loud"][key], n, rtol=0, atol=1e-13 * scale)  # float64 rounding only
        density = {lv.label: lv.value for lv in model.levels}[key[0]]
        assert np.std(n) == pytest.approx(floor_std(key[1], density, model, FS), rel=0.1)  # 3600 samples: 1 % std


def test_a_clipping_converter_counts_its_clipped_samples_per_window(config):
    """sensor.adc.overrange: clip holds acc_y2 (a sine of amplitude 1 and a pulse) at a range of 0.9 and counts
    the clipped samples in each window and record; the unquantised dte counts none. Refused by default."""
    run = _run(0.5)
    signals = synthetic_signals(1000.0, recorded_duration_s(FS, 1000.0, 1, 3), crack_pulse=0.5)
    config["sensor"] = {"tachometer": False, "housing": None,
                        "adc": {"bits": 16, "range": {"acc_y2": 0.9}, "overrange": "clip"}}
    features, windows, records = run_tables(signals, run, config)
    acc = features[features["channel"] == "acc_y2"]
    assert (acc["adc_clipped_samples"] > 0).all()
    assert (features.loc[features["channel"] == "dte", "adc_clipped_samples"] == 0).all()
    assert windows["adc_clipped_samples"].tolist() == features["adc_clipped_samples"].tolist()
    for row in windows[windows["channel"] == "acc_y2"].itertuples():
        # at the rails: -0.9 or 0.9 less one step
        assert np.count_nonzero(np.abs(row.samples) >= 0.9 - 1.8 / 2**16 - 1e-7) >= row.adc_clipped_samples
        assert np.abs(row.samples).max() <= 0.9
    assert (records.loc[records["channel"] == "acc_y2", "adc_clipped_samples"] >= acc["adc_clipped_samples"].max()).all()
    config["sensor"]["adc"]["overrange"] = "refuse"
    with pytest.raises(ParameterError, match="outside the ADC range"):
        run_tables(signals, run, config)
