"""The default resolution is accurate (issue 10): a run at the defaults against the same
run at twice the resolution and half the step (convergence under refinement; the
reference is the model itself, refined, and the claim is about the default's own error).

README (Accuracy and speed): at the default elements and step, the probe elevations and the
in-plane wrench are within 0.5 % of their peaks, and a coupled structure's q within 0.3 %
of its excursion, of that refined run, for 0.2 <= fill / width <= 1.5. The two cases here
are the hardest of benchmarks/convergence_grid.py's grid: the shallowest tank, swayed near
resonance, and the sprung cart of issue 10 released from 3 % of the width in that tank
(at the legacy default, 40 elements and T_1 / 50, that cart was 1.1 % of q0 off), whose
impulsive release the wall elevations do not meet (see that test).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import sloshpin as sp
from sloshpin.reports import refinement_error

ROOT = Path(__file__).resolve().parents[1]
CART = ROOT / "urdf" / "spring_tank.urdf"
G = 9.81
FILL = 0.2  # m, in a 1 m wide tank: fill / width = 0.2
PEAK, AMPLITUDE = 0.005, 0.003  # the README's bounds, with no margin taken


def _omega1(width, fill):
    return math.sqrt(G * math.pi / width * math.tanh(math.pi * fill / width))


def _refined(res):
    """(elements, dt, sample interval) of a run at twice the resolution and half the step
    of ``res``, sampled at its sample times."""
    n = res.summary["elements"]["surface"]
    return 2 * n, 0.5 * res.summary["time_step"], float(res.t[1] - res.t[0])


def _assert_within(err, peak=PEAK, amplitude=AMPLITUDE):
    assert err["times"] > 50
    assert max(err["probes"]) < peak, err
    assert err["force"] < peak, err
    assert err["moment"] < peak, err
    if err["q"] is not None:
        assert err["q"] and max(err["q"]) < amplitude, err


def test_shallow_tank_swayed_near_resonance_default_is_converged():
    tank = sp.Tank(width=1.0, height=0.6, depth=1.0, fill=FILL)
    liquid = sp.Liquid(density=1000.0, damping=0.05)
    t1 = 2 * math.pi / _omega1(1.0, FILL)
    motion = sp.sway(0.002, 1.1 * t1)
    out = sp.Output(probes=(0.0, 1.0))
    duration = 5 * t1
    res = sp.run_prescribed(tank, liquid, motion, simulation=sp.Simulation(
        duration=duration, gravity=G), output=out, progress=False)
    assert res.status == "completed"
    # the default is the tank's: more than the 40 elements of a deeper tank
    assert res.summary["elements"]["surface"] > 40
    n2, dt2, every = _refined(res)
    ref = sp.run_prescribed(tank, liquid, motion, simulation=sp.Simulation(
        duration=duration, gravity=G, elements=n2, dt=dt2), output=sp.Output(
        probes=(0.0, 1.0), sample_interval=every), progress=False)
    assert ref.summary["elements"]["surface"] == n2
    assert ref.summary["time_step"] == pytest.approx(dt2, rel=1e-12)
    _assert_within(refinement_error(res, ref))


def test_sprung_cart_in_a_shallow_tank_default_is_converged():
    """q and the loads; not the wall elevations. The release is impulsive: the flat surface
    meets the walls at a right angle while the effective gravity tilts by 7 degrees, the
    flow is singular there, and the wall elevations converge at about first order (3.8 %
    of their peak from the refined run at the default, 1.9 % from 2N to 4N): README."""
    # the paper's Fig. 6 cart (M = 356 kg, K = 20000 N/m, C = 266.83 N s/m)
    system = sp.load(CART).with_overrides(
        tank={"fill": FILL, "height": 0.6},
        joints={"slider": sp.JointElements(stiffness=20000.0, damping=266.83)})
    q0 = [0.03]  # 3 % of the width

    def run(sample=None, **sim):
        return sp.run_coupled(system, q0=q0, simulation=sp.Simulation(
            duration=5.0, gravity=G, **sim), output=sp.Output(
            probes=(0.0, 1.0), sample_interval=sample), progress=False)

    res = run()
    assert res.status == "completed"
    n2, dt2, every = _refined(res)
    ref = run(every, elements=n2, dt=dt2)
    err = refinement_error(res, ref)
    assert err["times"] > 50
    assert err["force"] < PEAK and err["moment"] < PEAK, err
    assert err["q"] and max(err["q"]) < AMPLITUDE, err
    # the cart moves: its excursion is the scale q is judged against
    assert np.abs(ref.q[:, 0] - ref.q[0, 0]).max() > 0.02
