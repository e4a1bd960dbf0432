"""2D boundary-element method for Laplace's equation on a polygon.

Straight elements with linear shape functions, collocation at the nodes, and the boundary
integral equation (n outward, G = -ln(r) / (2 pi))

    c(P) phi(P) + int phi dG/dn dS = int G dphi/dn dS.

Both integrals have closed forms over a straight element for linear shape functions, so the
element that holds the collocation node and its near neighbours need no special quadrature.
The free term c(P) (corner angles included) comes from the constant-potential identity.

Vocabulary: a *slot* is a node of one side of the polygon, carrying its own normal derivative
q; a *point* is a distinct location carrying one potential phi. Corners are double nodes: two
slots (one per side, distinct normals) at one point (Grilli & Svendsen 1990).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
from scipy.linalg import lu_factor, lu_solve


@dataclass(frozen=True)
class Topology:
    """Connectivity of a boundary mesh, fixed while the nodes move.

    Attributes:
        elem_a, elem_b: slot indices of each element's start and end node, shape (E,).
            The boundary is traversed counter-clockwise (liquid on the left), so the outward
            normal is the element tangent turned clockwise.
        slot_point: the point that each slot sits on, shape (S,).
        n_points: number of distinct points M.
    """

    elem_a: np.ndarray
    elem_b: np.ndarray
    slot_point: np.ndarray
    n_points: int

    def __post_init__(self) -> None:
        # For each point, the first slot on it; the remaining slots are corner duplicates.
        first = np.full(self.n_points, -1)
        for s in range(self.slot_point.size - 1, -1, -1):
            first[self.slot_point[s]] = s
        dup = np.setdiff1d(np.arange(self.slot_point.size), first)
        object.__setattr__(self, "primary_slot", first)
        object.__setattr__(self, "duplicate_slot", dup)
        object.__setattr__(self, "duplicate_point", self.slot_point[dup])


TINY = 1e-300  # added to r^2 so that log(r^2) stays finite where a node meets the point


@numba.njit(cache=True, fastmath=True)
def pair_geometry(px, pz, dx, dz, r2):  # pragma: no cover - compiled
    """For each pair j > i of the points (M,), packed row by row (k = j (j - 1) / 2 + i):
    dx = x_j - x_i, dz = z_j - z_i and r2 = dx^2 + dz^2, the vector from point i to point
    j. The pair (i, j) has the same distance and the opposite vector: only half are needed."""
    k = 0
    for j in range(px.size):
        xj = px[j]
        zj = pz[j]
        for i in range(j):
            a = xj - px[i]
            b = zj - pz[i]
            dx[k] = a
            dz[k] = b
            r2[k] = a * a + b * b
            k += 1


@numba.njit(cache=True, fastmath=True)
def unpack_pairs(log_p, theta_p, log_r2, theta):  # pragma: no cover - compiled
    """log_r2[j, i] = ln(r^2) and theta[j, i] = the angle of the vector from point i to
    point j, (M, M), from the packed pairs j > i: symmetric, and the angle turned by pi
    the other way; ln(TINY) and 0 on the diagonal (a node seen from its own point)."""
    m = log_r2.shape[0]
    k = 0
    log_tiny = np.log(TINY)
    for j in range(m):
        for i in range(j):
            lg = log_p[k]
            th = theta_p[k]
            log_r2[j, i] = lg
            log_r2[i, j] = lg
            theta[j, i] = th
            theta[i, j] = th - np.pi if th > 0.0 else th + np.pi
            k += 1
        log_r2[j, j] = log_tiny
        theta[j, j] = 0.0


@numba.njit(cache=True, fastmath=True)
def layer_integrals(px, pz, log_r2, theta, slot_point, elem_a, elem_b, gt, kt
                    ):  # pragma: no cover - compiled
    """Element integrals accumulated into gt (S, M) per slot and kt (M, M) per point, both
    transposed (gt[s, i] = G[i, s]), with the free term on kt's diagonal.

    For a collocation point P and a straight element A -> B of length l, with s the
    abscissa of P along the element from A and d its signed distance (positive outside),
    u = sigma - s and r^2 = u^2 + d^2:
        int ln r dsigma        = [u ln(r^2)/2 - u + d atan(u/d)]
        int u ln r du          = [(r^2 ln(r^2) - u^2)/4]
        int d / r^2 du         = atan(u/d)        (the angle the element subtends at P)
        int u d / r^2 du       = d ln(r^2)/2
    ln(r^2) and the angle of each node seen from each point (``log_r2``, ``theta``: (M, M),
    node first) are shared by the node's two elements: the subtended angle is the
    difference of its ends' angles, taken in (-pi, pi], and 0 where P is an end (P never
    lies inside an element). The inner loop runs over points so that it vectorises.
    """
    m = px.size
    gt[:, :] = 0.0
    kt[:, :] = 0.0
    c = 1.0 / (2.0 * np.pi)
    two_pi = 2.0 * np.pi
    for e in range(elem_a.size):
        a = elem_a[e]
        b = elem_b[e]
        pa = slot_point[a]
        pb = slot_point[b]
        ax = px[pa]
        az = pz[pa]
        dx = px[pb] - ax
        dz = pz[pb] - az
        length = np.sqrt(dx * dx + dz * dz)
        inv = 1.0 / length
        tx = dx * inv
        tz = dz * inv
        la, lb, ta, tb = log_r2[pa], log_r2[pb], theta[pa], theta[pb]
        ga, gb, ka, kb = gt[a], gt[b], kt[pa], kt[pb]
        for i in range(m):
            qx = px[i] - ax
            qz = pz[i] - az
            s = qx * tx + qz * tz
            d = qx * tz - qz * tx
            u2 = length - s
            d2 = d * d
            r1 = s * s + d2
            r2 = u2 * u2 + d2
            l1 = la[i]
            l2 = lb[i]
            j0 = ta[i] - tb[i]
            j0 = j0 - two_pi if j0 > np.pi else j0
            j0 = j0 + two_pi if j0 < -np.pi else j0
            j0 = 0.0 if r1 * r2 == 0.0 else j0
            i0 = 0.5 * (u2 * l2 + s * l1) - length + d * j0
            i1 = 0.25 * (r2 * l2 - r1 * l1 - u2 * u2 + s * s)
            g_b = -c * (i1 + s * i0) * inv
            gb[i] += g_b
            ga[i] += -c * i0 - g_b
            h_b = c * (0.5 * d * (l2 - l1) + s * j0) * inv
            kb[i] += h_b
            ka[i] += c * j0 - h_b
    # free term: a uniform potential has no flux, so each row of K sums to zero
    total = np.zeros(m)
    for j in range(m):
        total += kt[j]
    for i in range(m):
        kt[i, i] -= total[i]


class LayerWork:
    """Buffers for :func:`layers` on M points and S slots, reused from stage to stage."""

    def __init__(self, n_points: int, n_slots: int):
        m = n_points
        pairs = m * (m - 1) // 2
        self.dx, self.dz, self.r2 = np.empty(pairs), np.empty(pairs), np.empty(pairs)
        self.log_r2, self.theta = np.empty((m, m)), np.empty((m, m))
        self.gt, self.kt = np.empty((n_slots, m)), np.empty((m, m))


def layers(topo: Topology, px: np.ndarray, pz: np.ndarray, work: LayerWork | None = None
           ) -> tuple[np.ndarray, np.ndarray]:
    """(gt, kt): the single layer G (M, S) and the double layer K (M, M), transposed
    (C-ordered gt[s, i] = G[i, s], so gt.T is G in Fortran order), for points at
    (``px``, ``pz``) (M,), the slots at their points.

    The logarithms and angles go through numpy's vectorised ufuncs (several times faster
    than scalar calls in compiled loops), once per pair of points; the buffers of ``work``
    are overwritten.
    """
    w = work or LayerWork(topo.n_points, topo.slot_point.size)
    pair_geometry(px, pz, w.dx, w.dz, w.r2)
    np.log(w.r2, out=w.r2)
    np.arctan2(w.dz, w.dx, out=w.dz)
    unpack_pairs(w.r2, w.dz, w.log_r2, w.theta)
    layer_integrals(px, pz, w.log_r2, w.theta, topo.slot_point, topo.elem_a, topo.elem_b,
                    w.gt, w.kt)
    return w.gt, w.kt


@dataclass
class Influence:
    """Assembled influence matrices of one boundary configuration.

    Attributes:
        g: single-layer matrix, shape (M, S): equation at point i, q at slot j.
        k: double-layer matrix with the free term on its diagonal, shape (M, M); its rows
            sum to zero (a uniform potential has no flux).
    """

    g: np.ndarray
    k: np.ndarray


def assemble(topo: Topology, slot_xy: np.ndarray, point_xy: np.ndarray) -> Influence:
    """Assemble G and K for nodes at ``slot_xy`` (S, 2), collocated at their points
    ``point_xy`` (M, 2) (each slot sits on its point: ``slot_xy = point_xy[slot_point]``)."""
    px = np.ascontiguousarray(point_xy[:, 0], dtype=float)
    pz = np.ascontiguousarray(point_xy[:, 1], dtype=float)
    if not np.array_equal(np.asarray(slot_xy, float), point_xy[topo.slot_point]):
        raise ValueError("assemble: every slot must sit on its point (slot_xy = "
                         "point_xy[topology.slot_point])")
    gt, kt = layers(topo, px, pz)
    return Influence(g=np.ascontiguousarray(gt.T), k=np.ascontiguousarray(kt.T))


class MixedProblem:
    """phi given at ``dirichlet_points``, dphi/dn at every other slot: one LU, many solves.

    The unknowns are q at the Dirichlet points' slots that are not Neumann (``dirichlet_slots``,
    one per Dirichlet point) and phi at the remaining points. At a Dirichlet-Neumann corner,
    phi is known (continuity) and the Neumann slot's q is data.
    """

    def __init__(self, infl: Influence, dirichlet_points: np.ndarray, dirichlet_slots: np.ndarray,
                 neumann_slots: np.ndarray, free_points: np.ndarray):
        self.ds = dirichlet_slots
        # the right-hand side's operators, taken once for the several solves of a stage
        self._g_n = infl.g[:, neumann_slots]
        self._k_d = infl.k[:, dirichlet_points]
        a = np.hstack([-infl.g[:, dirichlet_slots], infl.k[:, free_points]])
        self.lu = lu_factor(a, check_finite=False)

    def solve(self, phi_d: np.ndarray, q_n: np.ndarray):
        """Solve for one or several load cases.

        Args:
            phi_d: phi at the Dirichlet points, shape (D,) or (D, C).
            q_n: q at the Neumann slots, shape (S - D,) or (S - D, C).

        Returns:
            (q_d, phi_f): q at the Dirichlet slots, shape (D[, C]), and phi at the free
            points, shape (M - D[, C]).
        """
        rhs = self._g_n @ q_n - self._k_d @ phi_d
        x = lu_solve(self.lu, rhs, check_finite=False)
        nd = self.ds.size
        return x[:nd], x[nd:]
