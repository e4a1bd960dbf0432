"""Torque sources and Coulomb stick-slip on the paper's pendulum (liquid frozen or absent,
so the checks are about the structure side: exact mechanics, no BEM)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin

import sloshpin

URDF = Path(__file__).resolve().parents[1] / "urdf" / "pendulum_tank.urdf"
G = 9.8


def _run(system, q0, controller=None, mode="none", duration=4.0, dt=0.002):
    return sloshpin.run_coupled(
        system, [q0], None, mode, controller, sloshpin.Initial(),
        sloshpin.Simulation(duration=duration, dt=dt, elements=12, gravity=G),
        sloshpin.Output(sample_interval=dt), progress=False)


def test_coulomb_friction_sticks_without_chatter():
    # friction 0.5 N m against a gravity moment of M g d sin(q) = 7.64 sin(q) N m: the
    # pendulum stops where |7.64 sin q| < 0.5 (|q| < 3.75 deg) and must then stay put
    s = sloshpin.load(URDF).with_overrides(joints={"pivot": sloshpin.JointElements(coulomb=0.5)})
    res = _run(s, math.radians(20.0))
    assert res.status == "completed", res.message
    q, v = res.q[:, 0], res.v[:, 0]
    late = res.t > 3.0
    hold = 1.95 * G * 0.4 * abs(math.sin(q[-1]))
    assert hold <= 0.5 + 1e-9, f"stuck where gravity ({hold:.3f} N m) beats the friction"
    assert np.ptp(q[late]) < 1e-6, f"moves after it stopped: {np.ptp(q[late]):.2e} rad"
    assert np.abs(v[late]).max() < 1e-5, f"velocity chatters: {np.abs(v[late]).max():.2e}"
    # dissipation: the energy falls; inside the stick band, where the velocity is relaxed to
    # zero, it may rise by a trace (measured: 3.7e-6 J in all against 0.45 J dissipated)
    e = res.energy[:, 0] + res.energy[:, 1]
    rises = np.clip(np.diff(e), 0.0, None).sum()
    assert rises < 1e-4 * (e[0] - e[-1]), f"energy rose by {rises:.2e} J"


def test_constant_and_callable_torques_agree():
    s = sloshpin.load(URDF)
    a = _run(s, 0.1, sloshpin.ConstantTorque((0.7,)), duration=1.0)
    b = _run(s, 0.1, sloshpin.CallableTorque(lambda t, q, v, state: np.array([0.7])),
             duration=1.0)
    np.testing.assert_allclose(a.q, b.q, rtol=0, atol=1e-14)
    # and the torque really acts: static equilibrium of M g d sin q = 0.7 is where it swings
    qs = math.asin(0.7 / (1.95 * G * 0.4))
    assert abs(np.mean(a.q[:, 0]) - qs) < 0.05


def test_pd_with_gravity_compensation_holds_the_target():
    # the PD compensates the structure's gravity: with the liquid frozen (its weight not
    # compensated) the steady offset is the liquid's gravity moment over kp, to within 1 %
    s = sloshpin.load(URDF).with_overrides(joints={"pivot": sloshpin.JointElements(damping=0.5)})
    kp, target = 200.0, 0.3
    res = _run(s, 0.0, sloshpin.JointPD([kp], [5.0], hold=[target]), mode="frozen",
               duration=4.0)
    assert res.status == "completed", res.message
    m_l = s.liquid.mass(s.tank)
    arm = 0.543 - 0.5 * s.tank.fill  # pivot to the liquid's centroid
    # equilibrium: kp (target - q) = m_l g arm sin q
    f = lambda q: kp * (target - q) - m_l * G * arm * math.sin(q)  # noqa: E731
    lo, hi = 0.0, target
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) > 0 else (lo, mid)
    q_eq = 0.5 * (lo + hi)
    assert abs(res.q[-1, 0] - q_eq) < 1e-3 * target, (res.q[-1, 0], q_eq)
    assert abs(res.v[-1, 0]) < 1e-4
    # without any liquid the target is reached exactly
    res = _run(s, 0.0, sloshpin.JointPD([kp], [5.0], hold=[target]), duration=4.0)
    assert abs(res.q[-1, 0] - target) < 1e-6


def test_gravity_compensation_matches_pinocchio():
    s = sloshpin.load(URDF)
    pd = sloshpin.JointPD([0.0], [0.0])
    q = np.array([0.4])
    s.model.gravity = pin.Motion(np.array([0, 0, -G]), np.zeros(3))
    tau = pd.torque(0.0, q, np.zeros(1), s.model, s.data)
    # the torque that holds the pendulum: M g d sin(q) (1.95 kg, COM 0.4 m below the pivot)
    np.testing.assert_allclose(tau, [1.95 * G * 0.4 * math.sin(q[0])], rtol=1e-12)
