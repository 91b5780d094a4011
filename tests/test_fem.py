"""The finite-element crack model (gearlib.physics.fem) against closed forms and handbook solutions.

References: Timoshenko beam theory with Cowper's shear coefficient (cantilever strip), the
single-edge-crack stress-intensity factor of Tada, Paris and Irwin (its added compliance by the
energy release rate), the uncracked body on the same mesh (tied crack faces), the involute of
gearlib.physics.geometry (fillet continuity) and physical sanity of the cracked pinion tooth.
All meshes are coarse: each test takes seconds.
"""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import quad

from gearlib.physics.fem.comparison import pem_fem_comparison
from gearlib.physics.fem.crack import crack_compliance
from gearlib.physics.fem.mesh import fillet_points, mesh_with_slit
from gearlib.physics.fem.settings import FEMError, FEMSettings
from gearlib.physics.fem.solve import ElasticBody, compliances, contact_forces, patch_load
from gearlib.physics.geometry import mesh_geometry
from gearlib.core.parameters import GearPair, ParameterError, load_config

E, NU, B = 2.0e11, 0.3, 0.01


def _rectangle(width, height, crack_depth=None):
    """``build`` of the rectangle [0, width] x [0, height], optionally an edge crack at mid-height from x = 0."""
    def build(geo):
        p = [geo.addPoint(x, y, 0) for x, y in ((0, 0), (width, 0), (width, height), (0, height))]
        bottom, right, top = geo.addLine(p[0], p[1]), geo.addLine(p[1], p[2]), geo.addLine(p[2], p[3])
        crack = None
        if crack_depth:
            mouth = geo.addPoint(0, height / 2, 0)
            left = [geo.addLine(p[3], mouth), geo.addLine(mouth, p[0])]
            crack = geo.addLine(mouth, geo.addPoint(crack_depth, height / 2, 0))
        else:
            left = [geo.addLine(p[3], p[0])]
        surface = geo.addPlaneSurface([geo.addCurveLoop([bottom, right, top] + left)])
        curves = {"bottom": [bottom], "right": [right], "top": [top], "left": left}
        return surface, curves, crack
    return build


def _uniform_load(body, curve, coordinate, length, direction):
    return patch_load(body, curve, lambda xy: xy[coordinate], 0.0, length, np.asarray(direction, float))[:, None]


def test_cantilever_strip_matches_timoshenko_beam():
    # L/H = 5: the shear term is 3 % of the deflection, so leaving it out would fail the 1 % check
    length, height = 0.05, 0.01
    slit = mesh_with_slit(_rectangle(length, height), height / 4, [])
    slit.curves = {"clamp": slit.curves["left"], "end": slit.curves["right"]}
    body = ElasticBody(slit, E, NU, B, ["clamp"])
    c = compliances(body, _uniform_load(body, "end", 1, height, [0.0, 1.0]), 0.0, 10)["cracked"][0]
    inertia, shear_modulus = B * height**3 / 12, E / (2 * (1 + NU))
    kappa = 10 * (1 + NU) / (12 + 11 * NU)  # Cowper (1966), rectangle
    timoshenko = length**3 / (3 * E * inertia) + length / (kappa * shear_modulus * B * height)
    assert c == pytest.approx(timoshenko, rel=0.01)


def _tada_added_compliance(a_over_w):
    """2 pi / (E B) int_0^{a/W} xi F(xi)^2 dxi: from G = K^2 / E and K = sigma sqrt(pi a) F(a/W)."""
    def F(xi):
        t = math.pi * xi / 2
        return math.sqrt(math.tan(t) / t) * (0.752 + 2.02 * xi + 0.37 * (1 - math.sin(t)) ** 3) / math.cos(t)
    return 2 * math.pi / (E * B) * quad(lambda xi: xi * F(xi) ** 2, 0.0, a_over_w)[0]


@pytest.mark.parametrize("a_over_w", [0.2, 0.5])
def test_edge_cracked_strip_added_compliance_matches_tada_paris_irwin(a_over_w):
    width, height = 0.01, 0.06  # the strip is 3 widths long each side of the crack: remote tension
    compliance = {}
    for depth in (None, a_over_w * width):
        refine = [("left", width / 50, 0.5 * width), ("crack_tip", width / 500, 0.2 * width)] if depth else []
        slit = mesh_with_slit(_rectangle(width, height, depth), width / 8, refine)
        body = ElasticBody(slit, E, NU, B, ["bottom"])
        compliance[depth] = compliances(body, _uniform_load(body, "top", 0, width, [0.0, 1.0]), 0.0, 10)
    cracked = compliance[a_over_w * width]
    added = cracked["cracked"][0] - compliance[None]["cracked"][0]
    assert added == pytest.approx(_tada_added_compliance(a_over_w), rel=0.02)
    # the crack opens under tension: contact takes nothing, the faces stay apart
    assert cracked["cracked"][0] == pytest.approx(cracked["open"][0], rel=1e-12)


def test_tied_crack_faces_are_the_uncracked_body_on_the_same_mesh():
    width, height = 0.01, 0.03
    results = []
    for open_slit in (True, False):
        slit = mesh_with_slit(_rectangle(width, height, 0.4 * width), width / 8,
                                  [("left", width / 30, width)], open_slit=open_slit)
        body = ElasticBody(slit, E, NU, B, ["bottom"])
        # a shear load, so that the tied faces carry normal and tangential forces
        results.append(compliances(body, _uniform_load(body, "top", 0, width, [1.0, 0.0]), 0.0, 10))
    assert results[0]["tied"][0] == pytest.approx(results[1]["cracked"][0], rel=1e-9)
    assert results[0]["cracked"][0] > results[0]["tied"][0] * (1 + 1e-3)


@pytest.fixture(scope="module")
def gears():
    return GearPair.from_config(load_config())


COARSE = FEMSettings(teeth_each_side=1, size_far_m=6e-4, size_flank_m=6e-5, size_crack_m=4e-5,
                         size_crack_tip_m=1e-5, crack_face_friction=0.0, path_samples=8, mouth_samples=11,
                         mouth_window_m=5e-4, contact_iterations=50)


def test_fillet_meets_the_involute_and_the_root_circle(gears):
    profile = mesh_geometry(gears).pinion
    pts = fillet_points(profile, gears, 50)
    foot, top = pts[:, 0], pts[:, -1]
    assert np.hypot(*foot) == pytest.approx(profile.root_radius_m, rel=1e-12)
    assert math.atan2(foot[0], foot[1]) == pytest.approx(profile.root_half_angle_rad, rel=1e-12)
    # the top lies on gearlib.physics.geometry's involute, with the same tangent
    a = float(profile.alpha_at_radius(np.hypot(*top)))
    assert np.allclose(top, [profile.h_m(a), profile.y_m(a)], rtol=0, atol=1e-9)
    fillet_tangent = (pts[:, -1] - pts[:, -2]) / np.linalg.norm(pts[:, -1] - pts[:, -2])
    assert abs(fillet_tangent @ np.array([math.cos(a), math.sin(a)])) < 0.02  # normal of the involute


@pytest.fixture(scope="module")
def two_depths(gears):
    return {q: crack_compliance(gears, q, math.radians(45.0), 0.01, 40.0, COARSE) for q in (0.5e-3, 1.1e-3)}


def test_added_compliance_is_positive_and_grows_with_depth(gears, two_depths):
    shallow, deep = (two_depths[q]["added_compliance_m_per_N"].to_numpy() for q in (0.5e-3, 1.1e-3))
    healthy = two_depths[1.1e-3]["healthy_compliance_m_per_N"].to_numpy()
    assert np.all(shallow >= -1e-12 * healthy) and np.all(deep > shallow)
    # the healthy tooth does not depend on the crack that was tied (same body, another mesh)
    assert np.allclose(two_depths[0.5e-3]["healthy_compliance_m_per_N"], healthy, rtol=0.02)
    # below the crack mouth (contact under the pitch point) the crack carries no bending: dC small
    s = two_depths[1.1e-3]["path_m"].to_numpy()
    below = s < mesh_geometry(gears).pitch_point_m - 2e-4
    assert np.all(deep[below] < 0.01 * healthy[below])


@pytest.fixture(scope="module")
def frictions(gears, two_depths):
    """dC(s) [m/N] at q = 1.1 mm for mu = 0 (the fixture above), 0.3, 1 and stuck faces."""
    dc = {0.0: two_depths[1.1e-3]["added_compliance_m_per_N"].to_numpy()}
    for mu in (0.3, 1.0, "stuck"):
        dc[mu] = crack_compliance(gears, 1.1e-3, math.radians(45.0), 0.01, 40.0,
                                      replace(COARSE, crack_face_friction=mu))["added_compliance_m_per_N"].to_numpy()
    return dc


def test_friction_matters_at_the_mouth_not_near_the_tip(gears, two_depths, frictions):
    s = two_depths[1.1e-3]["path_m"].to_numpy()
    healthy = two_depths[1.1e-3]["healthy_compliance_m_per_N"].to_numpy()
    pitch = mesh_geometry(gears).pitch_point_m
    just_above = (s > pitch) & (s < pitch + 2e-4)
    assert np.all(frictions[1.0][just_above] < 0.7 * frictions[0.0][just_above])
    # more friction, less slip, less compliance, at every s. Floor 1e-6 of C(s, 0): the contact
    # sets are decided to relative floors, and stuck faces may leave a pair at the edge of a
    # contact zone slipping (stuck_contact_forces); measured: stuck exceeds mu = 1 by 6e-8
    # of C(s, 0) 0.2 mm below the mouth, while the orderings hold by 1e-3 to 0.2 of C(s, 0)
    # above it. Stuck faces hold the flap: dC at the mouth falls to a small part of mu = 1's.
    floor = 1e-6 * healthy
    for stiffer, looser in (("stuck", 1.0), (1.0, 0.3), (0.3, 0.0)):
        assert np.all(frictions[stiffer] <= frictions[looser] + floor)
    assert np.all(frictions["stuck"][just_above] < 0.5 * frictions[1.0][just_above])
    # the crack is open under a tip load: friction, even stuck faces, changes nothing there
    for mu in (0.3, 1.0, "stuck"):
        assert frictions[mu][-1] == pytest.approx(frictions[0.0][-1], rel=1e-6)


def test_stuck_faces_are_refused_unless_spelled_stuck():
    with pytest.raises(ParameterError, match="crack_face_friction"):
        replace(COARSE, crack_face_friction="glued")


def test_added_compliance_converges_with_the_mesh(gears):
    # The default mesh (the pipeline's, 37.9k DOFs) against the same mesh with every element
    # size x 1.25 (25.5k DOFs), q = 1.1 mm, at positions from the crack mouth (the patch centred
    # on it; the patch, 2b wide, clears the mouth 0.26 mm above it) to the end of the path. The
    # tolerance is 1 % of dC at each s, and needs no floor: beyond the mouth dC is never near
    # zero (its minimum, 2.7e-11 m/N about 2.5 mm above the mouth, is still 0.8 % of the healthy
    # tooth's compliance). Measured: 0.64 % at most (at 2.0 mm, towards that minimum), 0.24 %
    # or less below 1.5 mm and beyond 2.6 mm; the default against x 2/3 (83k DOFs): 0.37 %.
    config = load_config()
    default = FEMSettings.from_config(config)
    geo = mesh_geometry(gears)
    above_mouth_mm = np.array([0.0, 0.05, 0.1, 0.15, 0.2, 0.27, 0.35, 0.5, 1.0, 1.5, 2.0, 2.3, 2.6, 3.0, 3.5])
    s = np.append(geo.pitch_point_m + above_mouth_mm * 1e-3, geo.path_end_m)
    dc = {f: crack_compliance(gears, 1.1e-3, math.radians(45.0), 0.01, 40.0, default.scaled(f), path_m=s)
          ["added_compliance_m_per_N"].to_numpy() for f in (1.5, 1.25, 1.0)}
    assert np.all(np.abs(dc[1.25] - dc[1.0]) < 0.01 * dc[1.0])
    # and the change shrinks as the mesh refines (the agreement is convergence, not chance)
    assert np.abs(dc[1.25] - dc[1.0]).max() < np.abs(dc[1.5] - dc[1.25]).max()


def test_bad_crack_is_refused_before_meshing(gears):
    with pytest.raises(ParameterError, match="crack_depth_m"):
        crack_compliance(gears, 5e-3, math.radians(45.0), 0.01, 40.0, COARSE)
    with pytest.raises(ParameterError, match="crack_angle_rad"):
        crack_compliance(gears, 1e-3, math.radians(95.0), 0.01, 40.0, COARSE)
    with pytest.raises(ParameterError, match="bore_radius_pinion_m"):
        crack_compliance(gears, 1e-3, math.radians(45.0), 0.03, 40.0, COARSE)


def test_meshing_and_contact_failures_name_their_stage():
    def broken(geo):
        return geo.addPlaneSurface([geo.addCurveLoop([geo.addLine(1, 2)])]), {}, None
    with pytest.raises(FEMError, match="meshing"):
        mesh_with_slit(broken, 1e-3, [])
    # a two-pair problem whose friction bound needs more than one fixed-point step
    W = np.array([[2.0, 0.0, 1.0, 0.5], [0.0, 2.0, 0.5, 1.0], [1.0, 0.5, 2.0, 0.0], [0.5, 1.0, 0.0, 2.0]])
    g0 = np.array([-1.0, -0.5, 2.0, -1.0])
    with pytest.raises(FEMError, match="contact"):
        contact_forces(W, g0, 0.3, 1)


def test_pem_against_fem_for_the_deepest_crack(gears, two_depths):
    # The numbers of the README's table (default mesh: FE 10.4 %, 0.27 mm above the pitch point;
    # PEM 8.74 % at the end of the path); this coarse mesh, sampled every 0.1 mm at the mouth,
    # gives 10.0 % at 0.30 mm.
    summary, curves = pem_fem_comparison(load_config(), {1.1e-3: two_depths[1.1e-3]})
    rows = summary.set_index("model")
    path_end = (mesh_geometry(gears).path_end_m - mesh_geometry(gears).pitch_point_m) * 1e3
    assert rows.loc["pem:half_thickness", "max_pair_drop_pct"] == pytest.approx(8.74, abs=0.05)
    assert rows.loc["pem:half_thickness", "max_pair_drop_at_s_minus_pitch_mm"] == pytest.approx(path_end, abs=1e-3)
    assert rows.loc["fem", "max_pair_drop_pct"] == pytest.approx(10.4, abs=0.6)
    assert 0.15 < rows.loc["fem", "max_pair_drop_at_s_minus_pitch_mm"] < 0.45
    # single contact there: the mesh stiffness drops nearly as much as the pair's
    assert rows.loc["fem", "max_mesh_drop_pct"] == pytest.approx(rows.loc["fem", "max_pair_drop_pct"], rel=0.05)
    assert set(curves["model"]) == {"pem:half_thickness", "pem:crack_tip", "fem"}
