"""The 12-DOF model: element assembly, kernels, static equilibrium, dimensionless form."""

import math

import numpy as np
import pytest

from gearlib.dynamics import _kernels
from gearlib.dynamics.model import DOF_NAMES, N_DOF, base_radii_m, build_model, to_dimensionless
from gearlib.core.parameters import ParameterError, System, load_config
from gearlib.dynamics.simulate import integrate

SYSTEM = System.from_config(load_config())
K0 = SYSTEM.mean_mesh_stiffness_N_per_m
HALF_B = 0.5 * SYSTEM.backlash_m
Y = {f"y{i}": i - 1 for i in range(1, 7)}
TH = {f"theta{i}": i + 5 for i in range(1, 7)}


def constant_table(k=K0, n=360):
    return np.full(n, k)


def test_base_radii_are_the_involute_base_circles():
    rb1, rb2 = base_radii_m(SYSTEM.gears)
    # r_b = m z cos(alpha_0) / 2 with m = 1.5 mm, z = 36 / 90, alpha_0 = 20 deg
    assert rb1 == pytest.approx(1.5e-3 * 36 * math.cos(math.radians(20)) / 2, rel=1e-12)
    assert rb2 == pytest.approx(1.5e-3 * 90 * math.cos(math.radians(20)) / 2, rel=1e-12)
    assert rb1 == pytest.approx(25.372e-3, abs=1e-6)  # SEED_NOTES


def test_torques_balance_and_load_the_mesh_as_the_paper_states():
    model = build_model(SYSTEM, constant_table(), 40.0, 1000.0)
    assert model.external_force[TH["theta1"]] == 40.0
    assert model.external_force[TH["theta6"]] == pytest.approx(-100.0)  # Table 1: T_e = 100 N·m
    # rigid rotation: every pinion-shaft disk turns by 1/r_b1, every gear-shaft disk by 1/r_b2
    rb1, rb2 = base_radii_m(SYSTEM.gears)
    rigid = np.zeros(N_DOF)
    rigid[[TH["theta1"], TH["theta2"], TH["theta3"]]] = 1.0 / rb1
    rigid[[TH["theta4"], TH["theta5"], TH["theta6"]]] = 1.0 / rb2
    assert model.external_force @ rigid == pytest.approx(0.0, abs=1e-9 * 40.0 / rb1)
    assert np.abs(model.stiffness_matrix() @ rigid).max() < 1e-9 * K0
    assert np.abs(model.damping_matrix() @ rigid).max() < 1e-9 * SYSTEM.mesh_damping_N_s_per_m


def test_matrices_hold_the_papers_equations():
    """Spot-check rows of K and C against the paper's equations of motion written out by hand."""
    model = build_model(SYSTEM, constant_table(), 40.0, 1000.0)
    k, c = model.stiffness_matrix(), model.damping_matrix()
    ps = SYSTEM.pinion_shaft
    rb1, rb2 = base_radii_m(SYSTEM.gears)
    # disk 1: k_sp (y1 - y2) + k_bp y1
    row = np.zeros(N_DOF)
    row[Y["y1"]] = ps.bending_stiffness_N_per_m + ps.bearing_stiffness_N_per_m
    row[Y["y2"]] = -ps.bending_stiffness_N_per_m
    np.testing.assert_allclose(k[Y["y1"]], row, rtol=1e-14)
    # disk 2 torsion: k_tp (2 theta2 - theta1 - theta3) + k_m r_b1 u
    row = np.zeros(N_DOF)
    row[[TH["theta1"], TH["theta3"]]] = -ps.torsional_stiffness_N_m_per_rad
    row[TH["theta2"]] = 2 * ps.torsional_stiffness_N_m_per_rad + K0 * rb1**2
    row[Y["y2"]], row[Y["y5"]], row[TH["theta5"]] = K0 * rb1, -K0 * rb1, -K0 * rb1 * rb2
    np.testing.assert_allclose(k[TH["theta2"]], row, rtol=1e-14, atol=1e-6)
    # disk 3 has bearing damping c_bp and bending damping c_sp only
    assert c[Y["y3"], Y["y3"]] == ps.bending_damping_N_s_per_m + ps.bearing_damping_N_s_per_m
    assert np.allclose(k, k.T) and np.allclose(c, c.T)


def test_kernel_rhs_equals_the_assembled_linear_system_in_contact():
    """The written-out kernel against M^-1 (F - K q - C v + k_m w b_n/2), built from the element list."""
    rng = np.random.default_rng(1)
    model = build_model(SYSTEM, constant_table(), 40.0, 1000.0)
    x = model.static_state() * (1.0 + 0.1 * rng.standard_normal(2 * N_DOF))
    x[N_DOF:] = 1e-3 * rng.standard_normal(N_DOF)
    w = model.mesh_vector()
    assert w @ x[:N_DOF] > HALF_B  # in contact, where the model is linear
    dx = np.empty(2 * N_DOF)
    u, fm = _kernels.rhs(0.0, x, dx, model.kernel_args())
    q, v = x[:N_DOF], x[N_DOF:]
    expected = (model.external_force - model.stiffness_matrix() @ q - model.damping_matrix() @ v
                + K0 * HALF_B * w) / model.mass
    np.testing.assert_allclose(dx[:N_DOF], v, rtol=0, atol=0)
    np.testing.assert_allclose(dx[N_DOF:], expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())
    assert u == pytest.approx(w @ q, rel=1e-14)
    assert fm == pytest.approx(K0 * (w @ q - HALF_B) + SYSTEM.mesh_damping_N_s_per_m * (w @ v), rel=1e-12)


@pytest.mark.parametrize("across_gap", [False, True])
def test_backlash_function_and_mesh_damping_choice(across_gap):
    model = build_model(SYSTEM, constant_table(), 40.0, 1000.0, damping_across_gap=across_gap)
    p = model.kernel_args()
    c = SYSTEM.mesh_damping_N_s_per_m
    dx = np.empty(2 * N_DOF)

    def force(u, du):
        x = np.zeros(2 * N_DOF)
        x[Y["y2"]], x[N_DOF + Y["y2"]] = u, du  # u = y2 when the rest is at zero
        return _kernels.rhs(0.0, x, dx, p)[1]

    for du in (0.0, 0.02):
        assert force(3 * HALF_B, du) == pytest.approx(K0 * 2 * HALF_B + c * du)  # drive side
        assert force(-3 * HALF_B, du) == pytest.approx(-K0 * 2 * HALF_B + c * du)  # back side
        assert force(0.5 * HALF_B, du) == pytest.approx(c * du if across_gap else 0.0)  # in the gap


def test_mesh_stiffness_follows_the_pinion_angle_with_periodic_interpolation():
    n = 360
    table = np.arange(n, dtype=float) + 1.0
    model = build_model(SYSTEM, table, 0.0, 600.0)  # 10 rev/s: sample i at t = i / 3600 s
    p = model.kernel_args()
    for t, expected in ((0.0, 1.0), (10.5 / 3600, 11.5), (0.1 + 3.25 / 3600, 4.25),
                        (359.5 / 3600, 0.5 * (360.0 + 1.0))):  # wraps to sample 0
        assert _kernels.mesh_excitation(t, p[7], p[8], p[9])[0] == pytest.approx(expected, rel=1e-12)


def test_static_state_is_the_closed_form_static_deflection():
    rb1, _ = base_radii_m(SYSTEM.gears)
    for torque in (40.0, 1.0, -5.0):
        model = build_model(SYSTEM, constant_table(), torque, 1000.0)
        u = model.mesh_vector() @ model.static_state()[:N_DOF]
        assert u == pytest.approx(torque / (rb1 * K0) + math.copysign(HALF_B, torque), rel=1e-10)
        # rest: every force balances, so the accelerations vanish
        dx = np.empty(2 * N_DOF)
        _kernels.rhs(0.0, model.static_state(), dx, model.kernel_args())
        assert np.abs(dx[N_DOF:] * model.mass).max() < 1e-9 * abs(torque) / rb1


def test_dimensionless_form_uses_consistent_units():
    model = build_model(SYSTEM, constant_table(), 40.0, 1000.0)
    nd, scales = to_dimensionless(model)
    m = SYSTEM.mass_kg
    omega_n = math.sqrt(K0 * (1 / m[1] + 1 / m[4]))
    b_c = HALF_B
    rb1, _ = base_radii_m(SYSTEM.gears)
    assert scales.omega_n == pytest.approx(omega_n)
    # paper's coefficients per unit dimensionless mass, without the spurious 1/b_c:
    # K_s11 = k_sp / (m_1 omega_n^2), C_s11 = c_sp / (m_1 omega_n), K_t11 = k_tp / (I_1 omega_n^2)
    ps = SYSTEM.pinion_shaft
    assert nd.coupling_stiffness[0] / nd.mass[0] == pytest.approx(ps.bending_stiffness_N_per_m / (m[0] * omega_n**2))
    assert nd.coupling_damping[0] / nd.mass[0] == pytest.approx(ps.bending_damping_N_s_per_m / (m[0] * omega_n))
    i1 = SYSTEM.inertia_kg_m2[0]
    assert nd.coupling_stiffness[4] / nd.mass[TH["theta1"]] == pytest.approx(
        ps.torsional_stiffness_N_m_per_rad / (i1 * omega_n**2))
    # torque term with r_b theta / b_c as torsional coordinate: T_p r_b1 / (I_1 b_c omega_n^2)
    assert nd.external_force[TH["theta1"]] / nd.mass[TH["theta1"]] == pytest.approx(
        40.0 * rb1 / (i1 * b_c * omega_n**2))
    # u / b_c = y2 - y5 + phi2 - phi5, half backlash 1
    np.testing.assert_allclose(nd.mesh_coefficients, [1.0, -1.0, 1.0, -1.0], rtol=1e-14)
    assert nd.half_backlash == 1.0


def test_dimensionless_integration_equals_si_integration():
    """Integrate both forms over the same steps (time-varying stiffness, a backlash crossing)."""
    n = 360
    table = K0 * (1.0 + 0.3 * np.sign(np.sin(2 * np.pi * 36 * np.arange(n) / n)))
    error = 2e-7 * np.cos(2 * np.pi * 36 * np.arange(n) / n)
    model = build_model(SYSTEM, table, 2.0, 1000.0, static_error_m=error)
    nd, scales = to_dimensionless(model)
    x0 = np.zeros(2 * N_DOF)  # from rest in the gap: the teeth first close the backlash
    # de/dt jumps at the table samples; a step that never lands exactly on one keeps rounding
    # from choosing different sides of a jump in the two forms
    dt, decim, n_out = 4.7e-7, 20, 400
    channels = ("disp_y2", "vel_theta5", "acc_y5", "dte", "mesh_force")
    si, _ = integrate(model, x0, dt, decim, 0, n_out, channels)
    dl, _ = integrate(nd, scales.state_to_dimensionless(x0), dt * scales.omega_n, decim, 0, n_out, channels)
    s = scales.coordinate_scale
    back = np.column_stack([
        dl[:, 0] * s[Y["y2"]],
        dl[:, 1] * s[TH["theta5"]] * scales.omega_n,
        dl[:, 2] * s[Y["y5"]] * scales.omega_n**2,
        dl[:, 3] * scales.b_c,
        dl[:, 4] * scales.force_scale,
    ])
    assert (si[:, 3] < HALF_B).any() and (si[:, 3] > HALF_B).any()  # the run crosses the backlash
    for j in range(len(channels)):  # round-off agreement, channel by channel
        assert np.abs(back[:, j] - si[:, j]).max() <= 1e-11 * np.abs(si[:, j]).max()


def test_dimensionless_form_needs_a_backlash():
    system = System.from_config({**load_config(), "gear_pair": {**load_config()["gear_pair"], "backlash_m": 0.0}})
    with pytest.raises(ParameterError, match="backlash_m"):
        to_dimensionless(build_model(system, constant_table(), 40.0, 1000.0))


def test_dof_names_follow_the_channel_convention():
    assert DOF_NAMES == ("y1", "y2", "y3", "y4", "y5", "y6",
                         "theta1", "theta2", "theta3", "theta4", "theta5", "theta6")


def test_inertial_torques_are_each_disks_inertia_times_its_lines_acceleration():
    """-J_i dOmega/dt on the pinion line, -J_i (z1/z2) dOmega/dt on the gear line, and the drive's
    feed-forward sum_i rho_i² J_i dOmega/dt on disk 1 (the train's inertia referred to the pinion),
    which leaves the rigid-body mode (1, 1, 1, z1/z2, z1/z2, z1/z2) unforced."""
    model = build_model(SYSTEM, constant_table(), 40.0, 1000.0)
    torque = model.inertial_torques()
    j = np.array(SYSTEM.inertia_kg_m2)
    ratio = SYSTEM.gears.teeth_pinion / SYSTEM.gears.teeth_gear
    rho = np.array([1.0, 1.0, 1.0, ratio, ratio, ratio])
    expected = -rho * j
    expected[0] += j[:3].sum() + ratio**2 * j[3:].sum()
    np.testing.assert_allclose(torque[6:], expected, rtol=1e-12)
    assert np.all(torque[:6] == 0.0)
    assert abs(rho @ torque[6:]) < 1e-15 * j.sum()


def test_the_dimensionless_form_and_an_unknown_mesh_angle_are_refused_where_they_do_not_apply():
    with pytest.raises(ParameterError, match="mesh_angle = 'gear': allowed nominal, actual"):
        build_model(SYSTEM, constant_table(), 40.0, 1000.0, mesh_angle="gear")
    with pytest.raises(ParameterError, match="dimensionless form is of the constant-speed model at the nominal angle"):
        to_dimensionless(build_model(SYSTEM, constant_table(), 40.0, 1000.0, mesh_angle="actual"))
