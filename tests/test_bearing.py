"""Ball-bearing radial stiffness: Hertz contact and load distribution against published results."""

import math

import numpy as np
import pytest

from gearlib.physics.bearing import ball_bearing_radial_stiffness_N_per_m, ball_load_sum, hertz_point_contact_approach_m
from gearlib.core.parameters import ParameterError

E, NU = 2.06e11, 0.3
E_STAR = E / (2 * (1 - NU**2))


def test_circular_contact_is_hertz_sphere_formula():
    # two equal spheres of radius r: R = r / 2 in both planes, delta = (9 Q^2 / (16 R E*^2))^(1/3)
    r, q = 0.005, 100.0
    exact = (9 * q**2 / (16 * (r / 2) * E_STAR**2)) ** (1 / 3)
    assert hertz_point_contact_approach_m(q, r / 2, r / 2, E, NU) == pytest.approx(exact, rel=1e-12)
    # the elliptic branch joins the circular one continuously
    assert hertz_point_contact_approach_m(q, r / 2, r / 2 * (1 + 1e-6), E, NU) == pytest.approx(exact, rel=1e-5)


@pytest.mark.parametrize("ratio", [3.0, 10.0, 30.0])
def test_elliptical_contact_against_hamrock_brewe(ratio):
    # Hamrock and Brewe (1983) curve fits, quoted accurate to a few per cent:
    # k = 1.0339 r^0.636, E(k) = 1.0003 + 0.5968 / r, F(k) = 1.5277 + 0.6023 ln r (r = R_y/R_x)
    rx, q = 0.004, 500.0
    ry = ratio * rx
    k = 1.0339 * ratio**0.636
    ell_e, ell_f = 1.0003 + 0.5968 / ratio, 1.5277 + 0.6023 * math.log(ratio)
    r = 1 / (1 / rx + 1 / ry)
    e_prime = E / (1 - NU**2)
    approx = ell_f * (9 / (2 * ell_e * r) * (q / (math.pi * k * e_prime)) ** 2) ** (1 / 3)
    assert hertz_point_contact_approach_m(q, rx, ry, E, NU) == pytest.approx(approx, rel=0.03)


def test_stribeck_load_distribution():
    # Stribeck: zero clearance, Q_max = 4.37 F_r / Z
    for z in (10, 15, 30):
        assert z / ball_load_sum(z) == pytest.approx(4.37, rel=0.01)


def test_bearing_stiffness_scales_with_load_to_one_third():
    geom = dict(number_of_balls=9, ball_diameter_m=7.94e-3, pitch_diameter_m=38.5e-3)
    k1 = ball_bearing_radial_stiffness_N_per_m(1000.0, **geom)
    k8 = ball_bearing_radial_stiffness_N_per_m(8000.0, **geom)
    assert k8 / k1 == pytest.approx(2.0, rel=1e-9)
    print(f"6205-size ball bearing at 1 kN: k_r = {k1:.3g} N/m (paper's Table 1: 1.04e9 N/m)")
    assert np.isfinite(k1) and k1 > 0


@pytest.mark.parametrize(
    "kwargs, name",
    [(dict(number_of_balls=2), "number_of_balls"), (dict(radial_load_N=0.0), "radial_load_N"),
     (dict(pitch_diameter_m=5e-3), "pitch_diameter_m"), (dict(inner_conformity=0.5), "inner_conformity")],
)
def test_bad_bearing_input(kwargs, name):
    args = dict(radial_load_N=1000.0, number_of_balls=9, ball_diameter_m=7.94e-3, pitch_diameter_m=38.5e-3) | kwargs
    with pytest.raises(ParameterError, match=name):
        ball_bearing_radial_stiffness_N_per_m(**args)
