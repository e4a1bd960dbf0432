"""sloshpin.reports: planar_motion_error and the tracking report, against closed forms.

The UR5 of urdf/ur5_tank.urdf in its carry pose has the tank's x axis radial and its y axis
parallel to shoulder_lift, elbow and wrist_1. With the liquid left out (model "none") and a
computed-torque controller on the exact model, the joints follow their minimum-jerk
reference to RK4's error (about 1e-8 rad), so the tank's motion is known in closed form:

- turning shoulder_pan alone by theta(t) carries T's origin on a circle of radius r about
  the base's z axis, at a fixed angle phi from T's x axis: centripetal -r theta'^2 and
  tangential r theta'' accelerations, resolved on T's x (in plane) and y (out of plane),
  and alpha_z = theta'' (out of plane); planar_motion_error = rms(a_y, L theta'') /
  rms(a_x), L = b / 2;
- moving shoulder_lift, elbow and wrist_1 keeps the motion in T's x-z plane: the error is
  round-off.

Measured: the pan's report is 5.9e-8 off the closed form (the servo's tracking error, 5e-10
rad); asserted 1e-6 (the README's bound). The in-plane motion reports 3.2e-10; asserted 1e-8
(the README's bound).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import sloshpin
from sloshpin import ComputedTorque, MinimumJerk, Simulation, run_coupled

ROOT = Path(__file__).resolve().parents[1]
UR5 = ROOT / "urdf" / "ur5_tank.urdf"
Q_CARRY = np.radians([0.0, -90.0, 90.0, -90.0, -90.0, 0.0])


def _run(system, q1, duration=1.0, move=0.8):
    ref = MinimumJerk(Q_CARRY, [(tuple(q1), move)])
    ctl = ComputedTorque(400.0, 40.0, reference=ref)
    res = run_coupled(system.with_overrides(liquid={"model": "none"}), Q_CARRY, None, ctl,
                      simulation=Simulation(duration=duration, dt=0.002), progress=False)
    assert res.status == "completed", res.message
    return res, ref


@pytest.fixture(scope="module")
def ur5():
    return sloshpin.load(UR5)


def test_pan_alone_matches_the_closed_form(ur5):
    dtheta = math.radians(30.0)
    res, ref = _run(ur5, Q_CARRY + np.array([dtheta, 0, 0, 0, 0, 0]))
    data = ur5.model.createData()
    pin.framesForwardKinematics(ur5.model, data, Q_CARRY)
    p = data.oMf[ur5.tank_frame].translation
    # the pan axis is the base's z axis; T's axes are the world's at q = Q_CARRY and turn
    # with the pan, so the radial direction stays at the angle phi from T's x axis
    r, phi = math.hypot(p[0], p[1]), math.atan2(p[1], p[0])
    _, v_ref, a_ref = ref(res.t)
    centripetal, tangential = -r * v_ref[:, 0] ** 2, r * a_ref[:, 0]
    a_x = centripetal * math.cos(phi) - tangential * math.sin(phi)
    a_y = centripetal * math.sin(phi) + tangential * math.cos(phi)
    half = 0.5 * ur5.tank.width
    inside = math.sqrt(np.mean(a_x ** 2))
    expected = math.sqrt(np.mean(a_y ** 2 + (half * a_ref[:, 0]) ** 2)) / inside
    pm = res.summary["planar_motion"]
    # measured 5.9e-8, 2.8e-8, 3.7e-9 relative (RK4's tracking error of the servo)
    assert res.summary["planar_motion_error"] == pytest.approx(expected, rel=1e-6)
    assert pm["rms_in_plane"] == pytest.approx(inside, rel=1e-6)
    assert pm["max_out_of_plane_omega"] == pytest.approx(15 / 8 * dtheta / 0.8, rel=1e-6)
    assert pm["max_out_of_plane_tilt_deg"] < 1e-6          # a pan does not roll the tank


def test_motion_in_the_tank_plane_is_planar(ur5):
    q1 = np.radians([0.0, -48.2, 24.4, -66.2, -90.0, 0.0])
    res, _ = _run(ur5, q1)
    pm = res.summary["planar_motion"]
    assert pm["rms_in_plane"] > 0.5                          # m/s^2: a real move
    assert res.summary["planar_motion_error"] < 1e-8          # measured 3.2e-10
    assert pm["max_out_of_plane_tilt_deg"] < 1e-6


def test_tracking_report_is_what_the_arrays_say(ur5):
    q1 = np.radians([10.0, -60.0, 60.0, -90.0, -90.0, 0.0])
    ref = MinimumJerk(Q_CARRY, [(tuple(q1), 0.5)])
    # a soft PD servo: a visible error, measured independently below
    ctl = sloshpin.JointPD(kp=200.0, kd=20.0, reference=ref)
    res = run_coupled(ur5.with_overrides(liquid={"model": "none"}), Q_CARRY, None, ctl,
                      simulation=Simulation(duration=0.8, dt=0.002), progress=False)
    q_ref = np.array([ref(float(t))[0] for t in res.t])
    np.testing.assert_allclose(res.q_ref, q_ref, rtol=0, atol=1e-15)
    err = np.abs(res.q - q_ref)
    track = res.summary["tracking"]
    assert track["max_joint_error"] == pytest.approx(err.max(), rel=1e-12)
    assert track["max_joint_error"] > 1e-3
    np.testing.assert_allclose(track["max_joint_error_per_joint"], err.max(axis=0), rtol=1e-12)
    data = ur5.model.createData()
    dist = []
    for q, qr in zip(res.q, q_ref, strict=True):
        pin.framesForwardKinematics(ur5.model, data, q)
        x = data.oMf[ur5.tank_frame].translation.copy()
        pin.framesForwardKinematics(ur5.model, data, qr)
        dist.append(np.linalg.norm(x - data.oMf[ur5.tank_frame].translation))
    assert track["max_tank_position_error"] == pytest.approx(max(dist), rel=1e-12)
