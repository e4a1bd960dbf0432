"""Free-surface operators on nodes fixed in x: derivative, smoothing, volume.

All are linear operators on nodal values (shape (N + 1,)), built once, since the nodes do not
move in x (paper eq. 34).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_banded


def spline_matrices(x: np.ndarray, points=()) -> tuple[np.ndarray, np.ndarray]:
    """The not-a-knot cubic spline through nodal values at ``x`` (increasing, at least 4
    nodes), as linear operators on those values: (D, P), D (N+1, N+1) its derivative at the
    nodes, P (len(points), N+1) its value at ``points`` (beyond the ends: the end pieces
    extended, as scipy's CubicSpline extrapolates).

    The slopes m = D y solve the spline's tridiagonal system (continuous second derivative
    at the interior nodes; not-a-knot: continuous third derivative at the second and the
    last but one), here with the identity's columns as right-hand sides; P is the cubic
    Hermite interpolation of the values and those slopes. The same numbers as
    ``scipy.interpolate.CubicSpline(x, np.eye(x.size))``, without importing
    scipy.interpolate (start-up: 0.4 s alone, 0.15 s beyond what a run needs of scipy).
    """
    x = np.asarray(x, float)
    n = x.size
    if x.ndim != 1 or n < 4 or np.any(np.diff(x) <= 0.0):
        raise ValueError("spline_matrices needs at least 4 increasing nodes")
    h = np.diff(x)
    # r: the divided differences (y[i+1] - y[i]) / h[i] as an operator on y, (n - 1, n)
    r = np.zeros((n - 1, n))
    i = np.arange(n - 1)
    r[i, i], r[i, i + 1] = -1.0 / h, 1.0 / h
    ab = np.zeros((3, n))  # the tridiagonal matrix in solve_banded's layout
    rhs = np.zeros((n, n))
    # interior rows: h[i] m[i-1] + 2 (h[i-1] + h[i]) m[i] + h[i-1] m[i+1]
    #                = 3 (h[i] r[i-1] + h[i-1] r[i])
    ab[0, 2:] = h[:-1]
    ab[1, 1:-1] = 2.0 * (h[:-1] + h[1:])
    ab[2, :-2] = h[1:]
    rhs[1:-1] = 3.0 * (h[1:, None] * r[:-1] + h[:-1, None] * r[1:])
    # not-a-knot ends
    d0, d1 = x[2] - x[0], x[-1] - x[-3]
    ab[1, 0], ab[0, 1] = h[1], d0
    rhs[0] = ((h[0] + 2.0 * d0) * h[1] * r[0] + h[0] ** 2 * r[1]) / d0
    ab[1, -1], ab[2, -2] = h[-2], d1
    rhs[-1] = (h[-1] ** 2 * r[-2] + (2.0 * d1 + h[-1]) * h[-2] * r[-1]) / d1
    d = solve_banded((1, 1), ab, rhs, check_finite=False)
    p = np.asarray(points, float).reshape(-1)
    k = np.clip(np.searchsorted(x, p, side="right") - 1, 0, n - 2)  # the piece of each point
    hk = h[k]
    u = (p - x[k]) / hk
    u2, u3 = u * u, u * u * u
    interp = (hk * (u3 - 2.0 * u2 + u))[:, None] * d[k] + (hk * (u3 - u2))[:, None] * d[k + 1]
    rows = np.arange(p.size)
    interp[rows, k] += 2.0 * u3 - 3.0 * u2 + 1.0
    interp[rows, k + 1] += 3.0 * u2 - 2.0 * u3
    return d, interp


def derivative_matrix(x: np.ndarray) -> np.ndarray:
    """d/dx of the not-a-knot cubic spline through nodal values at ``x``: shape (N+1, N+1)
    (:func:`spline_matrices`).

    A smooth interpolant (not element-wise slopes) gives the tangential derivatives that the
    velocity on the free surface needs (PHYSICS.md section 9).
    """
    return spline_matrices(x)[0]


def smoothing_matrix(n_nodes: int) -> np.ndarray:
    """The paper's smoothing (section II.B.9) as a matrix, shape (n, n).

    Five-point filter (-1, 4, 10, 4, -1)/16 of Longuet-Higgins & Cokelet away from the walls,
    the paper's near-wall kernel (3, 8, 6, 0, -1)/16 at the second node and at-wall kernel
    (11, 12, -6, -4, 3)/16 at the wall node, mirrored at the right wall. Each row sums to one,
    keeps quadratics and removes the sawtooth mode.
    """
    n = n_nodes
    if n < 7:
        raise ValueError("smoothing needs at least 7 free-surface nodes")
    s = np.zeros((n, n))
    interior = np.array([-1.0, 4.0, 10.0, 4.0, -1.0]) / 16.0
    for i in range(2, n - 2):
        s[i, i - 2:i + 3] = interior
    wall = np.array([11.0, 12.0, -6.0, -4.0, 3.0]) / 16.0
    near = np.array([3.0, 8.0, 6.0, 0.0, -1.0]) / 16.0  # f_{i-1} .. f_{i+3}
    s[0, 0:5] = wall
    s[1, 0:5] = near
    s[n - 1, n - 5:] = wall[::-1]
    s[n - 2, n - 5:] = near[::-1]
    return s


def trapezoid_weights(x: np.ndarray) -> np.ndarray:
    """Weights w with w @ f = trapezoid integral of f over ``x``: exact area under a polygon."""
    dx = np.diff(x)
    w = np.zeros(x.size)
    w[:-1] += 0.5 * dx
    w[1:] += 0.5 * dx
    return w


def mode_shape(x: np.ndarray, width: float, n: int) -> np.ndarray:
    """Linear sloshing mode n of a rectangular tank: cos(n pi (x + b/2) / b), x in T.

    It is +1 at the left wall; odd modes are antisymmetric (sway and pitch excite them).
    """
    return np.cos(n * np.pi * (x + 0.5 * width) / width)
