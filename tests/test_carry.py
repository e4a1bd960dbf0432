"""Manipulators carrying liquid: the ur5-carry and panda-carry demos.

What is checked, and against what (measured values re-taken on this machine kind):
- tracking: computed torque with the still liquid as a rigid payload keeps the UR5's joint
  error at 1.27 mrad (wrist_1; the tank 0.36 mm off its reference position) while the water
  sloshes: a property of this demo's servo against the sloshing, not a check against theory,
  asserted at the README's bounds (2 mrad, 0.5 mm). With the liquid frozen the controller's
  model is the plant, so the closed loop tracks exactly and what is left is RK4's error
  (8.4e-6 rad at dt = 0.02 s; asserted 2e-5): a consistency check (an identity up to the time
  integration), not an independent one. It says the 1.27 mrad is the sloshing's doing;
- the wrench on the end frame: it differs from the rigid-liquid wrench while the liquid
  sloshes (46 % of the horizontal force; asserted > 30 %: sloshing matters), and once the arm
  is at rest the difference oscillates at the first sloshing period of linear theory
  (T_1 = 2 pi / sqrt(g k tanh(k h)); measured +0.96 %, asserted 2 %) and dies out at least as
  fast as the liquid's own damping zeta omega_1 (the servo only removes energy; measured
  1.22 times, four peaks fitted; asserted >= 0.95 times, and below 1.5 times as a guard
  against a gross excess);
- the sloshing itself: for a small version of the same carry, the wall elevations follow the
  linear modal equations driven by the run's own tank motion (tests/coupled_theory.py), and
  the difference is first order in the amplitude (the nonlinearity) on top of a floor;
- the Panda's carry turns about the base, a 3D motion: its planar_motion_error (0.30) equals
  the same measure computed here from the minimum-jerk reference alone, T's pose
  differentiated numerically; it is warned about for the 2D liquid, and does not depend on
  whether the liquid sloshes or is frozen.
"""

from __future__ import annotations

import math
from dataclasses import replace

import coupled_theory as ct
import numpy as np
import pinocchio as pin
import pytest
from linear_theory import period_from_crossings
from test_wrench_kinematics import _fd, _vee

import sloshpin
from sloshpin import ComputedTorque, MinimumJerk, Waypoint
from sloshpin.demos import demo_path

G = 9.81


def _demo(name: str, mode: str, **simulation):
    sc = sloshpin.load_scenario(demo_path(name))
    system = sc.structure.system.with_overrides(liquid={"model": mode})
    sc.structure = replace(sc.structure, system=system)
    sc.liquid = system.liquid
    if simulation:
        sc.simulation = replace(sc.simulation, **simulation)
    res = sloshpin.run(sc, progress=False)
    assert res.status == "completed", res.message
    return sc, res


@pytest.fixture(scope="module")
def ur5_carry():
    """The demo as shipped (3.5 s: 1.5 s of motion, 2 s of rest), sloshing and frozen."""
    sc, bem = _demo("ur5-carry", "bem2d")
    _, frozen = _demo("ur5-carry", "frozen")
    return sc, bem, frozen


def test_ur5_demo_is_the_issue_case(ur5_carry):
    sc, bem, _ = ur5_carry
    tank = sc.structure.system.tank
    assert (tank.width, tank.height, tank.depth) == (0.2, 0.15, 0.1)
    assert tank.fill / tank.height == pytest.approx(0.6)
    ref = sc.structure.controller.reference
    assert ref.end_time == pytest.approx(1.5)
    assert sc.simulation.duration == pytest.approx(3.5)
    wall = bem.probe_elevation - tank.fill
    assert np.abs(wall).max() > 0.02                        # it visibly sloshes (32 mm)


def test_ur5_tracking_error_is_small(ur5_carry):
    _, bem, frozen = ur5_carry
    track = bem.summary["tracking"]
    # the demo's servo against the sloshing (a property of the demo, not theory): the
    # README's 2 mrad and 0.5 mm; measured 1.27 mrad (wrist_1, margin 1.57), 0.36 mm (1.37)
    assert track["max_joint_error"] < 2e-3
    assert track["max_tank_position_error"] < 5e-4
    # the same controller is exact for a rigid liquid (its model is the plant): RK4's error
    # only, a consistency check; the README's 2e-5 rad, measured 8.4e-6 (margin 2.4)
    assert frozen.summary["tracking"]["max_joint_error"] < 2e-5
    # the reference stays in T's x-z plane: planar to round-off with the liquid frozen
    # (measured 3.4e-10); the sloshing's push on the servo moves the pan and the wrists a
    # little: the README's 2e-3, measured 8.5e-4 (margin 2.3)
    assert frozen.summary["planar_motion_error"] < 1e-8
    assert bem.summary["planar_motion_error"] < 2e-3


def test_ur5_wrench_differs_while_sloshing_and_converges_at_rest(ur5_carry):
    sc, bem, frozen = ur5_carry
    t = bem.t
    np.testing.assert_array_equal(t, frozen.t)
    diff = bem.wrench - frozen.wrench
    moving = t <= 1.5
    # while moving, sloshing changes the horizontal force by a good part of its size
    # (measured 46 %: sloshing matters, which is all this asserts)
    assert np.abs(diff[moving, 0]).max() > 0.3 * np.abs(frozen.wrench[moving, 0]).max()
    # at rest: fx - fx_rigid oscillates at T_1 and its envelope decays at >= zeta omega_1
    tank, liquid = sc.structure.system.tank, sc.structure.system.liquid
    k = math.pi / tank.width
    omega1 = math.sqrt(G * k * math.tanh(k * tank.fill))
    rest = t >= 1.6
    period, _ = period_from_crossings(t[rest], diff[rest, 0])
    # the README's 2 %; measured +0.96 % (margin 2.1: amplitude and servo, not numerics)
    assert period == pytest.approx(2 * math.pi / omega1, rel=0.02)
    e = diff[rest, 0]
    peaks = [i for i in range(1, e.size - 1) if e[i] > e[i - 1] and e[i] >= e[i + 1]]
    assert len(peaks) >= 3
    rate = -np.polyfit(t[rest][peaks], np.log(e[peaks]), 1)[0]
    # the liquid's damping alone gives zeta omega_1 and the servo only removes energy, so the
    # rate is at least that (5 % for the four-peak fit); measured 1.22x. The upper bound is a
    # guard against a gross excess, not theory
    assert 0.95 * liquid.damping * omega1 < rate < 1.5 * liquid.damping * omega1
    # the rigid liquid's wrench at rest is the weight, straight down in T: an identity
    # (hydrostatics of a rigid body; measured 2e-16)
    mass = liquid.mass(tank)
    assert frozen.wrench[-1, 2] == pytest.approx(-mass * G, rel=1e-12)
    # and the sloshing liquid's tends to it (measured 2.3e-4 off at 3.5 s, what is left of
    # the slosh after 2 s at rest)
    assert bem.wrench[-1, 2] == pytest.approx(-mass * G, rel=1e-3)


def _small_carry(sc, scale):
    """The carry with every waypoint moved ``scale`` of the way from q0: (peak wall elevation,
    max |BEM - linear modal equations| / peak)."""
    st = sc.structure
    ctl, q0 = st.controller, np.asarray(st.q0)
    small = tuple(Waypoint(tuple(q0 + scale * (np.asarray(w.q) - q0)), w.duration, w.pause)
                  for w in ctl.reference.waypoints)
    controller = ComputedTorque(ctl.kp, ctl.kd, reference=MinimumJerk(q0, small),
                                model=ctl.model)
    assert st.system.liquid.model == "bem2d"
    res = sloshpin.run_coupled(st.system, q0, None, controller, sc.initial,
                               sc.simulation, sc.output, progress=False)
    assert res.status == "completed", res.message
    t, linear = ct.forced_wall_elevation(st.system, res, G)
    eta = res.probe_elevation[:t.size] - st.system.tank.fill
    peak = np.abs(eta).max()
    return peak, float(np.abs(eta - linear).max() / peak)


def test_small_ur5_carry_follows_linear_theory(ur5_carry):
    """The same carry at 5 % of its size: about 1.3 mm at the walls (k A = 0.02).

    Measured, max |BEM - linear| / peak, at 5 %, 2.5 % and 1.25 % of the size: 1.82 %,
    1.07 %, 0.84 % (N = 40, dt = 0.02 s; the oracle's wall series at 200 odd modes: at 20
    modes its truncation added about 0.4 %: 2.21 %, 1.52 %, 1.17 %). At 5 % the time step and
    the sampling do not matter (2.16 % at dt = 0.01 and 0.005 s with 20 modes). The error
    falls with the amplitude faster than linearly (differences 0.75 % and 0.23 %: first and
    second order in k A, the nonlinearity) onto a floor of about 0.7 % that does not depend on
    it: the discretisation at N = 40.
    Asserted: 3 % at 5 % of the size (the README's bound, margin 1.6), the error falling with
    the amplitude, and its differences at least halving (ratio > 1.5: first order or faster;
    measured 3.2).
    """
    sc, _, _ = ur5_carry
    (peak, e1), (peak2, e2), (peak3, e3) = (_small_carry(sc, s) for s in (0.05, 0.025, 0.0125))
    assert 1e-3 < peak < 2e-3
    assert peak2 == pytest.approx(peak / 2, rel=0.01) and peak3 == pytest.approx(peak / 4,
                                                                                rel=0.01)
    assert e1 < 0.03, (e1, e2, e3)
    assert e1 > e2 > e3, (e1, e2, e3)
    assert (e1 - e2) / (e2 - e3) > 1.5, (e1, e2, e3)


def _planar_error_of_reference(system, reference, t):
    """planar_motion_error (sloshpin.reports' definition, rms(a_y, L alpha_x, L alpha_z) /
    rms(a_x, a_z, L alpha_y), L = b / 2) of the reference motion at the times t, computed
    without sloshpin.reports and without Pinocchio's velocities and accelerations: T's pose
    from ``framesForwardKinematics`` along q_ref(t), differentiated twice by five-point
    stencils (tests/test_wrench_kinematics.py, step 1 ms): a = R^T p'', alpha = R^T vee(R'' R^T)
    in T."""
    model, data, fid = system.model, system.model.createData(), system.tank_frame
    half = 0.5 * system.tank.width
    inside = outside = 0.0
    for tk in t:
        def pose(s, tk=tk):
            pin.framesForwardKinematics(model, data, reference(tk + s)[0])
            m = data.oMf[fid]
            return np.concatenate([m.translation, m.rotation.reshape(-1)])

        _, d2 = _fd(pose)
        rot = pose(0.0)[3:].reshape(3, 3)
        a = rot.T @ d2[:3]
        al = half * (rot.T @ _vee(d2[3:].reshape(3, 3) @ rot.T))
        inside += a[0] ** 2 + a[2] ** 2 + al[1] ** 2
        outside += a[1] ** 2 + al[0] ** 2 + al[2] ** 2
    return math.sqrt(outside / inside)


def test_panda_carry_reports_its_out_of_plane_motion():
    sc, frozen = _demo("panda-carry", "frozen")
    _, bem = _demo("panda-carry", "bem2d", duration=1.5)
    err = frozen.summary["planar_motion_error"]
    assert err > 0.1                                   # a 3D motion (the README's 0.30)
    # the README's 0.30, computed independently from the minimum-jerk reference (the frozen
    # liquid's servo tracks it to 5e-6 rad): measured 2.2e-4 apart (margin 4.6)
    independent = _planar_error_of_reference(sc.structure.system,
                                             sc.structure.controller.reference, frozen.t)
    assert err == pytest.approx(independent, rel=1e-3)
    # the warning is the 2D liquid's: a frozen liquid moves as a rigid body in 3D anyway
    assert not any("left its x-z plane" in w for w in frozen.summary["warnings"])
    # the out-of-plane part is carried rigidly: a side force fy appears
    assert np.abs(frozen.wrench[:, 1]).max() > 0.5
    # the motion is the controller's, not the liquid's: sloshing hardly changes the report
    bem_err = bem.summary["planar_motion_error"]
    _, frozen_short = _demo("panda-carry", "frozen", duration=1.5)
    # measured 0.42 % apart (margin 2.4)
    assert bem_err == pytest.approx(frozen_short.summary["planar_motion_error"], rel=0.01)
    assert bem.summary["tracking"]["max_joint_error"] < 3e-3     # measured 1.6e-3
    assert any("left its x-z plane" in w for w in bem.summary["warnings"])
