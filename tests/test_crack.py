"""The pitch-circle crack: points c and g, effective section, and refusal of impossible cracks."""

import math

import numpy as np
import pytest

from gearlib.physics.crack import max_crack_depth_m, pitch_crack, section_properties
from gearlib.physics.geometry import tooth_profile
from gearlib.core.parameters import GearPair, ParameterError

PINION = tooth_profile(36, GearPair.default())
A45 = math.radians(45.0)
L = 0.0134581


def test_point_c_is_on_the_pitch_circle():
    crack = pitch_crack(PINION, 0.7e-3, A45)
    h_c, y_c = PINION.h_m(crack.alpha_c_rad), PINION.y_m(crack.alpha_c_rad)
    assert math.hypot(h_c, y_c) == pytest.approx(27.0e-3)
    assert crack.h_c_m == pytest.approx(h_c)
    assert crack.h_c1_m == pytest.approx(h_c - 0.7e-3 * math.sin(A45))


def test_half_thickness_reading_places_g_where_h_x_equals_h_c1():
    # shallow crack: g lies below the tip (phi_g <= phi_d possible)
    crack = pitch_crack(PINION, 0.3e-3, A45, "half_thickness")
    assert crack.alpha_c_rad < crack.alpha_g_rad < PINION.alpha_tip_rad
    assert PINION.h_m(crack.alpha_g_rad) == pytest.approx(crack.h_c1_m, rel=1e-12)
    # q = 0.7 mm: g just below the tip; q = 1.1 mm: the flank never thins to h_c1, so every
    # section above c is cracked (phi_g > phi_d for every contact point)
    mid = pitch_crack(PINION, 0.7e-3, A45, "half_thickness")
    assert crack.alpha_g_rad < mid.alpha_g_rad < PINION.alpha_tip_rad
    deep = pitch_crack(PINION, 1.1e-3, A45, "half_thickness")
    assert PINION.h_m(PINION.alpha_tip_rad) > deep.h_c1_m
    assert deep.alpha_g_rad == math.inf


def test_crack_tip_reading_places_g_at_the_geometric_tip():
    q = 0.7e-3
    crack = pitch_crack(PINION, q, A45, "crack_tip")
    rise = PINION.y_m(crack.alpha_g_rad) - PINION.y_m(crack.alpha_c_rad)
    assert rise == pytest.approx(q * math.cos(A45), rel=1e-10)


def test_section_is_reduced_only_between_c_and_g():
    crack = pitch_crack(PINION, 0.3e-3, A45)
    alpha = np.linspace(PINION.alpha_start_rad, PINION.alpha_tip_rad, 400)
    h = PINION.h_m(alpha)
    area, inertia = section_properties(crack, alpha, h, L)
    inside = (alpha >= crack.alpha_c_rad) & (alpha <= crack.alpha_g_rad)
    np.testing.assert_allclose(area[inside], (crack.h_c1_m + h[inside]) * L)
    np.testing.assert_allclose(inertia[inside], (crack.h_c1_m + h[inside]) ** 3 * L / 12)
    np.testing.assert_allclose(area[~inside], 2 * h[~inside] * L)
    np.testing.assert_allclose(inertia[~inside], (2 * h[~inside]) ** 3 * L / 12)
    healthy_area, _ = section_properties(None, alpha, h, L)
    assert np.all(area <= healthy_area) and np.any(area < healthy_area)


def test_deeper_cracks_leave_less_section():
    alpha = np.linspace(pitch_crack(PINION, 0.0).alpha_c_rad, PINION.alpha_tip_rad, 50)
    h = PINION.h_m(alpha)
    areas = [section_properties(pitch_crack(PINION, q, A45), alpha, h, L)[0] for q in (0.0, 0.3e-3, 0.7e-3, 1.1e-3)]
    for shallow, deep in zip(areas, areas[1:]):
        assert np.all(deep <= shallow) and np.any(deep < shallow)


def test_a_crack_through_the_tooth_is_refused():
    q_max = max_crack_depth_m(PINION, A45)
    # at 45 deg the crack tip reaches the centreline at q = h_c / sin(45 deg)
    h_c = PINION.h_m(pitch_crack(PINION, 0.0).alpha_c_rad)
    assert q_max == pytest.approx(h_c / math.sin(A45))
    pitch_crack(PINION, 0.999 * q_max, A45)
    with pytest.raises(ParameterError, match=r"crack_depth_m = .* allowed range \[0, 0\.0016"):
        pitch_crack(PINION, q_max, A45)
    with pytest.raises(ParameterError, match="crack_depth_m"):
        pitch_crack(PINION, -1e-4, A45)
    # a steep crack would leave through the top land first
    steep = math.radians(10.0)
    assert max_crack_depth_m(PINION, steep) < h_c / math.sin(steep)


@pytest.mark.parametrize("angle_deg", [0.0, -10.0, 95.0])
def test_crack_angle_out_of_range_is_refused(angle_deg):
    with pytest.raises(ParameterError, match=r"crack_angle_rad .* allowed range \(0, 1\.5708\]"):
        pitch_crack(PINION, 0.5e-3, math.radians(angle_deg))


def test_unknown_g_reading_is_refused():
    with pytest.raises(ParameterError, match="g_reading"):
        pitch_crack(PINION, 0.5e-3, A45, "midpoint")


def test_crack_tip_reading_never_widens_a_section():
    # a steep crack read with g at its tip reaches heights where the flank is already thinner
    # than h_c1; those sections keep their healthy width 2 h_x
    crack = pitch_crack(PINION, 1.0e-3, math.radians(10.0), "crack_tip")
    assert PINION.h_m(crack.alpha_g_rad) < crack.h_c1_m
    alpha = np.linspace(crack.alpha_c_rad, crack.alpha_g_rad, 100)
    h = PINION.h_m(alpha)
    width = crack.section_width_m(alpha, h)
    np.testing.assert_allclose(width, np.minimum(crack.h_c1_m + h, 2 * h))
    assert np.any(width == 2 * h) and np.any(width < 2 * h)
