"""Volume and energy (PHYSICS.md section 6) with damping 0 and no smoothing.

Energy of the liquid: result.energy columns 2 (kinetic, (1/2) rho E loop-integral of
phi dphi/dn) and 3 (potential relative to the still liquid). Fig. 5 tank (b = 1, h = 0.5).

1. Tank at rest, mode-1 start of amplitude 0.05 m (10 % of h: moderately nonlinear), five
   periods. Relative energy error max |E - E_0| / E_0 (measured at commit fbfe13e):

       dt = T_1/100:  N = 20: 6.2e-5   N = 40: 1.5e-5   (order 2.1)
       N = 40:        dt = T_1/100, /200, /400: 1.5e-5 (unchanged: the spatial error rules)

   Re-measured: 6.2e-5 (N = 20), 1.47e-5 (N = 40), order 2.07. Asserted: 3e-5 at N = 40, the
   README's bound (margin 2.0; the issue's criterion was 0.5 %), and order >= 1.5 from N = 20
   to 40 (second order expected). The time integration's share shows at
   coarse steps (N = 20), as the secular drift (mean of E over the last period minus over
   the first, / E_0):

       dt = T_1/15: -6.0e-3   T_1/30: -2.0e-4   T_1/60: -7.6e-6    (orders 4.9, 4.7; RK4;
       re-measured: ratios 30 and 26)

   asserted: the drift falls by more than 8 per halving (order >= 3).
   Volume: constant to 7e-16 relative (asserted 1e-12).

2. Forced energy balance: sway A = 25 mm (the Fig. 5 amplitude), T_p = 1.6 s, pitch
   0.02 rad about the tank origin, and a sum of sway, pitch and heave (the rotating frame's
   Omega x U terms), 3 s. The liquid's energy change equals the work of the
   tank on it, int -(f . U + m_y omega) dt with U the tank origin's velocity in tank axes
   (the power of the wall pressure on the moving walls). Residual max |dE - W| / max |dE|
   (power integrated by a cubic spline of the per-step samples; trapezoid adds an O(dt^2)
   quadrature error of 2e-4):

       sway   N = 20: 6.3e-4   N = 40: 1.6e-4   (dt / 2: 1.55e-4)
       pitch  N = 20: 3.6e-4   N = 40: 1.0e-4   (dt / 2: 1.04e-4)
       sum    N = 20: 6.5e-4   N = 40: 2.1e-4

   Re-measured at the default dt = T_1/50 (N = 20 / 40, order): sway 5.9e-4 / 1.49e-4 (2.0),
   pitch 3.6e-4 / 1.00e-4 (1.85), sum 9.7e-4 / 2.95e-4 (1.71).
   Asserted: below 5e-4 at N = 40, the README's bound (margin 1.7 for the sum, 3.4 and 5 for
   sway and pitch), and falling with N at order >= 1.5.
"""

from __future__ import annotations

import math

import linear_theory as lt
import numpy as np
import pytest
from conftest import G
from scipy.interpolate import CubicSpline

from sloshpin import Initial, Liquid, Output, Simulation, Tank, heave, pitch, run_prescribed, sway

B, H = 1.0, 0.5
TANK = Tank(width=B, height=1.0, depth=1.0, fill=H)
T1 = 2 * math.pi / float(lt.omega(B, H, [1], G)[0])


def free_run(elements, dt, amplitude=0.05, periods=5.0, sample=T1 / 50):
    sim = Simulation(duration=periods * T1, dt=dt, elements=elements, gravity=G,
                     smoothing_every=0)
    res = run_prescribed(TANK, Liquid(density=1000.0, damping=0.0),
                         initial=Initial(surface="mode1", surface_amplitude=amplitude),
                         simulation=sim, output=Output(sample_interval=sample), progress=False)
    assert res.status == "completed", res.message
    return res


def liquid_energy(res):
    return res.energy[:, 2] + res.energy[:, 3]


@pytest.fixture(scope="module")
def free_runs():
    return {n: free_run(n, T1 / 100) for n in (20, 40)}


def test_energy_conserved_over_five_periods(free_runs):
    res = free_runs[40]
    en = liquid_energy(res)
    assert res.energy[0, 2] == 0.0, "the liquid starts at rest"
    # potential energy of the start: rho g E int (xi^2 - h^2)/2 = rho g E a^2 b / 4
    assert abs(en[0] / (1000.0 * G * 0.05**2 * B / 4) - 1) < 2e-3
    err = np.max(np.abs(en - en[0])) / en[0]
    # the README's 3e-5; measured 1.47e-5 (margin 2.0)
    assert err < 3e-5, f"energy changed by {err:.2e} of E_0 = {en[0]:.4f} J over five periods"
    assert res.t[-1] >= 5 * T1 - 1e-9


def test_volume_constant(free_runs):
    for n, res in free_runs.items():
        v = res.volume
        dv = np.max(np.abs(v - B * H * 1.0)) / (B * H)
        assert dv < 1e-12, f"N = {n}: volume changed by {dv:.1e} (relative)"


def test_energy_error_decreases_with_elements(free_runs):
    errs = [np.max(np.abs(liquid_energy(free_runs[n]) - liquid_energy(free_runs[n])[0]))
            / liquid_energy(free_runs[n])[0] for n in (20, 40)]
    order = math.log2(errs[0] / errs[1])
    assert order > 1.5, (f"energy errors {errs[0]:.2e} (N=20), {errs[1]:.2e} (N=40): "
                         f"order {order:.2f}")


def secular_drift(res):
    en, t = liquid_energy(res), res.t
    first = t <= T1 + 1e-9
    last = t >= t[-1] - T1 - 1e-9
    mean_first = np.trapezoid(en[first], t[first]) / (t[first][-1] - t[first][0])
    mean_last = np.trapezoid(en[last], t[last]) / (t[last][-1] - t[last][0])
    return (mean_last - mean_first) / en[0]


def test_energy_drift_decreases_with_time_step():
    drifts = []
    for steps in (15, 30, 60):
        res = free_run(20, T1 / steps, sample=T1 / steps)
        drifts.append(abs(secular_drift(res)))
    drifts = np.array(drifts)
    ratios = drifts[:-1] / drifts[1:]
    assert np.all(ratios > 8), (f"secular energy drift at dt = T1/15, /30, /60: "
                                f"{np.array2string(drifts, precision=2)}, ratios "
                                f"{np.array2string(ratios, precision=1)} (need > 8)")


def balance_residual(motion, elements):
    sim = Simulation(duration=3.0, elements=elements, gravity=G, smoothing_every=0)
    res = run_prescribed(TANK, Liquid(density=1000.0, damping=0.0), motion, simulation=sim,
                         output=Output(sample_interval=1e-9), progress=False)  # every step
    assert res.status == "completed", res.message
    t = res.t
    vel = np.array([motion.kinematics(tt)[1] for tt in t])
    # the pitch angle from the pose's quaternion (qx, qy, qz, qw) of a rotation about y
    th = 2.0 * np.arctan2(res.tank_pose[:, 4], res.tank_pose[:, 6])
    np.testing.assert_allclose(th, [motion.kinematics(tt)[0][2] for tt in t], atol=1e-12)
    c, s = np.cos(th), np.sin(th)
    ux = c * vel[:, 0] - s * vel[:, 1]  # world velocity of the origin in tank axes
    uz = s * vel[:, 0] + c * vel[:, 1]
    power = -(res.wrench[:, 0] * ux + res.wrench[:, 2] * uz + res.wrench[:, 4] * vel[:, 2])
    work = CubicSpline(t, power).antiderivative()(t)
    de = liquid_energy(res) - liquid_energy(res)[0]
    return float(np.max(np.abs(de - work)) / np.max(np.abs(de))), float(np.max(np.abs(de)))


@pytest.mark.parametrize("name,motion", [
    ("sway", sway(0.025, 1.6)),
    ("pitch", pitch(0.02, 1.6)),
    ("sway+pitch+heave", sway(0.02, 1.6) + pitch(0.03, 1.3, 0.4) + heave(0.01, 0.9)),
])
def test_forced_energy_balance(name, motion):
    r40, de = balance_residual(motion, 40)
    # the README's 5e-4; measured 1.5e-4, 1.0e-4, 2.95e-4 (margins 3.4, 5, 1.7)
    assert r40 < 5e-4, (f"{name}: energy change and work of the tank differ by {r40:.2e} of "
                        f"max |dE| = {de:.3f} J")
    r20, _ = balance_residual(motion, 20)
    order = math.log2(r20 / r40)
    assert order > 1.5, f"{name}: residuals {r20:.2e} (N=20), {r40:.2e} (N=40): order {order:.2f}"
