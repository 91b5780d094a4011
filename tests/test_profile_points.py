"""Tests of gearlib.dynamics.profile_points and of profile runs through gearlib.data (runs, jobs, assembly).

References: the ramp's nominal angle inverted in closed form (a quadratic), the exact revolution
boundaries of a constant speed, the seed keys as documented, and constant-speed runs simulated
without any profile point beside them.
"""

import math

import numpy as np
import pandas as pd
import pytest

from gearlib.core import seeds
from gearlib.core.channels import DRIVE_CHANNELS
from gearlib.core.io import read_table
from gearlib.core.parameters import ParameterError, load_config, merge_config, validate_config
from gearlib.core.variants import variant_config
from gearlib.data.assembly import build_dataset
from gearlib.data.jobs import write_runs
from gearlib.data.runs import encoder_pulses_s, run_id
from gearlib.dynamics.profile_points import ProfilePoint, profile_points, revolution_times_s, transient_end_s
from gearlib.dynamics.speed_profile import ramp, sinusoidal
from gearlib.dynamics.variation import torque_factor, whole_revolutions_s
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.signals.windows import window_speed_rpm

RAMP = {"kind": "ramp", "speed_rpm": 1000.0, "end_rpm": 1500.0, "start_s": 0.06, "ramp_s": 0.5}


def test_time_at_angle_inverts_the_ramp_in_closed_form():
    """Phi = w0 t before t0, w0 t + a (t - t0)^2 / 2 on the ramp: its root of a quadratic (measured to 1e-12 s)."""
    profile = ramp(600.0, 1500.0, 0.1, 1.0)
    w0, a = 2 * math.pi * 10.0, 2 * math.pi * 15.0  # rad/s, rad/s^2 (900 rpm over 1 s)
    angles = 2 * math.pi * np.array([0.5, 1.0, 3.0, 7.5])
    t = profile.time_at_angle_s(angles)
    # before t0 = 0.1 s (Phi(t0) = 2 pi rad): t = Phi / w0; after: t0 + (-w0 + sqrt(w0^2 + 2 a (Phi - w0 t0))) / a
    after = 0.1 + (-w0 + np.sqrt(w0 ** 2 + 2 * a * (angles - w0 * 0.1))) / a
    expected = np.where(angles <= w0 * 0.1, angles / w0, after)
    np.testing.assert_allclose(t, expected, rtol=0, atol=1e-11)


def test_transient_ends_at_a_whole_revolution_and_at_constant_speed_as_before():
    """Where the speed is still n(0) the end is whole_revolutions_s's; a ramp or sinusoid inside the
    transient moves it to where Phi is 2 pi k (measured: the sinusoid's Phi there 2 pi k to 1e-11 rad)."""
    late = ramp(1000.0, 1500.0, 1.0, 1.0)
    assert transient_end_s(late, 0.1) == pytest.approx(whole_revolutions_s(0.1, 1000.0), abs=1e-11)
    for profile in (ramp(1000.0, 1500.0, 0.06, 0.5), sinusoidal(1000.0, 100.0, 5.0)):
        end = transient_end_s(profile, 0.1)
        turns = profile.angle_rad(np.array([end]))[0] / (2 * math.pi)
        assert end >= 0.1 and abs(turns - round(turns)) < 1e-10
        assert profile.angle_rad(np.array([0.1]))[0] / (2 * math.pi) > round(turns) - 1


def test_ideal_encoder_pulses_are_the_exact_revolution_boundaries_at_constant_speed():
    """A ramp that starts after the record is a constant speed over it: pulses 60/n apart (to 1e-11 s), and
    the window speed of any revolutions is n."""
    profile = ramp(1200.0, 1500.0, 5.0, 1.0)
    pulses = revolution_times_s(profile, 0.1, 0.6)
    np.testing.assert_allclose(np.diff(pulses), 0.05, rtol=0, atol=1e-11)
    assert pulses[0] == pytest.approx(0.1, abs=1e-11) and len(pulses) == 11
    assert window_speed_rpm(pulses - 0.1 + 0.01, 20000, 20000.0) == pytest.approx(1200.0, rel=1e-9)


def test_profile_points_refuse_bad_values_naming_key_range_and_unit():
    config = load_config()
    bad = merge_config(config, {"grid": {"profiles": {"fluctuating": {"amplitude_rpm": 1200.0}}}})
    with pytest.raises(ParameterError, match=r"grid\.profiles\.fluctuating\.amplitude_rpm = 1200\.0 rpm is outside "
                                             r"the allowed range \[0, 1000\] rpm"):
        profile_points(bad)
    with pytest.raises(ParameterError, match=r"grid\.profiles\.ramp\.end_rpm = -5\.0 is outside the allowed range "
                                             r"\[0, 100000\]"):
        validate_config(merge_config(config, {"grid": {"profiles": {"ramp": {"end_rpm": -5.0}}}}))
    with pytest.raises(ParameterError, match=r"grid\.profiles\.ramp\.kind: 'table' is not one of"):
        validate_config(merge_config(config, {"grid": {"profiles": {"ramp": {"kind": "table"}}}}))
    # the default points are valid; none runs without a torque, and a null point is dropped
    assert [p.name for p in profile_points(config)] == ["ramp", "fluctuating"]
    assert profile_points(merge_config(config, {"grid": {"profile_torques_Nm": []}})) == ()
    assert [p.name for p in profile_points(merge_config(config, {"grid": {"profiles": {"ramp": None}}}))] == ["fluctuating"]


def test_profile_runs_draw_from_streams_of_their_own_and_constant_runs_as_documented():
    """A constant run's torque draw is the documented seed key (stream, grid key, specimen) unchanged; a
    profile run at the same n(0) adds (PROFILE_KEY, crc32(name)) and draws another."""
    config = load_config()
    z = np.random.default_rng(np.random.SeedSequence(config["seed"], spawn_key=(4, 0, 40000, 1000000, 1))).standard_normal()
    assert torque_factor(config, 0.0, 40.0, 1000.0, 1) == math.exp(0.02 * z)
    assert torque_factor(config, 0.0, 40.0, 1000.0, 1, profile="fluctuating") != torque_factor(config, 0.0, 40.0, 1000.0, 1)
    assert seeds.profile_key(None) == () and seeds.profile_key("ramp")[0] == seeds.PROFILE_KEY
    assert run_id("realistic", 0.3, 40.0, 1000.0, 2, profile="ramp") == "realistic-q0.3-T40.0-ramp-s2"


def _job(tmp_path, variant, runs, overlay=None):
    base = merge_config(load_config(), {"specimens": {"count": 1}, "noise": {"snr_db": [40.0]},
                                        "features": {"record_revolutions": 4, "record_channels": ["acc_y2"],
                                                     "revolutions_per_window": 1, "windows_per_run": 3},
                                        **(overlay or {})})
    config = variant_config(base, variant, "config/variants")
    sim = {k: config[k] for k in ("gear_pair", "crack", "disks", "pinion_shaft", "gear_shaft", "stiffness", "drive",
                                   "simulation", "seed", "specimens", "errors", "sensor", "variant", "features")}
    feat = {"gear_pair": config["gear_pair"], "seed": config["seed"], "features": config["features"],
            "noise": config["noise"], "sensor": config["sensor"], "dataset": {"window_dtype": "float32"}}
    tmp_path.mkdir(parents=True, exist_ok=True)
    paths = {k: [tmp_path / f"{i}_{k}.parquet" for i in range(len(runs))] for k in ("s", "f", "w", "r")}
    list(write_runs(sim, feat, stiffness_table_from_config(sim, 0.0), 0.0, runs, *paths.values()))
    return base, paths


@pytest.mark.parametrize("variant", ["idealised", "realistic"])
def test_profile_windows_hold_whole_revolutions_at_their_mean_speed(tmp_path, variant):
    """Each window of a ramp run spans R revolutions between its pulses; its window_speed_rpm is 60 R / their
    span, and the nominal profile's mean speed over the same revolutions (closed-form Phi inverted) agrees:
    exactly for the ideal encoder, to the torsional vibration for the tacho (measured 1.0e-5 relative). The
    windows differ in length and a constant run simulated beside the profile run is unchanged."""
    point = ProfilePoint("ramp", RAMP)
    constant = (40.0, 1000.0, 0)
    _, alone = _job(tmp_path / "alone", variant, [constant])
    _, paths = _job(tmp_path / "both", variant, [constant, (40.0, 1000.0, 0, point.to_dict())])
    for k in ("f", "w", "r"):
        pd.testing.assert_frame_equal(pd.read_parquet(alone[k][0]), pd.read_parquet(paths[k][0]))
    windows = pd.read_parquet(paths["w"][1]).query("channel == 'acc_y2'")
    windows = windows[windows["noise_level"] == windows["noise_level"].iloc[0]]
    features = pd.read_parquet(paths["f"][1])
    assert set(windows["profile"]) == {"ramp"} and windows["run_id"].iloc[0] == f"{variant}-q0.0-T40.0-ramp-s0"
    assert (features["speed_rpm"] == 1000.0).all()
    lengths = windows["samples"].map(len).tolist()
    assert len(set(lengths)) == len(lengths)  # a run-up: each window shorter than the one before
    assert lengths == sorted(lengths, reverse=True)
    profile = point.speed_profile()
    start = transient_end_s(profile, 0.1)
    nominal = revolution_times_s(profile, start, start + 1.0)
    fs = 20000.0
    tolerance = 1e-12 if variant == "idealised" else 1e-4
    for _, row in windows.iterrows():
        pulses = np.asarray(row["tacho_pulses_s"])
        speed = window_speed_rpm(pulses, len(row["samples"]), fs)
        assert row["window_speed_rpm"] == speed
        k = row["window_id"] + 1  # the first window starts at the record's second pulse
        assert speed == pytest.approx(60.0 / (nominal[k + 1] - nominal[k]), rel=tolerance)
    records = pd.read_parquet(paths["r"][1])
    for _, row in records.iterrows():
        n = row["revolutions_averaged"]
        assert row["window_speed_rpm"] == pytest.approx(60.0 * n / (nominal[1 + n] - nominal[1]), rel=tolerance)


def test_assembly_with_profile_runs_keeps_the_constant_rows_as_without(tmp_path):
    """build_dataset of constant runs alone and with profile runs of another point: the constant rows, new
    columns dropped, equal value for value, and the profile rows after them within their class."""
    point = ProfilePoint("ramp", RAMP)
    base, paths = _job(tmp_path / "runs", "idealised", [(40.0, 1000.0, 0), (40.0, 1500.0, 0),
                                                        (40.0, 1000.0, 0, point.to_dict())])
    config = merge_config(base, {"grid": {"crack_depth_mm": [0.0], "profiles": {"ramp": RAMP, "fluctuating": None},
                                          "profile_torques_Nm": [40.0]}})
    without = build_dataset(paths["f"][:2], paths["w"][:2], paths["r"][:2], tmp_path / "without",
                            merge_config(config, {"grid": {"profile_torques_Nm": []}}))
    with_ = build_dataset(paths["f"], paths["w"], paths["r"], tmp_path / "with", config)
    for name in ("features", "windows", "records", "runs"):
        a, b = read_table(without[name]), read_table(with_[name])
        assert b["profile"].tolist() == sorted(b["profile"], key=lambda p: p != "constant")
        kept = b[b["profile"] == "constant"].reset_index(drop=True)
        # the idealised windows gain tacho_pulses_s (the profile rows' encoder pulses), null in the constant rows
        assert set(kept.columns) - set(a.columns) <= {"tacho_pulses_s", *DRIVE_CHANNELS} and kept.drop(columns=a.columns).isna().all().all()
        pd.testing.assert_frame_equal(a, kept[a.columns])
        assert set(b["profile"]) == {"constant", "ramp"}


LOADED = {**RAMP, "load_torque": {"kind": "random", "rms_fraction": 0.02, "bandwidth_hz": 20.0}}


def test_a_profile_run_carries_its_actual_speed_and_load_with_each_window(tmp_path):
    """A ramp point with a random load (rms 2 % of T_e0, flat to 20 Hz) under a 10 Hz speed loop, realistic
    variant: each window row holds the speed_rpm_actual and load_torque_Nm samples of its span. The actual
    speed is that of station 1, whose angle the tacho reads, so its mean between a window's first and last
    pulse is 60 R / their span (measured 1e-5 to 7e-5 relative: the pulses are timed between samples, the mean is
    taken over whole samples); the load moves about its mean T_e0 = T_p z2 / z1, the torque draw applied (measured
    0.4-2.4 % std in a window, at most 3.9 % off the mean). A constant run beside it records neither (null)."""
    point = ProfilePoint("ramp", LOADED)
    config, paths = _job(tmp_path, "realistic", [(40.0, 1000.0, 0), (40.0, 1000.0, 0, point.to_dict())],
                         {"drive": {"speed_loop_bandwidth_hz": 10.0}})
    constant = pd.read_parquet(paths["w"][0])
    assert not {"speed_rpm_actual", "load_torque_Nm"} & set(constant.columns)
    windows = pd.read_parquet(paths["w"][1])
    windows = windows[(windows["channel"] == "acc_y2") & (windows["noise_level"] == windows["noise_level"].iloc[0])]
    fs = 20000.0
    factor = torque_factor(config, 0.0, 40.0, 1000.0, 0, profile="ramp")
    mean_load = 40.0 * factor * 90 / 36
    for _, row in windows.iterrows():
        speed, load = np.asarray(row["speed_rpm_actual"]), np.asarray(row["load_torque_Nm"])
        assert speed.size == load.size == len(row["samples"])
        pulses = np.asarray(row["tacho_pulses_s"])
        inside = pulses[(pulses * fs >= 18) & (pulses * fs <= speed.size - 19)]
        t = np.arange(speed.size) / fs
        span = (t >= inside[0]) & (t <= inside[-1])
        mean_speed = np.trapezoid(speed[span], t[span]) / (t[span][-1] - t[span][0])
        assert mean_speed == pytest.approx(row["window_speed_rpm"], rel=2e-4)
        assert np.abs(load / mean_load - 1.0).max() < 4 * 0.02 and load.std() > 0.002 * mean_load


def test_a_random_load_without_the_speed_loop_is_refused_before_any_run():
    """The ideal drive has no feedback: a point's random load needs drive.speed_loop_bandwidth_hz > 0, and its
    keys' ranges are checked with the point's (both name the key, the range and the unit)."""
    config = merge_config(load_config(), {"grid": {"profiles": {"ramp": LOADED}}})
    with pytest.raises(ParameterError, match=r"drive\.speed_loop_bandwidth_hz = 0\.0 Hz.*\(0, 50\] Hz"):
        profile_points(config)
    bad = merge_config(config, {"drive": {"speed_loop_bandwidth_hz": 10.0},
                                "grid": {"profiles": {"ramp": {"load_torque": {"rms_fraction": 0.5}}}}})
    with pytest.raises(ParameterError, match=r"grid\.profiles\.ramp\.load_torque\.rms_fraction = 0\.5"):
        profile_points(bad)
