"""Joints beyond revolute and prismatic: continuous joints and a floating (free-flyer) base.

Each check compares with physics that does not come from sloshpin's own earlier output:

- continuous joints are exact: the Kinova (three continuous joints, Pinocchio's (cos, sin)
  configuration, nq = 9, nv = 6) and the same URDF with those joints made revolute with huge
  limits (nq = nv = 6) are the same mechanics, so a coupled run must give the same angles and
  wrench to round-off, with one joint turning through more than pi/2 and across +-pi;
- a free-flyer conserves momentum: a floating body whose weight and its liquid's is carried
  by a constant world-vertical force has no net external force, so the centre of mass of
  body + liquid (the liquid's from its computed surface, the body's from Pinocchio) stays put
  while the base sways and pitches; with no damping and no smoothing the energy is conserved;
- a free rigid body (no liquid) tumbling with its weight carried at its centre of mass is
  torque-free: its centre of mass moves in a straight line at constant speed and its angular
  momentum about it is constant, which checks the free-flyer's Lie-group integration;
- the demos with these URDFs run through the command line.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import sloshpin
from sloshpin.cli import main
from sloshpin.control import CallableTorque, ComputedTorque, JointPD, payload_model
from sloshpin.runs import initial_configuration

ROOT = Path(__file__).resolve().parent.parent
KINOVA = ROOT / "urdf" / "kinova_tank.urdf"
FLOATING = ROOT / "urdf" / "floating_tank.urdf"
CONTINUOUS = ("j2s6s200_joint_1", "j2s6s200_joint_4", "j2s6s200_joint_6")
G = 9.81


def wrap(a):
    """Angles into (-pi, pi]."""
    return np.arctan2(np.sin(a), np.cos(a))


def revolute_copy(path: Path) -> Path:
    """The Kinova URDF with its continuous joints made revolute, limits +-1e6 rad."""
    text = KINOVA.read_text()
    for name in CONTINUOUS:
        pattern = (rf'(<joint name="{name}") type="continuous">(.*?<limit [^>]*?)'
                   rf'lower="[^"]*" upper="[^"]*"')
        text, count = re.subn(pattern, r'\1 type="revolute">\2lower="-1e6" upper="1e6"', text,
                              flags=re.S)
        assert count == 1, name
    assert 'type="continuous"' not in text
    path.write_text(text)
    return path


def joint_angles(system, q: np.ndarray) -> np.ndarray:
    """Angles (T, nv) from configurations (T, nq): atan2(sin, cos) for a continuous joint,
    the value itself for a revolute one."""
    model = system.model
    out = np.empty((q.shape[0], model.nv))
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if jm.nq == 2:
            out[:, jm.idx_v] = np.arctan2(q[:, jm.idx_q + 1], q[:, jm.idx_q])
        elif jm.nq == 1:
            out[:, jm.idx_v] = q[:, jm.idx_q]
    return out


# ----------------------------------------------------------------------- continuous joints
def test_continuous_joints_match_revolute_ones_to_round_off(tmp_path):
    """Kinova: continuous joints (nq = 9) against the same joints revolute (nq = 6).

    Joint 1 starts at 150 degrees turning at 2 rad/s and coasts (its gains are zero, so the
    computed torque only cancels its dynamics with the rigid payload; the sloshing still acts
    on it), joint 6 turns at -1 rad/s; joints 2 to 5 are held. In 0.8 s joint 1 turns by
    1.64 rad (> pi/2) through +-pi, where its atan2 angle jumps from pi to -pi and the
    revolute copy's value goes on past pi. The two runs evaluate the same equations; the
    configurations differ only in how an angle is stored (q = q_base + dq, or (cos, sin)
    rotated by dq), which differs by an ulp (1e-16) per step. Measured: angles 1.3e-15 rad,
    v 8.9e-16 rad/s, wrench 2.8e-14 N (of 18 N), surface 1.7e-16 m. Tolerance 1e-10 (wrench
    1e-9 N, N m): 5 orders above that round-off, far below what any treatment of the
    continuous joints that is not exact would give (a wrong wrap, chart or (cos, sin)
    update shows at 1e-3 or more).
    """
    systems = {"continuous": sloshpin.load(KINOVA),
               "revolute": sloshpin.load(revolute_copy(tmp_path / "kinova_revolute.urdf"))}
    assert (systems["continuous"].nq, systems["continuous"].nv) == (9, 6)
    assert systems["continuous"].joint_kinds() == ["continuous", "revolute", "revolute",
                                                   "continuous", "revolute", "continuous"]
    assert (systems["revolute"].nq, systems["revolute"].nv) == (6, 6)
    assert set(systems["revolute"].joint_kinds()) == {"revolute"}
    angles0 = np.radians([150.0, 160.0, 240.0, 0.0, 80.0, 0.0])
    v0 = np.array([2.0, 0.0, 0.0, 0.0, 0.0, -1.0])
    results = {}
    for kind, system in systems.items():
        q0 = initial_configuration(system, angles0)
        controller = ComputedTorque([0, 400, 400, 400, 400, 0], [0, 40, 40, 40, 40, 0],
                                    hold=q0, model=payload_model(system))
        res = sloshpin.run_coupled(
            system, q0=q0, v0=v0, controller=controller,
            simulation=sloshpin.Simulation(duration=0.8, elements=16),
            output=sloshpin.Output(probes=(0.0,)), progress=False)
        assert res.status == "completed", res.summary["message"]
        results[kind] = res
    cont, rev = results["continuous"], results["revolute"]
    assert cont.q.shape[1] == 9 and rev.q.shape[1] == 6
    assert cont.t.shape == rev.t.shape and np.array_equal(cont.t, rev.t)
    # the run did what it is meant to test
    turn = rev.q[:, 0] - rev.q[0, 0]
    assert turn.max() > math.pi / 2
    assert rev.q[:, 0].max() > math.pi > rev.q[0, 0]  # across +-pi
    a_cont = joint_angles(systems["continuous"], cont.q)
    assert a_cont[:, 0].min() < -math.pi / 2  # the continuous joint's angle wrapped
    assert np.ptp(cont.probe_elevation[:, 0]) > 0.01  # the liquid sloshed (25 mm)
    # equal to round-off
    assert np.abs(wrap(a_cont - rev.q)).max() < 1e-10
    assert np.abs(cont.v - rev.v).max() < 1e-10
    assert np.abs(cont.wrench - rev.wrench).max() < 1e-9
    assert np.abs(cont.tank_pose[:, :3] - rev.tank_pose[:, :3]).max() < 1e-10
    assert np.abs(cont.surface_elevation - rev.surface_elevation).max() < 1e-10
    # a (cos, sin) pair stays on the unit circle
    model = systems["continuous"].model
    for name in CONTINUOUS:
        i = model.joints[model.getJointId(name)].idx_q
        assert np.abs(np.hypot(cont.q[:, i], cont.q[:, i + 1]) - 1.0).max() < 1e-12


# ----------------------------------------------------------------------- free-flyer
def liquid_centroid(x: np.ndarray, xi: np.ndarray) -> tuple[float, np.ndarray]:
    """Area and centroid (x, 0, z) in T of the section under the polygon through (x, xi),
    x in T (from -b/2 to b/2), by the shoelace formula over the polygon bottom-left,
    bottom-right, then the surface from right to left."""
    px = np.concatenate([[x[0], x[-1]], x[::-1]])
    pz = np.concatenate([[0.0, 0.0], xi[::-1]])
    qx, qz = np.roll(px, -1), np.roll(pz, -1)
    cross = px * qz - qx * pz
    area = cross.sum() / 2.0
    return area, np.array([((px + qx) * cross).sum() / (6.0 * area), 0.0,
                           ((pz + qz) * cross).sum() / (6.0 * area)])


def lifted_float(elements: int):
    """The floating tank (free-flyer), no liquid damping, held up by the weight of body and
    liquid as a constant world-vertical force through the base (the hull frame's origin), and
    nothing else, released at rest with the liquid in its first mode, 20 mm at the wall."""
    system = sloshpin.load(FLOATING, root="free-flyer").with_overrides(liquid={"damping": 0.0})
    tank = system.tank
    body = pin.buildModelFromUrdf(str(FLOATING), pin.JointModelFreeFlyer())
    m_body = sum(inertia.mass for inertia in body.inertias)
    m_liquid = system.liquid.density * tank.width * tank.depth * tank.fill
    weight = (m_body + m_liquid) * G

    def lift(t, q, v, state):
        # Pinocchio's free-flyer force is in the body's local frame, about its origin
        rotation = pin.XYZQUATToSE3(q[:7]).rotation
        return np.concatenate([rotation.T @ np.array([0.0, 0.0, weight]), np.zeros(3)])

    res = sloshpin.run_coupled(
        system, q0=[0, 0, 0, 0, 0, 0, 1], controller=CallableTorque(lift),
        initial=sloshpin.Initial(surface="mode1", surface_amplitude=0.02),
        simulation=sloshpin.Simulation(duration=1.0, elements=elements, gravity=G,
                                       smoothing_every=0),
        progress=False)
    assert res.status == "completed", res.summary["message"]
    data = body.createData()
    x = res.surface_x - 0.5 * tank.width
    com = np.empty((res.t.size, 3))
    for k in range(res.t.size):
        area, c_tank = liquid_centroid(x, res.surface_elevation[k])
        assert area == pytest.approx(tank.width * tank.fill, rel=1e-12)
        pose = pin.XYZQUATToSE3(res.tank_pose[k])
        c_liquid = pose.translation + pose.rotation @ c_tank
        c_body = np.array(pin.centerOfMass(body, data, res.q[k]))
        com[k] = (m_body * c_body + m_liquid * c_liquid) / (m_body + m_liquid)
    return res, com, weight


def test_free_flyer_conserves_momentum_and_energy():
    """No net external force on body + liquid: their centre of mass stays where it started.

    The liquid (1.8 kg) starts in its first mode; as it sloshes the 4.5 kg body sways and
    pitches against it. The residual drift of the centre of mass is the BEM's discretisation
    error of the pressure force against the liquid's momentum: it falls as h^2 (measured
    1.9e-4 m at 16 elements, 4.7e-5 m at 32, 1.2e-5 m at 64; the time step does not change
    it: 4.75e-5 m at dt = 0.005 s), against a base excursion of 5.7 mm and a pitch of +-1.5
    degrees. Bounds at 32 elements: drift < 2 % of the excursion (measured 0.82 %), and at
    most a third of the 16-element drift (measured 1/4.1). Energy: the structure's and the
    liquid's, minus the work of the constant lift, W (z_base - z_base(0)), within 1 % of the
    initial sloshing energy 0.0196 J (measured 2.8e-5 J, 0.14 %).
    """
    res, com, weight = lifted_float(32)
    assert res.q.shape == (res.t.size, 7)
    excursion = np.linalg.norm(res.q[:, :3] - res.q[0, :3], axis=1).max()
    pitch = 2.0 * np.arctan2(res.q[:, 4], res.q[:, 6])
    assert excursion > 3e-3
    assert np.degrees(np.abs(pitch).max()) > 1.0
    drift = np.linalg.norm(com - com[0], axis=1).max()
    assert drift < 0.02 * excursion, (drift, excursion)
    # symmetric about the x-z plane: nothing leaves it
    assert np.abs(res.q[:, [1, 3, 5]]).max() < 1e-12
    _, com16, _ = lifted_float(16)
    drift16 = np.linalg.norm(com16 - com16[0], axis=1).max()
    assert drift < drift16 / 3.0, (drift, drift16)
    # energy: no damping, no smoothing; the lift is a constant world force on the base
    tank = res.tank
    slosh = 0.5 * 1000.0 * G * tank.depth * 0.02 ** 2 * tank.width / 2.0
    energy = res.energy.sum(axis=1) - weight * (res.q[:, 2] - res.q[0, 2])
    assert np.abs(energy - energy[0]).max() < 0.01 * slosh
    assert np.ptp(res.energy[:, 2]) > 0.5 * slosh  # the liquid's energy did change hands


def test_free_flyer_tumbling_rigid_body_is_torque_free():
    """No liquid; the body's weight carried at its centre of mass: a torque-free rigid body.

    Started spinning at 4 rad/s about its vertical axis with a wobble (0.5 rad/s about x and
    y) and moving at 0.45 m/s, its centre of mass must travel in a straight line at constant
    velocity and its angular momentum about the centre of mass (Pinocchio's centroidal
    momentum, from a model built here) stay constant, as must its kinetic energy. This is
    what the free-flyer's chart (q = integrate(q_base, dq), dq' = dIntegrate^-1 v) is for:
    measured, the centre of mass is off its line by 3.1e-8 m over 0.43 m, the angular
    momentum drifts 3.3e-10 of 0.47 N m s, the energy 2.5e-9 J of 1.37 J; with dq' = v
    instead of the chart's Jacobian, 4.8e-5 m and 7.0e-6 N m s. Bounds: 1e-6 m, 1e-7 N m s,
    1e-6 J.
    """
    system = sloshpin.load(FLOATING, root="free-flyer").with_overrides(liquid={"model": "none"})
    body = pin.buildModelFromUrdf(str(FLOATING), pin.JointModelFreeFlyer())
    data = body.createData()
    mass = sum(inertia.mass for inertia in body.inertias)
    q0 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    c_local = np.array(pin.centerOfMass(body, data, q0))
    weight = np.array([0.0, 0.0, mass * G])

    def lift_at_com(t, q, v, state):
        force = pin.XYZQUATToSE3(q[:7]).rotation.T @ weight
        return np.concatenate([force, np.cross(c_local, force)])

    v0 = np.array([0.4, 0.2, 0.0, 0.5, 0.5, 4.0])
    res = sloshpin.run_coupled(
        system, q0=q0, v0=v0, controller=CallableTorque(lift_at_com),
        simulation=sloshpin.Simulation(duration=1.0, dt=0.01, elements=16, gravity=G),
        progress=False)
    assert res.status == "completed", res.summary["message"]
    com = np.array([pin.centerOfMass(body, data, q) for q in res.q])
    v_com = v0[:3] + np.cross(v0[3:], c_local)  # q0 is the identity rotation
    assert np.linalg.norm(com[-1] - com[0]) > 0.4
    assert np.abs(com - (com[0] + np.outer(res.t, v_com))).max() < 1e-6
    momentum = []
    for q, v in zip(res.q, res.v, strict=True):
        pin.computeCentroidalMomentum(body, data, q, v)
        momentum.append(np.array(data.hg.angular))
    momentum = np.array(momentum)
    assert np.abs(momentum - momentum[0]).max() < 1e-7
    # it tumbles: the body's z axis wobbles while it turns more than once about it
    tilt = [pin.XYZQUATToSE3(q).rotation[2, 2] for q in res.q]
    assert min(tilt) < 0.95
    energy = res.energy.sum(axis=1) - weight[2] * (com[:, 2] - com[0, 2])
    assert np.abs(energy - energy[0]).max() < 1e-6
    assert np.abs(np.linalg.norm(res.q[:, 3:], axis=1) - 1.0).max() < 1e-12


# ----------------------------------------------------------------------- demos
@pytest.mark.parametrize("name", ["kinova-carry", "floating"])
def test_demo_runs_through_the_cli(name, tmp_path):
    out = tmp_path / name
    assert main(["run", str(ROOT / "demos" / f"{name}.toml"), "--out", str(out),
                 "--no-plots", "--quiet"]) == 0
    res = np.load(out / "result.npz")
    n = res["t"].size
    if name == "floating":
        q = res["q"]
        assert q.shape == (n, 7)
        assert np.abs(np.linalg.norm(q[:, 3:], axis=1) - 1.0).max() < 1e-12
        assert np.ptp(q[:, 0]) > 5e-3  # rocked by the liquid: sway and pitch
        assert np.degrees(np.ptp(2.0 * np.arctan2(q[:, 4], q[:, 6]))) > 1.0
    else:
        assert res["q"].shape == (n, 9)  # three continuous joints: (cos, sin) each
        assert res["v"].shape == (n, 6)


def test_plots_of_a_run_with_nq_greater_than_nv(tmp_path):
    system = sloshpin.load(FLOATING, root="free-flyer")
    q0 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    res = sloshpin.run_coupled(system, q0=q0, controller=JointPD([100.0] * 6, [10.0] * 6,
                                                                 hold=q0),
                               simulation=sloshpin.Simulation(duration=0.1, elements=16),
                               progress=False)
    assert res.status == "completed", res.summary["message"]
    paths = sloshpin.plot_result(res, tmp_path)
    assert any(Path(p).name == "joints.png" for p in paths)
    assert any(Path(p).name == "tracking.png" for p in paths)


def test_a_free_flyer_without_liquid_may_fall_freely():
    """Free fall is no breakdown for a rigid or absent liquid: only a free surface needs
    gravity to hold it on the bottom. The body falls at g exactly."""
    system = sloshpin.load(FLOATING, root="free-flyer").with_overrides(liquid={"model": "none"})
    res = sloshpin.run_coupled(system, q0=[0, 0, 0, 0, 0, 0, 1],
                               simulation=sloshpin.Simulation(duration=0.1, elements=16),
                               progress=False)
    assert res.status == "completed", res.message
    np.testing.assert_allclose(res.q[:, 2], -0.5 * 9.81 * res.t ** 2, rtol=0, atol=1e-12)


def test_joint_plots_draw_a_quaternion_as_its_rotation_vector():
    """joints.png draws a free-flyer's rotation as axis times angle (rad), not the
    quaternion's components; a continuous joint as its unwrapped angle."""
    from sloshpin.viz.plots import _coordinates

    angle = np.linspace(-3.0, 3.0, 7)
    axis = np.array([0.0, 0.6, 0.8])
    quat = np.column_stack([np.outer(np.sin(angle / 2), axis), np.cos(angle / 2)])
    names = ("b.x", "b.y", "b.z", "b.qx", "b.qy", "b.qz", "b.qw", "j.cos", "j.sin")
    theta = np.linspace(0.0, 7.0, 7)  # beyond pi: unwrapped
    q = np.column_stack([np.zeros((7, 3)), -quat, np.cos(theta), np.sin(theta)])  # -q: same
    structure = sloshpin.StructureInfo("u.urdf", "free-flyer", (), names, ("-",) * 9,
                                       ("d",) * 7, ("-",) * 7)

    class R:
        pass

    r = R()
    r.structure = structure
    out_names, cols = _coordinates(r, q)
    assert out_names == ["b.x", "b.y", "b.z", "b.rx", "b.ry", "b.rz", "j"]
    np.testing.assert_allclose(cols[:, 3:6], np.outer(angle, axis), atol=1e-12)
    np.testing.assert_allclose(cols[:, 6], theta, atol=1e-12)
