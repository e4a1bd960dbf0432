"""Free-surface operators on nodes fixed in x: derivative, smoothing, volume.

All are linear operators on nodal values (shape (N + 1,)), built once, since the nodes do not
move in x (paper eq. 34).
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline


def derivative_matrix(x: np.ndarray) -> np.ndarray:
    """d/dx of the not-a-knot cubic spline through nodal values at ``x``: shape (N+1, N+1).

    A smooth interpolant (not element-wise slopes) gives the tangential derivatives that the
    velocity on the free surface needs (PHYSICS.md section 9).
    """
    return CubicSpline(x, np.eye(x.size), axis=0)(x, 1)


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
