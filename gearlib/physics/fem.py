"""Finite-element check of the crack model: a cracked pinion sector meshed by gmsh, solved by scikit-fem.

The potential-energy method (`gearlib.physics.mesh_stiffness`, `gearlib.physics.crack`) models a pitch-circle
crack by narrowing the tooth's section between c and g to h_c1 + h_x. This module computes the
same quantity independently, by two-dimensional elasticity:

* Geometry: a sector of the pinion with the cracked tooth in the middle and
  ``teeth_each_side`` healthy teeth on each side, from the tip circle down to the bore radius
  r_int. The tooth form is the one `gearlib.physics.geometry` assumes: the involute flank, and below the
  form circle the trochoidal fillet cut by the rack's tip round of radius
  rho = c m / (1 - sin alpha_0) (the round that sets theta_f), ending on the root circle at
  theta_f. The sector is fixed on the bore arc and on its two radial cuts (they stand for the
  rest of the gear body).
* Crack: the paper's, from point c (loaded flank, pitch circle), straight, at angle alpha to the
  normal of the centreline towards the tip (tip q sin(alpha) closer to the centreline and
  q cos(alpha) higher, as in `gearlib.physics.crack`), depth q. A zero-width slit: the mesh is built
  with the crack line embedded, then its nodes (all but the tip) are duplicated and the elements
  on one side moved onto the copies.
* Contact of the crack faces: unilateral (the faces may open, never pass through each other),
  with Coulomb friction of coefficient mu (0: frictionless).
  The faces match node for node, so the contact is written at the node pairs of the two faces.
* Elasticity: plane stress with thickness L (the face width), quadratic triangles (P2). Plane
  stress because the potential-energy model it is checked against is a beam of modulus E and
  G = E / (2 (1 + nu)), i.e. plane stress; plane strain (E / (1 - nu^2)) would make every
  compliance about 9 % smaller for steel and so change the healthy comparison, not the ratio
  of cracked to healthy.
* Load: a unit force along the line of action (normal to the involute at the contact point d
  of path position s), spread uniformly over a patch of the flank of the Hertzian contact width
  2 b at the configuration's load (`hertz_half_width_m`). C(s) is the mean displacement of the
  patch along the force per unit force [m/N] (the work-conjugate displacement).

The crack's added compliance dC(s, q) = C(s, q) - C(s, 0) is the quantity to trust: the healthy
C(s, 0) is computed on the same mesh with the two crack faces tied node to node (which is the
uncracked body, to round-off), so the local indentation under the patch cancels.

Solution: K is factorised once per crack depth (scipy's SuperLU). The contact is condensed to
the crack-face node pairs: with B the matrix of the relative normal and tangential displacement
of the pairs, W = B K^-1 B^T and the gap of the open crack g0 = B K^-1 f, the contact forces p
minimise 1/2 p^T W p + g0^T p over p_n >= 0 and |p_t| <= mu p_n (the dual of the Signorini
problem with Tresca friction, solved by bounded least squares; Coulomb friction by a fixed point
on the normal forces; stuck faces by a shrinking set of tangentially tied pairs), and C = f^T K^-1 f + g0^T p. One factorisation serves every load position.
"""

from __future__ import annotations

import math
import time
from contextlib import contextmanager
from dataclasses import asdict, dataclass, replace
from typing import Any, Callable

import numpy as np
import pandas as pd
import scipy.linalg
import scipy.sparse.linalg
from scipy.optimize import lsq_linear
from threadpoolctl import threadpool_limits

from gearlib.physics.crack import pitch_crack
from gearlib.physics.geometry import MeshGeometry, ToothProfile, mesh_geometry
from gearlib.core.parameters import GearPair, ParameterError, check_integer, check_range


class FEMError(RuntimeError):
    """A stage of the finite-element computation (meshing, solution, contact) failed."""


@dataclass(frozen=True)
class FEMSettings:
    """Mesh and solver settings of the finite-element crack model (config section ``fem``).

    Attributes
    ----------
    teeth_each_side : int
        Healthy teeth on each side of the cracked tooth in the sector [-].
    size_far_m : float
        Element size far from the flank and the crack [m].
    size_flank_m : float
        Element size on the loaded flank of the cracked tooth (resolves the load patch) [m].
    size_crack_m : float
        Element size along the crack faces [m].
    size_crack_tip_m : float
        Element size at the crack tip [m].
    crack_face_friction : float or "stuck"
        Coulomb coefficient mu of the crack faces [-]; 0 frictionless; "stuck": faces that
        open freely but never slip where closed (infinite friction, `stuck_contact_forces`).
    path_samples : int
        Load positions spread evenly over the path of contact [-].
    mouth_samples : int
        Extra load positions within ``mouth_window_m`` of the pitch point, where the patch
        crosses the crack mouth [-].
    mouth_window_m : float
        Half-width of that window along the path [m].
    contact_iterations : int
        Largest number of fixed-point iterations of the friction problem [-].
    """

    teeth_each_side: int
    size_far_m: float
    size_flank_m: float
    size_crack_m: float
    size_crack_tip_m: float
    crack_face_friction: float | str
    path_samples: int
    mouth_samples: int
    mouth_window_m: float
    contact_iterations: int

    def __post_init__(self) -> None:
        check_integer("fem.teeth_each_side", self.teeth_each_side, 1, 4)
        for name in ("size_far_m", "size_flank_m", "size_crack_m", "size_crack_tip_m"):
            check_range(f"fem.{name}", getattr(self, name), 1e-7, 1e-2, unit="m")
        if self.crack_face_friction != "stuck":
            if isinstance(self.crack_face_friction, str):
                raise ParameterError(f"fem.crack_face_friction = {self.crack_face_friction!r}: a number in "
                                     "[0, 100] or 'stuck'")
            check_range("fem.crack_face_friction", self.crack_face_friction, 0.0, 100.0)
        check_integer("fem.path_samples", self.path_samples, 2, 2000)
        check_integer("fem.mouth_samples", self.mouth_samples, 0, 2000)
        check_range("fem.mouth_window_m", self.mouth_window_m, 0.0, 1e-2, unit="m")
        check_integer("fem.contact_iterations", self.contact_iterations, 1, 1000)

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> "FEMSettings":
        """Build from the ``fem`` section of a configuration."""
        return cls(**config["fem"])

    def scaled(self, factor: float) -> "FEMSettings":
        """The same settings with every element size multiplied by ``factor``."""
        sizes = {k: getattr(self, k) * factor for k in ("size_far_m", "size_flank_m", "size_crack_m", "size_crack_tip_m")}
        return replace(self, **sizes)


# ---- meshing ---------------------------------------------------------------------------------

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


# ---- elasticity and crack-face contact -------------------------------------------------------

class ElasticBody:
    """Plane-stress P2 model of a `SlitMesh`, fixed on some boundary curves, factorised once.

    Parameters
    ----------
    slit : SlitMesh
        The mesh.
    youngs_modulus_Pa, poisson_ratio : float
        E [Pa] and nu [-].
    thickness_m : float
        Out-of-plane thickness (the face width L) [m]; forces are then totals [N].
    fixed : list of str
        Names of the curves where the displacement is zero.

    Raises
    ------
    FEMError
        If the stiffness matrix cannot be factorised (stage "solution").
    """

    def __init__(self, slit: SlitMesh, youngs_modulus_Pa: float, poisson_ratio: float, thickness_m: float,
                 fixed: list[str]):
        from skfem import Basis, ElementTriP2, ElementVector, MeshTri1, asm
        from skfem.models.elasticity import linear_elasticity

        self.slit = slit
        self.mesh = MeshTri1(np.ascontiguousarray(slit.points), np.ascontiguousarray(slit.triangles))
        self.basis = Basis(self.mesh, ElementVector(ElementTriP2()))
        E, nu = youngs_modulus_Pa, poisson_ratio
        mu = E / (2.0 * (1.0 + nu))
        lam_plane_stress = E * nu / (1.0 - nu**2)
        K = asm(linear_elasticity(lam_plane_stress, mu), self.basis) * thickness_m
        fixed_dofs = np.unique(np.concatenate([self.curve_dofs(name) for name in fixed]))
        self.free = np.setdiff1d(np.arange(self.basis.N), fixed_dofs)
        try:
            self._lu = scipy.sparse.linalg.splu(K[self.free][:, self.free].tocsc())
        except RuntimeError as exc:
            raise FEMError(f"solution: the stiffness matrix is singular ({exc}); check the fixed curves") from exc
        self._free_index = np.full(self.basis.N, -1)
        self._free_index[self.free] = np.arange(len(self.free))
        self._facet_of = {tuple(f): k for k, f in enumerate(np.sort(self.mesh.facets, axis=0).T.tolist())}

    def curve_facets(self, name: str) -> np.ndarray:
        """Boundary facets with both nodes on the named curve."""
        nodes = self.slit.curves[name]
        bf = self.mesh.boundary_facets()
        on = np.isin(self.mesh.facets[:, bf], nodes).all(axis=0)
        return bf[on]

    def curve_dofs(self, name: str) -> np.ndarray:
        """All DOFs (vertices and edge midpoints) on the named curve's boundary facets."""
        return self.basis.get_dofs(self.curve_facets(name)).all()

    def edge_dofs(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """DOFs (2, n) of the midpoints of the edges (a_i, b_i)."""
        facets = [self._facet_of[(min(x, y), max(x, y))] for x, y in zip(a.tolist(), b.tolist())]
        return self.basis.facet_dofs[:, facets]

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Displacements on the free DOFs for loads ``rhs`` (free DOFs x columns) [m]."""
        u = self._lu.solve(np.asarray(rhs, dtype=float))
        if not np.all(np.isfinite(u)):
            raise FEMError("solution: the displacement is not finite")
        return u

    def free_rows(self, dofs: np.ndarray) -> np.ndarray:
        """Positions of ``dofs`` among the free DOFs (they must be free)."""
        rows = self._free_index[dofs]
        if np.any(rows < 0):
            raise FEMError("solution: a loaded or contact DOF is fixed")
        return rows

    def crack_pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """DOFs (2, n) of the minus and plus node of every crack-face pair (vertices, then midpoints)."""
        s = self.slit
        nd = self.basis.nodal_dofs
        ends_minus = np.append(s.crack_minus[1:], s.crack_tip)
        ends_plus = np.append(s.crack_plus[1:], s.crack_tip)
        minus = np.hstack([nd[:, s.crack_minus], self.edge_dofs(s.crack_minus, ends_minus)])
        plus = np.hstack([nd[:, s.crack_plus], self.edge_dofs(s.crack_plus, ends_plus)])
        return minus, plus

    def crack_operator(self) -> scipy.sparse.csr_matrix:
        """B (2 n x free DOFs): rows 0..n-1 the normal opening, n..2n-1 the tangential slip [m]."""
        minus, plus = self.crack_pairs()
        n = minus.shape[1]
        rows, cols, vals = [], [], []
        for block, direction in ((0, self.slit.crack_normal), (1, self.slit.crack_tangent)):
            for comp in (0, 1):
                r = block * n + np.arange(n)
                rows += [r, r]
                cols += [self.free_rows(plus[comp]), self.free_rows(minus[comp])]
                vals += [np.full(n, direction[comp]), np.full(n, -direction[comp])]
        return scipy.sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                                       shape=(2 * n, len(self.free)))


def _bounded_minimum(W: np.ndarray, g0: np.ndarray, idx: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """p minimising 1/2 p^T W p + g0^T p with only p[idx] nonzero, lo <= p[idx] <= hi (bounded least squares)."""
    R = scipy.linalg.cholesky(W[np.ix_(idx, idx)])
    b = -scipy.linalg.solve_triangular(R, g0[idx], trans="T")
    res = lsq_linear(R, b, bounds=(lo, hi), method="bvls", tol=1e-14)
    if not res.success:
        raise FEMError(f"contact: the bounded least-squares solve failed ({res.message})")
    p = np.zeros(len(g0))
    p[idx] = res.x
    return p


def contact_forces(W: np.ndarray, g0: np.ndarray, friction: float | str, iterations: int) -> np.ndarray:
    """Crack-face pair forces p = (p_n, p_t) [N] for the condensed problem.

    Minimises 1/2 p^T W p + g0^T p over p_n >= 0 (Signorini: the faces push, never pull) and
    |p_t| <= mu p_n (Coulomb), the bound taken from the previous iterate's p_n until the normal
    forces stop changing (Tresca fixed point). ``friction="stuck"``: `stuck_contact_forces`.

    Parameters
    ----------
    W : ndarray, shape (2n, 2n)
        B K^-1 B^T [m/N].
    g0 : ndarray, shape (2n,)
        Opening and slip of the free crack under the load [m].
    friction : float or "stuck"
        mu [-], or "stuck" for faces that never slip where they touch.
    iterations : int
        Largest number of fixed-point iterations.

    Raises
    ------
    FEMError
        If the friction fixed point does not converge (stage "contact").
    """
    if friction == "stuck":
        return stuck_contact_forces(W, g0)
    n = len(g0) // 2
    p = _bounded_minimum(W, g0, np.arange(n), np.zeros(n), np.full(n, np.inf))
    if friction == 0.0:
        return p
    for _ in range(iterations):
        # only touching pairs carry a tangential force (a relative floor keeps round-off out of the set)
        touching = np.flatnonzero(p[:n] > 1e-8 * max(p[:n].max(), 1e-300))
        bound = friction * p[touching]
        idx = np.concatenate([np.arange(n), n + touching])
        new = _bounded_minimum(W, g0, idx, np.concatenate([np.zeros(n), -bound]), np.concatenate([np.full(n, np.inf), bound]))
        if np.allclose(new, p, rtol=1e-9, atol=1e-9 * np.abs(new).max()):
            return new
        p = new
    raise FEMError(f"contact: the crack-face friction iteration did not converge in {iterations} iterations "
                   f"(fem.contact_iterations, friction {friction:g})")


def stuck_contact_forces(W: np.ndarray, g0: np.ndarray) -> np.ndarray:
    """Crack-face pair forces p = (p_n, p_t) [N] for faces that open freely but never slip where closed.

    The limit of infinite friction: on the tied set T the slip is zero (p_t free), off it p_t = 0;
    everywhere p_n >= 0 with the gap g_n = (g0 + W p)_n >= 0 (Signorini). T starts as every pair
    (a convex problem whose tie also holds faces that open) and drops, one pass after another,
    the pairs that opened, until every tied pair is closed. T only shrinks, so this ends within
    n passes (an active set that also re-admits pairs can cycle: at the edge of a contact zone
    a pair may open when tied and close when free). A pair dropped earlier may close again and
    then slip, untied: where the load straddles the crack mouth up to a fifth of the pairs end
    so (36 of 184 on the default mesh at q = 1.1 mm, README), and there the faces are stuck only
    approximately.

    Parameters
    ----------
    W : ndarray, shape (2n, 2n)
        B K^-1 B^T [m/N].
    g0 : ndarray, shape (2n,)
        Opening and slip of the free crack under the load [m].
    """
    n = len(g0) // 2
    closed_floor = 1e-9 * max(np.abs(g0).max(), 1e-300)  # a gap below this is round-off: closed
    tied = np.arange(n)
    while True:
        idx = np.concatenate([np.arange(n), n + tied])
        p = _bounded_minimum(W, g0, idx, np.concatenate([np.zeros(n), np.full(len(tied), -np.inf)]),
                             np.full(len(idx), np.inf))
        still_closed = tied[(g0 + W @ p)[tied] <= closed_floor]
        if len(still_closed) == len(tied):
            return p
        tied = still_closed


def compliances(body: ElasticBody, loads: np.ndarray, friction: float | str, iterations: int) -> dict[str, np.ndarray]:
    """Compliance of each load vector with a contacting crack and with the crack tied [m/N].

    Parameters
    ----------
    body : ElasticBody
        The model.
    loads : ndarray, shape (free DOFs, k)
        Load vectors of unit total force [N].
    friction, iterations : float or "stuck", int
        Crack-face friction and fixed-point limit (`contact_forces`).

    Returns
    -------
    dict
        ``cracked`` C(s, q), ``tied`` C(s, 0) on the same mesh, ``open`` C with the faces
        free to interpenetrate (no contact), each shape (k,) [m/N].
    """
    with threadpool_limits(1):  # small dense solves: BLAS threads only contend on a shared machine
        return _compliances(body, loads, friction, iterations)


def _compliances(body, loads, friction, iterations):
    u0 = body.solve(loads)
    c_open = np.einsum("ik,ik->k", loads, u0)
    if body.slit.crack_minus.size == 0:
        return {"cracked": c_open, "tied": c_open, "open": c_open}
    B = body.crack_operator()
    W = B @ body.solve(B.T.toarray())
    W = 0.5 * (W + W.T)
    g0 = B @ u0
    tied = c_open - np.einsum("ik,ik->k", g0, np.linalg.solve(W, g0))
    cracked = np.array([c_open[k] + g0[:, k] @ contact_forces(W, g0[:, k], friction, iterations)
                        for k in range(loads.shape[1])])
    return {"cracked": cracked, "tied": tied, "open": c_open}


def patch_load(body: ElasticBody, curve: str, arc_m: Callable[[np.ndarray], np.ndarray], start_m: float, end_m: float,
               direction: np.ndarray) -> np.ndarray:
    """Load vector (free DOFs) of a unit force along ``direction`` spread evenly over a boundary patch.

    Parameters
    ----------
    body : ElasticBody
        The model.
    curve : str
        Boundary curve that holds the patch.
    arc_m : callable
        Arc-length coordinate [m] along the curve of points (2, n) [m].
    start_m, end_m : float
        The patch as an interval of that coordinate [m].
    direction : ndarray, shape (2,)
        Unit direction of the force.
    """
    facets = body.curve_facets(curve)
    ends = body.mesh.facets[:, facets]
    a, b = arc_m(body.mesh.p[:, ends[0]]), arc_m(body.mesh.p[:, ends[1]])
    lo, hi = np.maximum(np.minimum(a, b), start_m), np.minimum(np.maximum(a, b), end_m)
    keep = hi > lo
    if not np.any(keep):
        raise FEMError("solution: the load patch does not lie on the loaded flank")
    x, w = np.polynomial.legendre.leggauss(4)
    f = np.zeros(body.basis.N)
    for k in np.flatnonzero(keep):
        ell = 0.5 * (hi[k] - lo[k]) * (x + 1.0) + lo[k]
        t = (ell - a[k]) / (b[k] - a[k])  # local coordinate from end 0 to end 1
        shape = np.stack([(1 - t) * (1 - 2 * t), t * (2 * t - 1), 4 * t * (1 - t)])
        weights = shape @ w * 0.5 * (hi[k] - lo[k]) / (end_m - start_m)
        nodes = body.basis.nodal_dofs[:, ends[:, k]]
        mid = body.basis.facet_dofs[:, facets[k]]
        for dof_pair, wt in zip((nodes[:, 0], nodes[:, 1], mid), weights):
            f[dof_pair] += wt * direction
    total = f[body.basis.nodal_dofs].sum(axis=1) + f[body.basis.facet_dofs].sum(axis=1)
    if not np.isclose(np.linalg.norm(total), 1.0, rtol=1e-9):
        raise FEMError("solution: the load patch runs off the loaded flank")
    return f[body.free]


# ---- the pinion sector ------------------------------------------------------------------------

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
    m, a0, rp = gears.module_m, gears.pressure_angle_rad, profile.pitch_radius_m
    dedendum = gears.dedendum_coefficient * m
    rho = (gears.dedendum_coefficient - gears.addendum_coefficient) * m / (1.0 - math.sin(a0))
    xc = math.pi * m / 4 + (dedendum - rho) * math.tan(a0) + rho / math.cos(a0)
    yc = rp - dedendum + rho
    phi = np.linspace(xc / rp, (xc + (dedendum - rho) / math.tan(a0)) / rp, n)
    cx, cy = xc - rp * phi, np.full_like(phi, yc)
    dist = np.hypot(cx, cy - rp)
    px, py = cx + rho * cx / dist, cy + rho * (cy - rp) / dist
    # into the gear's frame: rotate back by the roll angle
    return np.stack([px * np.cos(phi) + py * np.sin(phi), -px * np.sin(phi) + py * np.cos(phi)])


def form_radius_m(profile: ToothProfile, gears: GearPair) -> float:
    """Radius where the fillet meets the involute (the form circle) [m]."""
    return float(np.hypot(*fillet_points(profile, gears, 2)[:, -1]))


def _rotate(xy: np.ndarray, angle_rad: float) -> np.ndarray:
    """Rotate points clockwise by ``angle_rad`` (towards +x from the +y axis)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.stack([c * xy[0] + s * xy[1], -s * xy[0] + c * xy[1]])


def _sector_outline(profile: ToothProfile, gears: GearPair, bore_radius_m: float, teeth_each_side: int,
                    flank_points: int = 40) -> list[tuple[str, np.ndarray, str]]:
    """The sector's boundary as a closed chain of (kind, points, name), kind "line", "arc" or "spline".

    Counter-clockwise from the bore at the right cut; each entry gives the points after the
    chain's current end (for an arc only its end; arcs are centred on the gear centre). The
    cracked tooth (k = 0) has its right (loaded) involute in two pieces meeting at c, named
    "flank_below_c" and "flank_above_c".
    """
    z = profile.teeth
    pitch = 2.0 * math.pi / z
    fillet = fillet_points(profile, gears)
    a_form = float(profile.alpha_at_radius(np.hypot(*fillet[:, -1])))
    a_c = float(profile.alpha_at_radius(profile.pitch_radius_m))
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
        chain.append(("spline", right_fillet[:, 1:], "fillet"))
        if k == 0:
            chain.append(("spline", rot(involute(lower))[:, 1:], "flank_below_c"))
            chain.append(("spline", rot(involute(upper))[:, 1:], "flank_above_c"))
        else:
            chain.append(("spline", rot(involute(whole))[:, 1:], "flank"))
        left_involute = rot(mirror * involute(whole[::-1]))
        chain.append(("arc", left_involute[:, :1], "tip"))
        chain.append(("spline", left_involute[:, 1:], "flank"))
        chain.append(("spline", rot(mirror * fillet[:, ::-1])[:, 1:], "fillet"))
    chain.append(("arc", polar(rf, -phi_cut), "root"))
    chain.append(("line", polar(bore_radius_m, -phi_cut), "cut"))
    chain.append(("arc", polar(bore_radius_m, phi_cut), "bore"))
    return chain


def _chain_builder(chain, start_xy: np.ndarray, crack_tip_xy: np.ndarray | None, mouth_after: str):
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


def hertz_half_width_m(gears: GearPair, geometry: MeshGeometry, path_m, force_N: float) -> np.ndarray:
    """Half-width b of the Hertzian contact band of two steel cylinders [m].

    b = sqrt(4 F R / (pi L E*)), with R = rho_1 rho_2 / (rho_1 + rho_2) from the involute radii
    of curvature rho_1 = s and rho_2 = T1T2 - s, 1/E* = 2 (1 - nu^2) / E and F [N] the force.
    """
    s = np.asarray(path_m, dtype=float)
    r = s * (geometry.line_of_action_m - s) / geometry.line_of_action_m
    e_star = gears.youngs_modulus_Pa / (2.0 * (1.0 - gears.poisson_ratio**2))
    return np.sqrt(4.0 * force_N * r / (math.pi * gears.tooth_width_m * e_star))


def path_samples_m(geometry: MeshGeometry, settings: FEMSettings) -> np.ndarray:
    """Load positions s [m]: even over the path, denser within the window around the pitch point."""
    s = np.linspace(geometry.path_start_m, geometry.path_end_m, settings.path_samples)
    if settings.mouth_samples:
        lo = max(geometry.path_start_m, geometry.pitch_point_m - settings.mouth_window_m)
        hi = min(geometry.path_end_m, geometry.pitch_point_m + settings.mouth_window_m)
        s = np.union1d(s, np.linspace(lo, hi, settings.mouth_samples))
    return s


def pinion_body(gears: GearPair, crack_depth_m: float, crack_angle_rad: float, bore_radius_m: float,
                settings: FEMSettings) -> ElasticBody:
    """Mesh and factorise the pinion sector with a crack of depth q (0: the healthy sector).

    Raises
    ------
    ParameterError
        For a crack the tooth cannot hold (`gearlib.physics.crack.pitch_crack`) or a bore outside the root.
    FEMError
        If gmsh fails (stage "meshing") or K cannot be factorised ("solution").
    """
    geo = mesh_geometry(gears)
    profile = geo.pinion
    crack = pitch_crack(profile, crack_depth_m, crack_angle_rad)
    check_range("stiffness.bore_radius_pinion_m", bore_radius_m, 0.0, 0.9 * profile.root_radius_m,
                low_open=True, unit="m")
    chain = _sector_outline(profile, gears, bore_radius_m, settings.teeth_each_side)
    phi_cut = (settings.teeth_each_side + 0.5) * 2.0 * math.pi / profile.teeth
    start = np.array([[bore_radius_m * math.sin(phi_cut)], [bore_radius_m * math.cos(phi_cut)]])
    tip_xy = None
    if crack.depth_m > 0.0:
        c = np.array([crack.h_c_m, float(profile.y_m(crack.alpha_c_rad))])
        tip_xy = c + crack.depth_m * np.array([-math.sin(crack.angle_rad), math.cos(crack.angle_rad)])
    build = _chain_builder(chain, start, tip_xy, "flank_below_c")
    refinements = [("flank_below_c", settings.size_flank_m, 0.5e-3), ("flank_above_c", settings.size_flank_m, 0.5e-3)]
    if tip_xy is not None:
        refinements += [("crack", settings.size_crack_m, 0.3e-3), ("crack_tip", settings.size_crack_tip_m, 0.1e-3)]
    slit = mesh_with_slit(build, settings.size_far_m, refinements)
    slit.curves["loaded_flank"] = np.union1d(slit.curves["flank_below_c"], slit.curves["flank_above_c"])
    slit.curves["fixed"] = np.union1d(slit.curves["bore"], slit.curves["cut"])
    return ElasticBody(slit, gears.youngs_modulus_Pa, gears.poisson_ratio, gears.tooth_width_m, ["fixed"])


def flank_loads(body: ElasticBody, gears: GearPair, path_m: np.ndarray, half_width_m: np.ndarray) -> np.ndarray:
    """Unit-force patch loads (free DOFs x positions) on the cracked tooth's loaded flank.

    The patch is centred on the contact point of path position s (involute arc length from the
    base circle l = s^2 / (2 r_b)), 2 b wide, clipped to the involute (form circle to tip), and
    pushes along the line of action into the tooth, (-cos alpha_d, -sin alpha_d).
    """
    geo = mesh_geometry(gears)
    prof = geo.pinion
    rb = prof.base_radius_m

    def arc(xy):
        return (np.sum(xy**2, axis=0) - rb**2) / (2.0 * rb)

    lo_lim = (form_radius_m(prof, gears) ** 2 - rb**2) / (2.0 * rb)
    hi_lim = (prof.tip_radius_m**2 - rb**2) / (2.0 * rb)
    loads = []
    for s, b in zip(path_m, half_width_m):
        centre = s**2 / (2.0 * rb)
        lo, hi = max(centre - b, lo_lim), min(centre + b, hi_lim)
        a_d = float(geo.pinion_alpha(s))
        loads.append(patch_load(body, "loaded_flank", arc, lo, hi, np.array([-math.cos(a_d), -math.sin(a_d)])))
    return np.stack(loads, axis=1)


def crack_compliance(gears: GearPair, crack_depth_m: float, crack_angle_rad: float, bore_radius_m: float,
                     torque_Nm: float, settings: FEMSettings, path_m: np.ndarray | None = None) -> pd.DataFrame:
    """Compliance of the pinion tooth along the path of contact, healthy and cracked, by FE.

    Parameters
    ----------
    gears : GearPair
        Geometry, material and the face width L (the plane-stress thickness).
    crack_depth_m, crack_angle_rad : float
        q [m] (> 0) and alpha [rad] of the pitch-circle crack.
    bore_radius_m : float
        Bore radius r_int of the pinion, where the sector is fixed [m].
    torque_Nm : float
        Input torque T_p [N m]: sets the Hertzian width of the load patch (force T_p / r_b1).
    settings : FEMSettings
        Mesh and solver settings.
    path_m : ndarray, optional
        Load positions s [m]; by default `path_samples_m`.

    Returns
    -------
    DataFrame
        ``path_m`` (s [m]), ``patch_half_width_m`` (b [m]), ``healthy_compliance_m_per_N``
        (C(s, 0), faces tied), ``cracked_compliance_m_per_N`` (C(s, q)),
        ``added_compliance_m_per_N`` (dC = C(s, q) - C(s, 0)); ``attrs`` hold the mesh size,
        the crack-face pair count and the wall times [s].
    """
    t0 = time.perf_counter()
    body = pinion_body(gears, crack_depth_m, crack_angle_rad, bore_radius_m, settings)
    t_mesh = time.perf_counter() - t0
    geo = mesh_geometry(gears)
    s = path_samples_m(geo, settings) if path_m is None else np.asarray(path_m, dtype=float)
    b = hertz_half_width_m(gears, geo, s, torque_Nm / geo.pinion.base_radius_m)
    c = compliances(body, flank_loads(body, gears, s, b), settings.crack_face_friction, settings.contact_iterations)
    dc = c["cracked"] - c["tied"]
    if not np.all(np.isfinite(dc)):
        raise FEMError("solution: the added compliance is not finite")
    df = pd.DataFrame({
        "path_m": s,
        "patch_half_width_m": b,
        "healthy_compliance_m_per_N": c["tied"],
        "cracked_compliance_m_per_N": c["cracked"],
        "added_compliance_m_per_N": dc,
    })
    df.attrs.update({
        "nodes": int(body.mesh.p.shape[1]),
        "triangles": int(body.mesh.t.shape[1]),
        "dofs": int(body.basis.N),
        "crack_face_pairs": int(len(body.slit.crack_minus) * 2),
        "mesh_and_factorisation_s": t_mesh,
        "total_s": time.perf_counter() - t0,
    })
    return df


# ---- from a configuration: the cached table of dC along the path ------------------------------

ADDED_COMPLIANCE_UNITS = {
    "path_m": "m",
    "patch_half_width_m": "m",
    "healthy_compliance_m_per_N": "m/N",
    "cracked_compliance_m_per_N": "m/N",
    "added_compliance_m_per_N": "m/N",
}


def added_compliance_from_config(config: dict[str, Any], crack_depth_m: float,
                                 settings: FEMSettings | None = None) -> tuple[pd.DataFrame, dict[str, Any]]:
    """FE compliance of the pinion tooth along the path for crack depth q, from a configuration.

    Uses the gear pair, ``crack.angle_deg``, ``stiffness.bore_radius_pinion_m``, the torque
    ``operating_point.input_torque_Nm`` (Hertzian patch width) and the ``fem`` section (or
    ``settings``). q = 0 gives dC = 0 at the same positions without meshing.

    Returns
    -------
    (DataFrame, dict)
        The `crack_compliance` table and its metadata (every mesh and solver setting).
    """
    gears = GearPair.from_config(config)
    settings = settings or FEMSettings.from_config(config)
    angle = math.radians(check_range("crack.angle_deg", config["crack"]["angle_deg"], 0.0, 90.0,
                                     low_open=True, unit="deg"))
    q = check_range("crack_depth_m", crack_depth_m, 0.0, None, unit="m")
    bore = config["stiffness"]["bore_radius_pinion_m"]
    torque = config["operating_point"]["input_torque_Nm"]
    metadata = {
        "crack_depth_m": q,
        "crack_angle_deg": math.degrees(angle),
        "bore_radius_pinion_m": bore,
        "input_torque_Nm": torque,
        "fem_settings": asdict(settings),
        "model": "plane stress, P2 triangles (scikit-fem), gmsh mesh, slit crack with unilateral Coulomb contact",
        "gear_pair": asdict(gears),
    }
    if q == 0.0:
        geo = mesh_geometry(gears)
        s = path_samples_m(geo, settings)
        zeros = np.zeros_like(s)
        df = pd.DataFrame({"path_m": s, "patch_half_width_m": hertz_half_width_m(gears, geo, s, torque / geo.pinion.base_radius_m),
                           "healthy_compliance_m_per_N": np.full_like(s, np.nan),
                           "cracked_compliance_m_per_N": np.full_like(s, np.nan), "added_compliance_m_per_N": zeros})
        return df, metadata
    df = crack_compliance(gears, q, angle, bore, torque, settings)
    metadata.update({k: df.attrs[k] for k in ("nodes", "triangles", "dofs", "crack_face_pairs")})
    return df, metadata


def added_compliance_interpolant(table: pd.DataFrame) -> Callable[[np.ndarray], np.ndarray]:
    """dC(s) [m/N] by linear interpolation of a `crack_compliance` table in s [m].

    Raises
    ------
    ParameterError
        If asked outside the table's path range (more than 1 nm beyond its ends).
    """
    s = table["path_m"].to_numpy()
    dc = table["added_compliance_m_per_N"].to_numpy()

    def dC(path_m):
        path_m = np.asarray(path_m, dtype=float)
        if path_m.min() < s[0] - 1e-9 or path_m.max() > s[-1] + 1e-9:
            raise ParameterError(f"path positions [{path_m.min():.6g}, {path_m.max():.6g}] m lie outside the FE "
                                 f"table's [{s[0]:.6g}, {s[-1]:.6g}] m: recompute it for this gear pair")
        return np.interp(path_m, s, dc)

    return dC


def pem_fem_comparison(config: dict[str, Any], fe_tables: dict[float, pd.DataFrame]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The crack's effect by the potential-energy model (both g readings) and by FE, side by side.

    Parameters
    ----------
    config : dict
        A merged configuration.
    fe_tables : dict
        Crack depth q [m] -> its `crack_compliance` table.

    Returns
    -------
    (summary, curves) : tuple of DataFrame
        ``summary``: one row per depth and model (``pem:half_thickness``, ``pem:crack_tip``,
        ``fem``): the largest single-pair stiffness drop [%] and where (s - s_pitch [mm]), the
        largest mesh stiffness drop over a revolution [%] and where (pinion angle from the
        cracked tooth's entry [deg]). ``curves``: dC(s) [m/N] of each model at the FE positions
        s [m] (also as s - s_pitch [mm]).
    """
    from gearlib.physics.mesh_stiffness import StiffnessModel, mesh_stiffness_revolution, single_pair_stiffness

    gears = GearPair.from_config(config)
    geo = mesh_geometry(gears)
    angle = math.radians(config["crack"]["angle_deg"])
    n_rev = config["stiffness"]["positions_per_revolution"]
    base = StiffnessModel.from_config(config)
    healthy_rev = mesh_stiffness_revolution(gears, 0.0, angle, n_rev, model=base)["mesh_stiffness_N_per_m"].to_numpy()
    rows, curves = [], []
    fine_s = np.linspace(geo.path_start_m, geo.path_end_m, 2001)
    k_healthy_fine = single_pair_stiffness(gears, fine_s, None, base, geo)["pair_N_per_m"]
    for q, table in sorted(fe_tables.items()):
        s = table["path_m"].to_numpy()
        k_h = single_pair_stiffness(gears, s, None, base, geo)["pair_N_per_m"]
        models = {}
        for reading in ("half_thickness", "crack_tip"):
            model = replace(base, g_reading=reading)
            crack = pitch_crack(geo.pinion, q, angle, reading)
            k_c = single_pair_stiffness(gears, s, crack, model, geo)["pair_N_per_m"]
            k_c_fine = single_pair_stiffness(gears, fine_s, crack, model, geo)["pair_N_per_m"]
            rev = mesh_stiffness_revolution(gears, q, angle, n_rev, model=model)
            models[f"pem:{reading}"] = (1 / k_c - 1 / k_h, k_c_fine, rev)
        dC = added_compliance_interpolant(table)
        rev = mesh_stiffness_revolution(gears, q, angle, n_rev, model=base, added_compliance=dC)
        models["fem"] = (table["added_compliance_m_per_N"].to_numpy(), 1 / (1 / k_healthy_fine + dC(fine_s)), rev)
        for name, (dc, k_c_fine, rev) in models.items():
            pair_drop = 1.0 - k_c_fine / k_healthy_fine
            mesh_drop = 1.0 - rev["mesh_stiffness_N_per_m"].to_numpy() / healthy_rev
            i, j = int(np.argmax(pair_drop)), int(np.argmax(mesh_drop))
            rows.append({
                "crack_depth_mm": q * 1e3,
                "model": name,
                "max_pair_drop_pct": 100.0 * pair_drop[i],
                "max_pair_drop_at_s_minus_pitch_mm": (fine_s[i] - geo.pitch_point_m) * 1e3,
                "max_mesh_drop_pct": 100.0 * mesh_drop[j],
                "max_mesh_drop_at_deg": math.degrees(rev["pinion_angle_rad"].iloc[j]),
            })
            curves.append(pd.DataFrame({"crack_depth_mm": q * 1e3, "model": name, "path_m": s,
                                        "s_minus_pitch_mm": (s - geo.pitch_point_m) * 1e3,
                                        "added_compliance_m_per_N": dc}))
    return pd.DataFrame(rows), pd.concat(curves, ignore_index=True)
