"""Manipulators carrying liquid: the ur5-carry and panda-carry demos.

What is checked, and against what:
- tracking: computed torque with the still liquid as a rigid payload keeps the UR5's joint
  error around a milliradian while the water sloshes (with the liquid frozen the same
  controller is exact, so the error is the sloshing's doing);
- the wrench on the end frame: it differs from the rigid-liquid wrench while the liquid
  sloshes, and once the arm is at rest the difference oscillates at the first sloshing
  period of linear theory (T_1 = 2 pi / sqrt(g k tanh(k h))) and dies out at least as fast
  as the liquid's own damping (zeta omega_1; the servo only adds damping);
- the sloshing itself: for a small version of the same carry, the wall elevations follow the
  linear modal equations driven by the run's own tank motion (tests/coupled_theory.py);
- the Panda's carry turns about the base, a 3D motion: its planar_motion_error is reported,
  warned about for the 2D liquid, and does not depend on whether the liquid sloshes or is
  frozen.
"""

from __future__ import annotations

import math
from dataclasses import replace

import coupled_theory as ct
import numpy as np
import pytest
from linear_theory import period_from_crossings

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
    assert np.abs(wall).max() > 0.02                        # it visibly sloshes (m)


def test_ur5_tracking_error_is_small(ur5_carry):
    _, bem, frozen = ur5_carry
    track = bem.summary["tracking"]
    # measured: 1.3 mrad (wrist_1), tank 0.36 mm off its reference position
    assert track["max_joint_error"] < 3e-3
    assert track["max_tank_position_error"] < 1e-3
    # the same controller is exact for a rigid liquid: RK4's error only (measured 8e-6)
    assert frozen.summary["tracking"]["max_joint_error"] < 1e-4
    assert bem.summary["planar_motion_error"] < 1e-2            # measured 9e-4


def test_ur5_wrench_differs_while_sloshing_and_converges_at_rest(ur5_carry):
    sc, bem, frozen = ur5_carry
    t = bem.t
    np.testing.assert_array_equal(t, frozen.t)
    diff = bem.wrench - frozen.wrench
    moving = t <= 1.5
    # while moving, sloshing changes the horizontal force by a good part of its size
    assert np.abs(diff[moving, 0]).max() > 0.3 * np.abs(frozen.wrench[moving, 0]).max()
    # at rest: fx - fx_rigid oscillates at T_1 and its envelope decays at >= zeta omega_1
    tank, liquid = sc.structure.system.tank, sc.structure.system.liquid
    k = math.pi / tank.width
    omega1 = math.sqrt(G * k * math.tanh(k * tank.fill))
    rest = t >= 1.6
    period, _ = period_from_crossings(t[rest], diff[rest, 0])
    assert period == pytest.approx(2 * math.pi / omega1, rel=0.03)    # measured +1.0 %
    e = diff[rest, 0]
    peaks = [i for i in range(1, e.size - 1) if e[i] > e[i - 1] and e[i] >= e[i + 1]]
    assert len(peaks) >= 3
    rate = -np.polyfit(t[rest][peaks], np.log(e[peaks]), 1)[0]
    # the liquid's damping alone gives zeta omega_1; the servo adds some (measured 1.16x)
    assert 0.95 * liquid.damping * omega1 < rate < 1.5 * liquid.damping * omega1
    # and the rigid liquid's wrench at rest is hydrostatic: the weight, straight down in T
    mass = liquid.mass(tank)
    assert frozen.wrench[-1, 2] == pytest.approx(-mass * G, rel=1e-3)


def test_small_ur5_carry_follows_linear_theory(ur5_carry):
    """The same carry at 5 % of its size: about 1.3 mm at the walls (k A = 0.02)."""
    sc, _, _ = ur5_carry
    st = sc.structure
    ctl, q0 = st.controller, np.asarray(st.q0)
    scale = 0.05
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
    assert 1e-3 < peak < 2e-3
    # measured 2.1 % of the peak, the same at N = 80 and at dt = 0.01 and 0.005 s, and 1.3 %
    # at half this amplitude: what is left is the nonlinearity, O(k A)
    assert np.abs(eta - linear).max() < 0.03 * peak


def test_panda_carry_reports_its_out_of_plane_motion():
    _, frozen = _demo("panda-carry", "frozen")
    _, bem = _demo("panda-carry", "bem2d", duration=1.5)
    err = frozen.summary["planar_motion_error"]
    assert 0.2 < err < 0.5                                        # measured 0.30
    # the warning is the 2D liquid's: a frozen liquid moves as a rigid body in 3D anyway
    assert not any("left its x-z plane" in w for w in frozen.summary["warnings"])
    # the out-of-plane part is carried rigidly: a side force fy appears
    assert np.abs(frozen.wrench[:, 1]).max() > 0.5
    # the motion is the controller's, not the liquid's: sloshing hardly changes the report
    bem_err = bem.summary["planar_motion_error"]
    _, frozen_short = _demo("panda-carry", "frozen", duration=1.5)
    assert bem_err == pytest.approx(frozen_short.summary["planar_motion_error"], rel=0.05)
    assert bem.summary["tracking"]["max_joint_error"] < 3e-3
    assert any("left its x-z plane" in w for w in bem.summary["warnings"])
