"""Tests of the root crack (gearlib.physics.root_crack, and its finite-element check).

References: the healthy pair (q -> 0, and its first-order approach), the paper's reduced-section
integrals evaluated by adaptive quadrature (scipy's quad) instead of the library's fixed
Gauss-Legendre rules, the closed-form start half-thickness h_c = r_b sin(alpha_2), the width
proportionality of every potential-energy term (a partial-width crack as two narrower teeth),
the trochoidal fillet of gearlib.physics.fem.mesh, and the finite-element model as a second
solver (coarse meshes: each FE test takes seconds).
"""

import dataclasses
import itertools
import math
import re

import numpy as np
import pytest
from scipy.integrate import quad

from gearlib.core.parameters import GearPair, ParameterError, load_config
from gearlib.physics.fem.comparison import pem_fem_comparison
from gearlib.physics.fem.crack import crack_compliance, crack_line
from gearlib.physics.fem.mesh import fillet_points
from gearlib.physics.fem.settings import FEMSettings
from gearlib.physics.geometry import mesh_geometry
from gearlib.physics.mesh_stiffness import (
    StiffnessModel,
    mesh_stiffness_revolution,
    single_pair_stiffness,
    tooth_compliances,
)
from gearlib.physics.root_crack import (
    RootCrack,
    check_root_crack,
    max_root_crack_depth_m,
)

CONFIG = load_config()
GEARS = GearPair.from_config(CONFIG)
MODEL = StiffnessModel.from_config(CONFIG)
GEO = mesh_geometry(GEARS)
PINION = GEO.pinion
L = GEARS.tooth_width_m
NU = math.radians(70.0)
# closed form of the default pinion: m = 1.5 mm, z1 = 36, alpha_0 = 20 deg
M, Z1, ALPHA0 = 1.5e-3, 36, math.radians(20.0)
RB1 = M * Z1 * math.cos(ALPHA0) / 2
ALPHA2 = math.pi / (2 * Z1) + math.tan(ALPHA0) - ALPHA0
H_C = RB1 * math.sin(ALPHA2)  # half-thickness of the tooth at the base circle
PATH = np.linspace(GEO.path_start_m, GEO.path_end_m, 41)


def _pair(crack_depth_m, gears=GEARS):
    crack = check_root_crack(RootCrack(crack_depth_m, NU, gears.tooth_width_m), PINION, gears.tooth_width_m)
    return single_pair_stiffness(gears, PATH, crack, MODEL, GEO)["pair_N_per_m"]


def _healthy(gears=GEARS):
    return single_pair_stiffness(gears, PATH, None, MODEL, GEO)["pair_N_per_m"]


def test_no_crack_is_the_healthy_table_and_a_shallow_one_nearly_so():
    """q = 0 is the healthy tooth exactly. As q -> 0+ the model tends to the healthy pair within
    1e-5, not exactly: above the base circle the involute bulges beyond h_c = r_b sin(alpha_2),
    by r_b (alpha_2 - sin(alpha_2)) = 0.85 um at alpha = 0, and the reduced section h_q + h_x
    (Wu et al.'s, from c up to where h_x is back to h_q) cuts that bulge off at any depth."""
    healthy = mesh_stiffness_revolution(GEARS, model=MODEL)
    none = mesh_stiffness_revolution(GEARS, model=MODEL, fault=RootCrack(0.0, NU, L))
    np.testing.assert_array_equal(none["mesh_stiffness_N_per_m"], healthy["mesh_stiffness_N_per_m"])
    assert RB1 * (ALPHA2 - math.sin(ALPHA2)) == pytest.approx(0.85e-6, abs=0.01e-6)
    drop = {q: 1.0 - _pair(q) / _healthy() for q in (1e-9, 1e-7, 1e-5)}
    assert np.all(drop[1e-9] > 0.0) and drop[1e-9].max() < 1e-5
    assert np.all(drop[1e-9] < drop[1e-7]) and np.all(drop[1e-7] < drop[1e-5])


def test_stiffness_falls_monotonically_with_depth_at_every_contact_position():
    # every contact point lies above the crack's start, so every position sees the crack
    depths = np.linspace(0.0, 0.98 * max_root_crack_depth_m(PINION, NU), 12)
    k = np.array([_pair(q) for q in depths])
    assert np.all(np.diff(k, axis=0) < 0.0)


def _paper_integrals(crack, a_d):
    """Bending and shear compliance [m/N] of the cracked pinion tooth for a unit force at the flank
    point alpha_d: the straight part healthy, (h_q + h_x) from c to g, 2 h_x above g; scipy's quad."""
    E, G = GEARS.youngs_modulus_Pa, GEARS.shear_modulus_Pa
    h_d, y_d = float(PINION.h_m(a_d)), float(PINION.y_m(a_d))

    def section(a):  # width of the load-carrying section at profile parameter a
        h = float(PINION.h_m(a))
        return crack.h_c1_m + h if crack.alpha_c_rad <= a <= crack.alpha_g_rad else 2.0 * h

    def bending(y, w):  # arm^2 / (E I_x) at height y for the section width w
        arm = math.cos(a_d) * (y_d - y) - math.sin(a_d) * h_d
        return arm**2 / (E * w**3 * L / 12)

    def shear(w):
        return 1.2 * math.cos(a_d) ** 2 / (G * w * L)

    def on_flank(f, lo, hi):
        return quad(lambda a: f(a) * float(PINION.dy_dalpha_m(a)), lo, hi, epsabs=0, epsrel=1e-12)[0]

    breaks = [crack.alpha_c_rad, min(crack.alpha_g_rad, a_d), a_d]
    pieces = [(lo, hi) for lo, hi in itertools.pairwise(breaks) if hi > lo]
    b = quad(lambda y: bending(y, 2 * H_C), PINION.root_y_m, PINION.base_y_m, epsabs=0, epsrel=1e-12)[0]
    b += sum(on_flank(lambda a: bending(float(PINION.y_m(a)), section(a)), lo, hi) for lo, hi in pieces)
    s = shear(2 * H_C) * (PINION.base_y_m - PINION.root_y_m)
    s += sum(on_flank(lambda a: shear(section(a)), lo, hi) for lo, hi in pieces)
    return b, s


def test_reduced_section_integrals_match_adaptive_quadrature():
    """The library's Gauss-Legendre sums against the paper's integrals by adaptive quadrature
    (`_paper_integrals`), with h_q = h_c - q sin(nu) from the closed-form h_c; the axial and
    fillet-foundation terms stay healthy (gearlib.physics.root_crack)."""
    q = 0.7e-3
    crack = check_root_crack(RootCrack(q, NU, L), PINION, L)
    assert crack.h_c1_m == pytest.approx(H_C - q * math.sin(NU), rel=1e-12)
    bore, nodes = MODEL.bore_radius_pinion_m, MODEL.quadrature_nodes
    for s in (GEO.path_start_m, GEO.pitch_point_m, GEO.path_end_m):
        a_d = float(GEO.pinion_alpha(s))
        bending, shear = _paper_integrals(crack, a_d)
        c = tooth_compliances(PINION, a_d, GEARS, bore, crack, nodes)
        healthy = tooth_compliances(PINION, a_d, GEARS, bore, None, nodes)
        assert c["bending"][0] == pytest.approx(bending, rel=1e-9)
        assert c["shear"][0] == pytest.approx(shear, rel=1e-9)
        for term in ("axial", "fillet"):
            assert c[term][0] == pytest.approx(healthy[term][0], rel=1e-12)


def test_partial_width_is_a_cracked_and_a_healthy_tooth_in_parallel():
    """The slice method: a crack over w = 0.4 L is a cracked pair of width w beside a healthy
    pair of width L - w (both by single_pair_stiffness, with their own widths)."""
    w, q = 0.4 * L, 1.1e-3
    table = mesh_stiffness_revolution(GEARS, model=MODEL, fault=RootCrack(q, NU, w))
    per_pitch = 3600 // Z1
    n = np.arange(math.ceil(GEO.contact_angle_rad / (2 * math.pi / 3600)))
    tooth0 = np.where(n < per_pitch, table["pair_1_N_per_m"].to_numpy()[n], table["pair_2_N_per_m"].to_numpy()[n])
    s = GEO.path_position_m(n * 2 * math.pi / 3600)
    narrow, rest = (dataclasses.replace(GEARS, tooth_width_m=x) for x in (w, L - w))
    crack = check_root_crack(RootCrack(q, NU, w), PINION, L)
    reference = (single_pair_stiffness(narrow, s, crack, MODEL, GEO)["pair_N_per_m"]
                 + single_pair_stiffness(rest, s, None, MODEL, GEO)["pair_N_per_m"])
    np.testing.assert_allclose(tooth0, reference, rtol=1e-12)
    whole = mesh_stiffness_revolution(GEARS, model=MODEL, fault=RootCrack(q, NU, L))["mesh_stiffness_N_per_m"]
    healthy = mesh_stiffness_revolution(GEARS, model=MODEL)["mesh_stiffness_N_per_m"]
    # the loss of stiffness scales with the cracked width
    np.testing.assert_allclose(healthy - table["mesh_stiffness_N_per_m"], 0.4 * (healthy - whole),
                               rtol=1e-9, atol=1e-9 * healthy.max())


def test_an_fe_added_compliance_is_a_spring_in_series_on_the_cracked_slices():
    """With added_compliance dC(s) the cracked pair is 1 / (1/k_healthy + dC) across the whole
    width (springs in series), and over half the width half of it beside half the healthy pair."""
    dC = 2e-10  # m/N, constant along the path
    healthy = mesh_stiffness_revolution(GEARS, model=MODEL)
    tooth0 = healthy["cracked_tooth_in_contact"].to_numpy()
    for w in (L, 0.5 * L):
        t = mesh_stiffness_revolution(GEARS, model=MODEL, fault=RootCrack(1.1e-3, NU, w),
                                      added_compliance=lambda s: np.full_like(s, dC))
        new = healthy["pair_1_N_per_m"].to_numpy()
        in_series = 1.0 / (1.0 / new + dC)
        expected = (w / L) * in_series + (1.0 - w / L) * new
        first = np.arange(len(t)) < 3600 // Z1  # tooth 0 is the newest pair during its first pitch
        np.testing.assert_allclose(t["pair_1_N_per_m"].to_numpy()[first], expected[first], rtol=1e-12)
        np.testing.assert_array_equal(t["pair_1_N_per_m"].to_numpy()[~first & ~tooth0], new[~first & ~tooth0])


def test_bad_root_cracks_are_refused_naming_the_parameter_and_range():
    q_max = max_root_crack_depth_m(PINION, NU)
    assert q_max == pytest.approx(H_C / math.sin(NU), rel=1e-12)  # the tip reaches the centreline
    check_root_crack(RootCrack(0.999 * q_max, NU, L), PINION, L)
    cases = [
        (RootCrack(q_max, NU, L), r"root crack depth_m .*cut through the tooth"),
        (RootCrack(-1e-4, NU, L), r"root crack depth_m"),
        (RootCrack(0.5e-3, 0.0, L), r"root crack angle_rad"),
        (RootCrack(0.5e-3, math.radians(95.0), L), r"root crack angle_rad"),
        (RootCrack(0.5e-3, NU, 0.0), r"root crack width_m"),
        (RootCrack(0.5e-3, NU, 1.01 * L), r"root crack width_m .*face width"),
    ]
    for crack, message in cases:
        with pytest.raises(ParameterError, match=message):
            mesh_stiffness_revolution(GEARS, model=MODEL, fault=crack)
    with pytest.raises(ParameterError, match=r"root crack depth_m .*\[0, " + re.escape(f"{H_C / math.sin(NU):.6g})")):
        check_root_crack(RootCrack(2e-3, NU, L), PINION, L)
    with pytest.raises(ParameterError, match="one fault"):
        mesh_stiffness_revolution(GEARS, 0.5e-3, model=MODEL, fault=RootCrack(0.5e-3, NU, L))
    with pytest.raises(ParameterError, match="root crack depth_m"):  # before any meshing
        crack_compliance(GEARS, 2e-3, NU, 0.01, 40.0, COARSE, location="root")
    with pytest.raises(ParameterError, match="location"):
        crack_compliance(GEARS, 0.5e-3, NU, 0.01, 40.0, COARSE, location="tip")


# ---- the finite-element check -------------------------------------------------------------

COARSE = FEMSettings(teeth_each_side=1, size_far_m=6e-4, size_flank_m=6e-5, size_crack_m=4e-5,
                     size_crack_tip_m=1e-5, crack_face_friction=0.0, path_samples=12, mouth_samples=0,
                     mouth_window_m=5e-4, contact_iterations=50)
FE_DEPTHS = (0.3e-3, 0.7e-3, 1.1e-3)


def test_the_fe_crack_starts_on_the_fillet_at_the_base_circle():
    radius, mouth, tip = crack_line(GEARS, 0.7e-3, NU, "root")
    assert radius == pytest.approx(RB1, rel=1e-12)
    assert np.hypot(*mouth) == pytest.approx(RB1, rel=1e-12)
    fillet = fillet_points(PINION, GEARS, 4001)  # the mouth lies on the trochoid: on one of its chords
    a, d = fillet[:, :-1], np.diff(fillet, axis=1)
    t = np.clip(np.einsum("ij,ij->j", mouth[:, None] - a, d) / np.einsum("ij,ij->j", d, d), 0.0, 1.0)
    assert np.min(np.hypot(*(a + t * d - mouth[:, None]))) < 1e-9
    np.testing.assert_allclose(tip - mouth, 0.7e-3 * np.array([-math.sin(NU), math.cos(NU)]), rtol=1e-12)


@pytest.fixture(scope="module")
def fe_tables():
    return {q: crack_compliance(GEARS, q, NU, 0.01, 40.0, COARSE, location="root") for q in FE_DEPTHS}


def test_fe_added_compliance_is_positive_and_grows_with_depth(fe_tables):
    dc = [fe_tables[q]["added_compliance_m_per_N"].to_numpy() for q in FE_DEPTHS]
    healthy = fe_tables[FE_DEPTHS[0]]["healthy_compliance_m_per_N"].to_numpy()
    assert np.all(dc[0] > 1e-3 * healthy)
    assert np.all(dc[1] > dc[0]) and np.all(dc[2] > dc[1])
    # the tied root-crack mesh is the healthy body: the pitch-crack mesh's tied faces give the same C(s, 0)
    s = fe_tables[FE_DEPTHS[0]]["path_m"].to_numpy()
    pitch = crack_compliance(GEARS, 0.7e-3, math.radians(45.0), 0.01, 40.0, COARSE, path_m=s)
    np.testing.assert_allclose(pitch["healthy_compliance_m_per_N"], healthy, rtol=0.01)


def test_pem_against_fe_along_the_path(fe_tables):
    """Where the two should agree: the sign of dC, its growth with depth, and its largest value at
    the pinion tip (the longest lever over the cracked section). Not in size: the PEM shadows every
    section from the crack up to g, the FE only the material the crack unloads, and the FE dC at
    the tip is below the PEM's (measured on this mesh: 0.53 / 0.55 / 0.48 of it for 0.3 / 0.7 /
    1.1 mm; README: the default mesh)."""
    summary, curves = pem_fem_comparison(CONFIG, fe_tables, location="root", angle_rad=NU)
    for q in FE_DEPTHS:
        c = curves[curves["crack_depth_mm"] == q * 1e3]
        pem = c[c["model"] == "pem:half_thickness"]["added_compliance_m_per_N"].to_numpy()
        fem = c[c["model"] == "fem"]["added_compliance_m_per_N"].to_numpy()
        assert np.all(pem > 0.0) and np.all(fem > 0.0)
        assert np.argmax(pem) == len(pem) - 1 and np.argmax(fem) == len(fem) - 1
        assert fem[-1] < pem[-1]
    rows = summary.set_index(["model", "crack_depth_mm"])["max_pair_drop_pct"]
    for model in ("pem:half_thickness", "pem:crack_tip", "fem"):
        drops = [rows[(model, q * 1e3)] for q in FE_DEPTHS]
        assert drops[0] > 0.0 and np.all(np.diff(drops) > 0.0)
