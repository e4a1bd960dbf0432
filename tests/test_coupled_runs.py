"""Coupled runs (issue 3 "Evidence"): sloshpin.run_coupled against the independent linear
coupled oracle tests/coupled_theory.py and against conservation laws. g = 9.8 throughout.

Numbers below are measured on this machine kind. The tolerances are the README's bounds,
each above the measured value by the margin stated; the references are the oracle's linear
theory and the conservation laws, never an earlier run.

Small amplitude, spring-cart (q0 = 2 mm, K = 20000, C = 266.83, liquid damping 0.05, flat
start, default dt = T_1/50 = 0.0236 s, smoothing every 5 steps), 10 s, max |q - q_ct| / q0:
    N = 20: 0.71 %   N = 40: 0.18 %   N = 80: 0.044 %      (order 2; dt = 0.01 at N = 20: 0.76 %)
  wall elevation, max error / max elevation: 7.8 % / 3.2 % / 1.3 %.
  Re-measured: q 0.707 % (N = 20), 0.183 % (N = 40), order 1.95; elevation 7.7 % / 3.1 %.
  Asserted: 0.3 % of q0 at N = 40 (the README's bound, margin 1.64), 1 % at N = 20 (margin
  1.41), the error falling > 2.5x (second order; measured 3.9x); elevation 5 % at N = 40
  (margin 1.6).
Small amplitude, pendulum (q0 = 1 deg, C = 0.01, no pin friction, damping 0.15, level start:
the oracle's "level" is the same surface, horizontal in the world), 10 s:
    q: N = 20: 0.10 %, N = 40: 0.05 % of q0 (dt = T_1/25 at N = 20: 0.03 %);
    wall elevation (0.85 mm peak): 3.7 % / 2.3 %. Re-measured: q 0.097 % (N = 20), 0.053 %
    (N = 40); elevation 3.8 % / 2.4 %.
  The liquid changes this q(t) little: the oracle's exact vs rigid-liquid responses differ by
  2.3 % of q0, exact vs no liquid by 5.0 %; asserted at N = 20: 0.15 % of q0 (the README's
  bound, margin 1.55, 15 times below the rigid liquid's difference) and 6 % on the elevation
  (margin 1.6).
Energy, no damping, no friction, liquid damping 0 (drift = max |E(t) - E(0)| over 10 s
relative to E(0) - E_rest, the energy above the system at rest; the absolute E holds
constant offsets of ~1500 J for the cart):
    spring-cart q0 = 0.02 m (4 J), smoothing off:  N = 20: 0.16 %  N = 40: 0.028 %
        N = 80: 0.016 %  (dt / 2 at N = 40: 0.045 %: the spatial error dominates)
    pendulum q0 = 5 deg (0.038 J), flat start, smoothing every 5 steps: N = 20: 0.25 %
        N = 40: 0.045 %. With smoothing off the pendulum breaks down (see below).
  Re-measured: spring-cart 0.24 % (N = 20), 0.017 % (N = 40); pendulum 0.23 % / 0.035 %.
  Asserted: 0.06 % at N = 40 (the README's bound; margins 3.5 cart, 1.7 pendulum), 0.5 % at
  N = 20 (margin 2.1), and the drift falling by more than 4x from N = 20 to 40 (second order;
  measured 14x and 6.6x). Without smoothing, the pendulum over 2 s at N = 20: 2.0e-5.
Momentum, K = 0, C = 0, liquid damping 0, mode-1 start (20 mm): the centre of mass of cart
plus liquid, (M + m_l) q + rho E int x (xi - h) dx, must move uniformly. Its largest deviation
relative to the cart's momentum exchange (max |M (q - v0 t)|, 3.4 kg m):
    v0 = 0, smoothing off: N = 20: 0.17 %, N = 40: 0.046 %;  v0 = 0.1 m/s, smoothing every 5
    steps: N = 20: 0.85 %, N = 40: 0.31 % (the smoothing moves the liquid's centroid a little).
  Re-measured: v0 = 0: 0.171 % (N = 20), 0.058 % (N = 40); v0 = 0.1: 0.80 % / 0.108 %.
  Asserted: 0.3 % (v0 = 0, N = 20; the README's bound, margin 1.75); v0 = 0.1: 1.5 % at
  N = 20 (margin 1.9), 0.2 % at N = 40 (margin 1.85), decreasing with N.
  M q-dd = f_x to round-off (the liquid's f_x is the only horizontal force on the cart).
Paper pendulum (the bundled demo sloshpin/data/pendulum.toml: -26 deg, level start, pin
friction, damping 0.15, dt = 0.0037, smoothing every step; elements = 20), 10 s: completes.
  Peak wall elevation |xi - h| per 1-s window: 23.9 mm in [0, 1) s, 2.8 in [1, 2), 1.3 in
  [4, 5) (5.3 % of the first), 1.0 in [9, 10). What is left after ~2 s is the response forced
  by the swinging (the pin friction's square-wave torque has harmonics near the slosh
  frequency), not free slosh: the wall elevation of the linear modal equations driven by the
  run's own tank motion (PHYSICS.md 2, masses of tests/coupled_theory.py) matches the BEM
  within 0.49 mm over [4, 10] s at N = 20 (0.42 mm at N = 40), 2.0 % of the initial 23.9 mm;
  in [0, 1) s they differ by 11.3 mm (the strongly nonlinear start). 10 s take ~15 s.
  Asserted: completed, window [4, 5) below 10 % of [0, 1), residual below 5 %; the summary's
  slosh_decay (range per first-mode period; settled 1.11 s here) says settled by 4 s.
Liquid models: "frozen" is the rigid-liquid system (cart 4.8337 rad/s, pendulum 4.3638 rad/s),
"none" the bare structure (7.4953, 4.3715 rad/s): each follows its own oracle (cart 1.6e-5 /
6.1e-5 of q0, pendulum 6.7e-4 / 6.4e-4; zero-crossing frequencies 4.36371 / 4.37141 rad/s).

Defects found here, since fixed (the BEM now solves for phi - U.r, so a tank's translation
cannot excite the surface), and kept as tests:
- A tank translating at constant velocity is not Galilean invariant: a flat surface moving
  at 1 m/s should stay flat, but grows from round-off at ~0.7 U N / b per second at the
  leading wall (N = 40: 27 /s, breakdown at 1.2 s; the same with the motion prescribed, so it
  is the liquid model's). Without smoothing it also stops the momentum run with v0 = 0.1 m/s
  (at 4.1 s, N = 20).
- Without smoothing the pendulum (5 deg, flat or level start) breaks down within 0.5 s at the
  wall nodes, even at 1 deg (level start, N = 40, 2.1 s). Most likely the same defect: the
  pendulum tank's translation is what triggers it (a prescribed sway of the pendulum tank,
  47 mm at 1.44 s, breaks down at 0.27 s; a 5 deg pitch about the tank origin does not).
"""

from __future__ import annotations

import math
from dataclasses import replace

import coupled_theory as ct
import numpy as np
import pytest
from test_structure import CART, PEND

import sloshpin
from sloshpin import Initial, JointElements, Output, Simulation, run_coupled
from sloshpin.coupling import CoupledModel
from sloshpin.demos import demo_path
from sloshpin.liquid import Bem2dLiquid, Discretisation, TankKinematics

G = 9.8


def _run(system, q0, v0=None, mode="bem2d", surface="flat", amplitude=0.0, elements=20,
         dt=None, smoothing=5, duration=10.0, probes=(), sample=None):
    res = run_coupled(system.with_overrides(liquid={"model": mode}), q0=q0, v0=v0,
                      initial=Initial(surface=surface, surface_amplitude=amplitude),
                      simulation=Simulation(duration=duration, dt=dt, elements=elements,
                                            gravity=G, smoothing_every=smoothing),
                      output=Output(probes=probes, sample_interval=sample), progress=False)
    return res


def _cart(k=20000.0, c=266.83, damping=0.05):
    return sloshpin.load(CART).with_overrides(
        liquid={"damping": damping}, joints={"slider": JointElements(stiffness=k, damping=c)})


def _pendulum(c=0.01, damping=0.15, pin_coefficient=0.0):
    el = JointElements(damping=c, pin_coefficient=pin_coefficient,
                       pin_radius=0.0125 if pin_coefficient else 0.0)
    return sloshpin.load(PEND).with_overrides(liquid={"damping": damping},
                                              joints={"pivot": el})


def _err(res, oracle, q0):
    return float(np.abs(res.q[:, 0] - oracle.q[:, 0]).max() / abs(q0))


# ------------------------------------------------------------------ small amplitude
@pytest.fixture(scope="module")
def cart_small():
    s = _cart()
    return {n: _run(s, [0.002], elements=n, probes=(0.0, 1.0)) for n in (20, 40)}


def test_spring_cart_small_amplitude_matches_linear_theory(cart_small):
    oracle = ct.spring_cart(g=G)
    err, elev = {}, {}
    for n, res in cart_small.items():
        assert res.status == "completed" and res.t[-1] == pytest.approx(10.0)
        r = ct.response(oracle, res.t, [0.002], surface="flat")
        err[n] = _err(res, r, 0.002)
        eta = r.elevation([0.0, 1.0])
        elev[n] = np.abs(res.probe_elevation - 0.5 - eta).max() / np.abs(eta).max()
    # the README's 0.3 % at N = 40 (measured 0.183 %); 1 % at N = 20 (0.707 %)
    assert err[20] < 0.01 and err[40] < 0.003, err
    assert err[40] < err[20] / 2.5, err             # second order: measured 3.9x
    assert elev[40] < 0.05 and elev[40] < elev[20], elev   # measured 3.1 %


@pytest.fixture(scope="module")
def pendulum_small():
    return _run(_pendulum(), [math.radians(1.0)], surface="level", elements=20,
                probes=(0.0, 0.098))


def test_pendulum_small_amplitude_matches_linear_theory(pendulum_small):
    res, q0 = pendulum_small, math.radians(1.0)
    assert res.status == "completed"
    r = ct.response(ct.pendulum(g=G, damping=0.15), res.t, [q0], surface="level")
    assert _err(res, r, q0) < 1.5e-3           # the README's 0.15 % (measured 0.097 %, N = 20)
    eta = r.elevation([0.0, 0.098])
    assert np.abs(eta).max() == pytest.approx(0.85e-3, rel=0.01)
    assert np.abs(res.probe_elevation - 0.049 - eta).max() < 0.06 * np.abs(eta).max()
    # the tolerance separates the liquid models: rigid liquid and no liquid lie outside it
    for model in ("rigid", "none"):
        other = ct.response(ct.pendulum(g=G, model=model), res.t, [q0])
        assert np.abs(other.q[:, 0] - r.q[:, 0]).max() / q0 > 0.02


# ------------------------------------------------------------------ liquid models
def _frequency(t, q):
    """Mean angular frequency from the zero crossings of q (linear interpolation)."""
    i = np.flatnonzero(np.sign(q[:-1]) != np.sign(q[1:]))
    tc = t[i] - q[i] * (t[i + 1] - t[i]) / (q[i + 1] - q[i])
    return math.pi / np.polyfit(np.arange(tc.size), tc, 1)[0]


@pytest.mark.parametrize("mode, model", [("frozen", "rigid"), ("none", "none")])
def test_spring_cart_frozen_and_removed_liquid(cart_small, mode, model):
    res = _run(_cart(), [0.002], mode=mode)
    oracle = ct.response(ct.spring_cart(g=G, model=model), res.t, [0.002])
    assert _err(res, oracle, 0.002) < 1e-3
    bem = cart_small[20]
    # sloshing matters here (the runs' default steps differ: compare at res's times)
    assert np.abs(res.q[:, 0] - np.interp(res.t, bem.t, bem.q[:, 0])).max() > 0.3 * 0.002
    w = ct.natural_frequencies(ct.spring_cart(g=G, C=0.0, model=model))[0]
    assert w == pytest.approx({"rigid": 4.8337, "none": 7.4953}[model], abs=1e-4)


@pytest.mark.parametrize("mode, model, omega", [("frozen", "rigid", 4.3638),
                                                ("none", "none", 4.3715)])
def test_pendulum_frozen_and_removed_liquid(pendulum_small, mode, model, omega):
    q0 = math.radians(1.0)
    res = _run(_pendulum(), [q0], mode=mode, sample=0.005)
    oracle = ct.response(ct.pendulum(g=G, model=model), res.t, [q0])
    assert _err(res, oracle, q0) < 3e-3       # sin q vs q: 8e-4 of q0 over 10 s
    assert ct.natural_frequencies(ct.pendulum(g=G, model=model))[0] == pytest.approx(
        omega, abs=1e-4)
    assert _frequency(res.t, res.q[:, 0]) == pytest.approx(omega, abs=5e-4)
    # the BEM run sits between: the coupled pendulum mode is 4.3648 rad/s
    assert ct.natural_frequencies(ct.pendulum(g=G))[0] == pytest.approx(4.3648, abs=1e-4)


# ------------------------------------------------------------------ energy
def _rest_energy(system, elements):
    """E of the system at rest at q = 0 with the still liquid (the reference level)."""
    liq = Bem2dLiquid(system.tank, system.liquid, G, Discretisation(elements))
    cm = CoupledModel(system, liq, gravity=G)
    y = liq.state0(Initial(), TankKinematics.at_rest(G))   # flat, with the tank (at rest)
    st = cm.evaluate(0.0, np.zeros(system.nq), np.zeros(system.nv), y, energy=True)
    return st.kinetic + st.potential + st.liquid_kinetic + st.liquid_potential


def _drift(res, e_rest):
    e = res.energy.sum(axis=1)
    return float(np.abs(e - e[0]).max() / (e[0] - e_rest))


def test_spring_cart_energy_is_conserved():
    s = _cart(c=0.0, damping=0.0)
    drift, dt = {}, None
    for n in (40, 20):  # N = 20 at N = 40's default step: the order is the mesh's
        res = _run(s, [0.02], elements=n, smoothing=0, dt=dt)
        dt = res.summary["time_step"]
        assert res.status == "completed", res.message
        e0 = res.energy[0].sum() - _rest_energy(s, n)
        assert e0 == pytest.approx(0.5 * 20000.0 * 0.02 ** 2, rel=1e-9)   # the spring's 4 J
        drift[n] = _drift(res, _rest_energy(s, n))
    # the README's 0.06 % at N = 40 (measured 0.017 %); 0.5 % at N = 20 (0.24 %)
    assert drift[20] < 5e-3 and drift[40] < 6e-4, drift
    assert drift[40] < drift[20] / 4, drift         # second order: measured 14x


def test_pendulum_energy_is_conserved():
    s = _pendulum(c=0.0, damping=0.0)
    drift, dt = {}, None
    for n in (40, 20):  # N = 20 at N = 40's default step: the order is the mesh's
        res = _run(s, [math.radians(5.0)], elements=n, smoothing=5, dt=dt)
        dt = res.summary["time_step"]
        assert res.status == "completed", res.message
        drift[n] = _drift(res, _rest_energy(s, n))
    # the README's 0.06 % at N = 40 (measured 0.035 %); 0.5 % at N = 20 (0.23 %)
    assert drift[20] < 5e-3 and drift[40] < 6e-4, drift
    assert drift[40] < drift[20] / 4, drift         # second order: measured 6.6x


def test_pendulum_energy_without_smoothing():
    # was a strict xfail until the BEM solved for phi - U.r (Galilean split)
    s = _pendulum(c=0.0, damping=0.0)
    res = _run(s, [math.radians(5.0)], elements=20, smoothing=0, duration=2.0)
    assert res.status == "completed", res.message
    assert _drift(res, _rest_energy(s, 20)) < 5e-3      # measured 2.0e-5 over 2 s


# ------------------------------------------------------------------ momentum
def _first_moment(res, width, rho_e):
    """rho E times the integral of x xi over the surface polygon (x from the centre line)."""
    x = res.surface_x - 0.5 * width
    xi = res.surface_elevation
    dx = np.diff(x)
    return rho_e * np.sum(dx / 6.0 * (2 * x[:-1] * xi[:, :-1] + x[:-1] * xi[:, 1:]
                                      + x[1:] * xi[:, :-1] + 2 * x[1:] * xi[:, 1:]), axis=1)


def _momentum_check(res, v0):
    m_cart, m_total = 356.0, 856.0
    # the only horizontal force on the cart is the liquid's f_x
    fx = res.wrench[:, 0]
    np.testing.assert_allclose(m_cart * res.qdd[:, 0], fx, rtol=0,
                               atol=1e-9 * np.abs(fx).max())
    com = m_total * res.q[:, 0] + _first_moment(res, 1.0, 1000.0)
    uniform = com[0] + m_total * v0 * res.t
    exchange = np.abs(m_cart * (res.q[:, 0] - v0 * res.t)).max()
    assert exchange > 3.0                     # the slosh does move the cart (3.4 kg m)
    return float(np.abs(com - uniform).max() / exchange)


def test_momentum_of_cart_and_liquid_at_rest_start():
    res = _run(_cart(k=0.0, c=0.0, damping=0.0), [0.0], [0.0], surface="mode1",
               amplitude=0.02, smoothing=0)
    assert res.status == "completed", res.message
    assert _momentum_check(res, 0.0) < 3e-3    # the README's 0.3 % (measured 0.171 %, N = 20)


def test_momentum_of_cart_and_liquid_moving():
    s = _cart(k=0.0, c=0.0, damping=0.0)
    dev = {}
    for n in (20, 40):
        res = _run(s, [0.0], [0.1], surface="mode1", amplitude=0.02, elements=n, smoothing=5)
        assert res.status == "completed", res.message
        dev[n] = _momentum_check(res, 0.1)
    # measured 0.80 % (N = 20), 0.108 % (N = 40)
    assert dev[20] < 0.015 and dev[40] < 2e-3 and dev[40] < dev[20], dev


def test_uniformly_moving_cart_keeps_a_flat_surface():
    # Galilean invariance (was a strict xfail: the surface grew at ~0.7 U N / b per s)
    res = _run(_cart(k=0.0, c=0.0, damping=0.0), [0.0], [1.0], elements=40, smoothing=0,
               duration=2.0)
    assert res.status == "completed", res.message
    assert np.abs(res.surface_elevation - 0.5).max() < 1e-9
    np.testing.assert_allclose(res.v[:, 0], 1.0, rtol=0, atol=1e-9)


# ------------------------------------------------------------------ the paper's pendulum
@pytest.fixture(scope="module")
def paper_pendulum():
    sc = sloshpin.load_scenario(demo_path("pendulum"))
    st = sc.structure
    assert st.q0 == [pytest.approx(math.radians(-26.0))] and sc.initial.surface == "level"
    assert sc.simulation.dt == 0.0074 and sc.simulation.smoothing_every == 1
    assert st.system.joints["pivot"].pin_coefficient == 0.4
    assert st.system.liquid.damping == 0.15
    sim = replace(sc.simulation, elements=20)
    res = run_coupled(st.system, st.q0, st.v0, st.controller, sc.initial, sim,
                      replace(sc.output, sample_interval=2 * sim.dt), progress=False)
    return st.system, res


def test_paper_pendulum_runs_and_the_slosh_decays(paper_pendulum):
    system, res = paper_pendulum
    assert res.status == "completed", res.message
    assert res.t[-1] == pytest.approx(10.0)
    assert np.all(np.isfinite(res.q)) and np.all(np.isfinite(res.surface_elevation))
    np.testing.assert_allclose(res.volume, 0.098 * 0.049 * 0.098, rtol=1e-9)
    assert res.q[0, 0] == pytest.approx(math.radians(-26.0))
    assert np.abs(res.q[-1, 0]) < np.abs(res.q[0, 0]) / 2       # friction takes its toll
    eta = res.probe_elevation - system.tank.fill                  # both walls
    t = res.t

    def peak(a, b, x=eta):
        return float(np.nanmax(np.abs(x[(t >= a) & (t < b)])))

    first = peak(0.0, 1.0)
    assert first == pytest.approx(0.049 * math.tan(math.radians(26.0)), rel=0.05)
    assert peak(4.0, 5.0) < 0.10 * first
    assert peak(9.0, 10.0) < peak(4.0, 5.0)
    # what is left is forced by the swinging, not free slosh
    t_lin, eta_lin = ct.forced_wall_elevation(system, res, G, -float(res.q[0, 0]))
    assert t_lin[-1] > 9.9
    resid = np.full_like(eta, np.nan)
    resid[:t_lin.size] = eta[:t_lin.size] - eta_lin
    assert peak(4.0, t_lin[-1] + 1e-9, resid) < 0.05 * first
    assert peak(0.0, 1.0, resid) > 0.3 * first          # the strongly nonlinear start
    # the summary states the decay: wall-elevation range per first-mode period
    decay = res.summary["slosh_decay"]
    period = decay["period"]
    assert period == pytest.approx(2 * math.pi / system.tank.natural_frequency(1, G))
    walls = res.surface_elevation[t <= period][:, [0, -1]]
    assert decay["ranges"][0] == pytest.approx(np.ptp(walls, axis=0).max(), rel=1e-12)
    assert decay["settled_time"] is not None and decay["settled_time"] <= 4.0
