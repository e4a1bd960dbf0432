"""The not-a-knot cubic spline's operators (sloshpin.liquid.bem2d.surface.spline_matrices)
against scipy.interpolate.CubicSpline, an independent implementation, as the oracle.

The two solve the same linear system by different routes (here: the identity's columns
through one banded solve, then cubic Hermite pieces; scipy: its own coefficients, evaluated
as a piecewise polynomial), so they agree to round-off: 1e-12 relative to the largest entry,
on even and uneven nodes, at the nodes, between them and beyond the ends (the end pieces
extended, as CubicSpline extrapolates).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from sloshpin.liquid.bem2d.surface import derivative_matrix, spline_matrices

RTOL = 1e-12


def _nodes(kind: str, n: int) -> np.ndarray:
    if kind == "even":
        return np.linspace(-0.5, 0.5, n)
    if kind == "cosine":  # clustered at both ends
        return -0.5 * np.cos(np.linspace(0.0, np.pi, n))
    rng = np.random.default_rng(n)  # uneven: spacings from 0.2 to 1 (times a scale)
    return 0.3 + np.cumsum(np.concatenate([[0.0], rng.uniform(0.2, 1.0, n - 1)])) / n


def _close(a: np.ndarray, b: np.ndarray) -> None:
    assert a.shape == b.shape
    err = np.max(np.abs(a - b)) / np.max(np.abs(b))
    assert err < RTOL, f"relative difference {err:.2e}"


@pytest.mark.parametrize("kind", ["even", "cosine", "uneven"])
@pytest.mark.parametrize("n", [4, 5, 9, 41, 161])
def test_spline_matrices_match_cubic_spline(kind, n):
    x = _nodes(kind, n)
    span = x[-1] - x[0]
    rng = np.random.default_rng(7 * n)
    points = np.concatenate([
        rng.uniform(x[0], x[-1], 50), x, 0.5 * (x[1:] + x[:-1]),  # inside, nodes, midpoints
        [x[0] - 0.05 * span, x[-1] + 0.05 * span]])  # beyond the ends
    d, interp = spline_matrices(x, points)
    oracle = CubicSpline(x, np.eye(n), axis=0)  # not-a-knot, its default
    _close(d, oracle(x, 1))
    _close(interp, oracle(points))
    _close(derivative_matrix(x), oracle(x, 1))


def test_spline_matrices_shapes_and_input():
    x = np.linspace(0.0, 1.0, 9)
    d, interp = spline_matrices(x)
    assert d.shape == (9, 9) and interp.shape == (0, 9)
    assert spline_matrices(x, 0.3)[1].shape == (1, 9)
    np.testing.assert_allclose(spline_matrices(x, x)[1], np.eye(9), atol=1e-14)
    for bad in (x[:3], x[::-1], np.array([0.0, 0.5, 0.5, 1.0])):
        with pytest.raises(ValueError):
            spline_matrices(bad)


def test_bem2d_probe_matrix_is_the_cubic_spline():
    import sloshpin as sp

    model = sp.Bem2dLiquid(sp.Tank(width=1.0, height=1.0, depth=1.0, fill=0.5),
                           sp.Liquid(density=1000.0), 9.8, sp.Discretisation(elements=20))
    probes = np.array([0.0, 0.05, 0.37, 1.0])  # from the left wall, m
    oracle = CubicSpline(model.x, np.eye(model.x.size), axis=0)(probes - 0.5)
    _close(model.probe_matrix(probes), oracle)
    _close(model.d_dx, CubicSpline(model.x, np.eye(model.x.size), axis=0)(model.x, 1))
