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

Convergence study (b = E = 1, rho = 1000; relative error of the BEM, N surface elements):

    h/b = 0.5      N=10       20         40         80        order (20->40, 40->80)
      A_xx = m_0   -2.03e-2   -5.56e-3   -1.45e-3   -3.56e-4  1.94 2.02
      A_x,rot      -1.78e-2   -5.15e-3   -1.37e-3   -3.37e-4  1.91 2.03
      A_rot,rot    -2.17e-2   -6.16e-3   -1.65e-3   -4.17e-4  1.90 1.98
      A_zz = m_l   round-off (2e-16)
    h/b = 1.0
      A_xx         -6.91e-3   -1.87e-3   -4.78e-4   -1.15e-4  1.97 2.06
      A_x,rot      -1.10e-2   -3.04e-3   -7.83e-4   -1.86e-4  1.96 2.07
      A_rot,rot    -2.08e-2   -5.87e-3   -1.57e-3   -3.97e-4  1.90 1.98
    h/b = 0.2
      A_xx         -1.04e-1   -2.97e-2   -8.14e-3   -2.12e-3  1.87 1.94
      A_x,rot      -2.67e-2   -9.05e-3   -2.68e-3   -7.22e-4  1.76 1.89
      A_rot,rot    -1.33e-2   -3.67e-3   -9.29e-4   -2.20e-4  1.98 2.08

So at the default resolution (40) h/b = 0.5 and 1.0 meet 0.5 % with a margin of 3 or more;
h/b = 0.2 does NOT for m_0 (-0.81 %): the absolute error of m_0 is about the same as for
h/b = 0.5 (0.35 kg), but m_0 is only 22 % of m_l there. That case is an expected failure
(strict: it must start passing if the BEM gets more accurate). The asymmetry
|A_x,rot - A_rot,x| / sqrt(A_xx A_rot,rot) is 1.3e-4 (h/b = 0.5) and 5.7e-4 (h/b = 0.2) at
N = 40 and falls with N; asserted below 2e-3. Refinement: order asserted >= 1.5 on
N = 10, 20, 40 (observed 1.76-2.0).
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


@pytest.mark.parametrize("hb", [
    0.5, 1.0,
    pytest.param(0.2, marks=pytest.mark.xfail(
        strict=True, reason="shallow tank: m_0 is off by 0.81 % at elements = 40 (0.21 % at 80)")),
])
def test_default_resolution_within_half_percent(hb):
    a, ex, rel = relative_errors(hb, 40)
    worst = max(rel, key=lambda k: abs(rel[k]))
    assert abs(rel[worst]) < 5e-3, (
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


@pytest.mark.parametrize("hb", [0.5, 0.2])
def test_refinement_converges(hb):
    errs = {}
    for n in (10, 20, 40):
        _, _, rel = relative_errors(hb, n)
        for k, v in rel.items():
            errs.setdefault(k, []).append(abs(v))
    for k, e in errs.items():
        if k == "m_l (zz)":
            assert max(e) < 1e-12
            continue
        e = np.array(e)
        orders = np.log2(e[:-1] / e[1:])
        assert np.all(orders >= 1.5), (
            f"h/b = {hb}, {k}: errors {np.array2string(e, precision=3)} at N = 10, 20, 40, "
            f"orders {np.array2string(orders, precision=2)} (need >= 1.5)")
