"""The RK4 engine and the simulation API, validated against independent references."""

import math
import os
import subprocess
import sys
from functools import lru_cache

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.signal import find_peaks, periodogram

from gearlib.dynamics import _kernels
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.dynamics.model import DOF_NAMES, N_DOF, base_radii_m, build_model
from gearlib.dynamics.modes import natural_modes
from gearlib.core.parameters import ParameterError, System, load_config
from gearlib.dynamics.simulate import (
    DEFAULT_CHANNELS,
    SimulationDiverged,
    integrate,
    simulate,
)
from gearlib.dynamics.step import stable_step_s, step_for_output

CONFIG = load_config()
SYSTEM = System.from_config(CONFIG)
K0 = SYSTEM.mean_mesh_stiffness_N_per_m
HALF_B = 0.5 * SYSTEM.backlash_m
RB1 = base_radii_m(SYSTEM.gears)[0]
FS = 20000.0
SPEED = 1000.0  # rpm: f_s = 16.67 Hz, f_m = 600 Hz, one revolution in 0.06 s


@lru_cache
def table(crack_depth_m=0.0):
    return stiffness_table_from_config(CONFIG, crack_depth_m)


def k_table(crack_depth_m=0.0):
    return table(crack_depth_m)["mesh_stiffness_N_per_m"].to_numpy()


def system_with(**gear_pair):
    cfg = {**CONFIG, "gear_pair": {**CONFIG["gear_pair"], **gear_pair}}
    return System.from_config(cfg)


# --- the integrator against a second solver -------------------------------------------------

def dop853_reference(model, x0, t_out):
    """The model's state at ``t_out`` by scipy's DOP853 (rtol 1e-12) on the engine's jitted equations."""
    p = model.kernel_args()

    def f(t, y):
        dy = np.empty_like(y)
        _kernels.rhs(t, y, dy, p)
        return dy

    ref = solve_ivp(f, (0.0, t_out[-1]), x0, method="DOP853", rtol=1e-12, atol=1e-22, t_eval=t_out)
    assert ref.success
    return ref


def test_rk4_agrees_with_dop853_on_the_same_equations():
    """Cracked table, start away from equilibrium (at k_m0 rather than k(0)), 2 ms."""
    model = build_model(SYSTEM, k_table(1.1e-3), 40.0, SPEED)
    x0 = model.static_state(K0)
    dt, decim = step_for_output(model, FS, None, CONFIG["simulation"]["step_safety"])
    n_out = 40
    t_out = np.arange(n_out) / FS
    ref = dop853_reference(model, x0, t_out)
    state = tuple(f"{kind}_{dof}" for kind in ("disp", "vel") for dof in DOF_NAMES)
    out, _ = integrate(model, x0, dt, decim, 0, n_out, state)
    # every state component, relative to its range: the engine's stated accuracy at the default step
    err = np.abs(out.T - ref.y).max(axis=1) / np.abs(ref.y).max(axis=1)
    assert err.max() < 1e-6
    # the step itself: safety 0.5 of the stability limit, a whole number of steps per sample
    assert dt <= 0.5 * stable_step_s(model) and decim * dt * FS == pytest.approx(1.0, rel=1e-12)


def test_rk4_converges_with_order_four():
    """Constant stiffness, in contact throughout: smooth equations, so RK4's order must show."""
    model = build_model(SYSTEM, np.full(360, K0), 40.0, SPEED)
    x0 = model.static_state(0.8 * K0)  # released from the deflection of a softer mesh
    channels = ("disp_y2", "disp_theta2", "vel_y5")
    runs = [integrate(model, x0, 1.0 / (FS * d), d, 0, 40, channels)[0] for d in (40, 80, 160)]
    assert (integrate(model, x0, 1.0 / (FS * 40), 40, 0, 40, ("dte",))[0] > HALF_B).all()
    for j in range(len(channels)):
        coarse = np.abs(runs[0][:, j] - runs[1][:, j]).max()
        fine = np.abs(runs[1][:, j] - runs[2][:, j]).max()
        assert 3.7 < math.log2(coarse / fine) < 4.3


# --- physical limits -------------------------------------------------------------------------

def test_static_limit_mean_dte_is_the_static_deflection_plus_half_backlash():
    """From rest with the teeth just touching the gap (q = 0), settle under constant stiffness."""
    k = 3.0e8
    model = build_model(SYSTEM, np.full(360, k), 40.0, SPEED)
    dt, decim = step_for_output(model, FS, None, 0.5)
    out, _ = integrate(model, np.zeros(2 * N_DOF), dt, decim, round(0.06 * FS), 200, ("dte", "mesh_force"))
    assert out[:, 0].mean() == pytest.approx(40.0 / (RB1 * k) + HALF_B, rel=1e-7)
    assert out[:, 1].mean() == pytest.approx(40.0 / RB1, rel=1e-7)


def test_linear_limit_free_response_peaks_at_the_natural_frequencies():
    """No damping, no backlash, constant k_m0: a free vibration is a sum of the normal modes."""
    ps = dict(bending_damping_N_s_per_m=0.0, torsional_damping_N_m_s_per_rad=0.0, bearing_damping_N_s_per_m=0.0)
    cfg = {**CONFIG, "gear_pair": {**CONFIG["gear_pair"], "backlash_m": 0.0, "mesh_damping_N_s_per_m": 0.0},
           "pinion_shaft": {**CONFIG["pinion_shaft"], **ps}, "gear_shaft": {**CONFIG["gear_shaft"], **ps}}
    system = System.from_config(cfg)
    freqs, _ = natural_modes(system)
    model = build_model(system, np.full(360, K0), 0.0, SPEED)
    fs, decim, n_out = 100e3, 10, 10000  # 0.1 s at dt = 1 us (|lambda| dt <= 0.09)
    x0 = np.zeros(2 * N_DOF)
    x0[:N_DOF] = np.random.default_rng(3).standard_normal(N_DOF) * np.r_[np.full(6, 1e-6), np.full(6, 1e-4)]
    channels = tuple(f"disp_{d}" for d in DOF_NAMES)
    out, _ = integrate(model, x0, 1.0 / (fs * decim), decim, 0, n_out, channels)
    f, pxx = periodogram(out - out.mean(axis=0), fs=fs, window="hann", axis=0)
    spectrum = (pxx / pxx.sum(axis=0)).sum(axis=1)
    peaks, _ = find_peaks(spectrum, height=1e-6 * spectrum.max())
    expected = np.unique(np.round(freqs[freqs > 0], 1))
    found = f[peaks]
    assert len(found) == len(np.unique(np.round(expected, -1)))  # degenerate pairs share a line
    for fn in expected:
        assert np.min(np.abs(found - fn)) <= f[1]  # within one bin (10 Hz)


def test_light_load_separates_the_teeth_default_load_does_not():
    """A pitch error on one tooth (1 um, load-independent) against the static deflection."""
    err = np.zeros(k_table().size)
    err[: err.size // SYSTEM.gears.teeth_pinion] = -1e-6
    # instantaneous samples: the contact force is exactly 0 across the gap
    light = simulate(SYSTEM, k_table(), 1.0, SPEED, 0.06, FS, 0.05, channels=("dte", "mesh_force"),
                     static_error_m=err, anti_alias=False)
    loaded = simulate(SYSTEM, k_table(), 40.0, SPEED, 0.06, FS, 0.05, channels=("dte", "mesh_force"),
                      static_error_m=err, anti_alias=False)
    assert 1.0 / (RB1 * K0) < 1e-6 < 40.0 / (RB1 * K0)  # the error lies between the two deflections
    assert (light["dte"] < HALF_B).any() and (light["mesh_force"] == 0.0).any()
    assert (loaded["dte"] > HALF_B).all() and (loaded["mesh_force"] > 0.0).all()


def test_without_a_load_independent_excitation_separation_does_not_depend_on_load():
    """In contact the model is linear: u - b_n/2 scales with T_p, so its relative swing is the same."""
    swing = []
    for torque in (1.0, 40.0):
        u = simulate(SYSTEM, k_table(), torque, SPEED, 0.06, FS, 0.05, channels=("dte",))["dte"] - HALF_B
        swing.append((u.min() / u.mean(), u.max() / u.mean()))
    np.testing.assert_allclose(swing[0], swing[1], rtol=1e-9)
    assert swing[0][0] > 0  # and the teeth stay in contact at both loads


def test_mesh_damping_choice_matters_only_when_the_teeth_separate():
    err = np.zeros(k_table().size)
    err[: err.size // SYSTEM.gears.teeth_pinion] = -1e-6
    result = {}
    for torque in (1.0, 40.0):
        for across in (False, True):
            model = build_model(SYSTEM, k_table(), torque, SPEED, static_error_m=err, damping_across_gap=across)
            dt, decim = step_for_output(model, FS, None, 0.5)
            result[torque, across] = integrate(model, model.static_state(), dt, decim, 0, 1200,
                                               ("acc_y2", "dte", "mesh_force"))[0]
    np.testing.assert_array_equal(result[40.0, False], result[40.0, True])
    diff = np.abs(result[1.0, False] - result[1.0, True]).max(axis=0)
    assert (diff > 1e-3 * np.abs(result[1.0, False]).max(axis=0)).all()


# --- the crack ---------------------------------------------------------------------------------

@lru_cache
def healthy_and_cracked():
    runs = {}
    for q in (0.0, 1.1e-3):
        runs[q] = simulate(SYSTEM, k_table(q), 40.0, SPEED, 0.12, FS, CONFIG["simulation"]["transient_s"],
                           channels=("acc_y1", "acc_y2", "dte"))
    return runs


def sideband_ratios(x, fs, k_max=3):
    """|X(f_m + k f_s)| / |X(f_m)| for k = +-1..k_max over a whole number of revolutions."""
    spec = np.abs(np.fft.rfft(x - x.mean()))
    df = fs / x.size
    im, ks = round(600.0 / df), round(SPEED / 60.0 / df)
    assert abs(im * df - 600.0) < 1e-9 and abs(ks * df - SPEED / 60.0) < 1e-9  # lines on bins
    return np.array([spec[im + k * ks] for k in range(-k_max, k_max + 1) if k]) / spec[im]


def test_healthy_response_has_no_shaft_order_lines():
    healthy = healthy_and_cracked()[0.0]
    for channel in ("acc_y1", "acc_y2", "dte"):
        assert sideband_ratios(healthy[channel].to_numpy(), FS).max() < 1e-8  # round-off only


def test_crack_adds_sidebands_at_the_shaft_frequency():
    cracked = healthy_and_cracked()[1.1e-3]
    for channel in ("acc_y1", "acc_y2", "dte"):
        assert sideband_ratios(cracked[channel].to_numpy(), FS).min() > 1e-4


def test_crack_impacts_once_per_revolution_while_the_cracked_tooth_meshes():
    runs = healthy_and_cracked()
    residual = np.abs(runs[1.1e-3]["acc_y1"].to_numpy() - runs[0.0]["acc_y1"].to_numpy())
    t = runs[0.0]["time_s"].to_numpy()
    per_rev = round(0.06 * FS)
    cracked = table(1.1e-3)["cracked_tooth_in_contact"].to_numpy()
    angle = table(1.1e-3)["pinion_angle_rad"].to_numpy()
    window_end = angle[cracked & (angle < np.pi)].max()  # the cracked tooth meshes from angle 0
    mesh_angle = 2 * np.pi / SYSTEM.gears.teeth_pinion
    peaks = []
    for r in range(residual.size // per_rev):
        i = r * per_rev + np.argmax(residual[r * per_rev:(r + 1) * per_rev])
        peaks.append(t[i])
        phase = (2 * np.pi * SPEED / 60.0 * t[i]) % (2 * np.pi)
        assert phase <= window_end + 0.25 * mesh_angle  # at (or just after) the cracked tooth's contact
    assert np.diff(peaks) == pytest.approx(0.06, abs=1.0 / FS)


# --- engine behaviour ----------------------------------------------------------------------------

def test_jitted_and_pure_python_runs_agree(tmp_path):
    script = (
        "import sys, numpy as np\n"
        "from gearlib.core.parameters import System, load_config\n"
        "from gearlib.dynamics.model import build_model\n"
        "from gearlib.dynamics.simulate import integrate\n"
        "k = np.load(sys.argv[1])\n"
        "model = build_model(System.from_config(load_config()), k, 40.0, 1000.0)\n"
        "out, x = integrate(model, model.static_state(800e6 / 3), 5e-7, 25, 2, 30, ('acc_y1', 'dte', 'mesh_force'))\n"
        "np.save(sys.argv[2], np.concatenate([out.ravel(), x]))\n"
    )
    np.save(tmp_path / "k.npy", k_table(1.1e-3))
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    subprocess.run([sys.executable, "-c", script, str(tmp_path / "k.npy"), str(tmp_path / "py.npy")],
                   env=env, check=True)
    python = np.load(tmp_path / "py.npy")
    model = build_model(SYSTEM, k_table(1.1e-3), 40.0, 1000.0)
    out, x = integrate(model, model.static_state(800e6 / 3), 5e-7, 25, 2, 30, ("acc_y1", "dte", "mesh_force"))
    jitted = np.concatenate([out.ravel(), x])
    np.testing.assert_allclose(jitted, python, rtol=1e-10, atol=1e-10 * np.abs(jitted).max())


def test_unstable_requested_step_is_refused_with_the_allowed_maximum():
    limit = stable_step_s(build_model(SYSTEM, k_table(), 40.0, SPEED))
    assert 1e-7 < limit < 1.4e-6  # SEED_NOTES: about a microsecond, from lambda near -2e6 1/s
    with pytest.raises(ParameterError, match=r"dt_s = .* outside the allowed range \(0, 1\.39"):
        simulate(SYSTEM, k_table(), 40.0, SPEED, 0.001, FS, 0.0, dt_s=1.0 / (FS * 35))
    with pytest.raises(ParameterError, match="dt_s .* must divide"):
        simulate(SYSTEM, k_table(), 40.0, SPEED, 0.001, FS, 0.0, dt_s=1.0e-6 / 1.37)


def test_rk4_stability_region_ends_where_the_literature_puts_it():
    from gearlib.dynamics.step import _rk4_ray_limit

    assert _rk4_ray_limit(-1.0 + 0j) == pytest.approx(2.785293563405282, rel=1e-9)  # real axis
    assert _rk4_ray_limit(1j) == pytest.approx(2 * math.sqrt(2), rel=1e-9)  # imaginary axis


def test_stability_limit_is_the_rk4_region_along_each_eigenvalue_ray():
    lam = build_model(SYSTEM, k_table(), 40.0, SPEED).eigenvalues()
    big = lam[np.argmax(np.abs(lam))]
    assert abs(big.imag) < 1e-6 * abs(big)  # the stiff eigenvalue is real (torsional damping)
    limit = stable_step_s(build_model(SYSTEM, k_table(), 40.0, SPEED))
    z = big * limit * np.array([0.999, 1.001])
    amp = np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)
    assert amp[0] <= 1.0 < amp[1]


def test_blow_up_raises_with_time_and_state():
    model = build_model(SYSTEM, k_table(), 40.0, SPEED)
    dt = 1.2 * stable_step_s(model)
    with pytest.raises(SimulationDiverged, match=r"state \S+ became non-finite between t = [0-9.e-]+ and"):
        integrate(model, model.static_state(), dt, 100, 0, 2000)


@pytest.mark.parametrize("kwargs, name", [
    (dict(speed_rpm=0.0), "speed_rpm"),
    (dict(fs_hz=-1.0), "fs_hz"),
    (dict(duration_s=0.0), "duration_s"),
    (dict(transient_s=-0.1), "transient_s"),
    (dict(step_safety=1.5), "step_safety"),
    (dict(channels=("acc_y7",)), "channels"),
    (dict(stiffness_N_per_m=np.array([K0, -K0])), "stiffness_N_per_m"),
    (dict(static_error_m=np.zeros(3)), "static_error_m"),
])
def test_bad_input_is_refused_before_work(kwargs, name):
    args = dict(system=SYSTEM, stiffness_N_per_m=k_table(), input_torque_Nm=40.0, speed_rpm=SPEED,
                duration_s=0.01, fs_hz=FS, transient_s=0.0)
    with pytest.raises(ParameterError, match=name):
        simulate(**{**args, **kwargs})


def test_simulate_output_columns_and_times():
    df = simulate(SYSTEM, k_table(), 40.0, SPEED, 0.005, FS, 0.002)
    assert list(df.columns) == ["time_s", *DEFAULT_CHANNELS]
    assert len(df) == 100 and np.isfinite(df.to_numpy()).all()
    np.testing.assert_allclose(df["time_s"], 0.002 + np.arange(100) / FS, rtol=1e-12)
    # started at rest in static equilibrium: the first sample is still almost at rest
    first = simulate(SYSTEM, k_table(), 40.0, SPEED, 0.001, FS, 0.0, channels=("dte", "vel_y2"),
                     anti_alias=False)
    assert first["dte"][0] == pytest.approx(40.0 / (RB1 * k_table()[0]) + HALF_B, rel=1e-10)
    assert first["vel_y2"][0] == 0.0


# --- anti-aliasing ----------------------------------------------------------------------------

def test_anti_alias_chain_passes_the_band_and_stops_what_would_fold():
    """The two stages: the triangular pre-average (gain sinc², by construction of its weights)
    and the FIR filter; together flat in the band, and what would fold into the band, above
    fs/2 or near multiples of the pre-average's rate, is suppressed."""
    from scipy.signal import freqz

    from gearlib.dynamics.simulate import OVERSAMPLE, anti_alias_filter

    # frequencies as fractions of the output rate fs; the FIR filter runs at OVERSAMPLE fs
    f = np.linspace(0.0, OVERSAMPLE / 2, 8001)
    _, h = freqz(anti_alias_filter(), worN=f, fs=OVERSAMPLE)
    chain = np.abs(h) * np.sinc(f / OVERSAMPLE) ** 2
    assert chain[0] == pytest.approx(1.0, abs=1e-6)  # means (static deflection) are kept
    assert np.all(np.abs(chain[f <= 0.35] - 1.0) < 1e-3)
    assert np.all(chain[f >= 0.5] < 10 ** (-90 / 20))
    # the pre-average alone, 0.35 fs either side of its rate's multiples (what the FIR stage
    # would fold back into the band): at least 40 dB down
    for m in (1, 2, 3):
        near = m * OVERSAMPLE + np.linspace(-0.35, 0.35, 101)
        assert np.all(np.sinc(near / OVERSAMPLE) ** 2 < 10 ** (-40 / 20))


def _amplitude(x, fs):
    from gearlib.signals.spectrum import amplitude_spectrum

    x = np.asarray(x)
    return amplitude_spectrum(x - x.mean(), fs, window="boxcar")


def test_sampled_spectrum_matches_a_finely_sampled_run_in_the_band():
    """Reference: the same run sampled at every RK4 step (1.44 MHz) without a filter, where
    folding is negligible. Below 0.35 fs the 20 kHz output must show the same lines to 0.1 % of
    the largest; the unfiltered 20 kHz samples must not (the modes above 10 kHz and the
    stiffness table's corners fold into the band)."""
    duration, transient, fine = 0.06, 0.05, 1.44e6
    ref = simulate(SYSTEM, k_table(), 40.0, SPEED, duration, fine, transient, channels=("acc_y1",),
                   anti_alias=False)
    fr, ar = _amplitude(ref["acc_y1"], fine)
    band = fr < 0.35 * FS
    for anti_alias, agrees in ((True, True), (False, False)):
        out = simulate(SYSTEM, k_table(), 40.0, SPEED, duration, FS, transient, channels=("acc_y1",),
                       anti_alias=anti_alias)
        fo, ao = _amplitude(out["acc_y1"], FS)
        error = np.max(np.abs(ao[: band.sum()] - ar[band])) / ar[band].max()
        assert (error < 1e-3) == agrees, (anti_alias, error)


def shaft_order_ratio(x, fs, speed_rpm, revolutions):
    """Largest line at a shaft order that is no mesh harmonic, below 0.35 fs, over the largest
    mesh-harmonic line; x spans a whole number of revolutions, so every order sits on a bin."""
    spec = np.abs(np.fft.rfft(x - x.mean()))
    orders = np.arange(1, int(0.35 * fs / (speed_rpm / 60.0)))
    lines = spec[revolutions * orders]
    mesh = orders % SYSTEM.gears.teeth_pinion == 0
    return lines[~mesh].max() / lines[mesh].max()


@pytest.mark.parametrize("speed_rpm", [600.0, 1500.0])
def test_sampled_healthy_response_has_no_shaft_orders_at_any_order_in_the_band(speed_rpm):
    """SEED_NOTES: the healthy pair repeats every mesh period, so shaft-order lines in its
    response come from the implementation (sampling, filtering, the step) and must not pass for
    a crack. Every order up to 0.35 fs (folding from above fs/2 would put lines at orders like
    12 k at 1000 rpm): the healthy lines must stay several times below those of the smallest
    crack of the default grid, 0.3 mm, on the pinion and a gear-side bearing channel."""
    revolutions = 4
    duration = revolutions * 60.0 / speed_rpm
    ratio = {}
    for q in (0.0, 0.3e-3):
        run = simulate(SYSTEM, k_table(q), 40.0, speed_rpm, duration, FS, 0.1, channels=("acc_y2", "acc_y4"))
        ratio[q] = [shaft_order_ratio(run[c].to_numpy(), FS, speed_rpm, revolutions) for c in ("acc_y2", "acc_y4")]
    assert max(ratio[0.0]) < min(ratio[0.3e-3]) / 5, ratio
