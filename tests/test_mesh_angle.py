"""The mesh at the pinion's actual angle: the angle-indexed kernel against the constant-speed one,
against equations written independently and integrated by scipy, and its periodicity."""

import os
import subprocess
import sys
from functools import lru_cache

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from gearlib.core.parameters import ParameterError, System, load_config
from gearlib.dynamics import _kernels, speed_profile
from gearlib.dynamics.model import DOF_NAMES, N_DOF, base_radii_m, build_model
from gearlib.dynamics.record import periodicity_error
from gearlib.dynamics.simulate import integrate, simulate
from gearlib.dynamics.step import max_speed_rpm, step_for_output
from gearlib.physics.stiffness_table import stiffness_table_from_config

CONFIG = load_config()
SYSTEM = System.from_config(CONFIG)
FS = 20000.0
SPEED = 1000.0
TRANSIENT = CONFIG["simulation"]["transient_s"]
CHANNELS = ("acc_y1", "acc_y2", "acc_y5", "dte", "mesh_force", "disp_theta2")
THETA2 = 7  # index of the pinion's torsion in the state
RB1, RB2 = base_radii_m(SYSTEM.gears)
RHO = RB1 / RB2  # the gear line's nominal rotation per pinion radian, z1 / z2


@lru_cache
def k_table(crack_depth_m=0.0):
    return stiffness_table_from_config(CONFIG, crack_depth_m)["mesh_stiffness_N_per_m"].to_numpy()


@lru_cache
def run(mesh_angle="nominal", crack_depth_m=1.1e-3, rotate_rad=0.0):
    """0.12 s after the default transient; the table turned by ``rotate_rad`` (the mesh phase shifted)."""
    k = k_table(crack_depth_m)
    n = k.size
    shifted = np.interp((np.arange(n) + rotate_rad * n / (2 * np.pi)) % n, np.arange(n + 1), np.append(k, k[0]))
    return simulate(SYSTEM, shifted, 40.0, SPEED, 0.12, FS, TRANSIENT, channels=CHANNELS, mesh_angle=mesh_angle)


def rms_difference(a, b, channel):
    """rms of the difference over the channel's standard deviation in ``a``."""
    return float(np.sqrt(np.mean((a[channel] - b[channel]) ** 2)) / a[channel].std())


# --- the angle-indexed kernel against the constant-speed one ---------------------------------------

@pytest.mark.parametrize("profile", [speed_profile.ramp(SPEED, SPEED, 0.0, 1.0),
                                     speed_profile.sinusoidal(SPEED, 0.0, 5.0)], ids=["ramp", "sinusoid"])
def test_angle_kernel_at_the_nominal_angle_and_a_steady_profile_is_the_constant_speed_kernel(profile):
    """A ramp of no slope and a sinusoid of no amplitude run the angle-indexed kernel (their profile
    code, four look-ups a step, the inertial torques at zero acceleration) at the nominal angle: the
    constant-speed kernel's response to round-off."""
    k = k_table(1.1e-3)
    fixed, varying = build_model(SYSTEM, k, 40.0, SPEED), build_model(SYSTEM, k, 40.0, profile)
    assert not fixed.uses_angle_kernel and varying.uses_angle_kernel
    dt, decim = step_for_output(fixed, FS, None, 0.5)
    a, xa = integrate(fixed, fixed.static_state(), dt, decim, 0, 600, CHANNELS)
    b, xb = integrate(varying, varying.static_state(), dt, decim, 0, 600, CHANNELS)
    assert (np.abs(a - b).max(axis=0) / a.std(axis=0)).max() < 1e-9
    np.testing.assert_allclose(xb, xa, rtol=1e-9, atol=1e-9 * np.abs(xa).max())


def test_actual_angle_reproduces_the_nominal_response_within_the_mesh_phase_it_shifts():
    """At constant speed and torque the actual angle differs from the nominal one by the pinion's
    vibration angle theta2 - theta2s. The response's sensitivity to the mesh phase, measured
    independently by turning the table by a fixed angle, brackets the difference: more than a
    turn by the vibration angle's rms, less than a turn by its largest magnitude. The figures
    (q = 1.1 mm, 40 N·m, 1000 rpm): the angle swings by 165 urad peak to peak (43 urad rms,
    0.025 of a table interval); the responses differ by 3.0 % (acc_y1), 2.6 % (acc_y2), 1.8 %
    (acc_y5), 0.6 % (dte) and 1.7 % (mesh_force) of their std, rms."""
    nominal, actual = run("nominal"), run("actual")
    theta_s = build_model(SYSTEM, k_table(1.1e-3), 40.0, SPEED).static_state()[THETA2]
    vib = nominal["disp_theta2"].to_numpy() - theta_s
    assert 1e-5 < vib.std() < 1e-4  # tens of urad: a few hundredths of the table's 1.7 mrad interval
    low, high = run("nominal", rotate_rad=vib.std()), run("nominal", rotate_rad=np.abs(vib).max())
    stated = {"acc_y1": 0.030, "acc_y2": 0.026, "acc_y5": 0.017, "dte": 0.0063, "mesh_force": 0.0165}
    for channel, value in stated.items():
        difference = rms_difference(nominal, actual, channel)
        assert rms_difference(nominal, low, channel) < difference < rms_difference(nominal, high, channel)
        assert difference == pytest.approx(value, rel=0.1)
    # the mean load is the static balance under both readings
    assert actual["mesh_force"].mean() == pytest.approx(40.0 / RB1, rel=2e-4)


def test_actual_angle_healthy_response_has_no_shaft_order_lines_and_repeats_its_revolution():
    """The healthy table repeats every mesh period, and the state-dependent look-up must not break
    that (SEED_NOTES): no lines at f_m + k f_s beyond round-off; and a revolution repeats the one
    before to round-off (the periodic records of gearlib.dynamics.record)."""
    healthy = run("actual", crack_depth_m=0.0)
    per_rev = round(60.0 / SPEED * FS)
    for channel in ("acc_y1", "acc_y2", "dte"):
        x = healthy[channel].to_numpy()[:2 * per_rev]
        spec = np.abs(np.fft.rfft(x - x.mean()))
        im = round(600.0 / (FS / x.size))  # f_m = 600 Hz on bin im; f_s = 16.7 Hz is 2 bins
        assert max(spec[im + 2 * k] for k in (-3, -2, -1, 1, 2, 3)) / spec[im] < 1e-8
    error = periodicity_error(healthy.drop(columns=["disp_theta2"]), per_rev, per_rev)
    assert max(error.values()) < 1e-9


# --- against a second solver on equations written independently ------------------------------------

def _ramp():
    """1000 -> 4000 rpm over 10 ms from t = 0: dOmega/dt = 3.1e4 rad/s², inertial torques of tens of N·m."""
    return speed_profile.ramp(SPEED, 4 * SPEED, 0.0, 0.01)


def _static_error(n):
    """A smooth static transmission error over the table's revolution [m], 0.2 um at the mesh order."""
    return 2e-7 * np.sin(SYSTEM.gears.teeth_pinion * 2 * np.pi * np.arange(n) / n + 0.3)


def reference_rhs(model, t, x):
    """dx/dt of the actual-angle model under ``_ramp``, written apart from the kernels: the shafts
    and bearings from the assembled matrices, the mesh from np.interp of the periodic tables, the
    ramp and the inertial torques from their closed forms and the configuration's inertias."""
    n = model.stiffness_table.size
    w0, w1, tr = 2 * np.pi * SPEED / 60, 2 * np.pi * 4 * SPEED / 60, 0.01
    acc = (w1 - w0) / tr if t < tr else 0.0
    omega = w0 + (w1 - w0) * min(t, tr) / tr
    phi = w0 * t + 0.5 * acc * t**2 if t < tr else w0 * tr + 0.5 * (w1 - w0) * tr + w1 * (t - tr)
    q, v = x[:N_DOF], x[N_DOF:]
    w = model.mesh_vector()
    stiffness = model.stiffness_matrix(0.0)  # shafts and bearings
    damping = model.damping_matrix() - model.mesh_damping * np.outer(w, w)
    angle = phi + q[THETA2] - model.static_state()[THETA2]
    s = (angle * n / (2 * np.pi)) % n
    grid = np.arange(n + 1)
    km = np.interp(s, grid, np.append(model.stiffness_table, model.stiffness_table[0]))
    e_ext = np.append(model.error_table, model.error_table[0])
    e = np.interp(s, grid, e_ext)
    slope = np.diff(e_ext)[min(int(s), n - 1)] * n / (2 * np.pi)  # de/dphi [m/rad]
    u, du = w @ q + e, w @ v + slope * (omega + v[THETA2])
    hb = model.half_backlash
    fm = km * (u - np.sign(u) * hb) + model.mesh_damping * du if abs(u) > hb else 0.0
    inertia = np.array(SYSTEM.inertia_kg_m2)
    rho = np.array([1, 1, 1, RHO, RHO, RHO])
    force = model.external_force.copy()
    force[6:] -= inertia * rho * acc
    force[6] += np.sum(inertia * rho**2) * acc  # the drive's feed-forward
    return np.concatenate([v, (force - stiffness @ q - damping @ v - w * fm) / model.mass])


def test_angle_kernel_right_hand_side_is_the_independently_written_equations():
    model = build_model(SYSTEM, k_table(1.1e-3), 40.0, _ramp(), static_error_m=_static_error(3600),
                        mesh_angle="actual")
    motion, knots, sine = model.motion_args()
    p = model.kernel_args()
    rng = np.random.default_rng(0)
    x0 = model.static_state()
    scale = np.concatenate([np.full(N_DOF, 2e-6), np.full(N_DOF, 2e-3)])
    scale[6:12] /= RB1  # torsions [rad]
    scale[18:] /= RB1
    for t in rng.uniform(0.0, 0.02, 40):  # through the ramp and after it
        x = x0 + scale * rng.standard_normal(2 * N_DOF)
        dx = np.empty(2 * N_DOF)
        _kernels.rhs_angle(t, x, dx, p, motion, knots, sine)
        ref = reference_rhs(model, t, x)
        np.testing.assert_allclose(dx, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())


STATE = tuple(f"{kind}_{dof}" for kind in ("disp", "vel") for dof in DOF_NAMES)


def engine_state(model, x0, multiple=1):
    """The state every 1/FS over 2 ms from ``x0`` by the engine at the default step over ``multiple``."""
    dt, decim = step_for_output(model, FS, None, 0.5)
    return integrate(model, x0, dt / multiple, decim * multiple, 0, 40, STATE)[0].T


def dop853_error(model, x0, multiple=1):
    """Largest error of any state component of :func:`engine_state`, relative to its range, against
    DOP853 (rtol 1e-12) on the kernel's jitted equations."""
    motion, knots, sine = model.motion_args()
    p = model.kernel_args()

    def f(t, y):
        dy = np.empty_like(y)
        _kernels.rhs_angle(t, y, dy, p, motion, knots, sine)
        return dy

    t_out = np.arange(40) / FS
    ref = solve_ivp(f, (0.0, t_out[-1]), x0, method="DOP853", rtol=1e-12, atol=1e-22, t_eval=t_out)
    assert ref.success
    return (np.abs(engine_state(model, x0, multiple) - ref.y).max(axis=1) / np.abs(ref.y).max(axis=1)).max()


def test_angle_kernel_converges_to_dop853_with_order_four_where_the_tables_are_smooth():
    """Tables of four samples a revolution: over the 2 ms (0.27 rad of the ramp) the pinion stays
    between two of them, where k and e are linear in the angle, so the equations are smooth and
    depend on the state through the actual angle (stiffness 20 % and error 0.1 um per quarter
    turn) and on the ramp's inertial torques. The engine's stated accuracy at the default step,
    and RK4's order four (halving the step divides the change by 16), which a stage read at
    another stage's state would lose. Started off equilibrium in the translations only, so the
    pinion starts at the table's angle 0."""
    model = build_model(SYSTEM, SYSTEM.mean_mesh_stiffness_N_per_m * np.array([1.1, 0.9, 1.1, 0.9]), 40.0, _ramp(),
                        static_error_m=np.array([1e-7, -1e-7, 1e-7, -1e-7]), mesh_angle="actual")
    x0 = model.static_state()
    x0[:6] += 2e-7  # every translation, released
    assert dop853_error(model, x0) < 1e-6
    runs = [engine_state(model, x0, m) for m in (2, 4, 8)]
    for j in (STATE.index("disp_y2"), STATE.index("disp_theta2"), STATE.index("vel_theta5")):
        coarse, fine = np.abs(runs[0][j] - runs[1][j]).max(), np.abs(runs[1][j] - runs[2][j]).max()
        assert 3.7 < np.log2(coarse / fine) < 4.3


def test_angle_kernel_agrees_with_dop853_on_the_cracked_tables():
    """The cracked table's corners (single/double contact, a table interval wide) fall inside the
    steps at the actual angle, which costs RK4 its order there: 1.5e-4 of the range (the pinion's
    angular velocity) at the default step and constant speed, 3.8e-6 at a quarter of it (at the
    nominal angle the corners lie on step boundaries: 2.5e-7). In the sampled channels this is
    the nominal angle's discretisation error, about 1e-4 of their std (against a quarter step,
    both readings)."""
    model = build_model(SYSTEM, k_table(1.1e-3), 40.0, SPEED, mesh_angle="actual")
    x0 = model.static_state(0.9 * SYSTEM.mean_mesh_stiffness_N_per_m)  # released from a softer mesh's deflection
    default, quarter = dop853_error(model, x0), dop853_error(model, x0, 4)
    assert default < 3e-4 and quarter < default / 10


def _short_angle_runs(k):
    """A ramp and a sinusoid at the actual angle, 30 samples of 25 steps each: outputs and final states."""
    out = []
    for profile in (speed_profile.ramp(1000.0, 4000.0, 0.0005, 0.01), speed_profile.sinusoidal(1000.0, 300.0, 400.0)):
        model = build_model(SYSTEM, k, 40.0, profile, mesh_angle="actual")
        o, x = integrate(model, model.static_state(2.5e8), 5e-7, 25, 2, 30, ("acc_y1", "dte", "mesh_force"))
        out.append(np.concatenate([o.ravel(), x]))
    return np.concatenate(out)


def test_jitted_and_pure_python_angle_kernels_agree(tmp_path):
    """The angle-indexed kernel under a ramp and a sinusoid, compiled and as plain Python (NUMBA_DISABLE_JIT)."""
    script = ("import sys, numpy as np\n"
              "sys.path.insert(0, sys.argv[3])\n"
              "from test_mesh_angle import _short_angle_runs\n"
              "np.save(sys.argv[2], _short_angle_runs(np.load(sys.argv[1])))\n")
    np.save(tmp_path / "k.npy", k_table(1.1e-3))
    subprocess.run([sys.executable, "-c", script, str(tmp_path / "k.npy"), str(tmp_path / "py.npy"),
                    os.path.dirname(__file__)], env={**os.environ, "NUMBA_DISABLE_JIT": "1"}, check=True)
    python, jitted = np.load(tmp_path / "py.npy"), _short_angle_runs(k_table(1.1e-3))
    np.testing.assert_allclose(jitted, python, rtol=1e-10, atol=1e-10 * np.abs(jitted).max())


# --- the speed the step allows ---------------------------------------------------------------------

def test_a_speed_above_one_table_interval_per_step_is_refused_naming_it():
    model = build_model(SYSTEM, k_table(), 40.0, SPEED)
    dt, _ = step_for_output(model, FS * 8, None, 0.5)
    limit = max_speed_rpm(model, dt)
    assert limit == pytest.approx(60.0 / (2 * np.pi * 3600 / (2 * np.pi) * dt))  # 3600 samples a revolution
    assert limit == pytest.approx(24000.0)  # dt = 1 / (160 kHz 9)
    with pytest.raises(ParameterError, match=r"speed_rpm = 30000.0 rpm is outside the allowed range \[0, 24000\] rpm: above it a step"):
        simulate(SYSTEM, k_table(), 40.0, 30000.0, 0.001, FS, 0.0)
    with pytest.raises(ParameterError, match=r"speed_profile.end_rpm = 30000.0 rpm is outside the allowed range \[0, 24000\] rpm"):
        simulate(SYSTEM, k_table(), 40.0, speed_profile.ramp(SPEED, 30000.0, 0.0, 1.0, "speed_profile."), 0.001,
                 FS, 0.0)
