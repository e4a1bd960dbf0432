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

import numpy as np
from scipy.linalg import lu_factor, lu_solve

_INV_2PI = 1.0 / (2.0 * np.pi)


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


def element_integrals(points: np.ndarray, a: np.ndarray, b: np.ndarray):
    """Single- and double-layer integrals of every element against every collocation point.

    Args:
        points: collocation points, shape (M, 2).
        a, b: element start and end coordinates, shape (E, 2).

    Returns:
        (ga, gb, ha, hb), each of shape (M, E): int G N_a dS, int G N_b dS,
        int dG/dn N_a dS and int dG/dn N_b dS, with N_a, N_b the linear shape functions.
    """
    d_ab = b - a
    length = np.hypot(d_ab[:, 0], d_ab[:, 1])
    tx, tz = d_ab[:, 0] / length, d_ab[:, 1] / length
    # outward normal (tz, -tx) for a counter-clockwise boundary
    px = points[:, 0:1] - a[:, 0]
    pz = points[:, 1:2] - a[:, 1]
    s = px * tx + pz * tz  # along the element, from a
    d = px * tz - pz * tx  # signed distance, positive outside
    u1 = -s
    u2 = length - s
    d2 = d * d
    r1 = u1 * u1 + d2
    r2 = u2 * u2 + d2
    with np.errstate(divide="ignore", invalid="ignore"):
        l1 = np.where(r1 > 0.0, np.log(r1), 0.0)
        l2 = np.where(r2 > 0.0, np.log(r2), 0.0)
    j0 = np.arctan2(d * length, u1 * u2 + d2)  # angle the element subtends at the point
    # int ln r dsigma and int (sigma - s) ln r dsigma, closed forms
    i0 = 0.5 * (u2 * l2 - u1 * l1) - length + d * j0
    i1 = 0.25 * (r2 * l2 - r1 * l1 - u2 * u2 + u1 * u1)
    gb = -_INV_2PI * (i1 + s * i0) / length
    ga = -_INV_2PI * i0 - gb
    k1 = 0.5 * d * (l2 - l1)
    hb = _INV_2PI * (k1 + s * j0) / length
    ha = _INV_2PI * j0 - hb
    return ga, gb, ha, hb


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
    ga, gb, ha, hb = element_integrals(point_xy, slot_xy[topo.elem_a], slot_xy[topo.elem_b])
    n_slots = topo.slot_point.size
    m = topo.n_points
    g = np.zeros((m, n_slots))
    g[:, topo.elem_a] += ga  # element starts are distinct slots, and so are element ends
    g[:, topo.elem_b] += gb
    hs = np.zeros((m, n_slots))
    hs[:, topo.elem_a] += ha
    hs[:, topo.elem_b] += hb
    k = hs[:, topo.primary_slot]
    k[:, topo.duplicate_point] += hs[:, topo.duplicate_slot]
    k[np.diag_indices(m)] -= k.sum(axis=1)
    return Influence(g=g, k=k)


class MixedProblem:
    """phi given at ``dirichlet_points``, dphi/dn at every other slot: one LU, many solves.

    The unknowns are q at the Dirichlet points' slots that are not Neumann (``dirichlet_slots``,
    one per Dirichlet point) and phi at the remaining points. At a Dirichlet-Neumann corner,
    phi is known (continuity) and the Neumann slot's q is data.
    """

    def __init__(self, infl: Influence, dirichlet_points: np.ndarray, dirichlet_slots: np.ndarray,
                 neumann_slots: np.ndarray, free_points: np.ndarray):
        self.infl = infl
        self.dp, self.ds, self.ns, self.fp = dirichlet_points, dirichlet_slots, neumann_slots, free_points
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
        rhs = self.infl.g[:, self.ns] @ q_n - self.infl.k[:, self.dp] @ phi_d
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
