"""Free-surface operators (sloshpin.liquid.bem2d.surface): derivative, smoothing, quadrature.

Exact properties, so the tolerances are round-off (1e-12 relative to the data), except the
derivative's convergence on a smooth non-polynomial function: the not-a-knot cubic spline's
nodal derivative of sin(3 x) on [-0.5, 0.5] has max errors 1.36e-2, 1.77e-3, 2.25e-4 at
N = 10, 20, 40 (orders 2.93, 2.98; largest at the end nodes; 1.1e-3, 1.3e-4, 1.6e-5 away from
them); the test asserts order >= 2.8.
"""

from __future__ import annotations

import numpy as np
import pytest

from sloshpin.liquid.bem2d.surface import (
    derivative_matrix,
    mode_shape,
    smoothing_matrix,
    trapezoid_weights,
)

# the paper's kernels (section II.B.9), coefficients / 16
PAPER_INTERIOR = np.array([-1, 4, 10, 4, -1]) / 16  # f_{i-2} .. f_{i+2}
PAPER_NEAR_WALL = np.array([3, 8, 6, 0, -1]) / 16   # f_{i-1} .. f_{i+3}
PAPER_AT_WALL = np.array([11, 12, -6, -4, 3]) / 16  # f_i .. f_{i+4}


@pytest.mark.parametrize("n_nodes", [7, 11, 41])
def test_smoothing_matches_paper_kernels(n_nodes):
    s = smoothing_matrix(n_nodes)
    n = n_nodes
    assert s.shape == (n, n)
    np.testing.assert_allclose(s[0, :5], PAPER_AT_WALL, atol=1e-15)
    np.testing.assert_allclose(s[1, :5], PAPER_NEAR_WALL, atol=1e-15)
    np.testing.assert_allclose(s[-1, -5:], PAPER_AT_WALL[::-1], atol=1e-15)
    np.testing.assert_allclose(s[-2, -5:], PAPER_NEAR_WALL[::-1], atol=1e-15)
    for i in range(2, n - 2):
        np.testing.assert_allclose(s[i, i - 2:i + 3], PAPER_INTERIOR, atol=1e-15)
    # nothing outside those stencils
    mask = np.zeros((n, n), bool)
    mask[0, :5] = mask[1, :5] = mask[-1, -5:] = mask[-2, -5:] = True
    for i in range(2, n - 2):
        mask[i, i - 2:i + 3] = True
    assert np.all(s[~mask] == 0.0)


@pytest.mark.parametrize("n_nodes", [7, 41])
def test_smoothing_rows_sum_to_one_keep_quadratics_kill_sawtooth(n_nodes):
    s = smoothing_matrix(n_nodes)
    x = np.linspace(-0.5, 0.5, n_nodes)
    np.testing.assert_allclose(s.sum(axis=1), 1.0, atol=1e-14)
    for f in (np.ones_like(x), x, x**2, 3.0 - 2.0 * x + 5.0 * x**2):
        np.testing.assert_allclose(s @ f, f, atol=1e-14, err_msg="a quadratic must be kept")
    saw = (-1.0) ** np.arange(n_nodes)
    assert np.max(np.abs(s @ saw)) < 1e-14, f"sawtooth not removed: {s @ saw}"


def test_interior_transfer_function():
    # Longuet-Higgins & Cokelet: the five-point filter multiplies exp(i k x) by 1 - sin^4(k dx/2)
    n = 64
    dx = 1.0 / n
    x = np.arange(n + 1) * dx
    s = smoothing_matrix(n + 1)
    for m in (1, 5, 16, 24):
        k = 2 * np.pi * m
        f = np.cos(k * x)
        gain = 1.0 - np.sin(0.5 * k * dx) ** 4
        inner = slice(2, n - 1)
        np.testing.assert_allclose((s @ f)[inner], gain * f[inner], atol=1e-13)


@pytest.mark.parametrize("n", [8, 13, 40])
def test_derivative_exact_for_cubics(n):
    x = np.linspace(-0.5, 0.5, n + 1)
    d = derivative_matrix(x)
    f = 1.0 - 2.0 * x + 0.7 * x**2 + 3.0 * x**3
    df = -2.0 + 1.4 * x + 9.0 * x**2
    err = np.max(np.abs(d @ f - df))
    assert err < 1e-11, f"derivative of a cubic off by {err:.2e} (N = {n})"
    assert np.max(np.abs(d @ np.ones_like(x))) < 1e-11


def test_derivative_converges_on_smooth_function():
    errs = []
    for n in (10, 20, 40):
        x = np.linspace(-0.5, 0.5, n + 1)
        errs.append(np.max(np.abs(derivative_matrix(x) @ np.sin(3 * x) - 3 * np.cos(3 * x))))
    errs = np.array(errs)
    orders = np.log2(errs[:-1] / errs[1:])
    assert np.all(orders >= 2.8), f"d/dx errors {errs}, orders {orders}"


@pytest.mark.parametrize("n", [8, 40])
def test_trapezoid_weights(n):
    x = np.linspace(-0.5, 0.5, n + 1)
    w = trapezoid_weights(x)
    assert abs(w.sum() - 1.0) < 1e-14
    assert abs(w @ (2.0 + 3.0 * x) - 2.0) < 1e-14  # exact for linear functions
    f = np.exp(x) * np.cos(4 * x)
    assert abs(w @ f - np.trapezoid(f, x)) < 1e-14
    # uneven nodes too
    xu = np.sort(np.concatenate([[-0.5, 0.5], np.random.default_rng(1).uniform(-0.5, 0.5, n)]))
    wu = trapezoid_weights(xu)
    assert abs(wu @ np.exp(xu) - np.trapezoid(np.exp(xu), xu)) < 1e-14


def test_mode_shape_convention():
    b = 2.0
    x = np.linspace(-1.0, 1.0, 9)
    for n in (1, 2, 3):
        m = mode_shape(x, b, n)
        assert abs(m[0] - 1.0) < 1e-15, "mode n is +1 at the left wall"
        np.testing.assert_allclose(m, np.cos(n * np.pi * (x + 1.0) / b), atol=1e-15)
    # odd modes antisymmetric about the centre line
    np.testing.assert_allclose(mode_shape(x, b, 3), -mode_shape(-x, b, 3), atol=1e-15)
