"""``impulsive_added_mass`` against the exact linear theory (PHYSICS.md section 3).

The exact matrix about the still-surface centre O, A_O = [[m_0, 0, S_x], [0, m_l, 0],
[S_x, 0, J_O]] for (F_x, F_y, M_O) = -A_O (U', V', theta'') (CCW theta), is moved to
sloshpin's convention, (f_x, f_z, m_y) = -A (a_x, a_z, alpha) about the bottom centre with
alpha about +y, by U'_O = a_x + h alpha, theta'' = -alpha, m_y = -M_O + h F_x:

    A = [[m_0, 0, m_0 h - S_x], [0, m_l, 0], [m_0 h - S_x, 0, J_O - 2 h S_x + m_0 h^2]]

(``linear_theory.added_mass_tank_origin``). The oracle itself is checked first: its closed
forms for S_x, J_O against the explicit series solution of the impulsive pressure problem
(derived separately, ``impulsive_moments_by_series``), the sum rule
sum m_n g / omega_n^2 = m_l b^2 / (12 h), and m_0 / m_l = 1/2 at h/b = 1/2.

Convergence study (b = E = 1, rho = 1000; relative error of the BEM, N surface elements;
measured at commit fbfe13e, wall mesh graded towards the surface, >= 0.4 N wall elements):

    h/b = 0.5      N=10       20         40         80        order (10->20->40->80)
      A_xx = m_0   -1.79e-2   -4.96e-3   -1.38e-3   -3.81e-4  1.85 1.85 1.86
      A_x,rot      -7.97e-3   -2.44e-3   -7.41e-4   -2.24e-4  1.71 1.72 1.73
      A_rot,x      -1.32e-2   -3.96e-3   -1.16e-3   -3.36e-4  1.74 1.77 1.79
      A_rot,rot    -1.51e-2   -4.17e-3   -1.15e-3   -3.21e-4  1.86 1.86 1.84
      A_zz = m_l   round-off (2e-16)
    h/b = 1.0
      A_xx         -5.35e-3   -1.52e-3   -4.29e-4   -1.20e-4  1.82 1.82 1.84
      A_x,rot      -5.29e-3   -1.61e-3   -4.83e-4   -1.43e-4  1.72 1.74 1.76
      A_rot,x      -7.63e-3   -2.25e-3   -6.52e-4   -1.87e-4  1.76 1.79 1.80
      A_rot,rot    -1.34e-2   -3.85e-3   -1.10e-3   -3.12e-4  1.80 1.81 1.82
    h/b = 0.2
      A_xx         -4.45e-2   -1.36e-2   -4.17e-3   -1.28e-3  1.71 1.71 1.70
      A_x,rot      -1.32e-2   -5.02e-3   -1.72e-3   -5.56e-4  1.39 1.55 1.63
      A_rot,x      -4.52e-3   -2.58e-3   -1.10e-3   -4.21e-4  0.81 1.23 1.39
      A_rot,rot    -1.13e-2   -3.34e-3   -9.64e-4   -2.77e-4  1.76 1.79 1.80
      (N = 160: A_xx -3.90e-4, A_x,rot -1.75e-4, A_rot,x -1.50e-4, A_rot,rot -8.0e-5)

(Before fbfe13e, with uniform walls of h/dx elements, h/b = 0.2 had m_0 0.81 % off at N = 40.)
At the default resolution (40) the worst entries, re-measured, are -0.138 % (h/b = 0.5,
m_0), -0.110 % (1.0, A_rot,rot) and -0.417 % (0.2, m_0). Asserted, as the README states
them: 0.2 % for h/b = 0.5 and 1 (margins 1.45 and 1.8) and the issue's 0.5 % for the shallow
h/b = 0.2 (margin 1.2: the BEM solve is deterministic, nothing in it varies between runs
but round-off, 1e-15). The asymmetry |A_x,rot - A_rot,x| /
sqrt(A_xx A_rot,rot) at N = 40 is 3.8e-4 (0.5), 1.6e-4 (1.0), 4.1e-4 (0.2) and falls with N;
asserted below 2e-3. Refinement on N = 10, 20, 40: order asserted >= 1.5 for h/b = 0.5 and
1.0 (observed 1.71 to 1.86); for h/b = 0.2 the moment due to a horizontal acceleration, A_rot,x,
converges more slowly (orders 0.81, 1.23, 1.39, 1.49 up to N = 160), so there the study runs
on N = 20, 40, 80 and asserts >= 1.2 (observed 1.22 and 1.39 for A_rot,x, >= 1.55 for the
others).
"""

from __future__ import annotations

import math

import linear_theory as lt
import numpy as np
import pytest

from sloshpin import Liquid, Tank, impulsive_added_mass

RHO = 1000.0
B = 1.0


def tank_for(hb):
    return Tank(width=B, height=2.0 * hb + 0.5, depth=1.0, fill=hb * B)


# ------------------------------------------------------------------ the oracle itself
@pytest.mark.parametrize("hb", [0.2, 0.5, 1.0, 0.3 / 2.0])
def test_oracle_closed_forms_match_series_solution(hb):
    mm = lt.mechanical_model(B, hb * B, 1.0, RHO)
    s_x, j_o = lt.impulsive_moments_by_series(B, hb * B)
    assert abs(RHO * s_x - mm.S_x) < 1e-9 * RHO * B**3, (RHO * s_x, mm.S_x)
    assert abs(RHO * j_o - mm.J_O) < 1e-9 * RHO * B**4, (RHO * j_o, mm.J_O)


@pytest.mark.parametrize("hb", [0.2, 0.5, 1.0])
def test_oracle_sum_rules(hb):
    h = hb * B
    mm = lt.mechanical_model(B, h, 1.0, RHO)
    w = lt.omega(B, h, lt.odd_modes(100001), 9.8)
    lhs = float(np.sum(mm.m_n * 9.8 / w**2))
    assert abs(lhs / (mm.m_l * B**2 / (12 * h)) - 1) < 1e-9
    if hb == 0.5:
        assert abs(mm.m_0 / mm.m_l - 0.5) < 1e-9
    # Housner's approximate model, for comparison only: observed m_1 +2.2..2.7 %,
    # omega_1 +0.3..0.6 %, but m_0 +6.4 % (h/b = 0.2), +8.5 % (0.5), +10.7 % (1.0)
    ell = B / 2
    m0_housner = mm.m_l * math.tanh(math.sqrt(3) * ell / h) / (math.sqrt(3) * ell / h)
    m1_housner = mm.m_l / 3 * math.sqrt(2.5) * (ell / h) * math.tanh(math.sqrt(2.5) * h / ell)
    w1_housner = math.sqrt(9.8 / ell * math.sqrt(2.5) * math.tanh(math.sqrt(2.5) * h / ell))
    assert abs(m1_housner / mm.m_n[0] - 1) < 0.03
    assert abs(w1_housner / w[0] - 1) < 0.01
    assert 0.0 < m0_housner / mm.m_0 - 1 < 0.12


def test_oracle_transform_is_a_congruence():
    # A_code = T^T A_O T; check one entry by hand and the symmetry
    h = 0.5
    a_o = lt.added_mass_about_O(B, h, 1.0, RHO)
    a = lt.added_mass_tank_origin(B, h, 1.0, RHO)
    m0, sx, jo = a_o[0, 0], a_o[0, 2], a_o[2, 2]
    np.testing.assert_allclose(a, a.T, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a[0, 2], m0 * h - sx, rtol=1e-14)
    np.testing.assert_allclose(a[2, 2], jo - 2 * h * sx + m0 * h * h, rtol=1e-14)


# ------------------------------------------------------------------ the BEM
def relative_errors(hb, elements):
    a = impulsive_added_mass(tank_for(hb), Liquid(density=RHO), elements=elements)
    ex = lt.added_mass_tank_origin(B, hb * B, 1.0, RHO)
    rel = {
        "m_0 (xx)": a[0, 0] / ex[0, 0] - 1,
        "x-rot": a[0, 2] / ex[0, 2] - 1,
        "rot-x": a[2, 0] / ex[2, 0] - 1,
        "m_l (zz)": a[1, 1] / ex[1, 1] - 1,
        "rot-rot": a[2, 2] / ex[2, 2] - 1,
    }
    return a, ex, rel


# the README's bounds at N = 40; measured worst entries 0.138 %, 0.110 %, 0.417 %
@pytest.mark.parametrize("hb,limit", [(0.5, 2e-3), (1.0, 2e-3), (0.2, 5e-3)])
def test_default_resolution_within_readme_bound(hb, limit):
    a, ex, rel = relative_errors(hb, 40)
    worst = max(rel, key=lambda k: abs(rel[k]))
    assert abs(rel[worst]) < limit, (
        f"h/b = {hb}: relative errors " + ", ".join(f"{k} {v:+.2e}" for k, v in rel.items())
        + f"; exact {np.array2string(ex, precision=4)}")


@pytest.mark.parametrize("hb", [0.5, 1.0, 0.2])
def test_symmetric_positive_definite_and_decoupled(hb):
    a = impulsive_added_mass(tank_for(hb), Liquid(density=RHO), elements=40)
    scale = math.sqrt(a[0, 0] * a[2, 2])
    asym = abs(a[0, 2] - a[2, 0]) / scale
    assert asym < 2e-3, f"h/b = {hb}: asymmetry {asym:.2e}"
    coupling = max(abs(a[0, 1]), abs(a[1, 0]), abs(a[1, 2]), abs(a[2, 1]))
    assert coupling < 1e-9 * a[1, 1], f"vertical coupling {coupling:.2e} should vanish"
    eig = np.linalg.eigvalsh(0.5 * (a + a.T))
    assert np.all(eig > 0), f"h/b = {hb}: eigenvalues {eig}"
    assert abs(a[1, 1] / (RHO * B * hb * B) - 1) < 1e-12, "A_zz is the liquid mass m_l"


@pytest.mark.parametrize("hb,levels,min_order", [(0.5, (10, 20, 40), 1.5),
                                                (1.0, (10, 20, 40), 1.5),
                                                (0.2, (20, 40, 80), 1.2)])
def test_refinement_converges(hb, levels, min_order):
    errs = {}
    for n in levels:
        _, _, rel = relative_errors(hb, n)
        for k, v in rel.items():
            errs.setdefault(k, []).append(abs(v))
    for k, e in errs.items():
        if k == "m_l (zz)":
            assert max(e) < 1e-12
            continue
        e = np.array(e)
        orders = np.log2(e[:-1] / e[1:])
        assert np.all(orders >= min_order), (
            f"h/b = {hb}, {k}: errors {np.array2string(e, precision=3)} at N = {levels}, "
            f"orders {np.array2string(orders, precision=2)} (need >= {min_order})")
