"""The chipped tip and the spall by finite elements: the faulted pinion sector and its compliance along the path.

An independent check of the slice method (`gearlib.physics.tooth_faults`) where the fault runs
through the whole face width, so that the plane-stress model of `gearlib.physics.fem` holds it:

* Chipped tip: tooth 0 loses everything above the radius r_c = r_a - h_chip, cut by an arc of
  the circle r_c centred on the gear's centre, across the whole tooth (both flanks end at r_c;
  a lower tip circle for that tooth). The loaded flank then ends at r_c.
* Spall: a pit of uniform depth d_pit in the loaded flank of tooth 0, between the involute points
  of the spall's rolls t_s and t_e (`gearlib.physics.tooth_faults.spall_path_m`). Its floor is the
  flank offset by d_pit along its normal, which is again an involute of the base circle, the one
  whose base half angle is alpha_2 - d_pit / r_b1 (the same profile parameter alpha on flank and
  floor); its two edges run along the flank's normals at t_s and t_e, so a point of the tooth lies
  in the pit if its depth below the flank along the normal is under d_pit and the normal's foot on
  the flank lies between t_s and t_e. Sharp edges: the edge profile is not modelled, as in the
  slice method.

Both bodies come from one mesh: the healthy sector is meshed with the fault's outline (the arc at
r_c, or the pit's floor and edges) embedded, and the faulted body is that mesh less the elements of
the removed material. The local indentation under the load patch is then the same in both, and the
difference of their compliances is the fault's effect alone; removing elements can only soften the
discrete model, so C_faulted >= C_healthy holds to round-off at every load position.

Load: as `gearlib.physics.fem.crack.flank_loads`, a unit force along the line of action spread over
2 b of the flank around the contact point of path position s, here clipped to the stretch of the
faulted tooth's flank that holds the patch centre (the contact band cut by the chip's edge or the
pit's edge); the healthy tooth takes the same patch. A patch centre with no flank under it (above
r_c, or inside the pit) is a contact the faulted tooth cannot carry: its compliance is infinite.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from gearlib.core.parameters import GearPair, ParameterError, check_range
from gearlib.physics.fem.crack import hertz_half_width_m
from gearlib.physics.fem.mesh import SlitMesh, chain_builder, form_radius_m, mesh_with_slit, sector_outline
from gearlib.physics.fem.settings import FEMError, FEMSettings
from gearlib.physics.fem.solve import ElasticBody, compliances, patch_load
from gearlib.physics.geometry import MeshGeometry, ToothProfile, mesh_geometry
from gearlib.physics.tooth_faults import Spall, TipChip, check_spall, check_tip_chip, chip_contact_limit_m, spall_path_m

PIT_DEPTH_M = 30e-6
"""Default depth d_pit of a spall's pit [m]: tens of micrometres, ten times and more the Hertzian
approach of the flanks at the default load (< 1 um), so the mating flank never reaches the floor."""


def _involute_xy(profile: ToothProfile, alpha_rad: np.ndarray) -> np.ndarray:
    """Points (2, n) [m] of the right flank at profile parameters alpha [rad], tooth frame."""
    return np.stack([profile.h_m(alpha_rad), profile.y_m(alpha_rad)])


def _samples(a_from: float, a_to: float, profile: ToothProfile, gears: GearPair, per_flank: int = 40) -> np.ndarray:
    """Profile parameters from a_from to a_to, as densely as `sector_outline` samples a whole flank."""
    a_form = float(profile.alpha_at_radius(form_radius_m(profile, gears)))
    n = max(4, math.ceil(per_flank * abs(a_to - a_from) / (profile.alpha_tip_rad - a_form)))
    return np.linspace(a_from, a_to, n)


def _tooth0_right_flank(chain: list) -> int:
    """Index in the sector chain of tooth 0's loaded flank (its first piece, "flank_below_c")."""
    names = [name for _, _, name in chain]
    i = names.index("flank_below_c")
    if names[i + 1:i + 4] != ["flank_above_c", "tip", "flank"]:
        raise FEMError("meshing: sector_outline's tooth 0 is not flank_below_c, flank_above_c, tip, flank")
    return i


def _faulted_chain(profile: ToothProfile, gears: GearPair, bore_radius_m: float, teeth_each_side: int,
                   pieces: list) -> list:
    """The sector chain with tooth 0's right flank, tip and left flank replaced by ``pieces``."""
    chain = sector_outline(profile, gears, bore_radius_m, teeth_each_side)
    i = _tooth0_right_flank(chain)
    return chain[:i] + pieces + chain[i + 4:]


def chip_chain(profile: ToothProfile, gears: GearPair, bore_radius_m: float, teeth_each_side: int,
               cut_radius_m: float) -> list:
    """The healthy sector chain with tooth 0's flanks split at r_c [m].

    Tooth 0's right flank is "flank_kept" (form circle to r_c) and "flank_tip" (r_c to r_a), its
    left flank "left_tip" (r_a to r_c) and "flank" (r_c down); the tip arc between them is "tip".
    """
    a_c, a_tip = float(profile.alpha_at_radius(cut_radius_m)), profile.alpha_tip_rad
    a_form = float(profile.alpha_at_radius(form_radius_m(profile, gears)))
    mirror = np.array([[-1.0], [1.0]])
    kept = _involute_xy(profile, _samples(a_form, a_c, profile, gears))
    tip = _involute_xy(profile, _samples(a_c, a_tip, profile, gears))
    left_tip = mirror * _involute_xy(profile, _samples(a_tip, a_c, profile, gears))
    left = mirror * _involute_xy(profile, _samples(a_c, a_form, profile, gears))
    pieces = [("spline", kept[:, 1:], "flank_kept"), ("spline", tip[:, 1:], "flank_tip"),
              ("arc", left_tip[:, :1], "tip"), ("spline", left_tip[:, 1:], "left_tip"),
              ("spline", left[:, 1:], "flank")]
    return _faulted_chain(profile, gears, bore_radius_m, teeth_each_side, pieces)


def pit_chain(profile: ToothProfile, gears: GearPair, bore_radius_m: float, teeth_each_side: int,
              alpha_start_rad: float, alpha_end_rad: float) -> list:
    """The healthy sector chain with tooth 0's right flank split at the pit's ends.

    The pieces: "flank_below_pit" (form circle to alpha_s), "pit_mouth" (alpha_s to alpha_e, the
    flank the pit removes) and "flank_above_pit" (alpha_e to the tip), profile parameters [rad].
    """
    a_form = float(profile.alpha_at_radius(form_radius_m(profile, gears)))
    a_tip = profile.alpha_tip_rad
    mirror = np.array([[-1.0], [1.0]])
    below = _involute_xy(profile, _samples(a_form, alpha_start_rad, profile, gears))
    mouth = _involute_xy(profile, _samples(alpha_start_rad, alpha_end_rad, profile, gears))
    above = _involute_xy(profile, _samples(alpha_end_rad, a_tip, profile, gears))
    left = mirror * _involute_xy(profile, _samples(a_tip, a_form, profile, gears))
    pieces = [("spline", below[:, 1:], "flank_below_pit"), ("spline", mouth[:, 1:], "pit_mouth"),
              ("spline", above[:, 1:], "flank_above_pit"), ("arc", left[:, :1], "tip"),
              ("spline", left[:, 1:], "flank")]
    return _faulted_chain(profile, gears, bore_radius_m, teeth_each_side, pieces)


def pit_floor_profile(profile: ToothProfile, pit_depth_m: float) -> ToothProfile:
    """The pit's floor: the flank moved d_pit [m] into the tooth along its normal, an involute with
    base half angle alpha_2 - d_pit / r_b (h and y at the same profile parameter alpha)."""
    return replace(profile, base_half_angle_rad=profile.base_half_angle_rad - pit_depth_m / profile.base_radius_m)


def _embedding_builder(chain: list, start_xy: np.ndarray, embedded):
    """``build`` for `mesh_with_slit`: the chain's surface, with the curves ``embedded(geo, end_point)`` adds
    (``end_point(name)``: the tag of the end point of the chain's curve ``name``) embedded in it."""
    base = chain_builder(chain, start_xy, None, "")

    def build(geo):
        import gmsh

        surface, curves, _ = base(geo)
        geo.synchronize()

        def end_point(name):
            return abs(gmsh.model.getBoundary([(1, curves[name][-1])], oriented=True)[-1][1])

        added = embedded(geo, end_point)
        geo.synchronize()
        gmsh.model.mesh.embed(1, [t for tags in added.values() for t in tags], 2, surface)
        return surface, {**curves, **added}, None

    return build


def _without_triangles(slit: SlitMesh, removed: np.ndarray) -> SlitMesh:
    """The mesh less the triangles flagged ``removed``, its unused nodes dropped (curves renumbered)."""
    tri = slit.triangles[:, ~removed]
    used = np.unique(tri)
    renumber = np.full(slit.points.shape[1], -1)
    renumber[used] = np.arange(len(used))
    curves = {name: renumber[n][renumber[n] >= 0] for name, n in slit.curves.items()}
    empty = np.zeros(0, dtype=np.int64)
    return SlitMesh(slit.points[:, used], renumber[tri], curves, empty, empty, -1, np.zeros(2), np.zeros(2))


def _pit_coordinates(profile: ToothProfile, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Depth below tooth 0's right flank along its normal [m] and the normal's foot (profile parameter alpha
    [rad]) of points (2, n) [m]: the point lies on the involute of base half angle alpha_2' =
    theta + t - atan(t) (theta its angle from the centreline, t its roll), at depth r_b (alpha_2 - alpha_2')."""
    rb = profile.base_radius_m
    t = np.sqrt(np.maximum(np.sum(xy**2, axis=0) / rb**2 - 1.0, 0.0))
    half_angle = np.arctan2(xy[0], xy[1]) + t - np.arctan(t)
    return rb * (profile.base_half_angle_rad - half_angle), t - half_angle


@dataclass
class _Outline:
    """What meshing a faulted sector needs: the chain, the embedded curves (`_embedding_builder`), the
    refined curves and their element size [m], tooth 0's flank pieces kept and removed, the faulted
    flank's stretches as arc length [m] and ``inside(xy)``: which points (2, n) [m] the fault removes."""

    chain: list
    embedded: Callable
    refine: list[str]
    size_m: float
    kept: list[str]
    removed: list[str]
    flank_arcs_m: list[tuple[float, float]]
    inside: Callable[[np.ndarray], np.ndarray]


def _arc_length_m(radius_m: float, base_radius_m: float) -> float:
    """Involute arc length (r^2 - r_b^2) / (2 r_b) [m] from the base circle to radius r."""
    return (radius_m**2 - base_radius_m**2) / (2.0 * base_radius_m)


def _chip_outline(profile: ToothProfile, gears: GearPair, bore_radius_m: float, settings: FEMSettings,
                  chip: TipChip) -> _Outline:
    """Tooth 0 cut by the arc of radius r_c = r_a - h_chip; removed: tooth 0 above r_c."""
    r_c = profile.tip_radius_m - chip.depth_m
    chain = chip_chain(profile, gears, bore_radius_m, settings.teeth_each_side, r_c)

    def embedded(g, end_point):
        centre = g.addPoint(0.0, 0.0, 0.0)
        return {"chip_cut": [g.addCircleArc(end_point("flank_kept"), centre, end_point("left_tip"))]}

    def inside(xy):
        return (np.hypot(*xy) > r_c) & (np.abs(np.arctan2(xy[0], xy[1])) < math.pi / profile.teeth)

    return _Outline(chain, embedded, ["flank_kept", "flank_tip", "chip_cut"], settings.size_flank_m, ["flank_kept"],
                    ["flank_tip"], [(0.0, _arc_length_m(r_c, profile.base_radius_m))], inside)


def _pit_outline(geo: MeshGeometry, gears: GearPair, bore_radius_m: float, settings: FEMSettings, spall: Spall,
                 pit_depth_m: float) -> _Outline:
    """Tooth 0's flank with a pit d_pit deep between the spall's rolls; removed: the pit."""
    profile = geo.pinion
    rb = profile.base_radius_m
    s_1, s_2 = spall_path_m(spall, geo)
    if math.hypot(rb, s_2) >= profile.tip_radius_m - 1e-6:
        raise ParameterError(f"spall length_m = {spall.length_m} m reaches the tip: the FE pit must end "
                             "on the flank, at least 1 um below the tip circle")
    check_range("pit_depth_m", pit_depth_m, 1e-6, 0.1 * float(profile.h_m(profile.alpha_tip_rad)), unit="m",
                reason="from 1 um to a tenth of the tooth's half-thickness at the tip")
    a_s, a_e = (float(geo.pinion_alpha(s)) for s in (s_1, s_2))
    chain = pit_chain(profile, gears, bore_radius_m, settings.teeth_each_side, a_s, a_e)
    floor = _involute_xy(pit_floor_profile(profile, pit_depth_m), _samples(a_s, a_e, profile, gears))

    def embedded(g, end_point):
        pts = [g.addPoint(float(x), float(y), 0.0) for x, y in floor.T]
        return {"pit_edge": [g.addLine(end_point("flank_below_pit"), pts[0]),
                             g.addLine(pts[-1], end_point("pit_mouth"))],
                "pit_floor": [g.addSpline(pts)]}

    def inside(xy):
        depth, foot = _pit_coordinates(profile, xy)
        return (depth > 0.0) & (depth < pit_depth_m) & (foot > a_s) & (foot < a_e)

    arcs = [(0.0, _arc_length_m(math.hypot(rb, s_1), rb)), (_arc_length_m(math.hypot(rb, s_2), rb), math.inf)]
    return _Outline(chain, embedded, ["flank_below_pit", "pit_mouth", "flank_above_pit", "pit_edge", "pit_floor"],
                    min(settings.size_flank_m, pit_depth_m), ["flank_below_pit", "flank_above_pit"], ["pit_mouth"],
                    arcs, inside)


class FaultedSector:
    """The pinion sector healthy and with a fault on tooth 0, meshed once, each body factorised.

    Parameters
    ----------
    gears : GearPair
        Geometry, material and the face width L (the plane-stress thickness).
    fault : TipChip or Spall
        Through the whole face width (width_m = L), checked as `mesh_stiffness_revolution` checks it.
    bore_radius_m : float
        Bore radius r_int of the pinion, where the sector is fixed [m].
    settings : FEMSettings
        Mesh settings (`teeth_each_side`, `size_far_m`, `size_flank_m`).
    pit_depth_m : float
        d_pit of a spall [m], from 1 um to a tenth of the tooth's half-thickness at the tip.

    Attributes
    ----------
    healthy, faulted : ElasticBody
        The two bodies, on the same mesh; curve ``loaded_flank`` is tooth 0's right flank.
    gears, fault, pit_depth_m, geometry
        As given, and the pair's `MeshGeometry`.
    flank_arcs_m : list of (float, float)
        The stretches of the faulted tooth's loaded flank as involute arc length from the base
        circle, l = (r^2 - r_b1^2) / (2 r_b1) [m].
    whole_flank_arcs_m : list of (float, float)
        The healthy tooth's loaded flank, form circle to tip, as arc length [m].
    removed_triangles : ndarray of bool
        The triangles of the healthy mesh the fault removes.
    removed_area_m2 : float
        Area of the removed triangles [m^2].
    """

    def __init__(self, gears: GearPair, fault: TipChip | Spall, bore_radius_m: float, settings: FEMSettings,
                 pit_depth_m: float = PIT_DEPTH_M):
        self.gears, self.fault, self.pit_depth_m = gears, fault, pit_depth_m
        geo = mesh_geometry(gears)
        self.geometry = geo
        profile = geo.pinion
        width = gears.tooth_width_m
        check_range("stiffness.bore_radius_pinion_m", bore_radius_m, 0.0, 0.9 * profile.root_radius_m,
                    low_open=True, unit="m")
        rb = profile.base_radius_m
        flank = (_arc_length_m(form_radius_m(profile, gears), rb), _arc_length_m(profile.tip_radius_m, rb))
        self.whole_flank_arcs_m = [flank]
        if isinstance(fault, TipChip):
            check_tip_chip(fault, geo, width)
            outline = _chip_outline(profile, gears, bore_radius_m, settings, fault)
        elif isinstance(fault, Spall):
            check_spall(fault, geo, width)
            outline = _pit_outline(geo, gears, bore_radius_m, settings, fault, pit_depth_m)
        else:
            raise ParameterError(f"fault {fault!r}: a TipChip or a Spall")
        if not math.isclose(fault.width_m, width, rel_tol=1e-12):
            raise ParameterError(f"{type(fault).__name__} width_m = {fault.width_m} m: the plane FE model holds a "
                                 f"fault through the whole face width L = {width} m only")
        self.flank_arcs_m = [(max(lo, flank[0]), min(hi, flank[1])) for lo, hi in outline.flank_arcs_m]
        phi_cut = (settings.teeth_each_side + 0.5) * 2.0 * math.pi / profile.teeth
        start = np.array([[bore_radius_m * math.sin(phi_cut)], [bore_radius_m * math.cos(phi_cut)]])
        refinements = [(name, outline.size_m, 0.5e-3) for name in outline.refine]
        build = _embedding_builder(outline.chain, start, outline.embedded)
        slit = mesh_with_slit(build, settings.size_far_m, refinements)
        slit.curves["fixed"] = np.union1d(slit.curves["bore"], slit.curves["cut"])
        whole_flank = outline.kept + outline.removed
        slit.curves["loaded_flank"] = np.unique(np.concatenate([slit.curves[n] for n in whole_flank]))
        centroids = slit.points[:, slit.triangles].mean(axis=1)
        gone = outline.inside(centroids)
        e1 = slit.points[:, slit.triangles[1]] - slit.points[:, slit.triangles[0]]
        e2 = slit.points[:, slit.triangles[2]] - slit.points[:, slit.triangles[0]]
        self.removed_triangles = gone
        self.removed_area_m2 = float(0.5 * np.sum((e1[0] * e2[1] - e1[1] * e2[0])[gone]))
        faulted = _without_triangles(slit, gone)
        faulted.curves["loaded_flank"] = np.unique(np.concatenate([faulted.curves[n] for n in outline.kept]))
        E, nu = gears.youngs_modulus_Pa, gears.poisson_ratio
        self.healthy = ElasticBody(slit, E, nu, width, ["fixed"])
        self.faulted = ElasticBody(faulted, E, nu, width, ["fixed"])

    def loads(self, body: ElasticBody, path_m: np.ndarray, half_width_m: np.ndarray,
              flank_arcs_m: list[tuple[float, float]] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Unit-force patch loads on ``body``'s loaded flank and the positions that carry one.

        The patch of position s: 2 b around the contact point (arc length l = s^2 / (2 r_b1)),
        clipped to the stretch of ``flank_arcs_m`` (default: the faulted tooth's, `flank_arcs_m`)
        that holds its centre, pushing along the line of action into the tooth (as
        `gearlib.physics.fem.crack.flank_loads`).

        Returns
        -------
        (ndarray, ndarray)
            Loads (free DOFs x loaded positions) and the boolean mask of loaded positions.
        """
        rb = self.geometry.pinion.base_radius_m

        def arc(xy):
            return (np.sum(xy**2, axis=0) - rb**2) / (2.0 * rb)

        arcs = self.flank_arcs_m if flank_arcs_m is None else flank_arcs_m
        columns, loaded = [], []
        for s, b in zip(np.asarray(path_m, dtype=float), np.asarray(half_width_m, dtype=float)):
            centre = s**2 / (2.0 * rb)
            stretch = [(lo, hi) for lo, hi in arcs if lo <= centre <= hi]
            loaded.append(bool(stretch))
            if stretch:
                lo, hi = stretch[0]
                a_d = float(self.geometry.pinion_alpha(s))
                columns.append(patch_load(body, "loaded_flank", arc, max(centre - b, lo), min(centre + b, hi),
                                          np.array([-math.cos(a_d), -math.sin(a_d)])))
        loads = np.stack(columns, axis=1) if columns else np.zeros((len(body.free), 0))
        return loads, np.array(loaded, dtype=bool)

    def compliance(self, path_m: np.ndarray, torque_Nm: float) -> pd.DataFrame:
        """Compliance of tooth 0 along the path, healthy and faulted, under the same patches.

        Parameters
        ----------
        path_m : ndarray
            Load positions s [m].
        torque_Nm : float
            Input torque T_p [N m]: sets the Hertzian half-width b of the patch (force T_p / r_b1).

        Returns
        -------
        DataFrame
            ``path_m`` (s [m]), ``patch_half_width_m`` (b [m]), ``loaded`` (the faulted tooth has
            flank under the patch centre), ``patch_kept`` (the clipped patch's share of 2 b [-]),
            ``healthy_compliance_m_per_N`` and ``faulted_compliance_m_per_N`` (C(s) [m/N]; inf
            for the faulted tooth where it carries nothing, and there the healthy tooth's under
            its own patch, clipped to its whole flank) and ``relative_difference``
            (C_faulted / C_healthy - 1 [-]).
        """
        s = np.asarray(path_m, dtype=float)
        rb = self.geometry.pinion.base_radius_m
        b = hertz_half_width_m(self.gears, self.geometry, s, torque_Nm / rb)
        f_h, loaded = self.loads(self.healthy, s, b)
        f_f, _ = self.loads(self.faulted, s, b)
        healthy = np.full(s.size, np.nan)
        faulted = np.full(s.size, np.inf)
        if loaded.any():
            healthy[loaded] = compliances(self.healthy, f_h, 0.0, 1)["open"]
            faulted[loaded] = compliances(self.faulted, f_f, 0.0, 1)["open"]
        if not loaded.all():  # the whole tooth, under the patch clipped to its own flank
            f_whole, _ = self.loads(self.healthy, s[~loaded], b[~loaded], self.whole_flank_arcs_m)
            healthy[~loaded] = compliances(self.healthy, f_whole, 0.0, 1)["open"]
        kept = np.array([self._kept(si, bi) for si, bi in zip(s, b)])
        with np.errstate(invalid="ignore"):
            rel = faulted / healthy - 1.0
        return pd.DataFrame({"path_m": s, "patch_half_width_m": b, "loaded": loaded, "patch_kept": kept,
                             "healthy_compliance_m_per_N": healthy, "faulted_compliance_m_per_N": faulted,
                             "relative_difference": rel})

    def _kept(self, s: float, b: float) -> float:
        """Share of the patch 2 b [-] left on the faulted flank at position s [m] (0 if none)."""
        centre = s**2 / (2.0 * self.geometry.pinion.base_radius_m)
        for lo, hi in self.flank_arcs_m:
            if lo <= centre <= hi:
                return (min(centre + b, hi) - max(centre - b, lo)) / (2.0 * b)
        return 0.0


def flank_end_path_m(body: ElasticBody, geometry: MeshGeometry) -> np.ndarray:
    """Path coordinates s [m] of the nodes of ``body``'s loaded flank, sorted, from their positions.

    The roll of each node follows from its angle from the centreline theta and the involute's polar
    angle alpha_2 - (t - atan t) (root-found in t), not from its radius: s = r_b1 t.
    """
    profile = geometry.pinion
    xy = body.mesh.p[:, body.slit.curves["loaded_flank"]]
    theta = np.arctan2(xy[0], xy[1])
    t_hi = math.sqrt((profile.tip_radius_m / profile.base_radius_m) ** 2 - 1.0) + 0.1
    def offset(t, th):
        return profile.base_half_angle_rad - (t - math.atan(t)) - th

    rolls = [brentq(offset, 0.0, t_hi, args=(th,), xtol=1e-15) for th in theta]
    return np.sort(profile.base_radius_m * np.array(rolls))


# ---- the figures of the check ------------------------------------------------------------------

EDGE_OFFSETS_M = (1.5e-3, 6e-4, 3e-4, 1e-4, 2e-5)
"""Path distances [m] outside each pit edge at which `check_positions_m` loads the tooth."""


def check_positions_m(sector: FaultedSector) -> np.ndarray:
    """Load positions s [m] of the check: a chip's 24 even from s_A up to s_c (excluded); a
    spall's 13 even over the path, `EDGE_OFFSETS_M` outside each edge and 5 across the stretch."""
    geo = sector.geometry
    if isinstance(sector.fault, TipChip):
        return np.linspace(geo.path_start_m, chip_contact_limit_m(sector.fault, geo), 25)[:-1]
    s_1, s_2 = spall_path_m(sector.fault, geo)
    offsets = np.asarray(EDGE_OFFSETS_M)
    return np.sort(np.concatenate([np.linspace(geo.path_start_m, geo.path_end_m, 13), s_1 - offsets,
                                   s_2 + offsets, np.linspace(s_1, s_2, 5)]))


def fault_effect_summary(sector: FaultedSector, table: pd.DataFrame) -> dict[str, float]:
    """The largest relative compliance differences C_faulted / C_healthy - 1 [-] of a `compliance` table, by zone.

    TipChip: ``below_half_thickness`` over the contact points at least h(r_c) (the tooth's
    half-thickness at r_c, ``half_thickness_at_cut_m``) below r_c, and ``loaded`` over all the
    loaded positions. Spall (an edge zone: patch centre within 2 b of flank arc length of a pit
    edge): ``away_from_edges``, ``below_pit`` (away from the edges, loads below the pit),
    ``lower_edge``, ``upper_edge``, and ``section_bound``, (1 - d / cos(alpha_e) / (2 h_e))^-3 - 1,
    the bending compliance's rise of the thinnest pitted section (at the pit's top, parameter alpha_e).
    """
    geo, profile = sector.geometry, sector.geometry.pinion
    rb = profile.base_radius_m
    s = table["path_m"].to_numpy()
    rel = table["relative_difference"].to_numpy()
    loaded = table["loaded"].to_numpy()
    if isinstance(sector.fault, TipChip):
        r_c = profile.tip_radius_m - sector.fault.depth_m
        h_c = float(profile.h_m(profile.alpha_at_radius(r_c)))
        below = loaded & (r_c - np.hypot(rb, s) >= h_c)
        return {"half_thickness_at_cut_m": h_c, "below_half_thickness": float(rel[below].max()),
                "loaded": float(rel[loaded].max())}
    s_1, s_2 = spall_path_m(sector.fault, geo)
    centre = s**2 / (2.0 * rb)
    b = table["patch_half_width_m"].to_numpy()
    near = loaded & (np.minimum(np.abs(centre - s_1**2 / (2 * rb)), np.abs(centre - s_2**2 / (2 * rb))) < 2 * b)
    far = loaded & ~near
    a_e = float(geo.pinion_alpha(s_2))
    depth = sector.pit_depth_m
    return {"away_from_edges": float(rel[far].max()), "below_pit": float(rel[far & (s < s_1)].max()),
            "lower_edge": float(rel[near & (s < s_1)].max()), "upper_edge": float(rel[near & (s > s_2)].max()),
            "section_bound": (1.0 - depth / math.cos(a_e) / (2.0 * float(profile.h_m(a_e)))) ** -3 - 1.0}


def fault_fem_check(gears: GearPair, faults: list[TipChip | Spall], pit_depths_m: list[float],
                    bore_radius_m: float, torque_Nm: float, settings: FEMSettings) -> pd.DataFrame:
    """The figures of the FE check of the slice method: one row per chip, and per spall and pit depth.

    Each fault's sector at `check_positions_m`, summarised by `fault_effect_summary` (columns: the
    summary's keys, ``fault``, ``pit_depth_m`` (NaN for a chip) and ``dofs`` of the healthy body).
    """
    rows = []
    for fault in faults:
        for depth in (pit_depths_m if isinstance(fault, Spall) else [math.nan]):
            sector = FaultedSector(gears, fault, bore_radius_m, settings,
                                   **({} if math.isnan(depth) else {"pit_depth_m": depth}))
            table = sector.compliance(check_positions_m(sector), torque_Nm)
            rows.append({"fault": repr(fault), "pit_depth_m": depth, "dofs": int(sector.healthy.basis.N),
                         **fault_effect_summary(sector, table)})
    return pd.DataFrame(rows)
