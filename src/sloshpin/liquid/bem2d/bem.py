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


@numba.njit(cache=True, fastmath=True)
def _integrals(px, pz, slot_xy, elem_a, elem_b, n_slots):  # pragma: no cover - compiled
    """Element integrals accumulated per slot, transposed: (S, M) single and double layer.

    For a collocation point P and a straight element A -> B of length l, with s the
    abscissa of P along the element from A and d its signed distance (positive outside),
    u = sigma - s and r^2 = u^2 + d^2:
        int ln r dsigma        = [u ln(r^2)/2 - u + d atan(u/d)]
        int u ln r du          = [(r^2 ln(r^2) - u^2)/4]
        int d / r^2 du         = atan(u/d)        (the angle the element subtends at P)
        int u d / r^2 du       = d ln(r^2)/2
    The inner loop runs over points so that it vectorises.
    """
    m = px.size
    gt = np.zeros((n_slots, m))
    ht = np.zeros((n_slots, m))
    c = 1.0 / (2.0 * np.pi)
    for e in range(elem_a.size):
        a = elem_a[e]
        b = elem_b[e]
        ax = slot_xy[a, 0]
        az = slot_xy[a, 1]
        dx = slot_xy[b, 0] - ax
        dz = slot_xy[b, 1] - az
        length = np.sqrt(dx * dx + dz * dz)
        inv = 1.0 / length
        tx = dx * inv
        tz = dz * inv
        ga, gb, ha, hb = gt[a], gt[b], ht[a], ht[b]
        for i in range(m):
            qx = px[i] - ax
            qz = pz[i] - az
            s = qx * tx + qz * tz
            d = qx * tz - qz * tx
            u2 = length - s
            d2 = d * d
            r1 = s * s + d2
            r2 = u2 * u2 + d2
            # r = 0 only where a factor r^2 or u vanishes too: the tiny shift keeps log finite
            l1 = np.log(r1 + 1e-300)
            l2 = np.log(r2 + 1e-300)
            j0 = np.arctan2(d * length, d2 - s * u2)
            i0 = 0.5 * (u2 * l2 + s * l1) - length + d * j0
            i1 = 0.25 * (r2 * l2 - r1 * l1 - u2 * u2 + s * s)
            g_b = -c * (i1 + s * i0) * inv
            gb[i] += g_b
            ga[i] += -c * i0 - g_b
            h_b = c * (0.5 * d * (l2 - l1) + s * j0) * inv
            hb[i] += h_b
            ha[i] += c * j0 - h_b
    return gt, ht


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
    """Assemble G and K for nodes at ``slot_xy`` (S, 2); collocation at ``point_xy`` (M, 2)."""
    gt, ht = _integrals(np.ascontiguousarray(point_xy[:, 0]), np.ascontiguousarray(point_xy[:, 1]),
                        np.ascontiguousarray(slot_xy), topo.elem_a, topo.elem_b,
                        topo.slot_point.size)
    kt = ht[topo.primary_slot]
    kt[topo.duplicate_point] += ht[topo.duplicate_slot]
    k = np.ascontiguousarray(kt.T)
    k[np.diag_indices(topo.n_points)] -= k.sum(axis=1)
    g = np.ascontiguousarray(gt.T)
    return Influence(g=g, k=k)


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


def solve_neumann(infl: Influence, q: np.ndarray) -> np.ndarray:
    """phi at all points for dphi/dn = ``q`` (S,) on the whole boundary, up to a constant.

    The constant is fixed by making the mean of phi zero (a rank-one term removes the
    constant null space of K). ``q`` should satisfy the compatibility condition.
    """
    m = infl.k.shape[0]
    a = infl.k + np.full((m, m), 1.0 / m)
    return np.linalg.solve(a, infl.g @ q)
