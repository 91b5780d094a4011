"""Timoshenko shaft stiffness against closed forms and Cowper's shear coefficients."""

import math

import pytest

from gearlib.core.parameters import ParameterError
from gearlib.physics.shaft import bending_stiffness_N_per_m, shear_coefficient, torsional_stiffness_N_m_per_rad

E, NU = 2.06e11, 0.3
G = E / (2 * (1 + NU))


def test_torsion_is_gj_over_l():
    # solid 20 mm shaft, 100 mm long: J = pi d^4 / 32, by hand
    j = math.pi * 0.02**4 / 32
    assert torsional_stiffness_N_m_per_rad(G, 0.02, 0.1) == pytest.approx(G * j / 0.1, rel=1e-14)
    hollow = torsional_stiffness_N_m_per_rad(G, 0.02, 0.1, bore_diameter_m=0.01)
    assert hollow == pytest.approx(G * math.pi * (0.02**4 - 0.01**4) / 32 / 0.1, rel=1e-14)


def test_cowper_shear_coefficients():
    # Cowper (1966): solid circle 6(1+nu)/(7+6nu) = 0.886 at nu = 0.3; thin tube 2(1+nu)/(4+3nu) = 0.530
    assert shear_coefficient(0.3) == pytest.approx(0.886, abs=5e-4)
    assert shear_coefficient(0.3, 1.0, 0.9999) == pytest.approx(2 * 1.3 / 4.9, rel=1e-6)


@pytest.mark.parametrize("support, c_b", [("simply_supported_midspan", 48.0), ("cantilever", 3.0)])
def test_slender_shaft_tends_to_euler_bernoulli(support, c_b):
    d, length = 0.01, 0.5  # l / d = 50: shear deflection is below 0.1 %
    inertia = math.pi * d**4 / 64
    k = bending_stiffness_N_per_m(E, NU, d, length, support=support)
    assert k == pytest.approx(c_b * E * inertia / length**3, rel=2e-3)
    assert k < c_b * E * inertia / length**3  # shear always adds compliance


def test_shear_share_of_a_stubby_shaft():
    # the shear deflection over the bending deflection of a simply supported shaft is
    # 12 E I / (kappa G A l^2); for d = l it is a large correction
    d = length = 0.05
    area, inertia = math.pi * d**2 / 4, math.pi * d**4 / 64
    kappa = 6 * 1.3 / (7 + 1.8)
    bending_only = 48 * E * inertia / length**3
    ratio = 12 * E * inertia / (kappa * G * area * length**2)
    assert bending_stiffness_N_per_m(E, NU, d, length) == pytest.approx(bending_only / (1 + ratio), rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, name",
    [(dict(diameter_m=0.0), "diameter_m"), (dict(length_m=-1.0), "length_m"),
     (dict(bore_diameter_m=0.03), "bore_diameter_m"), (dict(support="fixed"), "support")],
)
def test_bad_shaft_input(kwargs, name):
    args = dict(youngs_modulus_Pa=E, poisson_ratio=NU, diameter_m=0.02, length_m=0.1) | kwargs
    with pytest.raises(ParameterError, match=name):
        bending_stiffness_N_per_m(**args)
