"""The nonlinear Fig. 5 case converges under refinement of elements and time step.

The paper's Fig. 5 case (b = 1, h = 0.5, sway A = 25 mm at T_p = 1.6 s, damping 0.05) is
visibly nonlinear, and will be held against independent nonlinear solvers, so its result must
not depend on the resolution. There is no exact solution: the test is self-convergence, with
the errors against the finest run required to fall at the rate the method has.

Measured (benchmarks/convergence.py fig5, 6 s, probe 0.05 m from the left wall, max error over
time as a fraction of the peak elevation, about 52.5 mm):
- elements, dt = T_1/200: N = 20: 0.93 %, N = 40: 0.15 % against N = 60 (order 2.7);
- time step, N = 40: T_1/20: 0.10 %, T_1/40: 0.0067 %, T_1/80: 0.0004 % against T_1/160
  (order 4.0, RK4).
Here, cheaper (5 T_1): N = 20, 40, 80 at the default dt T_1/50 (smoothing every 5 steps) give
0.98 % and 0.194 % against N = 80 (order 2.34); dt = T_1/20, /40 against T_1/80 at N = 40
give 0.105 % and 0.0064 % (order 4.02). Asserted, as the README states them: N = 40 within
0.3 % of the peak of N = 80 (margin 1.5; the issue's resolution criterion was 1 %) with an
observed order >= 1.8 (second-order elements), dt = T_1/40 within 0.01 % of T_1/80 (margin
1.55) with an observed order >= 3.5 (RK4). The errors are against the finest level, not
against the limit, so they understate the error of the finest level itself; an order check
is what says the sequence converges.
The 10-s, N = 120 figures of the README are benchmarks/convergence.py's, not this test's.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import sloshpin as sp

G = 9.8
TANK = sp.Tank(width=1.0, height=1.0, depth=1.0, fill=0.5)
LIQUID = sp.Liquid(density=1000.0, damping=0.05)
T1 = 2 * math.pi / TANK.natural_frequency(1, G)


def probe(elements: int, k: int, duration: float, smoothing_every: int) -> sp.Result:
    res = sp.run_prescribed(
        TANK, LIQUID, sp.sway(0.025, 1.6), sp.Initial(),
        sp.Simulation(duration=duration, dt=T1 / k, elements=elements, gravity=G,
                      smoothing_every=smoothing_every),
        sp.Output(probes=(0.05,), sample_interval=T1 / 10), progress=False)
    assert res.status == "completed", res.message
    return res


def errors(runs):
    for r in runs:
        np.testing.assert_allclose(r.t, runs[-1].t, atol=1e-9)
    eta = [r.probe_elevation[:, 0] - TANK.fill for r in runs]
    peak = np.abs(eta[-1]).max()
    return [np.abs(e - eta[-1]).max() / peak for e in eta[:-1]], peak


@pytest.mark.parametrize("kind", ["elements", "time step"])
def test_fig5_converges(kind):
    duration = 5 * T1  # a whole number of steps for every dt below: identical sample times
    if kind == "elements":
        levels = (20, 40, 80)
        runs = [probe(n, 50, duration, 5) for n in levels]
    else:
        levels = (20, 40, 80)  # T_1 / k; smoothing every T_1/10 for each
        runs = [probe(40, k, duration, k // 10) for k in levels]
    errs, peak = errors(runs)
    assert peak > 0.04, f"the case is not the nonlinear one: peak {peak:.4f} m"
    order = math.log(errs[0] / errs[1]) / math.log(2.0)
    # the README's bounds (module docstring): measured 0.194 % / order 2.34 (elements),
    # 0.0064 % / order 4.02 (time step)
    limit, min_order = (3e-3, 1.8) if kind == "elements" else (1e-4, 3.5)
    assert errs[1] < limit, (f"{kind}: level {levels[1]} differs from {levels[2]} by "
                             f"{errs[1]:.4%} of the peak (need < {limit:.2%})")
    assert order > min_order, (
        f"{kind}: errors {errs} against level {levels[2]}: observed order {order:.2f}")
