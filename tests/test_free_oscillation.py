"""Free oscillation from a small mode-n surface: periods and damping against linear theory.

Tank b = 1 m, lid 1 m, at rest; initial surface h + a cos(n pi x / b) (x from the left wall),
a = 1e-3 h, liquid at rest; smoothing off. The modal amplitude is the projection of
surface_elevation - h onto the mode shape; its period is fitted to the zero crossings of a
cubic-spline interpolant of the samples, over five periods.

Exact: omega_n^2 = g k_n tanh(k_n h), k_n = n pi / b (PHYSICS.md section 1).

Convergence study (rk4, dt = T_1/100; relative period error T/T_exact - 1):

    h/b    mode   N=20        N=40        N=80        order    (measured at commit fbfe13e)
    0.5    1      -0.109 %    -0.028 %    -0.0068 %   1.99 2.02
    0.5    3      -0.87 %     -0.22 %     -0.055 %    1.96 2.02
    0.25   1      -0.165 %    -0.042 %    -0.0104 %   1.98 2.01
    0.25   3      -0.90 %     -0.23 %     -0.056 %    1.96 2.05

The time step does not matter at this level (RK4 phase error ~ (omega dt)^4 / 120 ~ 1e-6 for
mode 1). Re-measured at the defaults (N = 40, dt = T_1/50): -0.028 % and -0.042 % (mode 1,
h/b = 0.5 and 0.25), -0.224 % and -0.230 % (mode 3); mode 3 at N = 20 (h/b = 0.5) -0.87 %,
order 1.96. Asserted, as the README states them: mode 1 within 0.06 % (margins 2.1 and 1.4),
mode 3 within 0.3 % (margins 1.34 and 1.30), both well inside the issue's 0.5 %; and the
second-order convergence of the mode-3 period from N = 20 to 40 (order >= 1.7). The fit is
deterministic (no random input), so a margin of 1.3 is a margin, not a hope.

Damping (damping = zeta = 0.05, so mu = 2 zeta omega_1 for every mode, decay rate mu / 2):
fitting a e^{-s t} cos(w_d t + p) to the modal amplitude (mode 1 over four periods, mode 3
over eight) gives s / (mu/2) = 0.99999 (mode 1, N = 20 and 40) and 1.00004 (mode 3, N = 20 and
40): every mode decays at mu / 2, as modified Rayleigh damping should. w_d / sqrt(omega_n^2 -
mu^2/4) - 1 = +0.11 % / +0.028 % (mode 1, N = 20 / 40), +0.88 % / +0.22 % (mode 3), the
period errors above. Asserted: decay rate within 1 %, w_d within 0.3 % (mode 1) and 0.6 %
(mode 3).
"""

from __future__ import annotations

import math

import linear_theory as lt
import numpy as np
import pytest
from conftest import G
from scipy.optimize import curve_fit

from sloshpin import Initial, Liquid, Output, Simulation, Tank, run_prescribed

B = 1.0


def free_run(hb, mode, elements=40, damping=0.0, periods=5.0):
    tank = Tank(width=B, height=1.0, depth=1.0, fill=hb * B)
    omega_n = float(lt.omega(B, hb * B, [mode], G)[0])
    t_n = 2 * math.pi / omega_n
    sim = Simulation(duration=periods * t_n, elements=elements, gravity=G, smoothing_every=0)
    res = run_prescribed(tank, Liquid(density=1000.0, damping=damping),
                         initial=Initial(surface="mode", surface_amplitude=1e-3 * hb * B,
                                         mode=mode),
                         simulation=sim, output=Output(sample_interval=t_n / 40), progress=False)
    assert res.status == "completed", res.message
    a = lt.modal_amplitude(res.surface_x, res.surface_elevation, hb * B, B, mode)
    return res, a, omega_n


CASES = [(0.5, 1), (0.5, 3), (0.25, 1), (0.25, 3)]


@pytest.fixture(scope="module")
def periods():
    out = {}
    for hb, mode in CASES:
        res, a, omega_n = free_run(hb, mode)
        period, _ = lt.period_from_crossings(res.t, a)
        out[hb, mode] = (period, 2 * math.pi / omega_n, a)
    return out


@pytest.mark.parametrize("hb,mode", CASES)
def test_period_matches_dispersion_relation(periods, hb, mode):
    period, exact, a = periods[hb, mode]
    err = period / exact - 1
    # the README's bounds: mode 1 0.06 % (measured 0.028 %, 0.042 %), mode 3 0.3 % (0.224 %,
    # 0.230 %)
    limit = 6e-4 if mode == 1 else 3e-3
    assert abs(err) < limit, (f"h/b = {hb}, mode {mode}: period {period:.6f} s, exact "
                              f"{exact:.6f} s, error {err:+.3%} (limit {limit:.2%})")
    amp0 = 1e-3 * hb * B
    assert abs(a[0] / amp0 - 1) < 1e-9, "the mode-n start is +amplitude at the left wall"
    # linear, undamped: the amplitude neither grows nor decays
    peak = np.max(np.abs(a[len(a) // 2:]))
    assert abs(peak / amp0 - 1) < 0.02, f"amplitude changed to {peak / amp0:.4f} of its start"


def test_period_converges_at_second_order(periods):
    # mode 3, h/b = 0.5, the least resolved case: N = 20 against the default N = 40
    res, a, omega_n = free_run(0.5, 3, elements=20)
    period20, _ = lt.period_from_crossings(res.t, a)
    period40, exact, _ = periods[0.5, 3]
    e20, e40 = abs(period20 / exact - 1), abs(period40 / exact - 1)
    order = math.log2(e20 / e40)
    # second order; measured 1.96
    assert order > 1.7, (f"mode-3 period errors {e20:.3e} (N=20), {e40:.3e} (N=40): "
                         f"order {order:.2f}")


def decay_fit(t, a, omega_n):
    def model(tt, c, s, w, p):
        return c * np.exp(-s * tt) * np.cos(w * tt + p)

    p0 = (a[0], 0.0, omega_n, 0.0)
    popt, _ = curve_fit(model, t, a, p0=p0, maxfev=20000)
    return popt[1], popt[2]


@pytest.mark.parametrize("mode,periods_run", [(1, 4.0), (3, 8.0)])
def test_damping_decay_rate(mode, periods_run):
    zeta = 0.05
    res, a, omega_n = free_run(0.5, mode, damping=zeta, periods=periods_run)
    mu = zeta * 2 * float(lt.omega(B, 0.5, [1], G)[0])
    rate, w_d = decay_fit(res.t, a, omega_n)
    assert abs(rate / (0.5 * mu) - 1) < 0.01, (
        f"mode {mode}: decay rate {rate:.5f} 1/s, expected mu/2 = {0.5 * mu:.5f} 1/s "
        f"(ratio {rate / (0.5 * mu):.4f})")
    w_expected = math.sqrt(omega_n**2 - 0.25 * mu**2)
    tol = 3e-3 if mode == 1 else 6e-3
    assert abs(w_d / w_expected - 1) < tol, f"damped frequency {w_d:.5f}, expected {w_expected:.5f}"
