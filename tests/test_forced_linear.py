"""Small-amplitude prescribed motion against the linear modal solution (PHYSICS.md section 2).

Fig. 5 tank (b = 1, h = 0.5, E = 1, rho = 1000, g = 9.8, damping 0.05, so mu = 0.1 omega_1),
flat surface, liquid moving with the tank at t = 0 (so e_n = e_n' = 0; the "rest" start
below too), default numerics (elements 40, dt = T_1/50, smoothing every 5 steps), 6 s.

* sway x(t) = A sin(2 pi t / T_p), A = 1 mm, T_p = 1.6 s;
* pitch about the tank origin, theta_code(t) = A sin(2 pi t / T_p), A = 0.002 rad: the linear
  theory is written for a CCW tilt about O, so theta = -theta_code, theta'' = -alpha and
  U'_O = h alpha (the origin is fixed; O is h above it), and the code's moment about the
  origin is m_y = -M_O + h F_x (``linear_theory``). This exercises the rotating frame, the
  rotation potential of the initial state and of the damping, and the moment.

The oracle sums the odd modes to n = 401 (changing it to 4001 moves the probe elevation by
3e-6 of its peak, the loads by 5e-7). Errors below are max over 6 s, relative to the peak of
the linear signal (probe 0.05 m from the left wall; loads without the hydrostatic weight):

    sway A = 1 mm     N=20     N=40     N=80      (measured at commit fbfe13e)
      elevation       1.00 %   0.55 %   0.48 %
      f_x             0.40 %   0.10 %   0.03 %
      m_y             0.44 %   0.11 %   0.03 %
    pitch 0.002 rad
      elevation       0.68 %   0.35 %   0.30 %
      f_x             0.36 %   0.09 %   0.02 %
      m_y             0.38 %   0.09 %   0.02 %

The elevation difference that remains at N = 80 is physics, not numerics: it scales with the
amplitude (second-order terms). Sway elevation error against A and N:

    A         N=40     N=80
    0.25 mm   0.24 %   0.14 %
    0.5 mm    0.34 %   0.25 %
    1 mm      0.55 %   0.48 %

so the amplitude-independent (discretisation) part is about 0.15 % at N = 40 and halves or
better at N = 80. dt = T_1/200 instead of T_1/100: 0.56 % (no change); smoothing off instead
of every 10 steps: 0.55 % (no change). The loads converge at 2nd order.

The same with the liquid at absolute rest at t = 0 (``velocity = "rest"``: an impulsive start,
e_n'(0) = k_n T_n a_n - 2 theta' X_n from Phi = 0 on the surface, see ``linear_theory``; it
differs from the with-tank start by 39 % (sway) and 9.5 % (pitch) of the peak):

    rest start        N=20     N=40     N=80
      sway elevation  4.3 %    1.54 %   0.93 %
      sway f_x        1.06 %   0.28 %   0.10 %
      pitch elevation 3.2 %    1.23 %   0.70 %
      pitch f_x       0.68 %   0.18 %   0.06 %

Slower than the with-tank start because the impulsive start excites every mode
(e_n'(0) ~ 1/n) and is singular at the walls (the whole surface, walls included, is off by
3.1 % at N = 40 just after the start, so only the probe and the loads are checked there).

Re-measured at the defaults (N = 40, dt = T_1/50, smoothing every 5 steps), max error / peak:

                    probe    surface   f_x      m_y
    sway            0.55 %   0.67 %    0.10 %   0.11 %
    pitch           0.35 %   0.45 %    0.09 %   0.09 %
    sway, rest      1.54 %   -         0.28 %   0.31 %
    pitch, rest     1.23 %   -         0.18 %   0.19 %

Tolerances (the README's bounds, inside the issue's 3 % elevation / 1 % loads): with-tank
start, elevation at the probe and over the whole surface 1 % of the peak (margins 1.8 and 1.5
for sway, 2.9 and 2.2 for pitch), loads 0.2 % (margin 1.8); rest start, elevation 3 % (margin
1.9), loads 0.5 % (margin 1.6).

Static tilt (a tank held at theta = 0.1 and -0.25 rad with a level surface): exact
hydrostatic equilibrium, so the surface stays put (1e-10 m) and the wrench is the weight in
tank axes, with the moment of the weight at the trapezoid's centroid (1e-9 relative).

Heave z(t) = A sin(2 pi t / T), A = 1 cm, T = 1 s: a flat surface stays flat and moves with
the tank exactly, and the pressure is hydrostatic in the effective gravity g + a_z, so
f_z = -rho b h E (g + a_z) and f_x = m_y = 0 to round-off (observed 1e-12 relative).
"""

from __future__ import annotations

import functools
import math

import linear_theory as lt
import numpy as np
import pytest
from conftest import G
from scipy.integrate import solve_ivp

from sloshpin import (
    Initial,
    Liquid,
    Output,
    Simulation,
    Still,
    Tank,
    heave,
    pitch,
    run_prescribed,
    sway,
)

B, H, E, RHO, DAMPING, TP = 1.0, 0.5, 1.0, 1000.0, 0.05, 1.6
PROBE = 0.05
TANK = Tank(width=B, height=1.0, depth=E, fill=H)


@functools.cache
def forced(axis, amplitude, velocity="with-tank", elements=40, duration=6.0):
    motion = sway(amplitude, TP) if axis == "sway" else pitch(amplitude, TP)
    res = run_prescribed(TANK, Liquid(density=RHO, damping=DAMPING), motion,
                         Initial(surface="flat", velocity=velocity),
                         Simulation(duration=duration, elements=elements, gravity=G),
                         Output(probes=(PROBE,), sample_interval=0.02), progress=False)
    assert res.status == "completed", res.message
    lin = lt.prescribed_harmonic(B, H, E, RHO, G, DAMPING, axis, amplitude, TP, res.t,
                                 velocity=velocity)
    return res, lin


@pytest.fixture(scope="module",
                params=[("sway", 1e-3, "with-tank"), ("pitch", 2e-3, "with-tank"),
                        ("sway", 1e-3, "rest"), ("pitch", 2e-3, "rest")],
                ids=["sway", "pitch", "sway-rest", "pitch-rest"])
def case(request):
    axis, amplitude, velocity = request.param
    res, lin = forced(axis, amplitude, velocity)
    return f"{axis} ({velocity})", res, lin


#: (elevation, loads) bounds, fractions of the linear signal's peak (module docstring)
TOLERANCE = {"with-tank": (0.01, 0.002), "rest": (0.03, 0.005)}


def tolerance(label):
    return TOLERANCE["rest" if label.endswith("(rest)") else "with-tank"]


def rel_max(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_probe_elevation_matches_linear_modal_solution(case):
    axis, res, lin = case
    eta = lin.elevation([PROBE])[:, 0]
    got = res.probe_elevation[:, 0] - H
    err = rel_max(got, eta)
    i = int(np.argmax(np.abs(got - eta)))
    limit = tolerance(axis)[0]
    assert err < limit, (f"{axis}: probe elevation differs from linear theory by {err:.2%} of "
                         f"its peak {np.max(np.abs(eta)):.3e} m (worst at t = {res.t[i]:.2f} s: "
                         f"{got[i]:.4e} vs {eta[i]:.4e} m; limit {limit:.1%})")
    # the response is not trivially small: mode 1 is driven near resonance
    assert np.max(np.abs(eta)) > 1e-3


# Not for the impulsive ("rest") starts: there the linear surface velocity is singular at the
# walls (e_n'(0) ~ 1/n), so the probe and the loads are checked instead.
@pytest.mark.parametrize("axis,amplitude", [("sway", 1e-3), ("pitch", 2e-3)])
def test_whole_surface_matches_linear_solution(axis, amplitude):
    # the whole surface, not only the probe: a sign error in the frame would show here
    res, lin = forced(axis, amplitude)
    eta = lin.elevation(res.surface_x)
    err = rel_max(res.surface_elevation - H, eta)
    assert err < 0.01, f"{axis}: surface differs from linear theory by {err:.2%} of the peak"


@pytest.mark.parametrize("column,name", [(0, "f_x"), (4, "m_y")])
def test_loads_match_linear_formula(case, column, name):
    axis, res, lin = case
    want = lin.f_x if name == "f_x" else lin.m_y
    got = res.wrench[:, column]
    err = rel_max(got, want)
    i = int(np.argmax(np.abs(got - want)))
    limit = tolerance(axis)[1]
    assert err < limit, (f"{axis}: {name} differs from the linear load formula by {err:.2%} of "
                         f"its peak {np.max(np.abs(want)):.3f} (t = {res.t[i]:.2f} s: "
                         f"{got[i]:.4f} vs {want[i]:.4f}; limit {limit:.1%})")


def test_vertical_force_is_the_weight(case):
    axis, res, lin = case
    weight = RHO * B * H * E * G
    err = np.max(np.abs(res.wrench[:, 2] + weight)) / weight
    assert err < 1e-4, f"{axis}: f_z deviates from -m_l g by {err:.1e} of it"
    assert np.all(res.wrench[:, [1, 3, 5]] == 0.0)


def test_oracle_modal_solution_solves_the_ode():
    # the closed-form harmonic response against a direct numerical integration
    cf = lt.coefficients(B, H, G, n_max=5)
    w = 2 * math.pi / TP
    mu = DAMPING * 2 * cf.omega[0]
    c = np.array([0.3, -0.02, 0.004])
    t = np.linspace(0.0, 6.0, 301)
    e, ed = lt.harmonic_modal_response(c, cf.omega, mu, w, t)
    for j in range(3):
        def rhs(tt, y, j=j):
            return [y[1], c[j] * math.sin(w * tt) - mu * y[1] - cf.omega[j] ** 2 * y[0]]

        sol = solve_ivp(rhs, (0.0, 6.0), [0.0, 0.0], t_eval=t, rtol=1e-11, atol=1e-14)
        np.testing.assert_allclose(e[:, j], sol.y[0], atol=1e-8 * np.max(np.abs(sol.y[0])))
        np.testing.assert_allclose(ed[:, j], sol.y[1], atol=1e-8 * np.max(np.abs(sol.y[1])))


def test_heave_keeps_surface_flat_and_force_hydrostatic():
    amp, period = 0.01, 1.0
    res = run_prescribed(TANK, Liquid(density=RHO, damping=DAMPING), heave(amp, period),
                         Initial(surface="flat", velocity="with-tank"),
                         Simulation(duration=2.0, gravity=G),
                         Output(probes=(PROBE, 0.5), sample_interval=0.02), progress=False)
    assert res.status == "completed", res.message
    flat = np.max(np.abs(res.surface_elevation - H))
    assert flat < 1e-10, f"the surface left the flat state by {flat:.1e} m"
    w = 2 * math.pi / period
    a_z = -amp * w * w * np.sin(w * res.t)
    want = -RHO * B * H * E * (G + a_z)
    err = np.max(np.abs(res.wrench[:, 2] - want)) / (RHO * B * H * E * G)
    assert err < 1e-9, f"f_z differs from -rho b h E (g + a_z) by {err:.1e} of the weight"
    others = np.max(np.abs(res.wrench[:, [0, 4]]))
    assert others < 1e-9 * RHO * B * H * E * G, f"f_x, m_y should vanish: {others:.1e}"
    # the pose (x, y, z, qx, qy, qz, qw): heave moves z only, the tank stays upright
    np.testing.assert_allclose(res.tank_pose[:, 2], amp * np.sin(w * res.t), atol=1e-15)
    assert np.all(res.tank_pose[:, [0, 1, 3, 4, 5, 6]] == [0, 0, 0, 0, 0, 1])


@pytest.mark.parametrize("theta", [0.1, -0.25])
def test_static_tilt_with_level_surface_is_at_rest(theta):
    """A tank held tilted, surface level in the world: exact hydrostatic equilibrium.

    The liquid's force on the tank is its weight, in tank axes m_l g (sin theta, -cos theta)
    (up = (-sin theta, cos theta) for sloshpin's theta), and the moment about the origin is
    that of the weight at the centroid of the trapezoid the liquid fills.
    """
    res = run_prescribed(TANK, Liquid(density=RHO, damping=DAMPING), Still((0.0, 0.0, theta)),
                         Initial(surface="level"), Simulation(duration=0.5, gravity=G),
                         Output(sample_interval=0.1), progress=False)
    assert res.status == "completed", res.message
    x = res.surface_x - 0.5 * B
    xi0 = H + math.tan(theta) * x
    np.testing.assert_allclose(res.surface_elevation[0], xi0, atol=1e-15)
    drift = np.max(np.abs(res.surface_elevation - xi0))
    assert drift < 1e-10, f"the level surface moved by {drift:.1e} m"
    m_l = RHO * B * H * E
    # centroid of the trapezoid under z = h + tan(theta) x
    slope = math.tan(theta)
    x_c = slope * B**3 / 12 / (B * H)
    z_c = (H * H * B + slope**2 * B**3 / 12) / 2 / (B * H)
    f_x, f_z = m_l * G * math.sin(theta), -m_l * G * math.cos(theta)
    want = np.array([f_x, f_z, z_c * f_x - x_c * f_z])
    got = res.wrench[:, [0, 2, 4]]
    err = np.max(np.abs(got - want), axis=0) / (m_l * G * np.array([1, 1, B]))
    assert np.all(err < 1e-9), f"wrench {got[0]} vs weight {want}: errors {err}"
