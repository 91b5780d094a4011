"""The load torque: the random process's rms, spectrum and seeding on a long record, what a fluctuating
load does to the speed and the mesh under the drive's speed loop (against the closed loop's closed form),
the default's kernel, and the refusals before any work."""

from functools import lru_cache

import numpy as np
import pandas as pd
import pytest
from scipy.signal import welch
from scipy.stats import kurtosis

from gearlib.cli import main
from gearlib.core import seeds
from gearlib.core.parameters import ParameterError, System, load_config, load_torque_Nm
from gearlib.core.variants import variant_config
from gearlib.dynamics import _kernels, load_torque
from gearlib.dynamics.model import N_DOF, base_radii_m, build_model
from gearlib.dynamics.simulate import integrate, simulate
from gearlib.dynamics.step import step_for_output
from gearlib.dynamics.variation import simulate_specimen
from gearlib.physics.stiffness_table import stiffness_table_from_config

CONFIG = load_config()
SYSTEM = System.from_config(CONFIG)
FS = 20000.0
TORQUE = 40.0
TE0 = load_torque_Nm(TORQUE, SYSTEM.gears)  # 100 N·m
RB1, RB2 = base_radii_m(SYSTEM.gears)
RHO = RB1 / RB2
PINION_LINE = sum(SYSTEM.inertia_kg_m2[:3])  # J_1 + J_2 + J_3 [kg·m²]
GEAR_LINE = sum(SYSTEM.inertia_kg_m2[3:])  # J_4 + J_5 + J_6
J_EQ = PINION_LINE + RHO**2 * GEAR_LINE
RPM_PER_RAD_S = 60 / (2 * np.pi)


@lru_cache
def k_table():
    return stiffness_table_from_config(CONFIG, 0.0)["mesh_stiffness_N_per_m"].to_numpy()


def seed(specimen=0, torque=TORQUE):
    return seeds.load_seed(CONFIG["seed"], 0.0, torque, 1000.0, specimen)


# --- the process ---------------------------------------------------------------------------------

@lru_cache
def long_record():
    """60 s of rms 0.1 and bandwidth 50 Hz, read where the engine reads it (its linear interpolation) at 2 kHz."""
    process = load_torque.random(0.1, 50.0, 60.0, seed())
    t = np.arange(round(60.0 * 2000.0)) / 2000.0
    return process, process.fraction(t)


def test_random_load_has_the_configured_rms_and_a_flat_spectrum_to_the_bandwidth():
    """On 60 s (K = 3000 frequencies in the band, each of 2 Gaussian degrees of freedom): the rms 0.1
    within 3 % (its scatter over seeds 1 / sqrt(4 K) = 0.9 %; measured 0.0993, -0.7 %); the band's edge,
    the frequency below which 99.9 % of the power lies, 50 Hz within 1 % (measured 49.93 Hz) and 6e-7
    of the power above 52 Hz; the Welch PSD flat at sigma² / B in both halves of the band within 8 %
    (the scatter of 1500 frequencies is 2.6 %; measured -4.9 % and +0.7 %); Gaussian: excess kurtosis
    within 0.15 of 0 (its scatter sqrt(24 / 3000 x 2) = 0.06; measured 0.05), mean 0."""
    process, r = long_record()
    assert process.rate_hz == 32 * 50.0 and process.relative.size == 96000
    assert np.sqrt(np.mean(r**2)) == pytest.approx(0.1, rel=0.03)
    assert abs(r.mean()) < 1e-12
    power = np.abs(np.fft.rfft(r)) ** 2
    f = np.fft.rfftfreq(r.size, 1 / 2000.0)
    cumulative = np.cumsum(power) / power.sum()
    assert f[np.searchsorted(cumulative, 0.999)] == pytest.approx(50.0, rel=0.01)
    assert power[f > 52.0].sum() / power.sum() < 1e-5
    fw, psd = welch(r, fs=2000.0, nperseg=2000)  # 1 Hz resolution
    level = 0.1**2 / 50.0
    assert psd[(fw >= 2) & (fw <= 24)].mean() == pytest.approx(level, rel=0.08)
    assert psd[(fw >= 26) & (fw <= 48)].mean() == pytest.approx(level, rel=0.08)
    assert abs(kurtosis(r)) < 0.15


def test_the_same_seed_gives_the_same_process_and_another_seed_another():
    """Other seeds (specimen, torque, its sign) give uncorrelated processes: |correlation| below 0.15 over
    K = 1000 frequencies (scatter 1 / sqrt(K) = 0.03; measured below 0.025)."""
    a = load_torque.random(0.1, 50.0, 20.0, seed())
    np.testing.assert_array_equal(a.relative, load_torque.random(0.1, 50.0, 20.0, seed()).relative)
    for other in (seed(specimen=1), seed(torque=50.0), seed(torque=-TORQUE)):
        b = load_torque.random(0.1, 50.0, 20.0, other)
        assert abs(np.corrcoef(a.relative, b.relative)[0, 1]) < 0.15


def test_the_engine_applies_the_load_and_its_time_varying_path_adds_nothing_else():
    """A load of r = 0 through the angle-indexed kernel is the constant-speed kernel's response to
    round-off (the default, constant, load and ideal drive run the constant-speed kernel itself)."""
    k = k_table()
    default = build_model(SYSTEM, k, TORQUE, 1000.0)
    assert not default.uses_angle_kernel and default.drive_damping == 0.0 and default.drive_stiffness == 0.0
    zero = build_model(SYSTEM, k, TORQUE, 1000.0, load=load_torque.sampled(100.0, np.zeros(50), 10.0))
    assert zero.uses_angle_kernel
    dt, decim = step_for_output(default, FS, None, 0.5)
    channels = ("acc_y1", "acc_y2", "dte", "mesh_force", "vel_theta6")
    a, xa = integrate(default, default.static_state(), dt, decim, 0, 400, channels)
    b, xb = integrate(zero, zero.static_state(), dt, decim, 0, 400, channels)
    assert (np.abs(a - b).max(axis=0) / a.std(axis=0)).max() < 1e-9


def test_rhs_with_load_and_speed_loop_adds_their_torques_to_disks_6_and_1():
    """The right-hand side with a load and the speed loop against the one without: -dT_e(t) / J_6 on
    d²theta6/dt² (dT_e read from the table independently, by numpy's periodic interpolation) and
    -(K_i theta1 + K_p dtheta1/dt) / J_1 on d²theta1/dt², nothing else."""
    r = 0.05 * np.sin(2 * np.pi * np.arange(200) / 200)
    plain = build_model(SYSTEM, k_table(), TORQUE, 1000.0, mesh_angle="actual")
    loaded = build_model(SYSTEM, k_table(), TORQUE, 1000.0, mesh_angle="actual",
                         load=load_torque.sampled(1000.0, r, 5.0), speed_loop_bandwidth_hz=10.0)
    motion, knots, sine = plain.motion_args()
    load, loop = loaded.drive_args()
    rng = np.random.default_rng(1)
    for t in rng.uniform(0.0, 0.5, 20):
        x = plain.static_state() + np.concatenate([np.full(N_DOF, 1e-6), np.full(N_DOF, 1e-2)]) * rng.standard_normal(24)
        dx0, dx1 = np.empty(24), np.empty(24)
        _kernels.rhs_angle(t, x, dx0, plain.kernel_args(), motion, knots, sine)
        _kernels.rhs_angle(t, x, dx1, loaded.kernel_args(), motion, knots, sine, load, loop)
        expected = dx0.copy()
        expected[23] -= TE0 * np.interp(t * 1000.0, np.arange(200), r, period=200) / SYSTEM.inertia_kg_m2[5]
        expected[18] -= (loaded.drive_stiffness * x[6] + loaded.drive_damping * x[18]) / SYSTEM.inertia_kg_m2[0]
        np.testing.assert_allclose(dx1, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


# --- the load under the speed loop -----------------------------------------------------------------

F_LOOP = 10.0  # speed-loop crossover [Hz]
LOAD_LINES = {1.0: 0.04, 5.0: 0.04}  # frequency [Hz]: amplitude of r [1]


@lru_cache
def sinusoidal_load_run():
    """r = 0.04 sin(2 pi t) + 0.04 sin(2 pi 5 t) under a 10 Hz speed loop: 1 s after 0.3 s (the loop's
    poles, -31.4 1/s, shed the start in it to 1e-4)."""
    t = np.arange(1000) / 1000.0  # one period of both lines, sampled at 1 kHz
    r = sum(a * np.sin(2 * np.pi * f * t) for f, a in LOAD_LINES.items())
    process = load_torque.sampled(1000.0, r, 5.0)
    return simulate(SYSTEM, k_table(), TORQUE, 1000.0, 1.0, FS, 0.3, channels=("mesh_force", "speed_rpm_actual",
                    "load_torque_Nm"), load=process, speed_loop_bandwidth_hz=F_LOOP)


def line(df, channel, f):
    """Complex amplitude of ``channel`` at f [Hz] (a sin(w t) has amplitude -1j a), over its whole periods."""
    t = df["time_s"].to_numpy()
    return 2 * np.mean(df[channel].to_numpy() * np.exp(-2j * np.pi * f * t))


def closed_loop_speed(f):
    """d(dtheta1/dt) per N·m of load at f [Hz]: -rho s / (J_eq s² + K_p s + K_i), the gains from the tuning rule
    written out here (K_p = J_eq w_c, K_i = K_p w_c / 4)."""
    wc = 2 * np.pi * F_LOOP
    kp, ki = J_EQ * wc, J_EQ * wc**2 / 4
    s = 2j * np.pi * f
    return -RHO * s / (J_EQ * s**2 + kp * s + ki)


def test_speed_deviation_follows_the_closed_loop_of_the_load_torque():
    """The speed at station 1 against -rho s dT_e / (J_eq s² + K_p s + K_i) (the train as one rigid
    inertia under the loop: 1 and 5 Hz lie far below the torsional modes): within 0.5 % in magnitude
    and 0.005 rad in phase at both lines (measured 2e-5 and 1e-6, 2e-4 and 2e-5 rad; amplitudes 72.4 and
    188.2 rpm). Its mean is the profile's 1000 rpm (the loop's integral action: measured 1000.007 rpm)."""
    df = sinusoidal_load_run()
    for f, a in LOAD_LINES.items():
        expected = closed_loop_speed(f) * (-1j * a * TE0) * RPM_PER_RAD_S
        measured = line(df, "speed_rpm_actual", f)
        assert abs(measured) == pytest.approx(abs(expected), rel=5e-3)
        assert abs(np.angle(measured / expected)) < 5e-3
    assert df["speed_rpm_actual"].mean() == pytest.approx(1000.0, abs=0.05)


def test_mean_mesh_force_follows_the_load_torque_quasi_statically():
    """The mesh force's lines against (dT_e + rho J_g s² dtheta_rigid) / r_b2, the load plus the gear line's
    inertia torque of the speed the loop lets through: within 0.5 % (measured 2e-5 and 4e-5). At 1 Hz
    the force is T_e(t) / r_b2 within 3 % (measured 2.01 %, the closed form's inertia torque: 2.01 %;
    at 5 Hz it is 26 %), its mean T_e0 / r_b2 (measured 4e-7 off); the recorded load is the applied
    T_e0 (1 + r(t)) to 1e-4 of its fluctuation (the table's linear interpolation: measured 6e-5)."""
    df = sinusoidal_load_run()
    for f, a in LOAD_LINES.items():
        load = -1j * a * TE0
        s = 2j * np.pi * f
        expected = (load + RHO * GEAR_LINE * s * closed_loop_speed(f) * load) / RB2
        measured = line(df, "mesh_force", f)
        assert abs(measured / expected - 1) < 5e-3
    assert abs(line(df, "mesh_force", 1.0) / (-1j * LOAD_LINES[1.0] * TE0 / RB2) - 1) < 0.03
    assert df["mesh_force"].mean() == pytest.approx(TE0 / RB2, rel=1e-3)
    t = df["time_s"].to_numpy()
    applied = TE0 * (1 + sum(a * np.sin(2 * np.pi * f * t) for f, a in LOAD_LINES.items()))
    assert np.abs(df["load_torque_Nm"] - applied).max() < 1e-4 * 0.08 * TE0


# --- refusals, before any work ---------------------------------------------------------------------

P = "simulation.load_torque."


@pytest.mark.parametrize("section, message", [
    ({"kind": "gusty"}, f"{P}kind = 'gusty': allowed constant, random"),
    ({"kind": "random", "rms_fraction": 0.1, "bandwidth_hz": None}, f"{P}bandwidth_hz is required with {P}kind = random"),
    ({"kind": "random", "rms_fraction": 0.3, "bandwidth_hz": 50.0},
     f"{P}rms_fraction = 0.3 is outside the allowed range [0, 0.225]: above it the load reaches 0.1 of its mean at 4 rms"),
    ({"kind": "random", "rms_fraction": 0.1, "bandwidth_hz": 0.5},
     f"{P}bandwidth_hz = 0.5 Hz is outside the allowed range [1, 100000] Hz: a run of 1 s holds no lower frequency"),
])
def test_bad_load_is_refused_naming_the_key_its_range_and_unit(section, message):
    with pytest.raises(ParameterError) as err:
        load_torque.from_config(section, 1.0, seed())
    assert str(err.value) == message


def test_a_load_that_falls_below_a_tenth_of_its_mean_is_refused():
    r = np.array([0.0, 0.2, -0.95, 0.1])
    with pytest.raises(ParameterError, match=r"the load torque falls to 0.05 of its mean at t = 0.2 s; allowed range of "
                                             r"T_e\(t\) / T_e0 \[0.1, inf\), lest the mesh unload"):
        load_torque.sampled(10.0, r, 2.0)


@pytest.mark.parametrize("kwargs, message", [
    ({"speed_loop_bandwidth_hz": 0.0}, "speed_loop_bandwidth_hz = 0.0 Hz with a load torque that fluctuates "
     "(kind = random): allowed range (0, 50] Hz, the drive's speed loop"),
    ({"speed_loop_bandwidth_hz": 80.0}, "speed_loop_bandwidth_hz = 80.0 Hz is outside the allowed range [0, 50] Hz"),
    ({"speed_loop_bandwidth_hz": 10.0, "fs_hz": 2000.0},
     "bandwidth_hz = 1000.0 Hz is outside the allowed range [0, 700] Hz: the anti-alias filter's pass band"),
])
def test_simulate_refuses_a_load_the_drive_or_the_record_cannot_follow(kwargs, message):
    process = load_torque.random(0.1, 1000.0, 0.1, seed())
    args = {"fs_hz": FS, **kwargs}
    with pytest.raises(ParameterError) as err:
        simulate(SYSTEM, k_table(), TORQUE, 1000.0, 0.05, args["fs_hz"], 0.05, load=process,
                 speed_loop_bandwidth_hz=args["speed_loop_bandwidth_hz"])
    assert message in str(err.value)


def cli(tmp_path, simulation, top=""):
    """`gearlib simulate` of 5 ms with ``simulation`` laid into the config's simulation section and ``top`` after it."""
    cfg = tmp_path / "c.yaml"
    cfg.write_text("simulation:\n  transient_s: 0.0\n" + simulation + top)
    out = tmp_path / "s.parquet"
    status = main(["simulate", "--crack-depth", "0", "--torque", "40", "--speed", "1000", "--duration", "0.005",
                   "--config", str(cfg), "--out", str(out), "--quiet"])
    return status, cfg, out


def random_load(rms=0.1, bandwidth=500.0):
    return f"  load_torque:\n    kind: random\n    rms_fraction: {rms}\n    bandwidth_hz: {bandwidth}\n"


LOOP = "drive:\n  speed_loop_bandwidth_hz: {}\n"


@pytest.mark.parametrize("simulation, top, message", [
    (random_load(), "", "drive.speed_loop_bandwidth_hz = 0.0 Hz with a load torque that fluctuates "
     "(simulation.load_torque.kind = random): allowed range (0, 50] Hz"),
    (random_load(bandwidth=10.0), LOOP.format(10.0),
     "simulation.load_torque.bandwidth_hz = 10.0 Hz is outside the allowed range [200, 100000] Hz: a run of 0.005 s"),
    (random_load(rms=0.5), LOOP.format(10.0), "simulation.load_torque.rms_fraction = 0.5 is outside the allowed range "
     "[0, 0.225]"),
    ("", LOOP.format(80.0), "drive.speed_loop_bandwidth_hz = 80.0 is outside the allowed range [0, 50]"),
])
def test_the_command_line_refuses_a_bad_load_or_drive_and_writes_nothing(tmp_path, capsys, simulation, top, message):
    """Through `gearlib simulate --config`: exit status 2, the key, its range and unit (the schema's
    ranges name the unit in the key), nothing written."""
    status, cfg, _ = cli(tmp_path, simulation, top)
    assert status == 2
    assert message in capsys.readouterr().err
    assert sorted(tmp_path.iterdir()) == [cfg]


def test_the_command_line_records_the_drive_channels_with_a_random_load(tmp_path):
    status, _, out = cli(tmp_path, random_load() + "  mesh_angle: actual\n", LOOP.format(20.0))
    assert status == 0
    df = pd.read_parquet(out)
    assert list(df.columns[-2:]) == ["speed_rpm_actual", "load_torque_Nm"]
    # the applied load: mean T_e0 = 100 N·m, 10 % rms (of a short record: 5 ms, 2.5 of its 1/B)
    assert df["load_torque_Nm"].mean() == pytest.approx(TE0, rel=0.1)
    assert 0.0 < df["load_torque_Nm"].std() < 0.2 * TE0


def test_the_workflow_refuses_a_random_load_before_any_work():
    """simulation.load_torque is the command line's; a dataset run's load fluctuates only at its profile point."""
    config = variant_config(CONFIG, CONFIG["variants"][0])
    config["simulation"] = {**config["simulation"], "load_torque": {"kind": "random", "rms_fraction": 0.1,
                                                                    "bandwidth_hz": 50.0}}
    with pytest.raises(ParameterError, match=r"simulation.load_torque.kind = 'random': a dataset run's load is constant "
                                             r"or that of its profile point \(grid.profiles.<name>.load_torque\)"):
        simulate_specimen(config, None, 0.0, 40.0, 1000.0, 0, 0.01)
