"""Prescribed motions (sloshpin.motion) and the frame conventions the liquid relies on.

Harmonic kinematics are checked against central finite differences of the pose (step 1e-4 s,
error ~ (w dt)^2 / 6 of the derivative: about 1e-6 relative, tolerance 1e-5 relative). A table
sampled from a smooth motion (x = 0.01 sin(2 pi t) + 0.003 sin(6 pi t + 0.5), z and theta
similar) is interpolated by a C2 cubic spline: the pose error is O(dt^4) and the acceleration
error O(dt^2) (faster between the knots). Observed away from the ends, at 401 times that are
not knots, sample interval 0.02 / 0.01 / 0.005 s: pose 1.6e-7 / 8.9e-9 / 3.8e-10 m,
acceleration 8.2e-3 / 1.3e-3 / 1.3e-4 m/s^2 (peak 1.46 m/s^2).
Tolerances at 0.01 s: pose 1e-6 m, acceleration 1 % of the peak, acceleration order >= 1.8.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from sloshpin import InputError, Motion, MotionSum, Still, TableMotion, heave, pitch, sway

AXIS = {"sway": 0, "heave": 1, "pitch": 2}


def finite_difference(motion, t, h=1e-4):
    p = [np.asarray(motion.kinematics(t + k * h)[0]) for k in (-1, 0, 1)]
    v = [np.asarray(motion.kinematics(t + k * h)[1]) for k in (-1, 0, 1)]
    return (p[2] - p[0]) / (2 * h), (v[2] - v[0]) / (2 * h), (p[2] - 2 * p[1] + p[0]) / h**2


@pytest.mark.parametrize("make,axis", [(sway, "sway"), (heave, "heave"), (pitch, "pitch")])
def test_harmonic_kinematics(make, axis):
    amp, period, phase = 0.02, 1.3, 0.4
    m = make(amp, period, phase)
    w = 2 * math.pi / period
    for t in (0.0, 0.37, 2.1):
        pose, vel, acc = m.kinematics(t)
        i = AXIS[axis]
        assert abs(pose[i] - amp * math.sin(w * t + phase)) < 1e-15
        others = [j for j in range(3) if j != i]
        assert np.all(pose[others] == 0) and np.all(vel[others] == 0) and np.all(acc[others] == 0)
        fv, fa_from_v, fa = finite_difference(m, t)
        scale_v, scale_a = amp * w, amp * w * w
        assert np.max(np.abs(vel - fv)) < 1e-5 * scale_v, (vel, fv)
        assert np.max(np.abs(acc - fa_from_v)) < 1e-5 * scale_a, (acc, fa_from_v)
        assert np.max(np.abs(acc - fa)) < 1e-4 * scale_a, (acc, fa)


def test_sway_starts_moving():
    # x(t) = A sin(2 pi t / T): at t = 0 the tank already moves at A 2 pi / T
    pose, vel, acc = sway(0.025, 1.6).kinematics(0.0)
    np.testing.assert_allclose(pose, 0.0, atol=1e-15)
    np.testing.assert_allclose(vel, [0.025 * 2 * math.pi / 1.6, 0.0, 0.0], rtol=1e-14)
    np.testing.assert_allclose(acc, 0.0, atol=1e-15)


def test_sum_adds_pose_velocity_and_acceleration():
    parts = [sway(0.01, 1.1), heave(0.005, 0.7, 1.0), pitch(0.02, 2.0, -0.3), Still((0.1, 0.2, 0))]
    total = parts[0] + parts[1] + parts[2] + parts[3]
    assert isinstance(total, MotionSum)
    for t in (0.0, 0.55, 1.9):
        got = total.kinematics(t)
        for k in range(3):
            want = sum(np.asarray(p.kinematics(t)[k]) for p in parts)
            np.testing.assert_allclose(got[k], want, atol=1e-15)


def smooth_pose(t):
    x = 0.01 * np.sin(2 * np.pi * t) + 0.003 * np.sin(6 * np.pi * t + 0.5)
    z = 0.004 * np.sin(4 * np.pi * t)
    th = 0.01 * np.sin(2 * np.pi * t + 1.0)
    ax = -0.01 * (2 * np.pi) ** 2 * np.sin(2 * np.pi * t) \
        - 0.003 * (6 * np.pi) ** 2 * np.sin(6 * np.pi * t + 0.5)
    az = -0.004 * (4 * np.pi) ** 2 * np.sin(4 * np.pi * t)
    ath = -0.01 * (2 * np.pi) ** 2 * np.sin(2 * np.pi * t + 1.0)
    return np.stack([x, z, th], axis=-1), np.stack([ax, az, ath], axis=-1)


def table_errors(dt):
    ts = np.arange(0.0, 3.0 + 1e-12, dt)
    poses, _ = smooth_pose(ts)
    tm = TableMotion(ts, poses)
    tq = np.linspace(0.5, 2.5, 401) + 0.0013  # away from the ends, between the knots
    pose_err = acc_err = 0.0
    for t in tq:
        pose, _, acc = tm.kinematics(t)
        p_ex, a_ex = smooth_pose(t)
        pose_err = max(pose_err, np.max(np.abs(pose - p_ex)))
        acc_err = max(acc_err, np.max(np.abs(acc - a_ex)))
    return pose_err, acc_err


def test_table_reproduces_smooth_motion_and_acceleration():
    e1 = table_errors(0.01)
    e2 = table_errors(0.005)
    peak_acc = 0.01 * (2 * np.pi) ** 2 + 0.003 * (6 * np.pi) ** 2
    assert e1[0] < 1e-6, f"table pose error {e1[0]:.2e} m"
    assert e1[1] < 0.01 * peak_acc, f"table acceleration error {e1[1]:.2e} (peak {peak_acc:.2f})"
    order = math.log2(e1[1] / e2[1])
    assert order >= 1.8, f"acceleration errors {e1[1]:.2e}, {e2[1]:.2e}: order {order:.2f}"


def test_table_from_csv_and_clamped(tmp_path):
    ts = np.linspace(0.0, 2.0, 41)
    x = 0.01 * (1 - np.cos(np.pi * ts))  # starts and ends at rest
    rows = "\n".join(f"{t},{xx},0,0" for t, xx in zip(ts, x, strict=True))
    path = tmp_path / "motion.csv"
    path.write_text("# a table\nt,x,z,theta\n" + rows + "\n", encoding="utf-8")
    tm = TableMotion.from_csv(path, clamped=True)
    assert tm.end_time == 2.0
    pose, vel, acc = tm.kinematics(0.0)
    assert abs(vel[0]) < 1e-14, "clamped table starts at rest"
    pose, vel, acc = tm.kinematics(1.0)
    assert abs(pose[0] - 0.02) < 1e-6
    a_exact = 0.01 * np.pi**2 * np.cos(np.pi * 1.0)
    assert abs(acc[0] - a_exact) < 0.01 * abs(a_exact), (acc[0], a_exact)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,z\n0,0,0\n", encoding="utf-8")
    with pytest.raises(InputError, match="header"):
        TableMotion.from_csv(bad)


class Frozen(Motion):
    """A motion frozen at one instant: pose (x, z, theta), its rate and its second rate."""

    def __init__(self, pose, velocity, acceleration):
        self.state = tuple(np.asarray(v, float) for v in (pose, velocity, acceleration))

    def kinematics(self, t):
        return tuple(v.copy() for v in self.state)


def test_frame_conventions():
    """A positive theta turns the tank's x axis towards world -z (right wall goes down)."""
    th = 0.3
    c, s = math.cos(th), math.sin(th)
    g = 9.8
    kin, acc, pose = Frozen((0.0, 0.0, th), (1.0, 0.0, 0.0), (0.0, 1.0, 2.0)).tank_state(0.0, g)
    # world velocity (1, 0) in tank components: (x_T . e_x, z_T . e_x), x_T = (c, -s), z_T = (s, c)
    np.testing.assert_allclose(kin.velocity, [c, 0.0, s], atol=1e-15)
    # the world's up direction in the tank frame: tilted towards -x when the right wall is down
    up = -kin.gravity / g
    np.testing.assert_allclose(up, [-s, 0.0, c], atol=1e-15)
    np.testing.assert_allclose(acc, [-s, 0.0, c, 0.0, 2.0, 0.0], atol=1e-15)
    # the world pose: origin (x, 0, z) and the rotation by theta about y as a quaternion
    np.testing.assert_allclose(pose, [0.0, 0.0, 0.0, 0.0, math.sin(th / 2), 0.0,
                                      math.cos(th / 2)], atol=1e-15)
    # right wall goes down: the tank point (b/2, 0) has world height -(b/2) sin(theta) < 0
    right_wall_world_z = -0.5 * s
    assert right_wall_world_z < 0
    # the world height of a tank point is up . r (+ the origin's height)
    assert abs(up @ np.array([0.5, 0.0, 0.0]) - right_wall_world_z) < 1e-15
