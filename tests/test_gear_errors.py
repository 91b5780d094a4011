"""Tests of gearlib.physics.gear_errors: ISO 1328-1:2013 tolerances, the error draws against them, the
static transmission error over the hunting period, and what runout does to the simulated response.

References: the tolerance formulas of ISO 1328-1:2013 (eq. (5)-(9), (E.1), step factor 5.2.2,
rounding 5.2.3) evaluated by hand below; the binomial law of the share of draws inside a tolerance;
a closed form of the load modulation a kinematic once-per-revolution error makes in a free drive
train (gear_errors.runout_modulation); the pairing of teeth n mod z1 with n mod z2.
"""

import math

import numpy as np
import pandas as pd
import pytest

from gearlib.physics import gear_errors as ge
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.core.parameters import GearPair, ParameterError, System, load_config
from gearlib.core.variants import variant_config
from gearlib.dynamics.simulate import simulate
from gearlib.signals.spectrum import amplitude_spectrum, order_amplitudes

GEARS = GearPair.default()
Z1, Z2 = GEARS.teeth_pinion, GEARS.teeth_gear
COS_ALPHA = math.cos(GEARS.pressure_angle_rad)


@pytest.fixture(scope="module")
def healthy_table():
    return stiffness_table_from_config(load_config(), 0.0)


# ---- tolerances ---------------------------------------------------------------------------------

def test_tolerances_of_this_pair_at_class_5_follow_the_standards_formulas():
    """m_n = 1.5 mm, d1 = 54 mm, d2 = 135 mm, class 5 (step factor 1), each term evaluated by hand."""
    pinion = {k: round(v * 1e6, 9) for k, v in ge.iso1328_tolerances(5, 1.5e-3, 54e-3).items()}
    gear = {k: round(v * 1e6, 9) for k, v in ge.iso1328_tolerances(5, 1.5e-3, 135e-3).items()}
    # (5) f_pT = 0.054 + 0.6 + 5 = 5.654 and 0.135 + 0.6 + 5 = 5.735: 5 to 10 um, to 0.5 um
    assert pinion["single_pitch"] == 5.5 and gear["single_pitch"] == 5.5
    # (6) F_pT = 0.108 + 0.55 sqrt(54) + 1.05 + 12 = 17.20; 0.27 + 0.55 sqrt(135) + 1.05 + 12 = 19.71: to 1 um
    assert pinion["total_cumulative_pitch"] == 17.0 and gear["total_cumulative_pitch"] == 20.0
    # (7) f_HaT = 0.6 + 0.054 + 4 = 4.654 and 4.735: below 5 um, to 0.1 um
    assert pinion["profile_slope"] == 4.7 and gear["profile_slope"] == 4.7
    # (8) f_faT = 0.825 + 5 = 5.825 -> 6.0; (9) F_aT = hypot(4.654, 5.825) = 7.456 -> 7.5
    assert pinion["profile_form"] == gear["profile_form"] == 6.0
    assert pinion["total_profile"] == 7.5 and gear["total_profile"] == 7.5
    # (E.1) F_rT = 0.9 F_pT of the unrounded F_pT: 15.48 -> 15, 17.74 -> 18
    assert pinion["runout"] == 15.0 and gear["runout"] == 18.0


def test_tolerances_of_a_worked_example_and_the_class_step():
    """m_n = 3 mm, d = 100 mm at class 5: f_pT = 0.1 + 1.2 + 5 = 6.3 -> 6.5 um and F_pT =
    0.2 + 5.5 + 2.1 + 12 = 19.8 -> 20 um; each class multiplies the unrounded values by sqrt 2 (5.2.2)."""
    t5 = ge.iso1328_tolerances(5, 3e-3, 100e-3)
    assert t5["single_pitch"] == pytest.approx(6.5e-6) and t5["total_cumulative_pitch"] == pytest.approx(20e-6)
    t9 = ge.iso1328_tolerances(9, 3e-3, 100e-3)  # four classes coarser: x 4 before rounding
    assert t9["single_pitch"] == pytest.approx(25e-6) and t9["total_cumulative_pitch"] == pytest.approx(79e-6)
    t1 = ge.iso1328_tolerances(1, 3e-3, 100e-3)  # four classes finer: / 4
    assert t1["single_pitch"] == pytest.approx(1.6e-6)  # 6.3 / 4 = 1.575 -> 1.6


@pytest.mark.parametrize(("value", "rounded"), [(23.4, 23.0), (10.6, 11.0), (7.26, 7.5), (7.2, 7.0), (5.1, 5.0),
                                                (4.46, 4.5), (4.44, 4.4)])
def test_rounding_of_clause_5_2_3(value, rounded):
    assert ge.round_tolerance_um(value) == pytest.approx(rounded)


def test_tolerances_refuse_what_the_standard_does_not_cover():
    with pytest.raises(ParameterError, match="grade"):
        ge.iso1328_tolerances(12, 1.5e-3, 54e-3)
    with pytest.raises(ParameterError, match="module_m .* ISO 1328-1:2013 scope"):
        ge.iso1328_tolerances(5, 0.3e-3, 54e-3)
    with pytest.raises(ParameterError, match="tolerance_sigmas"):
        ge.draw_iso1328(np.random.SeedSequence(0), GEARS, 5, tolerance_sigmas=0.5)


# ---- draws --------------------------------------------------------------------------------------

def _outside_within_binomial(outside, n, p, n_se=4.0):
    """``outside`` of ``n`` independent draws is within n_se binomial standard errors of n (1 - p)."""
    q = 1.0 - p
    return abs(outside - n * q) <= n_se * math.sqrt(n * p * q) + 1.0


def test_draws_fall_inside_the_iso_limits_at_the_stated_rate():
    """2000 specimens: each kind of deviation inside its tolerance at erf(3 / sqrt 2) = 99.73 %."""
    rate = math.erf(3.0 / math.sqrt(2.0))
    draws = [ge.draw_iso1328(np.random.SeedSequence(7, spawn_key=(s,)), GEARS, 5) for s in range(2000)]
    for name, z in (("pinion", Z1), ("gear", Z2)):
        tol = ge.iso1328_tolerances(5, GEARS.module_m, GEARS.module_m * z)
        gears = [getattr(d, name) for d in draws]
        # single pitch deviations of disjoint tooth pairs (0-1, 2-3, ...) are independent
        positions = np.array([g.flank_position_m for g in gears]) / COS_ALPHA
        pitch = positions[:, 1::2] - positions[:, 0::2][:, : z // 2]
        slope = np.array([g.profile_slope_m for g in gears])
        form = np.array([g.profile_form_m for g in gears])
        runout = 2.0 * np.array([g.eccentricity_m for g in gears])
        for values, limit in ((pitch, tol["single_pitch"]), (slope, tol["profile_slope"]),
                              (form, tol["profile_form"]), (runout, tol["runout"])):
            outside = int(np.sum(np.abs(values) > limit))
            assert _outside_within_binomial(outside, values.size, rate), (name, limit, outside, values.size)
        assert abs(np.mean(positions)) < 1e-20  # a common offset (a rigid rotation) is removed
    # a pinion tooth's slope of one draw is not another's: independent per tooth
    slopes = np.array([d.pinion.profile_slope_m[:2] for d in draws])
    assert abs(np.corrcoef(slopes.T)[0, 1]) < 4.0 / math.sqrt(len(draws))


def test_draws_are_reproducible_and_the_ideal_model_is_the_pinion_offsets():
    a, b = (ge.draw_iso1328(np.random.SeedSequence(3), GEARS, 5) for _ in range(2))
    np.testing.assert_array_equal(a.gear.profile_form_m, b.gear.profile_form_m)
    assert a.pinion.eccentricity_m == b.pinion.eccentricity_m and a.period_revolutions() == 5
    ideal = ge.draw_errors(np.random.SeedSequence(3), {"model": "ideal", "tooth_error_std_m": 1e-8}, GEARS)
    assert ideal.gear.is_perfect() and ideal.period_revolutions() == 1
    assert not ideal.pinion.profile_slope_m.any() and ideal.pinion.eccentricity_m == 0.0
    with pytest.raises(ParameterError, match="errors.model = 'perfect'"):
        ge.draw_errors(np.random.SeedSequence(3), {"model": "perfect"}, GEARS)


# ---- static transmission error ------------------------------------------------------------------

def _errors(pinion=None, gear=None, model="iso1328"):
    return ge.PairErrors(pinion or ge.GearErrors.none(Z1), gear or ge.GearErrors.none(Z2), model)


def test_ideal_excitation_is_the_stiffness_weighted_mean_of_the_pinion_teeth_in_contact(healthy_table):
    offsets = np.random.default_rng(0).normal(0.0, 1e-7, Z1)
    exc = ge.mesh_excitation(_errors(ge.GearErrors(offsets, np.zeros(Z1), np.zeros(Z1)), model="ideal"),
                             healthy_table, GEARS)
    assert exc.revolutions == 1
    k_new, k_old = healthy_table["pair_1_N_per_m"].to_numpy(), healthy_table["pair_2_N_per_m"].to_numpy()
    newest = np.arange(len(healthy_table)) // (len(healthy_table) // Z1)
    expected = (k_new * offsets[newest] + k_old * offsets[(newest - 1) % Z1]) / (k_new + k_old)
    np.testing.assert_allclose(exc.static_error_m, expected, rtol=1e-14, atol=0)
    np.testing.assert_array_equal(exc.stiffness_N_per_m, healthy_table["mesh_stiffness_N_per_m"].to_numpy())


def test_a_gear_tooth_meets_the_pinion_every_90_meshes_over_the_hunting_period(healthy_table):
    """Gear tooth 7 alone 1 um proud: felt only while it is in contact, meshes 7 and 97 of the 180
    of 5 pinion revolutions (pinion teeth 7 and 25), and exactly 1 um in their single contact."""
    flank = np.zeros(Z2)
    flank[7] = 1e-6
    exc = ge.mesh_excitation(_errors(gear=ge.GearErrors(flank, np.zeros(Z2), np.zeros(Z2))), healthy_table, GEARS)
    per_mesh = len(healthy_table) // Z1
    assert exc.revolutions == 5 and exc.static_error_m.size == 5 * len(healthy_table)
    np.testing.assert_array_equal(exc.stiffness_N_per_m, np.tile(healthy_table["mesh_stiffness_N_per_m"], 5))
    felt = np.flatnonzero(exc.static_error_m > 0.0)
    meshes = set(felt // per_mesh)
    assert meshes == {7, 8, 97, 98}  # entering at mesh 7 (97), still in contact early in mesh 8 (98)
    single = healthy_table["pair_2_N_per_m"].to_numpy()[:per_mesh] == 0.0
    for n in (7, 97):
        np.testing.assert_allclose(exc.static_error_m[n * per_mesh:(n + 1) * per_mesh][single], 1e-6, rtol=1e-12)


def test_profile_slope_and_form_follow_the_contact_along_the_path(healthy_table):
    """Pinion tooth 3's slope and form: in single contact e = f_Ha xi + f_fa (4 xi^2 - 1/3), xi from
    the contact angle since the pair's entry, -1/2 at entry (the pinion's root end)."""
    from gearlib.physics.geometry import mesh_geometry

    slope, form = np.zeros(Z1), np.zeros(Z1)
    slope[3], form[3] = 2e-6, -1e-6
    exc = ge.mesh_excitation(_errors(pinion=ge.GearErrors(np.zeros(Z1), slope, form)), healthy_table, GEARS)
    n_rev = len(healthy_table)
    per_mesh = n_rev // Z1
    single = np.flatnonzero(healthy_table["pair_2_N_per_m"].to_numpy()[:per_mesh] == 0.0)
    xi = (single * 2 * np.pi / n_rev) / mesh_geometry(GEARS).contact_angle_rad - 0.5
    np.testing.assert_allclose(exc.static_error_m[3 * per_mesh + single], 2e-6 * xi - 1e-6 * (4 * xi**2 - 1 / 3),
                               rtol=1e-10, atol=1e-18)
    # form and slope sum to the total profile deviation the summary reports: their range over the profile
    xs = np.linspace(-0.5, 0.5, 201)
    assert ge.GearErrors(np.zeros(Z1), slope, form).summary(0.0)["total_profile_max_m"] == pytest.approx(
        np.ptp(2e-6 * xs - 1e-6 * (4 * xs**2 - 1 / 3)))


def test_pair_spread_and_unloaded_fraction(healthy_table):
    flank = np.zeros(Z1)
    flank[5] = -3e-6  # tooth 5 short: while it shares the load with a proud neighbour it may unload
    exc = ge.mesh_excitation(_errors(pinion=ge.GearErrors(flank, np.zeros(Z1), np.zeros(Z1))), healthy_table, GEARS)
    per_mesh = len(healthy_table) // Z1
    double = healthy_table["pair_2_N_per_m"].to_numpy() > 0.0
    assert np.all(exc.pair_spread_m[~double] == 0.0) and np.all(exc.pair_spread_m >= -1e-21)
    spread_5 = exc.pair_spread_m[5 * per_mesh:7 * per_mesh]
    assert spread_5.max() > 0.0 and np.all(exc.pair_spread_m[: 5 * per_mesh] == 0.0)
    # a flank approach u - b/2 held at 1 um: unloaded exactly where the spread exceeds it
    time_s = np.arange(len(healthy_table)) / len(healthy_table) * 0.06  # one revolution at 1000 rpm
    dte = np.full(time_s.size, 0.5e-6 + 1e-6)
    got = ge.unloaded_fraction(dte, time_s, 1000.0, exc, 1e-6)
    assert got == pytest.approx(np.mean(exc.pair_spread_m > 1e-6)) and got > 0.0


# ---- runout in the response ---------------------------------------------------------------------

def _runout_response(table, pinion_e=0.0, gear_e=0.0, torque=20.0, speed=1500.0, revolutions=5):
    errors = _errors(ge.GearErrors(np.zeros(Z1), np.zeros(Z1), np.zeros(Z1), pinion_e, 0.3),
                     ge.GearErrors(np.zeros(Z2), np.zeros(Z2), np.zeros(Z2), gear_e, 1.1))
    exc = ge.mesh_excitation(errors, table, GEARS)
    signals = simulate(System.default(), exc.stiffness_N_per_m, torque, speed, revolutions * 60.0 / speed, 20000.0,
                       0.12, channels=("acc_y2", "mesh_force"), static_error_m=exc.static_error_m,
                       table_revolutions=exc.revolutions)
    return errors, signals


@pytest.mark.parametrize("gear", ["pinion", "gear"])
def test_runout_makes_the_predicted_shaft_order_lines_and_nothing_else(healthy_table, gear):
    """A healthy specimen with a 20 um eccentricity only (1500 rpm, 20 N·m), against the same run
    without it: the mesh force's line at the gear's shaft order and the sidebands of the mesh
    harmonics are those of gear_errors.runout_modulation; every other order changes by less than
    a thousandth of the largest sideband."""
    errors, run = _runout_response(healthy_table, **{f"{gear}_e": 20e-6})
    _, perfect = _runout_response(healthy_table)
    predicted = ge.runout_modulation(System.default(), errors, 20.0, 1500.0)[gear]
    r = predicted["order"]
    lines = lambda signals, channel, orders: order_amplitudes(signals[channel], 20000.0, 1500.0, orders)  # noqa: E731
    force, force_0 = lines(run, "mesh_force", [r]), lines(perfect, "mesh_force", [r])
    assert force[0] == pytest.approx(predicted["force_N"], rel=0.01)
    assert force_0[0] < 1e-6 * predicted["force_N"]
    harmonics = 36 * np.arange(1, 8)  # the mesh harmonics in the anti-alias filter's pass band (< 280)
    for channel in ("mesh_force", "acc_y2"):
        carrier = lines(perfect, channel, harmonics)
        low, high = lines(run, channel, harmonics - r), lines(run, channel, harmonics + r)
        # The frequency response's slope across 36 h +- r tilts the pair (up to 15 % apart), its
        # curvature shifts their mean: within 0.5 % for the mesh force, 3 % for acc_y2 at h = 1
        # (a weak carrier between resonances), so the mean is held to 5 %.
        np.testing.assert_allclose(0.5 * (low + high)[:3], predicted["sideband_ratio"] * carrier[:3], rtol=0.05)
        np.testing.assert_allclose(low[:3], high[:3], rtol=0.3)
        f, amp = amplitude_spectrum(run[channel].to_numpy(), 20000.0, window="boxcar")
        _, amp_0 = amplitude_spectrum(perfect[channel].to_numpy(), 20000.0, window="boxcar")
        order = f / 25.0
        others = order < 280.0
        for o in (0.0, r, *harmonics, *(harmonics - r), *(harmonics + r)):
            others &= np.abs(order - o) > 0.1
        # what is left elsewhere is second order in the modulation (m ~ 3e-4 here): 1e-5 of the largest sideband
        assert np.max(np.abs(amp - amp_0)[others]) < 1e-3 * max(low.max(), high.max()), channel


def test_same_config_same_bytes_with_real_errors(healthy_table):
    from gearlib.dynamics.variation import simulate_specimen

    config = variant_config(load_config(), "realistic")
    runs = [simulate_specimen(config, healthy_table, 0.0, 40.0, 1500.0, 1, 0.02) for _ in range(2)]
    pd.testing.assert_frame_equal(runs[0][0], runs[1][0], check_exact=True)
    assert runs[0][1] == runs[1][1]
    assert runs[0][1]["variation"]["errors"]["model"] == "iso1328"

