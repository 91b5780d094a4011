"""Meshing of the finite-element crack model: gmsh meshes with the crack opened into a slit, the sector's outline.

A zero-width slit: the mesh is built with the crack line embedded, then its nodes (all but the
tip) are duplicated and the elements on one side moved onto the copies (`mesh_with_slit`). The
sector's outline (`sector_outline`) follows the tooth form `gearlib.physics.geometry` assumes:
the involute flank, and below the form circle the trochoidal fillet cut by the rack's tip round
(`fillet_points`).
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
from scipy.optimize import brentq

from gearlib.core.parameters import GearPair
from gearlib.physics.fem.settings import FEMError
from gearlib.physics.geometry import ToothProfile


@dataclass
class SlitMesh:
    """A triangle mesh whose crack line has been opened into two faces.

    Attributes
    ----------
    points : ndarray, shape (2, N)
        Node coordinates [m].
    triangles : ndarray, shape (3, M)
        Counter-clockwise node indices of each triangle.
    curves : dict
        Name of a boundary curve -> indices of its nodes (on the minus side of the crack).
    crack_minus, crack_plus : ndarray
        Nodes of the two faces, ordered from the mouth to the tip, the tip (shared) excluded.
    crack_tip : int
        The tip node (not duplicated).
    crack_normal, crack_tangent : ndarray, shape (2,)
        Unit normal pointing into the plus side, and unit vector from mouth to tip.
    """

    points: np.ndarray
    triangles: np.ndarray
    curves: dict[str, np.ndarray]
    crack_minus: np.ndarray
    crack_plus: np.ndarray
    crack_tip: int
    crack_normal: np.ndarray
    crack_tangent: np.ndarray


@contextmanager
def _gmsh_model():
    import gmsh

    gmsh.initialize(readConfigFiles=False, interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add("gearlib-fem")
        yield gmsh
    finally:
        gmsh.finalize()


def mesh_with_slit(
    build: Callable[[Any], tuple[int, dict[str, list[int]], int | None]],
    size_far_m: float,
    refinements: list[tuple[str, float, float]],
    open_slit: bool = True,
) -> SlitMesh:
    """Mesh a plane domain with gmsh and open its crack line into a slit.

    Parameters
    ----------
    build : callable
        ``build(geo)`` adds the geometry with gmsh's built-in kernel ``geo`` and returns
        ``(surface, curves, crack)``: the surface tag, named lists of curve tags, and the tag of
        a straight crack line (embedded in the surface, first point the mouth on the boundary)
        or None.
    size_far_m : float
        Element size away from the refinements [m].
    refinements : list of (curve name, size [m], distance [m])
        Element ``size`` on the named curves (``"crack_tip"``: the crack's end point), growing
        linearly to ``size_far_m`` at ``distance``.
    open_slit : bool
        False: keep the crack line's nodes shared (the uncracked body on the same mesh).

    Raises
    ------
    FEMError
        If gmsh cannot build the mesh (stage "meshing").
    """
    with _gmsh_model() as gmsh:
        try:
            surface, curves, crack = build(gmsh.model.geo)
            gmsh.model.geo.synchronize()
            if crack is not None:
                gmsh.model.mesh.embed(1, [crack], 2, surface)
                ends = [abs(tag) for _, tag in gmsh.model.getBoundary([(1, crack)], oriented=True)]
                mouth_xy, tip_xy = (np.asarray(gmsh.model.getValue(0, e, []))[:2] for e in ends)
                tip_point = ends[1]
            fields = []
            for name, size, distance in refinements:
                dist = gmsh.model.mesh.field.add("Distance")
                if name == "crack_tip":
                    gmsh.model.mesh.field.setNumbers(dist, "PointsList", [abs(tip_point)])
                else:
                    gmsh.model.mesh.field.setNumbers(dist, "CurvesList", curves[name])
                    gmsh.model.mesh.field.setNumber(dist, "Sampling", 400)
                thr = gmsh.model.mesh.field.add("Threshold")
                gmsh.model.mesh.field.setNumber(thr, "InField", dist)
                gmsh.model.mesh.field.setNumber(thr, "SizeMin", size)
                gmsh.model.mesh.field.setNumber(thr, "SizeMax", size_far_m)
                gmsh.model.mesh.field.setNumber(thr, "DistMin", 0.0)
                gmsh.model.mesh.field.setNumber(thr, "DistMax", distance)
                fields.append(thr)
            if fields:
                fmin = gmsh.model.mesh.field.add("Min")
                gmsh.model.mesh.field.setNumbers(fmin, "FieldsList", fields)
                gmsh.model.mesh.field.setAsBackgroundMesh(fmin)
            for opt, val in (("Mesh.MeshSizeExtendFromBoundary", 0), ("Mesh.MeshSizeFromPoints", 0),
                             ("Mesh.MeshSizeFromCurvature", 0), ("Mesh.MeshSizeMax", size_far_m),
                             ("Mesh.Algorithm", 5)):
                gmsh.option.setNumber(opt, val)
            gmsh.model.mesh.generate(2)
            tags, coords, _ = gmsh.model.mesh.getNodes()
            _, _, tri_nodes = gmsh.model.mesh.getElements(2, surface)
            if len(tri_nodes) == 0 or len(tri_nodes[0]) == 0:
                raise FEMError("no triangles were generated")
            curve_tags = {name: np.concatenate([gmsh.model.mesh.getNodes(1, c, includeBoundary=True)[0]
                                                for c in cs]) for name, cs in curves.items()}
            crack_tags = gmsh.model.mesh.getNodes(1, crack, includeBoundary=True)[0] if crack is not None else None
        except Exception as exc:  # gmsh raises bare Exceptions
            raise FEMError(f"meshing (gmsh) failed: {exc}") from exc
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    points = coords.reshape(-1, 3)[:, :2].T.copy()
    tri = index[np.asarray(tri_nodes[0], dtype=np.int64)].reshape(-1, 3).T.copy()
    curve_nodes = {name: np.unique(index[t.astype(np.int64)]) for name, t in curve_tags.items()}
    # drop nodes of curves that bound no triangle
    used = np.unique(tri)
    renumber = np.full(points.shape[1], -1)
    renumber[used] = np.arange(len(used))
    points, tri = points[:, used], renumber[tri]
    curve_nodes = {name: renumber[n][renumber[n] >= 0] for name, n in curve_nodes.items()}
    crack_tags = None if crack_tags is None else crack_tags[renumber[index[crack_tags.astype(np.int64)]] >= 0]
    # counter-clockwise triangles
    e1, e2 = points[:, tri[1]] - points[:, tri[0]], points[:, tri[2]] - points[:, tri[0]]
    flip = e1[0] * e2[1] - e1[1] * e2[0] < 0
    tri[1, flip], tri[2, flip] = tri[2, flip].copy(), tri[1, flip].copy()
    if crack_tags is None or not open_slit:
        empty = np.zeros(0, dtype=np.int64)
        return SlitMesh(points, tri, curve_nodes, empty, empty, -1, np.zeros(2), np.zeros(2))
    return _open_slit(points, tri, curve_nodes, np.unique(renumber[index[crack_tags.astype(np.int64)]]), mouth_xy, tip_xy)


def _open_slit(points, tri, curves, crack_nodes, mouth_xy, tip_xy) -> SlitMesh:
    """Duplicate the crack's nodes (all but the tip) and move the plus-side elements onto them."""
    tangent = (tip_xy - mouth_xy) / np.linalg.norm(tip_xy - mouth_xy)
    normal = np.array([-tangent[1], tangent[0]])
    ordered = crack_nodes[np.argsort((points[:, crack_nodes] - mouth_xy[:, None]).T @ tangent)]
    minus, tip_node = ordered[:-1], int(ordered[-1])
    plus = np.arange(points.shape[1], points.shape[1] + len(minus))
    remap = np.arange(points.shape[1] + len(minus))
    remap[minus] = plus
    # elements on the plus side of the line (all their nodes off the line or on it) take the copies
    centroid = points[:, tri].mean(axis=1)
    on_plus = (centroid - mouth_xy[:, None]).T @ normal > 0.0
    tri = tri.copy()
    tri[:, on_plus] = remap[tri[:, on_plus]]
    points = np.hstack([points, points[:, minus]])
    # a boundary curve through the mouth also holds the mouth's copy
    curves = {name: np.union1d(nodes, remap[np.intersect1d(nodes, minus)]) for name, nodes in curves.items()}
    return SlitMesh(points, tri, curves, minus, plus, tip_node, normal, tangent)


# ---- the pinion sector ------------------------------------------------------------------------

def _fillet_roll_range_rad(profile: ToothProfile, gears: GearPair) -> tuple[float, float, float, float, float]:
    """Rack tip round of the fillet: (phi_foot, phi_form, rho, x_c, y_c) [rad, rad, m, m, m] (`fillet_points`)."""
    m, a0, rp = gears.module_m, gears.pressure_angle_rad, profile.pitch_radius_m
    dedendum = gears.dedendum_coefficient * m
    rho = (gears.dedendum_coefficient - gears.addendum_coefficient) * m / (1.0 - math.sin(a0))
    xc = math.pi * m / 4 + (dedendum - rho) * math.tan(a0) + rho / math.cos(a0)
    yc = rp - dedendum + rho
    return xc / rp, (xc + (dedendum - rho) / math.tan(a0)) / rp, rho, xc, yc


def _fillet_at_roll(profile: ToothProfile, gears: GearPair, phi: np.ndarray) -> np.ndarray:
    """Fillet points (2, n) [m] cut at the rack's roll angles ``phi`` [rad] (`fillet_points`)."""
    rp = profile.pitch_radius_m
    _, _, rho, xc, yc = _fillet_roll_range_rad(profile, gears)
    cx, cy = xc - rp * phi, np.full_like(phi, yc)
    dist = np.hypot(cx, cy - rp)
    px, py = cx + rho * cx / dist, cy + rho * (cy - rp) / dist
    # into the gear's frame: rotate back by the roll angle
    return np.stack([px * np.cos(phi) + py * np.sin(phi), -px * np.sin(phi) + py * np.cos(phi)])


def fillet_points(profile: ToothProfile, gears: GearPair, n: int = 24) -> np.ndarray:
    """Trochoidal fillet of the right flank in the tooth frame (x = h, y along the centreline) [m].

    The rack cutter's tip round (radius rho = c m / (1 - sin alpha_0), centre h_f m - rho below
    the pitch line and x_c = pi m / 4 + (h_f m - rho) tan(alpha_0) + rho / cos(alpha_0) from the
    tooth's centreline) rolls with the pitch line on the pitch circle; at roll angle phi the
    cut point is the centre pushed by rho away from the pitch point. From phi = x_c / r_p (the
    foot, on the root circle at theta_f) to where the round meets the rack's straight flank
    (the form circle, where the involute starts).

    Returns
    -------
    ndarray, shape (2, n)
        From the foot (root circle) to the form circle.
    """
    phi_foot, phi_form = _fillet_roll_range_rad(profile, gears)[:2]
    return _fillet_at_roll(profile, gears, np.linspace(phi_foot, phi_form, n))


def fillet_split(profile: ToothProfile, gears: GearPair, radius_m: float, n: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """The fillet of `fillet_points` in two pieces meeting at its point of radius ``radius_m`` [m].

    The fillet's radius grows from the root circle (foot) to the form circle; the point is found
    by Brent's method in the rack's roll angle. Returns (foot to the point, the point to the
    form circle), each (2, n // 2 + 1) [m]; the point closes the first and opens the second.
    """
    phi_foot, phi_form = _fillet_roll_range_rad(profile, gears)[:2]

    def radius(phi):
        return float(np.hypot(*_fillet_at_roll(profile, gears, np.array([phi]))[:, 0])) - radius_m

    phi_mouth = brentq(radius, phi_foot, phi_form, xtol=1e-15)
    k = n // 2 + 1
    return (_fillet_at_roll(profile, gears, np.linspace(phi_foot, phi_mouth, k)),
            _fillet_at_roll(profile, gears, np.linspace(phi_mouth, phi_form, k)))


def form_radius_m(profile: ToothProfile, gears: GearPair) -> float:
    """Radius where the fillet meets the involute (the form circle) [m]."""
    return float(np.hypot(*fillet_points(profile, gears, 2)[:, -1]))


def _rotate(xy: np.ndarray, angle_rad: float) -> np.ndarray:
    """Rotate points clockwise by ``angle_rad`` (towards +x from the +y axis)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.stack([c * xy[0] + s * xy[1], -s * xy[0] + c * xy[1]])


def sector_outline(profile: ToothProfile, gears: GearPair, bore_radius_m: float, teeth_each_side: int,
                    flank_points: int = 40, mouth_radius_m: float | None = None) -> list[tuple[str, np.ndarray, str]]:
    """The sector's boundary as a closed chain of (kind, points, name), kind "line", "arc" or "spline".

    Counter-clockwise from the bore at the right cut; each entry gives the points after the
    chain's current end (for an arc only its end; arcs are centred on the gear centre). The
    cracked tooth (k = 0) has its right (loaded) side split at the crack's mouth c, of radius
    ``mouth_radius_m`` [m] (default the pitch radius): on the involute (at or above the form
    circle) into "flank_below_c" and "flank_above_c"; on the fillet (below it) into
    "fillet_below_c" and "fillet_above_c", its involute then whole as "flank_above_c". Either
    way the piece that ends at the mouth is `mouth_curve`'s.
    """
    z = profile.teeth
    pitch = 2.0 * math.pi / z
    fillet = fillet_points(profile, gears)
    a_form = float(profile.alpha_at_radius(np.hypot(*fillet[:, -1])))
    on_fillet = mouth_radius_m is not None and mouth_curve(profile, gears, mouth_radius_m) == "fillet_below_c"
    r_c = profile.pitch_radius_m if mouth_radius_m is None or on_fillet else mouth_radius_m
    a_c = float(profile.alpha_at_radius(r_c))
    lower = np.linspace(a_form, a_c, flank_points // 2)
    upper = np.linspace(a_c, profile.alpha_tip_rad, flank_points // 2)
    whole = np.concatenate([lower, upper[1:]])

    def involute(a):
        return np.stack([profile.h_m(a), profile.y_m(a)])

    def polar(r, phi):
        return np.array([[r * math.sin(phi)], [r * math.cos(phi)]])

    mirror = np.array([[-1.0], [1.0]])
    phi_cut = (teeth_each_side + 0.5) * pitch
    rf = profile.root_radius_m
    chain = [("line", polar(rf, phi_cut), "cut")]
    for k in range(teeth_each_side, -teeth_each_side - 1, -1):
        rot = lambda xy: _rotate(xy, k * pitch)  # noqa: E731
        right_fillet = rot(fillet)
        chain.append(("arc", right_fillet[:, :1], "root"))
        if k != 0:
            chain.append(("spline", right_fillet[:, 1:], "fillet"))
            chain.append(("spline", rot(involute(whole))[:, 1:], "flank"))
        elif on_fillet:
            below, above = fillet_split(profile, gears, mouth_radius_m, fillet.shape[1])
            chain.append(("spline", rot(below)[:, 1:], "fillet_below_c"))
            chain.append(("spline", rot(above)[:, 1:], "fillet_above_c"))
            chain.append(("spline", rot(involute(whole))[:, 1:], "flank_above_c"))
        else:
            chain.append(("spline", right_fillet[:, 1:], "fillet"))
            chain.append(("spline", rot(involute(lower))[:, 1:], "flank_below_c"))
            chain.append(("spline", rot(involute(upper))[:, 1:], "flank_above_c"))
        left_involute = rot(mirror * involute(whole[::-1]))
        chain.append(("arc", left_involute[:, :1], "tip"))
        chain.append(("spline", left_involute[:, 1:], "flank"))
        chain.append(("spline", rot(mirror * fillet[:, ::-1])[:, 1:], "fillet"))
    chain.append(("arc", polar(rf, -phi_cut), "root"))
    chain.append(("line", polar(bore_radius_m, -phi_cut), "cut"))
    chain.append(("arc", polar(bore_radius_m, phi_cut), "bore"))
    return chain


def mouth_curve(profile: ToothProfile, gears: GearPair, mouth_radius_m: float) -> str:
    """Name of the outline piece of the cracked tooth that ends at a mouth of radius ``mouth_radius_m`` [m]
    (`sector_outline`): "flank_below_c" on the involute, "fillet_below_c" below the form circle."""
    return "flank_below_c" if mouth_radius_m >= form_radius_m(profile, gears) else "fillet_below_c"


def mouth_point(profile: ToothProfile, gears: GearPair, mouth_radius_m: float) -> np.ndarray:
    """The point of radius ``mouth_radius_m`` [m] on the cracked tooth's loaded side, (h, y) [m]:
    on the involute, or on the fillet below the form circle (where `sector_outline` splits it)."""
    if mouth_curve(profile, gears, mouth_radius_m) == "fillet_below_c":
        return fillet_split(profile, gears, mouth_radius_m)[0][:, -1]
    a_c = float(profile.alpha_at_radius(mouth_radius_m))
    return np.array([float(profile.h_m(a_c)), float(profile.y_m(a_c))])


def chain_builder(chain, start_xy: np.ndarray, crack_tip_xy: np.ndarray | None, mouth_after: str):
    """``build`` for `mesh_with_slit` from a closed chain; the crack starts at the end of ``mouth_after``."""

    def build(geo):
        def pt(xy):
            return geo.addPoint(float(xy[0]), float(xy[1]), 0.0)

        centre = geo.addPoint(0.0, 0.0, 0.0)
        first = last = pt(start_xy[:, 0])
        curves: dict[str, list[int]] = {}
        mouth, loop = None, []
        for i, (kind, xy, name) in enumerate(chain):
            closing = i == len(chain) - 1
            tags = [pt(xy[:, j]) for j in range(xy.shape[1] - (1 if closing else 0))] + ([first] if closing else [])
            end = tags[-1]
            if kind == "line":
                tag = geo.addLine(last, end)
            elif kind == "arc":
                tag = geo.addCircleArc(last, centre, end)
            else:
                tag = geo.addSpline([last] + tags)
            curves.setdefault(name, []).append(tag)
            loop.append(tag)
            if name == mouth_after:
                mouth = end
            last = end
        surface = geo.addPlaneSurface([geo.addCurveLoop(loop)])
        crack = None
        if crack_tip_xy is not None:
            crack = geo.addLine(mouth, pt(crack_tip_xy))
            curves["crack"] = [crack]
        return surface, curves, crack

    return build
