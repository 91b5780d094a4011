"""Speed profiles: their closed forms, what a ramp and a fluctuation do to the mesh (against closed
forms from the disks' inertias), and the refusals of bad profiles before any work."""

from functools import lru_cache

import numpy as np
import pytest
from scipy.integrate import quad

from gearlib.cli import main
from gearlib.core.parameters import ParameterError, System, load_config
from gearlib.core.variants import variant_config
from gearlib.dynamics import speed_profile
from gearlib.dynamics.model import base_radii_m
from gearlib.dynamics.simulate import simulate
from gearlib.dynamics.variation import simulate_specimen
from gearlib.physics.stiffness_table import stiffness_table_from_config

CONFIG = load_config()
SYSTEM = System.from_config(CONFIG)
FS = 20000.0
TORQUE = 40.0
Z1 = SYSTEM.gears.teeth_pinion
RB1, RB2 = base_radii_m(SYSTEM.gears)
RHO = RB1 / RB2
GEAR_LINE_INERTIA = sum(SYSTEM.inertia_kg_m2[3:])  # J_4 + J_5 + J_6 [kg·m²]
RAD_S = 2 * np.pi / 60  # rad/s per rpm


@lru_cache
def k_table():
    return stiffness_table_from_config(CONFIG, 0.0)["mesh_stiffness_N_per_m"].to_numpy()


def ramp_speed_rpm(t):
    """Issue 21's ramp: 600 rpm until 0.1 s, linearly to 1500 rpm by 1.1 s, then 1500 rpm."""
    return np.interp(t, [0.0, 0.1, 1.1], [600.0, 600.0, 1500.0])


def ramp_angle_rad(t):
    """Its nominal angle, integrated here piece by piece."""
    t = np.asarray(t, dtype=float)
    w0, w1 = 600 * RAD_S, 1500 * RAD_S
    a = (w1 - w0) / 1.0
    during = np.clip(t - 0.1, 0.0, 1.0)
    return w0 * np.minimum(t, 0.1) + w0 * during + 0.5 * a * during**2 + w1 * np.clip(t - 1.1, 0.0, None)


# --- the closed forms ------------------------------------------------------------------------------

@pytest.mark.parametrize("profile, speed", [
    (speed_profile.constant(1000.0), lambda t: 1000.0),
    (speed_profile.ramp(600.0, 1500.0, 0.1, 1.0), ramp_speed_rpm),
    (speed_profile.ramp(1500.0, 300.0, 0.0, 0.5), lambda t: np.interp(t, [0.0, 0.5], [1500.0, 300.0])),
    (speed_profile.sinusoidal(1000.0, 80.0, 7.0), lambda t: 1000.0 + 80.0 * np.sin(2 * np.pi * 7.0 * t)),
    (speed_profile.table([0.0, 0.2, 0.5, 0.9], [900.0, 1200.0, 1100.0, 1300.0]),
     lambda t: np.interp(t, [0.0, 0.2, 0.5, 0.9], [900.0, 1200.0, 1100.0, 1300.0])),
], ids=["constant", "run-up", "coast-down", "sinusoidal", "table"])
def test_profile_speed_and_angle_are_the_speed_and_its_integral(profile, speed):
    t = np.array([0.0, 0.05, 0.1, 0.37, 0.8, 1.1, 1.7])
    np.testing.assert_allclose(profile.speed_rpm(t), [speed(v) for v in t], rtol=1e-12)
    integral = [quad(lambda s: RAD_S * speed(s), 0.0, v, points=[0.1, 0.2, 0.5, 0.9, 1.1], limit=200)[0] for v in t]
    np.testing.assert_allclose(profile.angle_rad(t), integral, rtol=1e-10, atol=1e-12)
    assert profile.start_rpm == speed(0.0)


def test_a_table_file_is_the_profile_of_its_rows(tmp_path):
    path = tmp_path / "n.csv"
    path.write_text("time_s,speed_rpm\n0,600\n0.1,600\n1.1,1500\n")
    read = speed_profile.from_config({"kind": "table", "file": str(path)}, 600.0)
    ramp = speed_profile.ramp(600.0, 1500.0, 0.1, 1.0)
    for a, b in zip(read.kernel_args()[1], ramp.kernel_args()[1]):
        np.testing.assert_array_equal(a, b)
    assert read.parameters == {"kind": "table", "file": str(path)}


# --- issue 21's ramp, 600 -> 1500 rpm over 1 s ------------------------------------------------------

@lru_cache
def ramp_run():
    """1.2 s from rest at 600 rpm, the ramp from 0.1 s to 1.1 s, the mesh at the actual angle."""
    return simulate(SYSTEM, k_table(), TORQUE, speed_profile.ramp(600.0, 1500.0, 0.1, 1.0), 1.2, FS, 0.0,
                    channels=("dte", "mesh_force"), mesh_angle="actual")


def mesh_cycles(df):
    """Times [s] at which the band-limited dte rises through a level a quarter of its std above
    zero (once per mesh period; it must fall a quarter std below zero between two)."""
    from scipy.signal import butter, sosfiltfilt

    t, x = df["time_s"].to_numpy(), df["dte"].to_numpy()
    y = sosfiltfilt(butter(4, 150.0, btype="highpass", fs=FS, output="sos"), x)  # the mean and its drift out
    level = 0.25 * y.std()
    times, armed = [], False
    for i in range(1, y.size):
        armed = armed or y[i] < -level
        if armed and y[i - 1] < level <= y[i]:
            times.append(t[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) / FS)
            armed = False
    return np.array(times)


def test_ramp_mesh_frequency_follows_z1_n_over_60():
    """The mesh frequency over every 5 mesh periods (3 to 14 ms) of the ramp against z1 n(t) / 60,
    as the ratio of the 5 periods to the mesh cycles z1 Phi / 2 pi the nominal angle turns through:
    within 0.5 % (measured 0.13 %; over single periods 0.51 %)."""
    up = mesh_cycles(ramp_run())
    a, b = up[:-5], up[5:]
    on_ramp = (a > 0.15) & (b < 1.1)
    assert on_ramp.sum() > 400
    expected = Z1 * (ramp_angle_rad(b) - ramp_angle_rad(a)) / (2 * np.pi)
    error = 5.0 / expected[on_ramp] - 1.0
    assert np.abs(error).max() < 5e-3
    # the mesh frequency rose from 360 Hz to 900 Hz: at the first and last 5 periods of the ramp
    middle = 0.5 * (a + b)[on_ramp]
    rate = 5 / (b - a)[on_ramp]
    for i in (0, -1):
        assert rate[i] == pytest.approx(Z1 * ramp_speed_rpm(middle[i]) / 60, rel=5e-3)
    assert rate[0] < 400.0 and rate[-1] > 890.0


def test_ramp_mean_mesh_force_carries_the_gear_lines_inertia_torque():
    """Over whole mesh periods of the ramp (after its start's transient) the mean mesh force exceeds the
    static T_p / r_b1 by the torque that accelerates the gear line, rho dOmega/dt (J_4 + J_5 + J_6) / r_b2
    = 2.512 N (measured 2.523 N); before the ramp and after it, the static value."""
    df = ramp_run()
    t, force = df["time_s"].to_numpy(), df["mesh_force"].to_numpy()
    up = mesh_cycles(df)
    accel = (1500.0 - 600.0) * RAD_S / 1.0
    inertia_force = RHO * accel * GEAR_LINE_INERTIA / RB2
    assert inertia_force == pytest.approx(2.51, abs=0.01)

    def mean_over_cycles(start, end):
        inside = up[(up >= start) & (up <= end)]
        return force[(t >= inside[0]) & (t < inside[-1])].mean()

    assert mean_over_cycles(0.3, 1.05) - TORQUE / RB1 == pytest.approx(inertia_force, rel=0.01)
    assert mean_over_cycles(0.05, 0.1) == pytest.approx(TORQUE / RB1, abs=0.05 * inertia_force)
    assert mean_over_cycles(1.15, 1.2) == pytest.approx(TORQUE / RB1, abs=0.05 * inertia_force)


def test_speed_fluctuation_modulates_the_mesh_force_by_the_inertia_torque():
    """n = 1000 + 100 sin(2 pi 5 t) rpm: the mesh force's component at 5 Hz, in phase with dOmega/dt,
    is rho (J_4 + J_5 + J_6) dOmega/dt_max / r_b2 = 8.768 N (5 Hz is far below the torsional modes,
    so the response is quasi-static: measured 8.768 N, and 3e-4 N in quadrature)."""
    profile = speed_profile.sinusoidal(1000.0, 100.0, 5.0)
    df = simulate(SYSTEM, k_table(), TORQUE, profile, 0.4, FS, 0.2, channels=("mesh_force",))
    t, force = df["time_s"].to_numpy(), df["mesh_force"].to_numpy()  # 0.2 .. 0.6 s: two whole periods
    om = 2 * np.pi * 5.0
    in_phase = 2 * np.mean(force * np.cos(om * t))  # dOmega/dt = dOmega om cos(om t)
    quadrature = 2 * np.mean(force * np.sin(om * t))
    expected = RHO * GEAR_LINE_INERTIA * 100.0 * RAD_S * om / RB2
    assert expected == pytest.approx(8.8, abs=0.1)
    assert in_phase == pytest.approx(expected, rel=1e-3)
    assert abs(quadrature) < 1e-3 * expected


# --- refusals, before any work ----------------------------------------------------------------------

P = "simulation.speed_profile."


@pytest.mark.parametrize("section, speed, message", [
    ({"kind": "spiral"}, 1000.0, f"{P}kind = 'spiral': allowed constant, ramp, sinusoidal, table"),
    ({"kind": "ramp", "end_rpm": None, "start_s": 0.1, "ramp_s": 1.0}, 1000.0,
     f"{P}end_rpm is required with {P}kind = ramp"),
    ({"kind": "ramp", "end_rpm": -5.0, "start_s": 0.1, "ramp_s": 1.0}, 1000.0,
     f"{P}end_rpm = -5.0 rpm is outside the allowed range [0, 100000] rpm: a speed is not negative"),
    ({"kind": "ramp", "end_rpm": 1500.0, "start_s": 0.1, "ramp_s": 0.0}, 1000.0,
     f"{P}ramp_s = 0.0 s is outside the allowed range (0, 10000] s"),
    ({"kind": "sinusoidal", "amplitude_rpm": 1200.0, "frequency_hz": 5.0}, 1000.0,
     f"{P}amplitude_rpm = 1200.0 rpm is outside the allowed range [0, 1000] rpm: a larger one makes the speed "
     "negative (speed_rpm = 1000 rpm)"),
    ({"kind": "sinusoidal", "amplitude_rpm": 100.0, "frequency_hz": 0.0}, 1000.0,
     f"{P}frequency_hz = 0.0 Hz is outside the allowed range (0, 10000] Hz"),
    ({"kind": "constant"}, -1000.0, "speed_rpm = -1000.0 rpm is outside the allowed range (0, 100000] rpm"),
])
def test_bad_profile_is_refused_naming_the_key_its_range_and_unit(section, speed, message):
    with pytest.raises(ParameterError) as err:
        speed_profile.from_config(section, speed)
    assert str(err.value) == message


@pytest.mark.parametrize("rows, message", [
    ("0,1000\n0.5,-20\n", "speed_rpm = -20.0 rpm at time_s = 0.5 s (row 1) is outside the allowed range [0, 100000] rpm"),
    ("0,1000\n0.5,1200\n0.4,1300\n", "time_s must start at 0 s and increase"),
    ("0.1,1000\n0.5,1200\n", "time_s must start at 0 s and increase"),
    ("0,900\n0.5,1200\n", "starts at 900 rpm, the run at speed_rpm = 1000 rpm"),
])
def test_bad_profile_table_is_refused_naming_the_row(tmp_path, rows, message):
    path = tmp_path / "n.csv"
    path.write_text("time_s,speed_rpm\n" + rows)
    with pytest.raises(ParameterError, match=message.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")):
        speed_profile.from_config({"kind": "table", "file": str(path)}, 1000.0)


@pytest.mark.parametrize("overlay, message", [
    ("  speed_profile:\n    kind: ramp\n    end_rpm: 30000.0\n",
     f"{P}end_rpm = 30000.0 rpm is outside the allowed range [0, 24000] rpm: above it a step of 6.944e-07 s passes "
     "more than one interval of the mesh tables"),
    ("  speed_profile:\n    kind: sinusoidal\n    amplitude_rpm: 2000.0\n    frequency_hz: 5.0\n",
     f"{P}amplitude_rpm = 2000.0 rpm is outside the allowed range [0, 1000] rpm"),
    ("  speed_profile:\n    kind: ramp\n    end_rpm: -1.0\n", f"{P}end_rpm = -1.0 is outside the allowed range [0, 100000]"),
])
def test_the_command_line_refuses_a_bad_profile_and_writes_nothing(tmp_path, capsys, overlay, message):
    """Through `gearlib simulate --config`: exit status 2, the key, its range and unit (the schema's
    range names the unit in the key), nothing written."""
    cfg = tmp_path / "c.yaml"
    cfg.write_text("simulation:\n  transient_s: 0.0\n" + overlay)
    out = tmp_path / "s.parquet"
    assert main(["simulate", "--crack-depth", "0", "--torque", "40", "--speed", "1000", "--duration", "0.005",
                 "--config", str(cfg), "--out", str(out), "--quiet"]) == 2
    assert message in capsys.readouterr().err
    assert sorted(tmp_path.iterdir()) == [cfg]


def test_the_workflow_refuses_a_speed_profile_before_any_work():
    config = variant_config(CONFIG, CONFIG["variants"][0])
    config["simulation"] = {**config["simulation"], "speed_profile": {**config["simulation"]["speed_profile"],
                                                                      "kind": "ramp"}}
    with pytest.raises(ParameterError, match="simulation.speed_profile.kind = 'ramp': a dataset run's speed is a point of grid.speed_rpm or a profile point of grid.profiles"):
        simulate_specimen(config, None, 0.0, 40.0, 1000.0, 0, 0.01)
