"""Plane-stress elasticity of a slit mesh and the contact of its crack faces (scikit-fem, scipy).

`ElasticBody` assembles P2 plane-stress stiffness on a `gearlib.physics.fem.mesh.SlitMesh` and
factorises it once (scipy's SuperLU). The contact is condensed to the crack-face node pairs
(`contact_forces`, `stuck_contact_forces`); `compliances` gives the compliance of each load
vector with contacting, tied and free crack faces; `patch_load` spreads a unit force over a
boundary patch.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import scipy.linalg
import scipy.sparse.linalg
from scipy.optimize import lsq_linear
from threadpoolctl import threadpool_limits

from gearlib.physics.fem.mesh import SlitMesh
from gearlib.physics.fem.settings import FEMError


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
