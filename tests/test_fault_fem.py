"""Tests of gearlib.physics.fem.tooth_faults: the chipped tip and the spall through the whole face width
by finite elements, against the slice method of gearlib.physics.tooth_faults.

The references: closed-form geometry (the flank's end and the pit's corners from the mesh nodes'
angles, the removed areas by quadrature of the involute), the energy theorem that a body with
material removed is never stiffer under the same load, Saint-Venant's decay for the chip and the
thinned section's beam compliance for the pit (module docstrings of the tests).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from gearlib.core.parameters import GearPair, ParameterError, load_config
from gearlib.physics.fem.crack import flank_loads, hertz_half_width_m, pinion_body
from gearlib.physics.fem.settings import FEMError, FEMSettings
from gearlib.physics.fem.solve import compliances, patch_load
from gearlib.physics.fem.tooth_faults import (FaultedSector, check_positions_m, fault_effect_summary, fault_fem_check,
                                              flank_end_path_m)
from gearlib.physics.geometry import mesh_geometry
from gearlib.physics.mesh_stiffness import hertz_stiffness_N_per_m
from gearlib.physics.tooth_faults import Spall, TipChip, chip_contact_limit_m, spall_path_m
from test_tooth_faults import N_REV, STEP_RAD, _table, _tooth0

GEARS = GearPair.from_config(load_config())
GEO = mesh_geometry(GEARS)
PINION = GEO.pinion
RB1 = PINION.base_radius_m
WIDTH = GEARS.tooth_width_m
TORQUE_NM, BORE_M = 40.0, 0.01
# the coarse mesh of tests/test_fem.py: each sector meshes and factorises in about a second
COARSE = FEMSettings(teeth_each_side=1, size_far_m=6e-4, size_flank_m=6e-5, size_crack_m=4e-5,
                     size_crack_tip_m=1e-5, crack_face_friction=0.0, path_samples=8, mouth_samples=11,
                     mouth_window_m=5e-4, contact_iterations=50)
CHIP_DEPTHS_M = (0.5e-3, 1.0e-3)
PIT_DEPTHS_M = (20e-6, 50e-6)
SPALL = Spall(26.6e-3, 1.0e-3, WIDTH)  # from just below the pitch circle, 1 mm up the flank (test_tooth_faults')


def _half_angle_rad(radius_m):
    """Angle between tooth 0's centreline and its flank at radius r: alpha_2 - inv(phi), t = tan(phi)."""
    t = math.sqrt((radius_m / RB1) ** 2 - 1.0)
    return PINION.base_half_angle_rad - (t - math.atan(t))


def _arc_m(s_m):
    """Involute arc length from the base circle of the contact point at path coordinate s."""
    return np.asarray(s_m) ** 2 / (2.0 * RB1)


@pytest.fixture(scope="module")
def chips():
    return {h: FaultedSector(GEARS, TipChip(h, WIDTH), BORE_M, COARSE) for h in CHIP_DEPTHS_M}


@pytest.fixture(scope="module")
def pits():
    return {d: FaultedSector(GEARS, SPALL, BORE_M, COARSE, pit_depth_m=d) for d in PIT_DEPTHS_M}


def test_the_patch_loads_are_the_crack_models_on_the_whole_flank(chips):
    s = np.linspace(GEO.path_start_m, GEO.path_end_m, 9)
    b = hertz_half_width_m(GEARS, GEO, s, TORQUE_NM / RB1)
    body = chips[CHIP_DEPTHS_M[0]].healthy
    mine, loaded = chips[CHIP_DEPTHS_M[0]].loads(body, s, b, chips[CHIP_DEPTHS_M[0]].whole_flank_arcs_m)
    assert loaded.all()
    np.testing.assert_allclose(mine, flank_loads(body, GEARS, s, b), rtol=0, atol=1e-15)


@pytest.mark.parametrize("fault", [TipChip(CHIP_DEPTHS_M[1], WIDTH), SPALL])
def test_the_healthy_body_is_the_crack_models_healthy_sector(chips, pits, fault):
    """The sector with the fault's outline embedded, all its elements kept, against the crack FE's
    uncracked sector (crack.pinion_body with q = 0, another mesh of the same body), along the path:
    within 1 %, the FE's validated accuracy (beam theory 0.4 %, Tada-Paris-Irwin < 1 %; README).
    Measured: 0.17 % for the chip's sector, 0.40 % for the pit's (20 um, elements down to 20 um there)."""
    sector = chips[fault.depth_m] if isinstance(fault, TipChip) else pits[PIT_DEPTHS_M[0]]
    s = np.linspace(GEO.path_start_m, GEO.path_end_m, 9)
    b = hertz_half_width_m(GEARS, GEO, s, TORQUE_NM / RB1)
    reference = pinion_body(GEARS, 0.0, math.radians(45.0), BORE_M, COARSE)
    c_ref = compliances(reference, flank_loads(reference, GEARS, s, b), 0.0, 1)["open"]
    c = compliances(sector.healthy, sector.loads(sector.healthy, s, b, sector.whole_flank_arcs_m)[0], 0.0, 1)["open"]
    assert np.abs(c / c_ref - 1.0).max() < 0.01


# ---- the chipped tip ----------------------------------------------------------------------------

@pytest.mark.parametrize("depth_m", CHIP_DEPTHS_M)
def test_the_chipped_flank_ends_where_the_slice_method_ends_its_contact(chips, depth_m):
    """The faulted mesh's flank ends at r_c: its last node's path coordinate, from the node's angle
    (not its radius), is chip_contact_limit_m's sqrt(r_c^2 - r_b1^2) to geometric precision; the
    whole-width chip's pair from mesh_stiffness_revolution stops there to one table step; and a
    patch above r_c finds no flank to load."""
    sector = chips[depth_m]
    end = flank_end_path_m(sector.faulted, GEO)[-1]
    s_c = chip_contact_limit_m(TipChip(depth_m, WIDTH), GEO)
    assert end == pytest.approx(s_c, abs=1e-10)
    assert flank_end_path_m(sector.healthy, GEO)[-1] == pytest.approx(GEO.path_end_m, abs=1e-10)
    k = _tooth0(_table(fault=TipChip(depth_m, WIDTH)))
    s = GEO.path_position_m(np.arange(k.size) * STEP_RAD)
    last = np.flatnonzero(k > 0.0)[-1]
    assert s[last] <= end < s[last] + RB1 * STEP_RAD and np.all(k[last + 1:] == 0.0)
    rb = RB1
    with pytest.raises(FEMError, match="does not lie on the loaded flank"):
        patch_load(sector.faulted, "loaded_flank", lambda xy: (np.sum(xy**2, axis=0) - rb**2) / (2 * rb),
                   float(_arc_m(end)) + 1e-6, float(_arc_m(end)) + 1e-4, np.array([1.0, 0.0]))
    table = sector.compliance(np.array([end - 1e-4, end + 1e-5, GEO.path_end_m]), TORQUE_NM)
    assert table["loaded"].tolist() == [True, False, False]
    assert np.isinf(table["faulted_compliance_m_per_N"].to_numpy()[1:]).all()


def _chord_sag_m2(sector: FaultedSector, radius_of_curvature_m: float) -> float:
    """Bound on the area between the removed region's curved outline and the mesh's straight edges:
    sum of e^3 / (12 rho) over its boundary edges of length e, rho the outline's least radius of curvature."""
    tri = sector.healthy.slit.triangles[:, sector.removed_triangles]
    edges = np.sort(np.hstack([tri[[0, 1]], tri[[1, 2]], tri[[2, 0]]]), axis=0)
    unique, count = np.unique(edges, axis=1, return_counts=True)
    boundary = unique[:, count == 1]
    pts = sector.healthy.slit.points
    e = np.linalg.norm(pts[:, boundary[0]] - pts[:, boundary[1]], axis=0)
    return float(np.sum(e**3) / (12.0 * radius_of_curvature_m))


@pytest.mark.parametrize("depth_m", CHIP_DEPTHS_M)
def test_the_chip_removes_the_tip_above_r_c(chips, depth_m):
    """Area of the removed triangles against the tooth's area above r_c, int 2 theta(r) r dr, within
    the straight edges' sag (the outline's least radius of curvature: the flank's at r_c, s_c)."""
    r_c = PINION.tip_radius_m - depth_m
    exact = quad(lambda r: 2.0 * _half_angle_rad(r) * r, r_c, PINION.tip_radius_m)[0]
    sag = _chord_sag_m2(chips[depth_m], chip_contact_limit_m(TipChip(depth_m, WIDTH), GEO))
    assert abs(chips[depth_m].removed_area_m2 - exact) <= sag
    assert sag < 2e-3 * exact


@pytest.fixture(scope="module")
def chip_tables(chips):
    return {h: sector.compliance(check_positions_m(sector), TORQUE_NM) for h, sector in chips.items()}


@pytest.mark.parametrize("depth_m", CHIP_DEPTHS_M)
def test_below_the_chip_the_tooth_is_as_stiff_as_the_whole_one(chips, chip_tables, depth_m):
    """The slice method keeps the chipped tooth's stiffness below r_c: the FE agrees away from r_c.

    Removing material never stiffens a body under the same load (the healthy body's energy
    functional is the chipped one's plus the removed elements' energy, >= 0), so on one mesh
    C_chipped >= C_whole at every s, exactly. Tolerance 1 % for contact points at least the
    tooth's half-thickness h(r_c) below r_c: the chip's effect is that of a free end, largest with the
    patch at r_c itself (a few per cent: the band then loads a free corner), and by Saint-Venant a
    self-equilibrated disturbance of a strip decays as exp(-2.1 x / h) for half-width h
    (Papkovich-Fadle, slowest mode), a factor 0.12 at x = h. Measured (coarse mesh; half the
    element sizes changes these by < 3 % of themselves): h_chip = 0.5 mm, at most 0.038 % below
    r_c - h(r_c) (h(r_c) = 0.80 mm), 0.14 / 0.42 / 1.57 % with the contact 0.34 / 0.23 / 0.12 mm
    below r_c; h_chip = 1.0 mm, at most 0.066 % below r_c - h(r_c) (1.00 mm), 0.50 / 0.94 / 1.92 /
    4.65 % at 0.34 / 0.26 / 0.17 / 0.09 mm.
    """
    table = chip_tables[depth_m]
    s = table["path_m"].to_numpy()
    rel = table["relative_difference"].to_numpy()
    assert table["loaded"].all()
    assert np.all(rel >= -1e-9)
    r_c = PINION.tip_radius_m - depth_m
    below = r_c - np.hypot(RB1, s) >= float(PINION.h_m(PINION.alpha_at_radius(r_c)))
    assert below.sum() >= 5
    assert rel[below].max() < 0.01
    summary = fault_effect_summary(chips[depth_m], table)
    assert summary["below_half_thickness"] == rel[below].max() and summary["loaded"] == rel.max()
    # towards r_c the change grows (the last 0.5 mm of contact radius): the free end comes nearer the load
    near = r_c - np.hypot(RB1, s) < 0.5e-3
    assert near.sum() >= 3 and np.all(np.diff(rel[near]) > 0)


# ---- the spall ------------------------------------------------------------------------------------

def test_the_pit_is_deeper_than_the_flanks_approach():
    """The slice method's premise for a spall: the mating flank never reaches the pit's floor. The
    Hertzian approach at the load, F / k_h = (T_p / r_b1) 4 (1 - nu^2) / (pi E L), is 0.66 um."""
    approach = TORQUE_NM / RB1 / hertz_stiffness_N_per_m(GEARS)
    assert approach == pytest.approx(0.66e-6, rel=0.01)
    assert min(PIT_DEPTHS_M) > 10 * approach


@pytest.mark.parametrize("pit_depth_m", PIT_DEPTHS_M)
def test_the_pit_covers_the_spalls_stretch_and_the_spalled_pair_is_zero_over_it(pits, pit_depth_m):
    """The pit's corners on the FE flank (path coordinates from the nodes' angles) are the spall's
    s_1, s_2; the whole-width spall's pair from mesh_stiffness_revolution is zero exactly over that
    stretch, to one table step, and the healthy pair elsewhere; and the pit's area is that of a
    strip of the involute d_pit deep: d l - d^2 (t_e - t_s) / 2 (the flank's curvature 1 / (r_b t))."""
    sector = pits[pit_depth_m]
    nodes = flank_end_path_m(sector.faulted, GEO)
    gap = np.argmax(np.diff(nodes))
    lo, hi = nodes[gap], nodes[gap + 1]
    s_1, s_2 = spall_path_m(SPALL, GEO)
    assert (lo, hi) == pytest.approx((s_1, s_2), abs=1e-10)
    # the healthy flank has no such gap: the mesh's flank nodes are a few element sizes apart
    assert np.diff(flank_end_path_m(sector.healthy, GEO)).max() < 0.1 * (hi - lo)
    healthy = _tooth0(_table())
    k = _tooth0(_table(fault=SPALL))
    s = GEO.path_position_m(np.arange(k.size) * STEP_RAD)
    zero = np.flatnonzero(k == 0.0)
    step = RB1 * STEP_RAD
    assert np.all(np.diff(zero) == 1)
    assert s[zero[0]] == pytest.approx(lo, abs=step) and s[zero[-1]] == pytest.approx(hi, abs=step)
    assert lo <= s[zero[0]] and s[zero[-1]] <= hi
    outside = np.setdiff1d(np.arange(k.size), zero)
    np.testing.assert_array_equal(k[outside], healthy[outside])
    t_s, t_e = s_1 / RB1, s_2 / RB1
    area = pit_depth_m * SPALL.length_m - pit_depth_m**2 * (t_e - t_s) / 2.0
    assert sector.removed_area_m2 == pytest.approx(area, rel=1e-4)


@pytest.fixture(scope="module")
def pit_tables(pits):
    return {d: sector.compliance(check_positions_m(sector), TORQUE_NM) for d, sector in pits.items()}


@pytest.mark.parametrize("pit_depth_m", PIT_DEPTHS_M)
def test_the_pitted_tooth_carries_nothing_in_the_pit_and_loses_little_outside(pits, pit_tables, pit_depth_m):
    """Inside the stretch the FE tooth has no flank to load (the slice method's zero); outside it,
    the section the pit removes, which the slice method neglects, softens the tooth a little.

    Bound away from the pit's edges (patch centre more than 2 b of flank from them): the pit thins
    no section across the tooth by more than d / cos(alpha_e) (alpha_e = 20.8 deg, the tilt of the
    flank's normal at the pit's top), so no section's bending compliance, the largest term,
    ~ 1 / (2 h)^3, rises by more than (1 - d / cos(alpha_e) / (2 h_e))^-3 - 1, h_e = 0.99 mm the
    half-thickness at the pit's top (the thinnest pitted section); the tooth's compliance, which
    also holds the unchanged Hertz, fillet and other sections, rises by less. A load below the pit
    does not bend the pitted sections at all: there the change is only local, and smaller than for
    any load above the pit. At the edges the load band, cut by the edge, sits beside a free corner,
    which the slice method does not model: there the change is measured, and must exceed the far
    field. Measured (coarse mesh): d = 20 um, away from the edges at most 0.22 % (at the end of the
    path, the tip; the bound is 3.3 %), 0.012 % for loads below the pit, at the edges 0.83 % below
    the pit (patch centre 0.02 mm of path before s_1) and 0.49 % above it; d = 50 um: 0.62 % (bound
    8.6 %), 0.041 %, 4.1 % and 2.3 %.
    """
    table = pit_tables[pit_depth_m]
    s = table["path_m"].to_numpy()
    rel = table["relative_difference"].to_numpy()
    s_1, s_2 = spall_path_m(SPALL, GEO)
    inside = (s >= s_1) & (s <= s_2)
    assert inside.sum() >= 5
    np.testing.assert_array_equal(table["loaded"].to_numpy(), ~inside)
    assert np.isinf(table["faulted_compliance_m_per_N"].to_numpy()[inside]).all()
    loaded = ~inside
    assert np.all(rel[loaded] >= -1e-9)
    b_arc = table["patch_half_width_m"].to_numpy()
    centre = _arc_m(s)
    near_edge = loaded & (np.minimum(np.abs(centre - _arc_m(s_1)), np.abs(centre - _arc_m(s_2))) < 2 * b_arc)
    far = loaded & ~near_edge
    assert near_edge.sum() >= 6 and far.sum() >= 10
    a_e = float(GEO.pinion_alpha(s_2))  # the pit's largest profile parameter (the normal's tilt from the section)
    h_e = float(PINION.h_m(a_e))
    bound = (1.0 - pit_depth_m / math.cos(a_e) / (2.0 * h_e)) ** -3 - 1.0
    assert rel[far].max() < bound
    assert rel[far & (s < s_1)].max() < rel[far & (s > s_2)].min()
    assert rel[near_edge].max() > rel[far].max()
    summary = fault_effect_summary(pits[pit_depth_m], table)
    assert summary["section_bound"] == pytest.approx(bound, rel=1e-12)
    assert summary["away_from_edges"] == rel[far].max() and summary["below_pit"] == rel[far & (s < s_1)].max()
    assert max(summary["lower_edge"], summary["upper_edge"]) == rel[near_edge].max()


def test_a_deeper_pit_softens_the_tooth_more(pit_tables):
    """The 50 um pit holds the 20 um one: more compliance at every loaded position (two meshes,
    yet the difference is 2.5 times the shallow pit's or more, far above their disagreement)."""
    shallow, deep = (pit_tables[d] for d in PIT_DEPTHS_M)
    loaded = shallow["loaded"].to_numpy()
    assert np.all(deep["relative_difference"].to_numpy()[loaded] > shallow["relative_difference"].to_numpy()[loaded])


def test_the_check_reports_the_figures_of_these_tests(chips, chip_tables):
    """fault_fem_check (the README's command) meshes its own sector: the same figures, bit for bit."""
    depth = CHIP_DEPTHS_M[0]
    row = fault_fem_check(GEARS, [TipChip(depth, WIDTH)], [], BORE_M, TORQUE_NM, COARSE).iloc[0]
    assert row["below_half_thickness"] == fault_effect_summary(chips[depth], chip_tables[depth])["below_half_thickness"]
    assert row["dofs"] == chips[depth].healthy.basis.N and math.isnan(row["pit_depth_m"])


@pytest.mark.parametrize("share", [0.2, 0.75])
def test_a_partial_width_spall_keeps_the_rest_of_the_width(share):
    """Slice method in the independent-slice limit: inside the stretch the pair is (1 - w / L) of the
    healthy pair's, outside it the healthy pair (tests/test_tooth_faults.py checks w = L / 2)."""
    healthy = _tooth0(_table())
    k = _tooth0(_table(fault=Spall(SPALL.start_radius_m, SPALL.length_m, share * WIDTH)))
    s = GEO.path_position_m(np.arange(k.size) * STEP_RAD)
    s_1, s_2 = spall_path_m(SPALL, GEO)
    inside = (s >= s_1) & (s <= s_2)
    assert inside.sum() > 10 and N_REV == 3600
    np.testing.assert_allclose(k[inside], (1.0 - share) * healthy[inside], rtol=1e-12)
    np.testing.assert_array_equal(k[~inside], healthy[~inside])


@pytest.mark.parametrize(("fault", "kwargs", "message"), [
    (TipChip(0.5e-3, 0.5 * WIDTH), {}, "through the whole face width"),
    (Spall(26.6e-3, 1e-3, 0.3 * WIDTH), {}, "through the whole face width"),
    (TipChip(3.0e-3, WIDTH), {}, "chip depth_m"),
    (Spall(26.6e-3, 1e-3, WIDTH), {"pit_depth_m": 0.5e-6}, "pit_depth_m"),
])
def test_faults_the_plane_model_cannot_hold_are_refused_before_meshing(fault, kwargs, message):
    with pytest.raises(ParameterError, match=message):
        FaultedSector(GEARS, fault, BORE_M, COARSE, **kwargs)
