"""Tests of the linear coupled oracle (tests/coupled_theory.py) itself.

Against the numbers PHYSICS.md section 5 quotes, the sum rules of section 3, an independent
implementation of the loads and modal equations of section 2 (the direct form the
Lagrangian must be equivalent to), the other oracle tests/linear_theory.py, and solve_ivp.
"""

from __future__ import annotations

import math

import coupled_theory as ct
import linear_theory
import numpy as np
import pytest
from scipy.integrate import solve_ivp

G = 9.8
Q0_CART = 0.1


@pytest.fixture(scope="module")
def cart():
    return ct.spring_cart()


@pytest.fixture(scope="module")
def pend():
    return ct.pendulum()


# ------------------------------------------------------------- published numbers
def test_spring_cart_frequencies_are_the_damped_systems(cart):
    """4.0823 and 7.3321 rad/s (PHYSICS.md 5) are |lambda| of the damped system
    (C = 266.83, damping 0.05, pressure-only slosh damping); undamped they are 4.0832 and
    7.3307, and with the damping transmitted to the tank 4.0835 and 7.3316."""
    wabs, zeta = ct.damped_modes(cart)
    assert wabs[0] == pytest.approx(4.0823, rel=2e-5)
    assert wabs[1] == pytest.approx(7.3321, rel=2e-5)
    assert np.all(zeta[:2] > 0.0) and np.all(zeta[:2] < 0.1)
    w0 = ct.natural_frequencies(cart)
    assert w0[0] == pytest.approx(4.0832, rel=2e-5)
    assert w0[1] == pytest.approx(7.3307, rel=2e-5)
    wt, _ = ct.damped_modes(ct.spring_cart(transmit_damping=True))
    assert abs(wt[0] - 4.0823) > 1e-3   # the published pair tells the two conventions apart


def test_spring_cart_impulsive_mass_and_initial_acceleration(cart):
    lq = cart.liquid
    assert lq.m_0_exact == pytest.approx(250.0, rel=1e-9)   # m_0 / m_l = 1/2 at h/b = 1/2
    assert 356.0 + lq.m_0_exact == pytest.approx(606.0, rel=1e-9)
    acc = ct.initial_acceleration(cart, [Q0_CART])[0]
    # the folded tail (rigid high modes) adds sum_{n>79} m_n = 0.010 kg to the 606
    assert acc == pytest.approx(-20000.0 * Q0_CART / (356.0 + lq.m_0), rel=1e-12)
    assert acc == pytest.approx(-20000.0 * Q0_CART / 606.0, rel=2e-5)
    # and the slosh masses start with the opposite acceleration (they stay put in the world)
    z0 = ct.initial_state(cart, [Q0_CART])
    xdd = (cart.state_matrix() @ z0)[cart.n_dof + 1:]
    np.testing.assert_allclose(xdd, -acc, rtol=1e-9)


def test_pendulum_frequencies(pend):
    w = ct.natural_frequencies(pend)
    assert w[0] == pytest.approx(4.3648, abs=5e-5)
    assert w[1] == pytest.approx(18.035, abs=5e-4)
    wabs, _ = ct.damped_modes(pend)                  # the damped |lambda| round the same
    assert wabs[0] == pytest.approx(4.3648, abs=5e-5)
    assert wabs[1] == pytest.approx(18.035, abs=5e-4)
    rigid = ct.natural_frequencies(ct.pendulum(model="rigid"))[0]
    assert rigid == pytest.approx(4.3638, abs=5e-5)
    empty = ct.natural_frequencies(ct.pendulum(model="none"))[0]
    assert empty == pytest.approx(math.sqrt(1.95 * G * 0.4 / 0.4), rel=1e-12)


def test_pendulum_damping_coefficient(pend):
    assert pend.mu == pytest.approx(5.0923, abs=5e-5)   # PHYSICS.md 4
    assert ct.spring_cart().mu == pytest.approx(0.53138, abs=5e-6)


def test_pendulum_needs_the_pitch_coupling():
    """The slosh masses' heights matter: with every d_n = 0 (the masses at the surface
    centre O, S_x and J_O kept) the slosh-like mode misses 18.035 by more than 0.05."""
    lq = ct.equivalent_model(0.098, 0.049, 0.098, 1000.0, G)
    r_o = 0.543 - 0.049
    st = ct.linear_structure(0.4, 0.0, 1.95 * G * 0.4, a=-r_o, beta=-1.0, Hy=r_o)
    full = ct.natural_frequencies(ct.couple(st, lq))
    lq_no_depth = ct.EquivalentModel(**{**lq.__dict__, "d_n": 0.0 * lq.d_n})
    crude = ct.natural_frequencies(ct.couple(st, lq_no_depth))
    assert full[1] == pytest.approx(18.035, abs=5e-4)
    assert abs(crude[1] - 18.035) > 0.05


def test_converged_in_modes():
    for build, q0 in ((ct.spring_cart, 0.1), (ct.pendulum, 0.02)):
        a, b = build(n_modes=20), build(n_modes=60)
        np.testing.assert_allclose(ct.natural_frequencies(a)[:2], ct.natural_frequencies(b)[:2],
                                   rtol=1e-6)
        t = np.linspace(0.0, 10.0, 401)
        qa, qb = ct.response(a, t, [q0]).q, ct.response(b, t, [q0]).q
        assert np.abs(qa - qb).max() < 1e-5 * q0


# ------------------------------------------------------------------ sum rules
@pytest.mark.parametrize("b,h,E", [(1.0, 0.5, 1.0), (0.098, 0.049, 0.098), (1.0, 0.2, 0.5),
                                   (0.6, 1.2, 0.3)])
def test_sum_rules(b, h, E):
    rho = 1000.0
    lq = ct.equivalent_model(b, h, E, rho, G, n_modes=40)
    m_l = rho * b * h * E
    # the folded model keeps the mass and the first moment exactly
    assert lq.m_0 + lq.m_n.sum() == pytest.approx(m_l, rel=1e-12)
    h_0 = h - lq.S_x / lq.m_0
    assert lq.m_0 * h_0 + np.sum(lq.m_n * lq.H_n) == pytest.approx(m_l * h / 2, rel=1e-12)
    # the exact series: m_0 H_0 + sum m_n H_n = m_l h/2 and the static-tilt rule
    big = ct.equivalent_model(b, h, E, rho, G, n_modes=20000, n_series=20000)
    h_0 = h - big.S_x_exact / big.m_0_exact
    assert (big.m_0_exact * h_0 + np.sum(big.m_n * big.H_n)
            == pytest.approx(m_l * h / 2, rel=1e-9))
    assert np.sum(big.m_n * G / big.omega**2) == pytest.approx(m_l * b**2 / (12 * h), rel=1e-9)
    # x_n = c_n e_n: c_n omega_n^2 X_n / g = 1 (PHYSICS.md 2)
    cf = linear_theory.coefficients(b, h, G, n_max=79)
    np.testing.assert_allclose(lq.c_n * lq.omega**2 * cf.X / G, 1.0, rtol=1e-12)
    np.testing.assert_allclose(lq.c_n * lq.omega**2 * cf.P / G, lq.d_n, rtol=1e-12)


@pytest.mark.parametrize("b,h,E", [(1.0, 0.5, 1.0), (0.098, 0.049, 0.098), (1.0, 0.2, 0.5)])
def test_agrees_with_the_other_oracle(b, h, E):
    """linear_theory.mechanical_model (another session's implementation) gives the same."""
    lq = ct.equivalent_model(b, h, E, 1000.0, G)
    mm = linear_theory.mechanical_model(b, h, E, 1000.0)
    # its series stop at n = 100001, ours at n = 399999: the m_n tail differs by 1e-10
    assert lq.m_0_exact == pytest.approx(mm.m_0, rel=1e-9)
    assert lq.S_x_exact == pytest.approx(mm.S_x, rel=1e-9)
    assert lq.J_O_exact == pytest.approx(mm.J_O, rel=1e-9)
    np.testing.assert_allclose(lq.m_n, mm.m_n[:lq.n_modes], rtol=1e-12)
    np.testing.assert_allclose(lq.H_n, mm.H_n[:lq.n_modes], rtol=1e-12)
    np.testing.assert_allclose(lq.omega, linear_theory.omega(b, h, lq.n, G), rtol=1e-12)


# -------------------------------------------- the Lagrangian against PHYSICS.md 2
def _direct_state_matrix(system: ct.CoupledSystem) -> np.ndarray:
    """First-order matrix of the section-2 form, written independently of the Lagrangian:
    unknowns (q, e_n), the structure row M_s q'' + C_s q' + K_s q = a F_x + beta M_O with
    the section-2 loads, the modal rows e'' + mu e' + w^2 e = -(w^2/g)[(U' + g th) X + th'' P]
    (U' = a.q'', th = beta.q). Same folded m_0, S_x, J_O and the same modes as ``system``.
    """
    s, lq = system.structure, system.liquid
    nq, nm = s.a.size, lq.n_modes
    rho_e = lq.rho * lq.E
    cf = linear_theory.coefficients(lq.b, lq.h, lq.g, n_max=int(lq.n[-1]))
    w2, mu = cf.omega**2, system.mu
    # rows: coefficients of (q'', e''), (q', e'), (q, e)
    m = np.zeros((nq + nm, nq + nm))
    c = np.zeros_like(m)
    k = np.zeros_like(m)
    # F_x = -m_0 a.q'' - m_0 g beta.q - S_x beta.q'' + rho E Fe.e ; M_O likewise
    fx_qdd = -lq.m_0 * s.a - lq.S_x * s.beta
    fx_q = -lq.m_0 * lq.g * s.beta
    mo_qdd = -lq.S_x * s.a - lq.J_O * s.beta
    mo_q = -lq.S_x * lq.g * s.beta
    m[:nq, :nq] = s.M - np.outer(s.a, fx_qdd) - np.outer(s.beta, mo_qdd)
    c[:nq, :nq] = s.C
    # no Hy term: the weight's restoring moment comes in through the g theta parts of
    # F_x and M_O (the static F_y = -m_l g acts along the pendulum's arm, or is vertical
    # on the cart, and does no work in either structure)
    k[:nq, :nq] = s.K - np.outer(s.a, fx_q) - np.outer(s.beta, mo_q)
    k[:nq, nq:] = -(np.outer(s.a, rho_e * cf.Fe) + np.outer(s.beta, rho_e * cf.Me))
    m[nq:, nq:] = np.eye(nm)
    c[nq:, nq:] = mu * np.eye(nm)
    k[nq:, nq:] = np.diag(w2)
    m[nq:, :nq] = (w2 / lq.g)[:, None] * (np.outer(cf.X, s.a) + np.outer(cf.P, s.beta))
    k[nq:, :nq] = (w2 * cf.X)[:, None] * s.beta[None, :]
    n = nq + nm
    return np.block([[np.zeros((n, n)), np.eye(n)],
                     [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])


def _sorted_eigs(a):
    lam = np.linalg.eigvals(a)
    return lam[np.lexsort((lam.imag, np.round(lam.real, 6)))]


@pytest.mark.parametrize("build", [ct.spring_cart, ct.pendulum])
def test_lagrangian_equals_physics_section_2(build):
    """Same eigenvalues (damped, pressure-only) as the direct section-2 form, so the
    mechanical model's Lagrangian (masses, springs, pitch and gravity couplings, damping
    generalized forces) is PHYSICS.md 2 exactly."""
    sy = build(n_modes=12)
    lam_l = np.sort_complex(np.linalg.eigvals(sy.state_matrix()))
    lam_d = np.sort_complex(np.linalg.eigvals(_direct_state_matrix(sy)))
    np.testing.assert_allclose(lam_l, lam_d, rtol=1e-9, atol=1e-9)


def test_static_condensation_gives_the_metacentric_weight_moment(pend):
    """Slosh masses at their static equilibrium (the level surface): the pendulum's
    stiffness is g [M d + m_l (l - h/2) - m_l b^2 / (12 h)] (free-surface effect)."""
    k = pend.K
    k_c = k[0, 0] - k[0, 1:] @ np.linalg.solve(k[1:, 1:], k[1:, 0])
    m_l = pend.liquid.m_l
    expect = G * (1.95 * 0.4 + m_l * (0.543 - 0.049 / 2) - m_l * 0.098**2 / (12 * 0.049))
    assert k_c == pytest.approx(expect, rel=1e-7)


def test_matrices_symmetric_and_definite(cart, pend):
    for sy in (cart, pend):
        np.testing.assert_allclose(sy.M, sy.M.T, rtol=0, atol=1e-14 * np.abs(sy.M).max())
        np.testing.assert_allclose(sy.K, sy.K.T, rtol=0, atol=1e-14 * np.abs(sy.K).max())
        assert np.all(np.linalg.eigvalsh(sy.M) > 0)
        assert np.all(np.linalg.eigvalsh(sy.K) > 0)
        assert np.all(np.linalg.eigvals(sy.state_matrix()).real < 0)


# ----------------------------------------------------------------- time response
@pytest.mark.parametrize("build,q0,surface", [(ct.spring_cart, 0.1, "flat"),
                                              (ct.pendulum, math.radians(-1.0), "flat"),
                                              (ct.pendulum, math.radians(-1.0), "level"),
                                              (ct.spring_cart, 0.002, "flat")])
def test_response_solves_its_ode(build, q0, surface):
    sy = build(n_modes=8)
    t = np.linspace(0.0, 3.0, 301)
    resp = ct.response(sy, t, [q0], v0=[0.3 * q0], surface=surface)
    a_mat = sy.state_matrix()
    z0 = ct.initial_state(sy, [q0], [0.3 * q0], surface)
    sol = solve_ivp(lambda _t, z: a_mat @ z, (0.0, 3.0), z0, method="DOP853", t_eval=t,
                    rtol=1e-11, atol=1e-14 * abs(q0))
    n = sy.n_dof
    np.testing.assert_allclose(resp.q[:, 0], sol.y[0], rtol=0, atol=1e-8 * abs(q0))
    np.testing.assert_allclose(resp.v[:, 0], sol.y[n], rtol=0, atol=1e-7 * abs(q0))
    np.testing.assert_allclose(resp.x, sol.y[1:n].T, rtol=0, atol=1e-8 * abs(q0))
    # the initial conditions are those asked for
    assert resp.q[0, 0] == pytest.approx(q0)
    assert resp.v[0, 0] == pytest.approx(0.3 * q0)
    np.testing.assert_allclose(resp.xdot[0], 0.0, atol=1e-12 * abs(q0))


def test_energy_balance_of_the_response(cart):
    """(1/2) y'^T M y' + (1/2) y^T K y falls at the rate y'^T C y' (the damping power)."""
    t = np.linspace(0.0, 5.0, 5001)
    r = ct.response(cart, t, [Q0_CART])
    y = np.hstack([r.q, r.x])
    yd = np.hstack([r.v, r.xdot])
    energy = 0.5 * np.einsum("ti,ij,tj->t", yd, cart.M, yd) + 0.5 * np.einsum(
        "ti,ij,tj->t", y, cart.K, y)
    power = np.einsum("ti,ij,tj->t", yd, cart.C, yd)
    dissipated = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    assert np.abs(energy + dissipated - energy[0]).max() < 1e-5 * energy[0]
    undamped = ct.spring_cart(C=0.0, damping=0.0, n_modes=10)
    r = ct.response(undamped, t, [Q0_CART])
    y, yd = np.hstack([r.q, r.x]), np.hstack([r.v, r.xdot])
    e = 0.5 * np.einsum("ti,ij,tj->t", yd, undamped.M, yd) + 0.5 * np.einsum(
        "ti,ij,tj->t", y, undamped.K, y)
    assert np.ptp(e) < 1e-9 * e[0]


def test_structure_equation_with_the_liquid_loads(cart, pend):
    """The structure's own equation holds with the liquid's loads (PHYSICS.md 2)."""
    t = np.linspace(0.0, 4.0, 201)
    r = ct.response(cart, t, [Q0_CART])
    loads = ct.liquid_loads(r)
    lhs = 356.0 * r.a[:, 0] + 266.83 * r.v[:, 0] + 20000.0 * r.q[:, 0]
    np.testing.assert_allclose(lhs, loads["F_x"], rtol=0, atol=1e-9 * 20000 * Q0_CART)
    assert loads["F_x"][0] == pytest.approx(-cart.liquid.m_0 * r.a[0, 0], rel=1e-12)  # -m_0 U'
    assert cart.liquid.m_0 == pytest.approx(250.0, rel=5e-5)
    q0 = math.radians(1.0)
    r = ct.response(pend, t, [q0])
    loads = ct.liquid_loads(r)
    lhs = 0.4 * r.a[:, 0] + 0.01 * r.v[:, 0] + 1.95 * G * 0.4 * r.q[:, 0]
    rhs = -(0.543 - 0.049) * loads["F_x"] - loads["M_O"]   # moment about +y at the pivot
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-9 * 1.95 * G * 0.4 * q0)


def test_level_start_and_wall_elevation(pend):
    """q0 > 0 tips the tank's right wall down: a surface level in the world stands
    q0 b / 2 above the still level at the right wall (0.5 % short at 40 modes: the missing
    high modes, b theta / (pi^2 N))."""
    q0 = math.radians(1.0)
    r = ct.response(pend, [0.0], [q0], surface="level")
    lq = pend.liquid
    assert r.wall_elevation("right")[0] == pytest.approx(q0 * lq.b / 2, rel=6e-3)
    assert r.wall_elevation("left")[0] == pytest.approx(-q0 * lq.b / 2, rel=6e-3)
    np.testing.assert_allclose(r.x[0], G * q0 / lq.omega**2, rtol=1e-12)
    mid = r.elevation([0.25 * lq.b])[0, 0]
    assert mid == pytest.approx(-0.25 * lq.b * q0, rel=2e-2)


def test_spring_cart_slosh_signs_and_size(cart):
    """Released at q0 > 0 the cart accelerates to -x, so the liquid piles up at the right
    wall first; linear elevations reach about 28 % of h (PHYSICS.md 5)."""
    t = np.linspace(0.0, 10.0, 10001)
    r = ct.response(cart, t, [Q0_CART])
    early = r.wall_elevation("right")[(t > 0.0) & (t < 0.2)]
    assert np.all(early > 0.0)
    np.testing.assert_allclose(r.wall_elevation("left"), -r.wall_elevation("right"), atol=1e-15)
    peak = np.abs(r.elevation([0.05])).max()
    assert 0.26 * 0.5 < peak < 0.29 * 0.5
    assert np.abs(r.wall_elevation()).max() == pytest.approx(0.28 * 0.5, abs=0.01 * 0.5)


def test_transmitted_damping_changes_the_cart_by_about_ten_percent(cart):
    t = np.linspace(0.0, 10.0, 2001)
    a = ct.response(cart, t, [Q0_CART]).q[:, 0]
    b = ct.response(ct.spring_cart(transmit_damping=True), t, [Q0_CART]).q[:, 0]
    assert 0.05 < np.abs(a - b).max() / Q0_CART < 0.15


# -------------------------------------------------------------------- Housner
def test_housner_two_mass_model(cart):
    h = ct.spring_cart(model="housner")
    lq = h.liquid
    m_l = 500.0
    assert lq.m_0 == pytest.approx(m_l * math.tanh(math.sqrt(3)) / math.sqrt(3), rel=1e-12)
    assert lq.m_n[0] == pytest.approx(m_l * math.sqrt(2.5) * math.tanh(math.sqrt(2.5)) / 3,
                                      rel=1e-12)
    assert lq.omega[0] == pytest.approx(math.sqrt(2 * G * math.sqrt(2.5)
                                                  * math.tanh(math.sqrt(2.5))), rel=1e-12)
    # a few per cent from the exact model (PHYSICS.md 3)
    ex = cart.liquid
    assert abs(lq.m_0 / ex.m_0_exact - 1) < 0.1
    assert abs(lq.m_n[0] / ex.m_n[0] - 1) < 0.05
    assert abs(lq.omega[0] / ex.omega[0] - 1) < 0.01
    w_h, w_e = ct.damped_modes(h)[0], ct.damped_modes(cart)[0]
    assert h.n_dof == 2
    np.testing.assert_allclose(w_h, w_e[:2], rtol=0.02)
    # its q(t): the paper's "remarkably similar plot"
    t = np.linspace(0.0, 10.0, 2001)
    qh = ct.response(h, t, [Q0_CART]).q[:, 0]
    qe = ct.response(cart, t, [Q0_CART]).q[:, 0]
    assert np.abs(qh - qe).max() < 0.08 * Q0_CART
    assert ct.initial_acceleration(h, [Q0_CART])[0] == pytest.approx(
        -20000 * Q0_CART / (356 + lq.m_0), rel=1e-12)
    with pytest.raises(ValueError):
        ct.couple(ct.linear_structure(1.0, 0.0, 1.0, a=0.0, beta=1.0), lq)
    with pytest.raises(ValueError):
        r = ct.response(h, t[:3], [Q0_CART])
        r.wall_elevation()


def test_rigid_and_empty_limits():
    t = np.linspace(0.0, 2.0, 11)
    rigid = ct.spring_cart(model="rigid")
    assert ct.natural_frequencies(rigid)[0] == pytest.approx(math.sqrt(20000 / 856), rel=1e-12)
    assert ct.natural_frequencies(ct.spring_cart(model="none"))[0] == pytest.approx(
        math.sqrt(20000 / 356), rel=1e-12)
    r = ct.response(rigid, t, [Q0_CART])
    assert r.x.shape == (t.size, 0)
