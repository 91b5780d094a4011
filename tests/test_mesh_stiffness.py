"""Potential-energy mesh stiffness: each term against an independent reference, then the table."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import quad

from gearlib.physics import mesh_stiffness as ms
from gearlib.physics.geometry import mesh_geometry
from gearlib.core.parameters import GearPair, ParameterError, load_config

GEARS = GearPair.from_config(load_config())
MODEL = ms.StiffnessModel.from_config(load_config())
GEO = mesh_geometry(GEARS)
E, NU, L = GEARS.youngs_modulus_Pa, GEARS.poisson_ratio, GEARS.tooth_width_m


def test_hertz_term_is_the_yang_lin_closed_form():
    expected = math.pi * 2.06e11 * L / (4 * (1 - 0.3**2))
    out = ms.single_pair_stiffness(GEARS, [GEO.pitch_point_m], model=MODEL, geometry=GEO)
    assert 1.0 / out["hertz"][0] == pytest.approx(expected, rel=1e-14)


def test_uniform_cantilever_through_the_tooth_integrator():
    # Contact exactly at the pinion's base circle: only the straight root segment (a uniform
    # rectangular cantilever of length l, half-thickness h) is integrated. Beam theory:
    # 1/k_b = (c^2 l^3/3 - c s h l^2 + s^2 h^2 l) / (E I), 1/k_s = 1.2 c^2 l / (G A), 1/k_a = s^2 l / (E A).
    p = GEO.pinion
    a_d = p.alpha_start_rad
    out = ms.tooth_compliances(p, [a_d], GEARS, MODEL.bore_radius_pinion_m, quadrature_nodes=4)
    ln, h = p.base_y_m - p.root_y_m, float(p.h_m(a_d))
    c, s = math.cos(a_d), math.sin(a_d)
    area, inertia, g_mod = 2 * h * L, (2 * h) ** 3 * L / 12, E / (2 * (1 + NU))
    assert out["bending"][0] == pytest.approx((c**2 * ln**3 / 3 - c * s * h * ln**2 + s**2 * h**2 * ln) / (E * inertia), rel=1e-12)
    assert out["shear"][0] == pytest.approx(1.2 * c**2 * ln / (g_mod * area), rel=1e-12)
    assert out["axial"][0] == pytest.approx(s**2 * ln / (E * area), rel=1e-12)


def _tian_compliances(alpha_1, alpha_2):
    """Tian's closed-form integrands (Wu, Zuo and Parey 2008, eqs. 4-6), integrated by quad."""
    def den(a):
        return math.sin(a) + (alpha_2 - a) * math.cos(a)

    bend = quad(lambda a: 3 * (1 + math.cos(alpha_1) * ((alpha_2 - a) * math.sin(a) - math.cos(a))) ** 2
                * (alpha_2 - a) * math.cos(a) / (2 * E * L * den(a) ** 3), -alpha_1, alpha_2, epsabs=0, epsrel=1e-12)[0]
    shear = quad(lambda a: 1.2 * (1 + NU) * (alpha_2 - a) * math.cos(a) * math.cos(alpha_1) ** 2 / (E * L * den(a)),
                 -alpha_1, alpha_2, epsabs=0, epsrel=1e-12)[0]
    axial = quad(lambda a: (alpha_2 - a) * math.cos(a) * math.sin(alpha_1) ** 2 / (2 * E * L * den(a)),
                 -alpha_1, alpha_2, epsabs=0, epsrel=1e-12)[0]
    return bend, shear, axial


@pytest.mark.parametrize("teeth", [36, 90])
def test_involute_tooth_against_tians_published_integrals(teeth):
    # Tian's formulas assume the tooth starts at the base circle: move the root there.
    from gearlib.physics.geometry import tooth_profile

    prof = tooth_profile(teeth, GEARS)
    prof = replace(prof, root_radius_m=prof.base_radius_m, alpha_start_rad=-prof.base_half_angle_rad,
                   root_y_m=float(prof.y_m(-prof.base_half_angle_rad)))
    alpha_d = np.linspace(0.05, prof.alpha_tip_rad, 5)
    ours = ms.tooth_compliances(prof, alpha_d, GEARS, prof.root_radius_m / 3, quadrature_nodes=16)
    for i, a1 in enumerate(alpha_d):
        bend, shear, axial = _tian_compliances(a1, prof.base_half_angle_rad)
        assert ours["bending"][i] == pytest.approx(bend, rel=1e-9)
        assert ours["shear"][i] == pytest.approx(shear, rel=1e-9)
        assert ours["axial"][i] == pytest.approx(axial, rel=1e-9)


def test_sainsot_table_matches_the_published_coefficients():
    # Sainsot, Velex and Duverger (2004), Table 1, as reproduced in ROSS (gear_mesh_TVMS.py)
    published = {
        "L": (-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045),
        "M": (60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086),
        "P": (-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236),
        "Q": (-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904),
    }
    np.testing.assert_array_equal(ms.SAINSOT_COEFFICIENTS, np.array(list(published.values())))
    h_f, theta = 2.5, 0.08
    terms = [1 / theta**2, h_f**2, h_f / theta, 1 / theta, h_f, 1.0]
    expected = [sum(c * t for c, t in zip(row, terms)) for row in published.values()]
    np.testing.assert_allclose(ms.sainsot_coefficients(h_f, theta), expected, rtol=1e-14)


@pytest.mark.parametrize("h_f, theta", [(1.2, 0.05), (8.0, 0.05), (3.0, 0.005), (3.0, 0.2)])
def test_sainsot_outside_its_fit_is_refused(h_f, theta):
    with pytest.raises(ParameterError, match="allowed range"):
        ms.sainsot_coefficients(h_f, theta)


def test_iso_6336_reference_and_ratio():
    iso = ms.iso_6336_stiffness(GEARS)
    # by hand: q' = 0.04723 + 0.15551/36 + 0.25791/90 = 0.054416 mm um/N; C_B = 0.975, C_M = 0.8
    c_th = 1 / (0.04723 + 0.15551 / 36 + 0.25791 / 90)
    assert iso["c_th_N_per_m"] == pytest.approx(c_th * 1e9 * L, rel=1e-12)
    assert iso["c_prime_N_per_m"] == pytest.approx(c_th * 0.8 * 0.975 * 1e9 * L, rel=1e-12)
    single = ms.single_pair_stiffness(GEARS, [GEO.pitch_point_m], model=MODEL, geometry=GEO)["pair_N_per_m"][0]
    mean = ms.mean_mesh_stiffness_N_per_m(GEARS, MODEL)
    ratio_single, ratio_mesh = single / iso["c_prime_N_per_m"], mean / iso["c_gamma_N_per_m"]
    print(f"PE / ISO 6336-1: single stiffness {ratio_single:.3f}, mesh stiffness {ratio_mesh:.3f}")
    # Plausible band, not a fit: ISO's own theory-to-measurement factor C_M = 0.8 is a 20 %
    # gap, and analytical methods differ from ISO by about as much again.
    assert 0.7 <= ratio_single <= 1.3
    assert 0.7 <= ratio_mesh <= 1.3


def test_calibrated_width_is_the_config_value():
    width = ms.calibrate_tooth_width(replace(GEARS, tooth_width_m=0.02), 2.747e8, MODEL)
    assert width == pytest.approx(load_config()["gear_pair"]["tooth_width_m"], rel=1e-5)
    assert ms.mean_mesh_stiffness_N_per_m(GEARS, MODEL) == pytest.approx(2.747e8, rel=1e-5)
    # every term of the model is proportional to L, so the root finder must land on the
    # linear rescaling of any trial width
    trial = replace(GEARS, tooth_width_m=0.01)
    assert width == pytest.approx(0.01 * 2.747e8 / ms.mean_mesh_stiffness_N_per_m(trial, MODEL), rel=1e-9)


def test_healthy_single_pair_rises_peaks_near_the_pitch_point_and_falls():
    s = np.linspace(GEO.path_start_m, GEO.path_end_m, 401)
    k = ms.single_pair_stiffness(GEARS, s, model=MODEL, geometry=GEO)["pair_N_per_m"]
    peak = int(np.argmax(k))
    assert np.all(np.diff(k[: peak + 1]) > 0) and np.all(np.diff(k[peak:]) < 0)
    assert abs(s[peak] - GEO.pitch_point_m) < 0.05 * (GEO.path_end_m - GEO.path_start_m)
    print(f"healthy single-pair stiffness {k.min() / 1e6:.1f} .. {k.max() / 1e6:.1f} N/um")


def test_table_contract():
    df = ms.mesh_stiffness_revolution(GEARS, model=MODEL)
    assert list(df.columns) == ["pinion_angle_rad", "mesh_stiffness_N_per_m", "pair_1_N_per_m", "pair_2_N_per_m",
                                "cracked_tooth_in_contact"]
    assert len(df) == 3600 and df.pinion_angle_rad.iloc[0] == 0.0
    np.testing.assert_allclose(np.diff(df.pinion_angle_rad), 2 * math.pi / 3600, rtol=1e-12)
    np.testing.assert_array_equal(df.mesh_stiffness_N_per_m, df.pair_1_N_per_m + df.pair_2_N_per_m)
    assert (df.pair_1_N_per_m > 0).all()
    # double contact lasts (epsilon - 1) of each mesh period
    double = (df.pair_2_N_per_m > 0).mean()
    assert double == pytest.approx(GEO.contact_ratio - 1, abs=1 / 100)
    # tooth 0 enters at angle 0 and stays in contact for epsilon mesh periods
    in_contact = df.cracked_tooth_in_contact.to_numpy()
    assert in_contact[0] and not in_contact[-1]
    assert in_contact.sum() == math.ceil(GEO.contact_ratio * 100)
    assert np.all(in_contact[: in_contact.sum()])


def test_healthy_table_repeats_exactly_every_mesh_period():
    k = ms.mesh_stiffness_revolution(GEARS, model=MODEL).mesh_stiffness_N_per_m.to_numpy()
    periods = k.reshape(36, 100)
    assert np.array_equal(periods, np.broadcast_to(periods[0], periods.shape))


def test_cracks_lower_stiffness_only_where_the_cracked_tooth_meets_the_gear_beyond_the_pitch_point():
    tables = {q: ms.mesh_stiffness_revolution(GEARS, q, model=MODEL) for q in (0.0, 0.7e-3, 1.1e-3)}
    k = {q: t.mesh_stiffness_N_per_m.to_numpy() for q, t in tables.items()}
    in_contact = tables[0.0].cracked_tooth_in_contact.to_numpy()
    step = 2 * math.pi / 3600
    beyond_pitch = np.arange(3600) * step * GEO.pinion.base_radius_m + GEO.path_start_m >= GEO.pitch_point_m
    affected = in_contact & beyond_pitch
    for q in (0.7e-3, 1.1e-3):
        assert np.array_equal(k[q][~affected], k[0.0][~affected])
        assert np.all(k[q][affected] < k[0.0][affected])
    assert np.all(k[1.1e-3][affected] < k[0.7e-3][affected])
    loss = [float(np.sum(k[0.0] - k[q])) for q in (0.0, 0.7e-3, 1.1e-3)]
    assert loss[0] == 0.0 < loss[1] < loss[2]


def test_loss_grows_monotonically_with_depth():
    healthy = ms.mesh_stiffness_revolution(GEARS, model=MODEL).mesh_stiffness_N_per_m.to_numpy()
    losses = [np.max(healthy - ms.mesh_stiffness_revolution(GEARS, q, model=MODEL).mesh_stiffness_N_per_m.to_numpy())
              for q in np.linspace(0.1e-3, 1.5e-3, 8)]
    assert np.all(np.diff(losses) > 0)


def test_crack_tip_reading_cracks_fewer_sections():
    # the crack-tip g lies below the half-thickness g at 45 deg, so fewer sections are cracked
    tip = ms.mesh_stiffness_revolution(GEARS, 1.1e-3, model=replace(MODEL, g_reading="crack_tip"))
    half = ms.mesh_stiffness_revolution(GEARS, 1.1e-3, model=MODEL)
    healthy = ms.mesh_stiffness_revolution(GEARS, model=MODEL)
    assert np.all(half.mesh_stiffness_N_per_m <= tip.mesh_stiffness_N_per_m)
    assert np.all(tip.mesh_stiffness_N_per_m <= healthy.mesh_stiffness_N_per_m)
    assert (half.mesh_stiffness_N_per_m < tip.mesh_stiffness_N_per_m).any()


@pytest.mark.parametrize("q", [0.0, 1.1e-3])
def test_quadrature_converges(q):
    results = {n: ms.mesh_stiffness_revolution(GEARS, q, model=replace(MODEL, quadrature_nodes=n))
               .mesh_stiffness_N_per_m.to_numpy() for n in (4, 8, 16, 64)}
    change = {n: np.max(np.abs(results[n] / results[64] - 1)) for n in (4, 8, 16)}
    assert change[4] > change[8] > change[16]
    assert change[16] < 1e-12  # the default rule is converged to round-off


def test_bad_input_is_refused_before_work():
    with pytest.raises(ParameterError, match="positions_per_revolution"):
        ms.mesh_stiffness_revolution(GEARS, positions_per_revolution=3601, model=MODEL)
    with pytest.raises(ParameterError, match="crack_depth_m"):
        ms.mesh_stiffness_revolution(GEARS, 5e-3, model=MODEL)
    with pytest.raises(ParameterError, match="crack_angle_rad"):
        ms.mesh_stiffness_revolution(GEARS, 1e-3, math.radians(120), model=MODEL)
    with pytest.raises(ParameterError, match="h_f"):
        ms.mesh_stiffness_revolution(GEARS, model=replace(MODEL, bore_radius_pinion_m=1e-3))
    with pytest.raises(ParameterError, match="quadrature_nodes"):
        replace(MODEL, quadrature_nodes=1)
    with pytest.raises(ParameterError, match="g_reading"):
        replace(MODEL, g_reading="tip")
