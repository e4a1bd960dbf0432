"""Torque sources and Coulomb stick-slip on the paper's pendulum (liquid frozen or absent,
so the checks are about the structure side: exact mechanics, no BEM)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import sloshpin

URDF = Path(__file__).resolve().parents[1] / "urdf" / "pendulum_tank.urdf"
G = 9.8


def _run(system, q0, controller=None, mode="none", duration=4.0, dt=0.002):
    return sloshpin.run_coupled(
        system.with_overrides(liquid={"model": mode}), [q0], None, controller,
        sloshpin.Initial(),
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


@pytest.mark.parametrize("controller, match", [
    (lambda: sloshpin.JointPD([1.0, 2.0], [1.0]), r"controller\.kp must have 1 value \(one"),
    (lambda: sloshpin.ComputedTorque([1.0], [1.0, 2.0, 3.0]),
     r"controller\.kd must have 1 value \(one per degree"),
    (lambda: sloshpin.ConstantTorque((1.0, 2.0)), r"controller\.torque must have 1 value \("),
    (lambda: sloshpin.JointPD(1.0, 1.0, hold=[0.1, 0.2]), r"returned q of shape \(2,\)"),
])
def test_controller_sizes_are_checked_before_the_run(controller, match):
    s = sloshpin.load(URDF)
    steps = []
    with pytest.raises(sloshpin.InputError, match=match):
        sloshpin.run_coupled(s, [0.1], None, controller(), progress=False,
                             simulation=sloshpin.Simulation(duration=0.01, elements=12),
                             callback=lambda t, y: steps.append(t))
    assert steps == []


def test_computed_torque_never_changes_the_model_given():
    s = sloshpin.load(URDF)
    pm = sloshpin.payload_model(s, gravity=1.0)
    before = (pm.nbodies, np.array(pm.gravity.linear), [i.mass for i in pm.inertias])
    ct = sloshpin.ComputedTorque(10.0, 1.0, hold=[0.2], model=pm)
    res = _run(s, 0.1, ct, mode="frozen", duration=0.05)
    assert res.status == "completed", res.message
    assert (pm.nbodies, [i.mass for i in pm.inertias]) == (before[0], before[2])
    np.testing.assert_array_equal(pm.gravity.linear, before[1])
    np.testing.assert_array_equal(s.model.gravity.linear, [0.0, 0.0, -9.81])


def test_gravity_compensation_matches_pinocchio():
    s = sloshpin.load(URDF)
    pd = sloshpin.JointPD([0.0], [0.0])
    q = np.array([0.4])
    s.model.gravity = pin.Motion(np.array([0, 0, -G]), np.zeros(3))
    tau = pd.torque(0.0, q, np.zeros(1), s.model, s.data)
    # the torque that holds the pendulum: M g d sin(q) (1.95 kg, COM 0.4 m below the pivot)
    np.testing.assert_allclose(tau, [1.95 * G * 0.4 * math.sin(q[0])], rtol=1e-12)


# ------------------------------------------------------------------ minimum-jerk waypoints
# Theory: s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, s' = 30 tau^2 (1 - tau)^2,
# s'' = 60 tau (1 - tau) (1 - 2 tau): peak velocity s'(1/2) = 15/8 = 1.875 and peak
# |acceleration| s''((3 -+ sqrt 3)/6) = 10/sqrt(3), times dq/T and dq/T^2.
START = np.array([0.1, -0.3, 0.7])
WAYPOINTS = [((0.3, 0.2, 0.7), 0.8, 0.25),    # q, duration, pause
             ((-0.4, 0.2, 1.9), 1.3),          # no pause
             ((0.0, -1.0, 0.5), 0.5, 0.4)]


def _trajectory():
    return sloshpin.MinimumJerk(START, WAYPOINTS)


def _segments():
    """(t_begin, T, p_from, p_to) of each segment, from the waypoint list itself."""
    out, t, p = [], 0.0, START
    for w in WAYPOINTS:
        q, dur, pause = np.array(w[0]), w[1], (w[2] if len(w) > 2 else 0.0)
        out.append((t, dur, p, q))
        t, p = t + dur + pause, q
    return out


def test_minimum_jerk_endpoints_rest_and_peaks():
    tr = _trajectory()
    segs = _segments()
    assert tr.arrival_times == pytest.approx([b + d for b, d, _, _ in segs], abs=1e-15)
    assert tr.end_time == pytest.approx(0.8 + 0.25 + 1.3 + 0.5 + 0.4, abs=1e-15)
    for b, dur, p, q in segs:
        dq = q - p
        for t, at in ((b, p), (b + dur, q)):  # both ends: exact positions, at rest
            qr, vr, ar = tr(t)
            np.testing.assert_array_equal(qr, at)
            np.testing.assert_array_equal(vr, 0.0)
            np.testing.assert_array_equal(ar, 0.0)
        # mid-segment: half-way, peak velocity 1.875 dq / T, zero acceleration
        qr, vr, ar = tr(b + 0.5 * dur)
        np.testing.assert_allclose(qr, 0.5 * (p + q), rtol=0, atol=1e-15)
        np.testing.assert_allclose(vr, 1.875 * dq / dur, rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(ar, 0.0, atol=1e-13)
        # peak acceleration 10/sqrt(3) dq / T^2 at tau = (3 - sqrt 3)/6, minus it at 1 - tau
        tau = (3.0 - math.sqrt(3.0)) / 6.0
        np.testing.assert_allclose(tr(b + tau * dur)[2], 10 / math.sqrt(3) * dq / dur ** 2,
                                   rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(tr(b + (1 - tau) * dur)[2],
                                   -10 / math.sqrt(3) * dq / dur ** 2, rtol=1e-13, atol=1e-13)
        # and these are the maxima over the segment, reached nowhere else
        ts = np.linspace(b, b + dur, 2001)
        _, v, a = tr(ts)
        np.testing.assert_allclose(np.abs(v).max(axis=0), 1.875 * np.abs(dq) / dur, rtol=1e-12)
        assert np.all(np.abs(a).max(axis=0) <= 10 / math.sqrt(3) * np.abs(dq) / dur ** 2
                      * (1 + 1e-12))
        # monotone between the ends: no overshoot
        qs = tr(ts)[0]
        assert np.all(np.diff(qs, axis=0) * np.sign(dq) >= -1e-15)


def test_minimum_jerk_derivatives_match_finite_differences_and_are_continuous():
    tr = _trajectory()
    ts = np.linspace(-0.5, tr.end_time + 0.5, 1237)
    h = 1e-5
    q, v, a = tr(ts)
    fd_v = (tr(ts + h)[0] - tr(ts - h)[0]) / (2 * h)
    fd_a = (tr(ts + h)[1] - tr(ts - h)[1]) / (2 * h)
    # central differences err by at most h^2/6 max|q'''| (resp. max|q''''|), with
    # |s'''| <= 60 and |s''''| <= 360 on a segment, plus round-off ~ 1e-16 |q| / h
    jerk = max(60 * np.abs(q1 - p).max() / d ** 3 for _, d, p, q1 in _segments())
    snap = max(360 * np.abs(q1 - p).max() / d ** 4 for _, d, p, q1 in _segments())
    np.testing.assert_allclose(fd_v, v, rtol=0, atol=h * h / 6 * jerk * 1.01 + 1e-10)
    np.testing.assert_allclose(fd_a, a, rtol=0, atol=h * h / 6 * snap * 1.01 + 1e-9)
    # continuity of q, v and a at every start and end of a segment (pauses included): the
    # jump over 2 eps is O(eps) for q, v, a (C2), while the jerk jumps there
    eps = 1e-9
    for b, dur, _, _ in _segments():
        for t in (b, b + dur):
            lo, hi = tr(t - eps), tr(t + eps)
            for k in range(3):
                assert np.abs(hi[k] - lo[k]).max() < 1e-6, (t, k)
    # a scalar call and a vector call agree
    for i in range(0, ts.size, 97):
        for k, x in enumerate(tr(float(ts[i]))):
            np.testing.assert_allclose(x, (q, v, a)[k][i], rtol=0, atol=1e-15)


def test_minimum_jerk_holds_outside_the_schedule():
    tr = _trajectory()
    for t in (-3.0, -1e-9, 0.0):
        qr, vr, ar = tr(t)
        np.testing.assert_array_equal(qr, START)
        assert not vr.any() and not ar.any()
    last = np.array(WAYPOINTS[-1][0])
    for t in (tr.arrival_times[-1], tr.end_time, tr.end_time + 1.0, 1e6):
        qr, vr, ar = tr(t)
        np.testing.assert_array_equal(qr, last)
        assert not vr.any() and not ar.any()
    # during a pause the reference rests at the waypoint
    t1 = tr.arrival_times[0]
    for t in np.linspace(t1, t1 + 0.25, 7):
        np.testing.assert_array_equal(tr(t)[0], WAYPOINTS[0][0])


@pytest.mark.parametrize("waypoints, match", [
    ([], "at least one waypoint"),
    ([((0.0, 0.0, 0.0), 0.0)], "duration must be a finite number > 0 s: the time.*, got 0.0"),
    ([((0.0, 0.0, 0.0), -1.0)], "duration must be a finite number > 0 s: .*, got -1.0"),
    ([((0.0, 0.0, 0.0), 1.0, -0.1)],
     "pause must be a finite number >= 0 s: the rest.*, got -0.1"),
    ([((0.0, 0.0), 1.0)], r"waypoints\[0\].q has 2 values; the start has 3"),
    ([((0.0, math.nan, 0.0), 1.0)], "finite"),
])
def test_minimum_jerk_is_validated(waypoints, match):
    with pytest.raises(sloshpin.InputError, match=match):
        sloshpin.MinimumJerk(START, waypoints)


def test_waypoints_as_dicts_and_objects():
    a = sloshpin.MinimumJerk([0.0], [{"q": [1.0], "duration": 2.0, "pause": 1.0}])
    b = sloshpin.MinimumJerk([0.0], [sloshpin.Waypoint((1.0,), 2.0, 1.0)])
    for t in (0.3, 1.0, 2.5, 3.5):
        assert a(t)[0] == b(t)[0]
    assert a.end_time == 3.0


# ------------------------------------------------------------------ controllers on a reference
def test_pd_accepts_two_and_three_tuples_and_ignores_a_ref():
    s = sloshpin.load(URDF)
    s.model.gravity = pin.Motion(np.array([0, 0, -G]), np.zeros(3))
    q, v = np.array([0.2]), np.array([-0.3])
    g = 1.95 * G * 0.4 * math.sin(0.2)
    two = sloshpin.JointPD([50.0], [3.0], reference=lambda t: ([0.5], [0.1]))
    three = sloshpin.JointPD([50.0], [3.0], reference=lambda t: ([0.5], [0.1], [99.0]))
    expected = 50.0 * (0.5 - 0.2) + 3.0 * (0.1 + 0.3) + g
    for pd in (two, three):
        np.testing.assert_allclose(pd.torque(0.0, q, v, s.model, s.data), [expected],
                                   rtol=1e-13)
    assert callable(two.reference)
    # hold becomes a constant reference; neither gives None (nothing to track)
    held = sloshpin.JointPD(1.0, 1.0, hold=[0.4])
    np.testing.assert_array_equal(held.reference(7.0)[0], [0.4])
    assert sloshpin.JointPD(1.0, 1.0).reference is None
    with pytest.raises(sloshpin.InputError, match="not both"):
        sloshpin.JointPD(1.0, 1.0, reference=lambda t: ([0], [0]), hold=[0.0])


def test_computed_torque_is_mass_matrix_times_command_plus_bias():
    s = sloshpin.load(UR5) if UR5.exists() else sloshpin.load(URDF)
    n = s.nv
    rng = np.random.default_rng(3)
    q, v = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
    ref = (rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-1, 1, n))
    kp, kd = rng.uniform(10, 100, n), rng.uniform(1, 10, n)
    s.model.gravity = pin.Motion(np.array([0, 0, -G]), np.zeros(3))
    ct = sloshpin.ComputedTorque(kp, kd, reference=lambda t: ref)
    data = s.model.createData()
    m = np.asarray(pin.crba(s.model, data, q)).reshape(n, n)
    m = np.triu(m) + np.triu(m, 1).T
    b = np.asarray(pin.nonLinearEffects(s.model, data, q, v)).reshape(n)
    cmd = ref[2] + kp * (ref[0] - q) + kd * (ref[1] - v)
    np.testing.assert_allclose(ct.torque(0.0, q, v, s.model, s.data), m @ cmd + b,
                               rtol=1e-12, atol=1e-12)
    # the payload model is used with the caller's gravity (the simulation's), on the
    # controller's own copy: the model given is never changed
    pm = sloshpin.payload_model(s, gravity=1.0)
    ct = sloshpin.ComputedTorque(kp, kd, reference=lambda t: ref, model=pm)
    tau = ct.torque(0.0, q, v, s.model, s.data)
    np.testing.assert_allclose(pm.gravity.linear, [0, 0, -1.0])
    pg = pin.Model(pm)
    pg.gravity = pin.Motion(np.array([0, 0, -G]), np.zeros(3))
    pdata = pg.createData()
    m = np.asarray(pin.crba(pg, pdata, q)).reshape(n, n)
    m = np.triu(m) + np.triu(m, 1).T
    b = np.asarray(pin.nonLinearEffects(pg, pdata, q, v)).reshape(n)
    np.testing.assert_allclose(tau, m @ cmd + b, rtol=1e-12, atol=1e-12)


UR5 = Path(__file__).resolve().parents[1] / "urdf" / "ur5_tank.urdf"
Q0_UR5 = np.radians([0.0, -90.0, 90.0, -90.0, -90.0, 0.0])
DQ_UR5 = np.radians([20.0, -15.0, 25.0, 20.0, -20.0, 30.0])


def _ur5_run(system, controller, mode, q0=Q0_UR5, v0=None, duration=0.4, dt=0.002):
    res = sloshpin.run_coupled(
        system.with_overrides(liquid={"model": mode}), q0, v0, controller, sloshpin.Initial(),
        sloshpin.Simulation(duration=duration, dt=dt, elements=12, gravity=G),
        sloshpin.Output(sample_interval=dt), progress=False)
    assert res.status == "completed", res.message
    return res


def test_computed_torque_with_the_exact_model_tracks_exactly():
    # with an exact model the error obeys e'' + kd e' + kp e = 0 from e(0) = e'(0) = 0, so
    # it stays 0: what remains is RK4's error (O(dt^4)). Measured max |e|: 2.4e-8 rad at
    # dt = 2 ms in both cases; PD (same bandwidth, gains scaled by diag M) 0.18 rad; the
    # computed torque without the liquid's 1.8 kg in its model 0.065 rad; at dt = 1 ms
    # 1.5e-9 (ratio 15.8).
    s = sloshpin.load(UR5)
    tr = sloshpin.MinimumJerk(Q0_UR5, [(Q0_UR5 + DQ_UR5, 0.2, 0.05), (Q0_UR5, 0.15)])

    def error(res):
        return np.abs(res.q - tr(res.t)[0]).max()

    ct = sloshpin.ComputedTorque(400.0, 40.0, reference=tr, model=sloshpin.payload_model(s))
    e_frozen = error(_ur5_run(s, ct, "frozen"))
    e_none = error(_ur5_run(s, sloshpin.ComputedTorque(400.0, 40.0, reference=tr), "none"))
    assert e_frozen < 1e-6 and e_none < 1e-6, (e_frozen, e_none)
    # it is integration error: halving dt divides it by about 16
    e_half = error(_ur5_run(s, ct, "frozen", dt=0.001))
    assert 10.0 < e_frozen / e_half < 22.0, (e_frozen, e_half)
    # a model without the payload, and a PD of the same bandwidth, track visibly worse
    e_nopay = error(_ur5_run(s, sloshpin.ComputedTorque(400.0, 40.0, reference=tr), "frozen"))
    pm = sloshpin.payload_model(s)
    diag = np.diag(np.asarray(pin.crba(pm, pm.createData(), Q0_UR5)))
    e_pd = error(_ur5_run(s, sloshpin.JointPD(400.0 * diag, 40.0 * diag, reference=tr),
                          "frozen"))
    assert e_nopay > 1e-2 and e_pd > 1e-2, (e_nopay, e_pd)


def _second_order(e0, ed0, kp, kd, t):
    """Closed-form solution of e'' + kd e' + kp e = 0, e(0) = e0, e'(0) = ed0."""
    disc = kd * kd - 4.0 * kp
    if abs(disc) < 1e-12:  # critically damped
        r = -0.5 * kd
        return (e0 + (ed0 - r * e0) * t) * np.exp(r * t)
    if disc < 0:
        sigma, wd = -0.5 * kd, 0.5 * math.sqrt(-disc)
        return np.exp(sigma * t) * (e0 * np.cos(wd * t) + (ed0 - sigma * e0) / wd
                                    * np.sin(wd * t))
    r1, r2 = -0.5 * kd + 0.5 * math.sqrt(disc), -0.5 * kd - 0.5 * math.sqrt(disc)
    c1 = (ed0 - r2 * e0) / (r1 - r2)
    return c1 * np.exp(r1 * t) + (e0 - c1) * np.exp(r2 * t)


def test_computed_torque_error_dynamics_are_the_closed_form():
    # per joint: underdamped (zeta 0.2, 0.5), critically damped, overdamped, pure stiffness,
    # starting off the trajectory (position and velocity errors) while it moves.
    # Measured max deviation from the closed form: 2.6e-10 rad (dt = 1 ms) against errors
    # up to 0.058 rad.
    s = sloshpin.load(UR5)
    w = np.array([10.0, 15.0, 20.0, 12.0, 25.0, 8.0])
    zeta = np.array([0.2, 0.5, 1.0, 1.6, 0.7, 0.0])
    kp, kd = w ** 2, 2 * zeta * w
    tr = sloshpin.MinimumJerk(Q0_UR5, [(Q0_UR5 + DQ_UR5, 0.3)])
    e0 = np.array([0.05, -0.03, 0.04, -0.05, 0.02, 0.03])
    ed0 = np.array([0.0, 0.5, -0.2, 0.0, 0.3, -0.4])
    ct = sloshpin.ComputedTorque(kp, kd, reference=tr, model=sloshpin.payload_model(s))
    res = _ur5_run(s, ct, "frozen", q0=Q0_UR5 - e0, v0=-ed0, duration=0.4, dt=0.001)
    q_ref, v_ref, _ = tr(res.t)
    e = q_ref - res.q
    for j in range(6):
        theory = _second_order(e0[j], ed0[j], kp[j], kd[j], res.t)
        dev = np.abs(e[:, j] - theory).max()
        assert dev < 1e-6, (j, dev)
    # and the error did decay
    assert np.abs(e[-1]).max() < np.abs(e0).max()


def test_error_dynamics_on_the_pendulum_holding_a_target():
    # one joint, no liquid, holding: e'' + 4 e' + 100 e = 0 from e0 = 0.2 rad; measured
    # deviation from the closed form 4.9e-10 rad
    s = sloshpin.load(URDF)
    kp, kd, target = 100.0, 4.0, 0.3
    res = _run(s, target - 0.2, sloshpin.ComputedTorque(kp, kd, hold=[target]),
               duration=1.0, dt=0.002)
    theory = _second_order(0.2, 0.0, kp, kd, res.t)
    dev = np.abs((target - res.q[:, 0]) - theory).max()
    assert dev < 1e-6, dev
