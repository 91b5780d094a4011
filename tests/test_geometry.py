"""Involute geometry of the paper's 36/90 pair, checked against textbook relations."""

import math
from dataclasses import replace

import numpy as np
import pytest

from gearlib.physics.geometry import involute, mesh_geometry, tooth_profile, undercut_limit_teeth
from gearlib.core.parameters import GearPair, ParameterError

GEARS = GearPair.default()


def test_radii_of_the_papers_pair():
    # SEED_NOTES: pinion root 25.125 mm inside base 25.372 mm; gear root 65.625 mm outside 63.43 mm
    geo = mesh_geometry(GEARS)
    p, g = geo.pinion, geo.gear
    assert p.root_radius_m == pytest.approx(25.125e-3) and p.base_radius_m == pytest.approx(25.372e-3, abs=1e-6)
    assert g.root_radius_m == pytest.approx(65.625e-3) and g.base_radius_m == pytest.approx(63.43e-3, abs=1e-5)
    assert p.root_inside_base and not g.root_inside_base
    assert p.tip_radius_m == pytest.approx(28.5e-3) and g.tip_radius_m == pytest.approx(69.0e-3)


def test_contact_ratio_matches_the_textbook_formula():
    # epsilon = (sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a sin a0) / (pi m cos a0), numbers by hand
    m, a0 = 1.5, math.radians(20.0)
    rb1, rb2 = 27.0 * math.cos(a0), 67.5 * math.cos(a0)
    eps = (math.sqrt(28.5**2 - rb1**2) + math.sqrt(69.0**2 - rb2**2) - 94.5 * math.sin(a0)) / (math.pi * m * math.cos(a0))
    geo = mesh_geometry(GEARS)
    assert geo.contact_ratio == pytest.approx(eps, rel=1e-12)
    assert geo.contact_ratio == pytest.approx(1.76, abs=0.01)  # SEED_NOTES
    assert geo.contact_angle_rad == pytest.approx(eps * 2 * math.pi / 36, rel=1e-12)


@pytest.mark.parametrize("teeth", [36, 90])
def test_flank_points_lie_on_the_involute(teeth):
    # polar form of the flank: radius r and angle from the centreline alpha_2 - inv(arccos(rb/r))
    prof = tooth_profile(teeth, GEARS)
    alpha = np.linspace(max(prof.alpha_start_rad, -prof.base_half_angle_rad), prof.alpha_tip_rad, 50)
    h, y = prof.h_m(alpha), prof.y_m(alpha)
    r = np.hypot(h, y)
    polar = prof.base_half_angle_rad - involute(np.arccos(np.minimum(prof.base_radius_m / r, 1.0)))
    np.testing.assert_allclose(np.arctan2(h, y), polar, rtol=0, atol=1e-12)
    # the pitch circle: tooth thickness is half the circular pitch, pi m / 2
    a_p = prof.alpha_at_radius(prof.pitch_radius_m)
    assert 2 * prof.pitch_radius_m * math.atan2(prof.h_m(a_p), prof.y_m(a_p)) == pytest.approx(math.pi * 1.5e-3 / 2)
    assert math.hypot(prof.h_m(prof.alpha_tip_rad), prof.y_m(prof.alpha_tip_rad)) == pytest.approx(prof.tip_radius_m)
    # Jacobian against a central difference
    step = 1e-6
    numeric = (prof.y_m(alpha + step) - prof.y_m(alpha - step)) / (2 * step)
    np.testing.assert_allclose(prof.dy_dalpha_m(alpha), numeric, rtol=1e-7, atol=1e-12)


def test_root_segments():
    p, g = tooth_profile(36, GEARS), tooth_profile(90, GEARS)
    # pinion: straight part from the root circle up to the base circle at the base half-thickness
    assert math.hypot(p.h_m(p.alpha_start_rad), p.root_y_m) == pytest.approx(p.root_radius_m)
    assert p.base_y_m > p.root_y_m
    # gear: the involute starts on the root circle
    assert math.hypot(g.h_m(g.alpha_start_rad), g.y_m(g.alpha_start_rad)) == pytest.approx(g.root_radius_m)
    assert g.root_y_m == pytest.approx(g.base_y_m)


@pytest.mark.parametrize("teeth", [36, 90])
def test_fillet_foot_angle_matches_the_rack_fillet_centre(teeth):
    # Ma et al. (2015) place the rack cutter's tip-round centre at b = pi m/4 + ha m tan a0
    # + rho cos a0 from the tooth centreline; the fillet meets the root circle below it.
    m, a0 = 1.5e-3, math.radians(20.0)
    rho = 0.25 * m / (1 - math.sin(a0))
    b = math.pi * m / 4 + m * math.tan(a0) + rho * math.cos(a0)
    assert tooth_profile(teeth, GEARS).root_half_angle_rad == pytest.approx(b / (m * teeth / 2), rel=1e-12)


def test_undercut_limit_is_the_rack_formula():
    assert undercut_limit_teeth(GEARS) == 18  # 2 / sin^2(20 deg) = 17.1
    assert undercut_limit_teeth(replace(GEARS, pressure_angle_rad=math.radians(25.0))) == 12  # 11.2


@pytest.mark.parametrize(
    "change, words",
    [
        (dict(teeth_pinion=14), ["teeth_pinion = 14", "[18, inf)"]),
        (dict(teeth_gear=12, teeth_pinion=36), ["teeth_gear = 12", "[18, inf)"]),
        (dict(addendum_coefficient=1.9, dedendum_coefficient=2.2, pressure_angle_rad=math.radians(35), teeth_pinion=20),
         ["addendum_coefficient", "pointed", "allowed range (0,"]),
        (dict(dedendum_coefficient=0.9), ["dedendum_coefficient = 0.9", "allowed range (1, 2.5]"]),
    ],
)
def test_non_physical_geometry_is_refused(change, words):
    with pytest.raises(ParameterError) as err:
        mesh_geometry(replace(GEARS, **change))
    for w in words:
        assert w in str(err.value)


@pytest.mark.parametrize(
    "change, name",
    [(dict(module_m=0.0), "module_m"), (dict(module_m=-1e-3), "module_m"),
     (dict(pressure_angle_rad=math.radians(50)), "pressure_angle_rad"), (dict(teeth_pinion=3), "teeth_pinion")],
)
def test_bad_scalar_parameters_name_themselves(change, name):
    with pytest.raises(ParameterError, match=name):
        replace(GEARS, **change)


def test_angular_positions_along_the_path_of_contact():
    geo = mesh_geometry(GEARS)
    assert geo.path_position_m(0.0) == geo.path_start_m
    assert geo.path_position_m(geo.contact_angle_rad) == pytest.approx(geo.path_end_m, rel=1e-14)
    # the pitch point: the pinion's contact radius equals its pitch radius there
    r = math.hypot(geo.pinion.base_radius_m, geo.path_position_m(geo.pitch_point_angle_rad))
    assert r == pytest.approx(geo.pinion.pitch_radius_m, rel=1e-14)
    start, end = geo.single_contact_rad
    assert start < geo.pitch_point_angle_rad < end  # the pitch point lies in single contact
    assert end - start == pytest.approx((2 - geo.contact_ratio) * 2 * math.pi / 36)
    # the gear's contact runs from its tip (entry) to near its root (exit)
    assert geo.gear_alpha(geo.path_start_m) == pytest.approx(geo.gear.alpha_tip_rad, rel=1e-12)
    assert geo.pinion_alpha(geo.path_end_m) == pytest.approx(geo.pinion.alpha_tip_rad, rel=1e-12)
