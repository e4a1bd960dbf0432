"""A UR5 carrying the tank, held about a pose: sloshpin against a linear oracle built at q0 only.

The structure is urdf/ur5_tank.urdf (6 joints) in the ur5-carry pose q0 of
demos/ur5-carry.toml (T upright, its x-z plane the plane of shoulder_lift, elbow and wrist_1).
The arm is held by joint springs and dampers realised as a controller,

    tau = Kp (q0 - q) - Kd v + G0,

G0 the constant torque that makes q0 an exact equilibrium with the still liquid: the
generalized gravity at q0 of the URDF model with the still liquid appended as a rigid box
(``pin.buildModelFromUrdf`` + ``appendBodyToJoint``, in tests/coupled_theory.py).

The oracle (tests/coupled_theory.py, independent of sloshpin: it reads the URDF with Pinocchio
and the ``<sloshpin:tank>`` element with ElementTree) is the linearisation about q0:
M(q0) = crba of the structure (walls included, liquid not); the tank frame's LOCAL Jacobian
J(q0), moved to O (the still surface's centre): a = v_x + h w_y, theta = -theta_y so
beta = -w_y, c = v_z, and the out-of-plane rows (v_y - h w_x, w_x, w_z) in which the liquid
is carried as a rigid box (as sloshpin states its model); the stiffness Kp + the Hessian of the
structure's potential energy (central differences, step 1e-6, of
``pin.computeGeneralizedGravity``; checked here against
``pin.computeGeneralizedGravityDerivatives``); the Hessian Hy of O's world height (central
differences of the analytic Jacobian); the liquid as the exact linear equivalent mechanical
model (40 odd modes, pressure-only Rayleigh damping) coupled by ``ct.couple``'s Lagrangian.
Nothing in the oracle comes from sloshpin. The oracle is checked against Pinocchio itself:
its mass and stiffness matrices equal those of the rigid-box model except for the ideal
liquid's pitch inertia (J_O + sum m_n d_n^2 instead of the box's), to round-off.

Gains: Kp = (220, 500, 200, 45, 45, 4) N m/rad (about (11.7 rad/s)^2 times the diagonal of
the rigid-liquid mass matrix, less its gravity stiffness), Kd = 0.003 s Kp. The first slosh
mode is omega_1 = 11.700 rad/s (T_1 = 0.5370 s, g = 9.81). With the liquid frozen the
structure's modes are 8.557, 10.148, 12.008, 12.799, 15.325, 23.207 rad/s; without liquid
9.624, 12.550, 13.235, 14.427, 16.858, 24.747; with the sloshing liquid (undamped) 8.576,
9.916, 11.107, 12.009, 14.172, 16.338 (then 21.617, 23.268, 27.786: slosh modes 3 and 5 at
21.496 and 27.757 and the last arm mode). Slosh mode 1 sits among the arm's modes: its
slosh mass moves in the coupled modes at 9.92, 11.11, 14.17 and 16.34 rad/s, which also turn
the pan and the wrists (in-plane and out-of-plane motion mix); the 12.009 mode (wrist_2 and
wrist_3, mostly a yaw of the tank) hardly moves it.

Perturbation: v0 = (0.005, 0.015, 0, 0, 0, 0) rad/s (pan and shoulder_lift: in-plane and
out-of-plane motion, coupled through pan), q(0) = q0, flat surface moving with the tank. The
oracle's peak wall elevation is 0.902 mm (1.0 % of the 90 mm fill), max |q - q0| = 2.1 mrad.
4 s (7.4 T_1), dt = T_1/50.

Measured (this machine kind): max over joints and time of |q - q_oracle| / max |q - q0|
    N = 20: 1.05 %   N = 30: 0.71 %   N = 40: 0.59 %   N = 60: 0.50 %   N = 80: 0.47 %
    N = 30 at dt = T_1/100: 0.73 %, at T_1/25: 0.65 % (the time step hardly matters)
    at half the amplitude: N = 20: 0.84 %, 30: 0.49 %, 40: 0.37 %, 80: 0.26 %
  so the error is a spatial part of about 0.6 % (20/N)^2 (second order) on top of a floor
  proportional to the amplitude (0.45 % here, 0.22 % at half): the nonlinearity, of which the
  structure's own (liquid frozen, against the rigid-liquid oracle) is 0.17 % (0.085 % at half).
  Wall elevations, max error / peak: N = 20: 5.0 %, 30: 3.3 %, 40: 2.3 %, 80: 1.3 %.
  Asserted: q within 1.5 % at N = 20 and 1.0 % at N = 30 (margins 1.4x), the error falling
  with N; elevations within 7 % and 5 %. Each run takes about 1.5 s.

What the bound catches (planted by monkeypatching sloshpin's coupled right-hand side; N = 30,
max q error / max |q - q0|; the bound is 1 %):
  - dropping J^T H J from the left-hand side: 128 %;
  - dropping the rigidly carried liquid's out-of-plane inertia: 115 %;
  - gravity not rotated into T: 43 %;
  - the tank's pitch rate passed to the BEM with the wrong sign: 8.7 %;
  and, in the oracle, theta = +theta_y: 9.4 %; a taken at T's origin instead of O: 67 %;
  no out-of-plane rows: 117 %; Hy = 0: 41 %; no gravity stiffness of the structure: 11 %; the
  slosh damping transmitted to the tank: 6.8 %; no slosh damping: 30 %. The frozen-liquid and
  no-liquid oracles differ from the exact one by 115 % and 141 % (asserted > 50 %).
  NOT caught: the spatial instead of the classical drift (N = 20: 1.03 %, N = 30: 0.68 %,
  against 1.05 % and 0.71 %). The two differ by omega x v, second order in the perturbation,
  so no small-amplitude test about rest can see it. The pan spin below (a steady rotation,
  where omega x v is the centripetal acceleration) is meant to catch it; it found a defect
  instead, see ``test_ur5_pan_spin``.
"""

from __future__ import annotations

import math
from pathlib import Path

import coupled_theory as ct
import numpy as np
import pinocchio as pin
import pytest

import sloshpin

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10 (pyproject: tomli there)
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
URDF = ROOT / "urdf" / "ur5_tank.urdf"
G = 9.81
KP = np.array([220.0, 500.0, 200.0, 45.0, 45.0, 4.0])    # N m/rad
KD = 0.003 * KP                                          # N m s/rad
V0 = np.array([0.005, 0.015, 0.0, 0.0, 0.0, 0.0])        # rad/s
DURATION = 4.0                                           # s


def _carry_pose() -> np.ndarray:
    with open(ROOT / "demos" / "ur5-carry.toml", "rb") as f:
        return np.radians(tomllib.load(f)["structure"]["q0_deg"])


Q0 = _carry_pose()


@pytest.fixture(scope="module")
def oracle():
    """Everything from the URDF through Pinocchio (and ElementTree), nothing from sloshpin."""
    ut = ct.read_urdf_tank(URDF, G)
    rigid = ct.rigid_liquid_model(ut)
    st = ct.urdf_structure(ut, Q0, K=np.diag(KP), C=np.diag(KD))
    lq = ut.equivalent_model(G, n_modes=40)
    return {"ut": ut, "rigid": rigid, "G0": ct.gravity_torque(rigid, Q0), "st": st, "lq": lq,
            "system": ct.couple(st, lq, ut.damping), "T1": 2.0 * math.pi / lq.omega[0]}


def _hold(g0, kp=KP, kd=KD):
    """tau = Kp (q0 - q) - Kd v + G0: joint springs and dampers about q0."""
    return sloshpin.CallableTorque(lambda t, q, v, state: kp * (Q0 - q) - kd * v + g0)


def _run(system, oracle, v0, elements, duration=DURATION, controller=None):
    ut = oracle["ut"]
    res = sloshpin.run_coupled(
        system, Q0, np.asarray(v0, float), controller=controller or _hold(oracle["G0"]),
        initial=sloshpin.Initial(surface="flat", velocity="with-tank"),
        simulation=sloshpin.Simulation(duration=duration, dt=oracle["T1"] / 50,
                                       elements=elements, gravity=G),
        output=sloshpin.Output(probes=(0.0, ut.width)), progress=False)
    assert res.status == "completed", res.message
    return res


# ------------------------------------------------------------------ the oracle itself
def test_sloshpin_system_is_the_urdf(tmp_path):
    """What tests/coupled_theory.py's forced_wall_elevation shares with sloshpin when given a
    System (its model, tank frame, tank and liquid) against the URDF read directly."""
    text = (ROOT / "urdf" / "spring_tank.urdf").read_text(encoding="utf-8")
    offset = text.replace('<sloshpin:tank link="tank"',
                          '<sloshpin:tank link="tank" xyz="0.1 -0.2 0.3" rpy="0.3 -0.2 0.5"')
    assert offset != text
    (tmp_path / "offset.urdf").write_text(offset, encoding="utf-8")
    paths = [ROOT / "urdf" / f"{n}.urdf" for n in ("ur5_tank", "panda_tank", "spring_tank",
                                                   "pendulum_tank")] + [tmp_path / "offset.urdf"]
    rng = np.random.default_rng(0)
    for path in paths:
        ut = ct.read_urdf_tank(path, G)
        s = sloshpin.load(path)
        assert list(s.joint_names) == ut.joint_names and s.nv == ut.model.nv
        assert (s.tank.width, s.tank.height, s.tank.depth, s.tank.fill) == (
            ut.width, ut.height, ut.depth, ut.fill)
        assert (s.liquid.density, s.liquid.damping) == (ut.density, ut.damping)
        d_s, d_o = s.model.createData(), ut.model.createData()
        for _ in range(5):
            q = rng.uniform(-1.0, 1.0, ut.model.nq)
            pin.framesForwardKinematics(s.model, d_s, q)
            pin.framesForwardKinematics(ut.model, d_o, q)
            np.testing.assert_allclose(d_s.oMf[s.tank_frame].homogeneous,
                                       d_o.oMf[ut.frame_T].homogeneous, rtol=0, atol=1e-12)
            np.testing.assert_allclose(ct.mass_matrix(s.model, q), ct.mass_matrix(ut.model, q),
                                       rtol=0, atol=1e-12)


def test_urdf_structure_reproduces_the_hand_built_pendulum_and_cart():
    pend = ct.urdf_structure(ct.read_urdf_tank(ROOT / "urdf" / "pendulum_tank.urdf", G), [0.0])
    hand = ct.pendulum(g=G).structure       # I, M g d, a = -r_O, beta = -1, Hy = r_O
    for key in ("M", "K", "a", "beta", "c", "Hy"):
        np.testing.assert_allclose(getattr(pend, key), getattr(hand, key), rtol=1e-7,
                                   atol=1e-9, err_msg=key)
    np.testing.assert_allclose(pend.out, 0.0, atol=1e-12)
    cart = ct.urdf_structure(ct.read_urdf_tank(ROOT / "urdf" / "spring_tank.urdf", G), [0.0])
    np.testing.assert_allclose([cart.M[0, 0], cart.a[0], cart.beta[0], cart.c[0]],
                               [356.0, 1.0, 0.0, 0.0], atol=1e-9)


def test_ur5_oracle_agrees_with_pinocchio(oracle):
    ut, rigid, st, lq, sy = (oracle[k] for k in ("ut", "rigid", "st", "lq", "system"))
    assert ut.joint_names[1:4] == ["shoulder_lift_joint", "elbow_joint", "wrist_1_joint"]
    # the finite-difference gravity Hessian against Pinocchio's analytic derivatives
    for model in (ut.model, rigid):
        dg = pin.computeGeneralizedGravityDerivatives(model, model.createData(), Q0)
        np.testing.assert_allclose(ct.gravity_hessian(model, Q0), dg, rtol=0, atol=1e-7)
    # shoulder_lift, elbow, wrist_1 move T in its x-z plane only
    np.testing.assert_allclose(st.out[:, 1:4], 0.0, atol=1e-9)
    assert np.abs(st.a[1:4]).min() > 0.05 and np.abs(st.beta[1:4] + 1.0).max() < 1e-9
    # Lagrangian vs the rigid-box model: equal but for the ideal liquid's pitch inertia
    n = 6
    i_box = ut.mass * (ut.width ** 2 + ut.fill ** 2) / 12.0 + ut.mass * (0.5 * ut.fill) ** 2
    pitch = lq.J_O + float(np.sum(lq.m_n * lq.d_n ** 2)) - i_box
    assert pitch < 0.0
    np.testing.assert_allclose(sy.M[:n, :n] - ct.mass_matrix(rigid, Q0),
                               pitch * np.outer(st.beta, st.beta), rtol=0, atol=1e-12)
    np.testing.assert_allclose(sy.K[:n, :n], np.diag(KP) + ct.gravity_hessian(rigid, Q0),
                               rtol=0, atol=1e-7)
    # the coupled frequencies (module docstring): slosh mode 1 among the arm's modes
    w = ct.natural_frequencies(sy)
    np.testing.assert_allclose(w[:6], [8.576, 9.916, 11.107, 12.009, 14.172, 16.338],
                               atol=2e-3)
    assert lq.omega[0] == pytest.approx(11.700, abs=1e-3)
    assert np.sum(np.abs(w / lq.omega[0] - 1.0) < 0.2) >= 3


def test_ur5_held_still_stays_at_q0(oracle):
    """G0, from Pinocchio with a rigid box, balances sloshpin's still liquid exactly."""
    system = sloshpin.load(URDF)
    res = _run(system, oracle, np.zeros(6), elements=20, duration=1.0)
    assert np.abs(res.q - Q0).max() < 1e-9                    # measured 9e-13 rad
    assert np.abs(res.probe_elevation - oracle["ut"].fill).max() < 1e-9


# ------------------------------------------------------------------ small amplitude
@pytest.fixture(scope="module")
def small(oracle):
    system = sloshpin.load(URDF)
    return {n: _run(system, oracle, V0, elements=n) for n in (20, 30)}


def test_ur5_small_amplitude_matches_linear_oracle(oracle, small):
    ut, sy = oracle["ut"], oracle["system"]
    err, elev = {}, {}
    for n, res in small.items():
        assert res.t[-1] == pytest.approx(DURATION)
        r = ct.response(sy, res.t, np.zeros(6), V0)
        dq_max = np.abs(r.q).max()
        assert dq_max == pytest.approx(2.1e-3, rel=0.05)
        err[n] = float(np.abs(res.q - Q0 - r.q).max() / dq_max)
        eta = r.elevation([0.0, ut.width])
        assert np.abs(eta).max() == pytest.approx(0.01 * ut.fill, rel=0.05)   # 0.902 mm
        elev[n] = float(np.abs(res.probe_elevation - ut.fill - eta).max() / np.abs(eta).max())
    # measured 1.05 % and 0.71 % (q), 5.0 % and 3.3 % (walls); see the module docstring
    assert err[20] < 0.015 and err[30] < 0.010, err
    assert err[30] < 0.8 * err[20], err
    assert elev[20] < 0.07 and elev[30] < 0.05 and elev[30] < elev[20], elev


def test_ur5_forced_wall_elevation_from_the_urdf(oracle, small):
    """ct.forced_wall_elevation from the URDF alone equals its sloshpin-System form, and the
    BEM's walls follow it (the liquid given the run's own tank motion)."""
    ut, res = oracle["ut"], small[20]
    t, linear = ct.forced_wall_elevation(ut, res, G)
    t_s, linear_s = ct.forced_wall_elevation(sloshpin.load(URDF), res, G)
    np.testing.assert_array_equal(t, t_s)
    np.testing.assert_allclose(linear, linear_s, rtol=0, atol=1e-15)
    eta = res.probe_elevation[:t.size] - ut.fill
    # measured 5.7 % (N = 20), 3.8 % (30), 2.7 % (40): as against the coupled oracle
    assert np.abs(eta - linear).max() < 0.08 * np.abs(linear).max()


def test_ur5_tolerance_separates_the_liquid_models(oracle, small):
    """The liquid frozen, or no liquid: the oracle's own alternatives, far outside 1 %."""
    st, t = oracle["st"], small[30].t
    exact = ct.response(oracle["system"], t, np.zeros(6), V0).q
    rigid = oracle["rigid"]
    frozen = ct.couple(ct.linear_structure(ct.mass_matrix(rigid, Q0), st.C,
                                           np.diag(KP) + ct.gravity_hessian(rigid, Q0),
                                           a=st.a, beta=st.beta), None)
    for other in (frozen, ct.couple(st, None)):
        diff = np.abs(ct.response(other, t, np.zeros(6), V0).q - exact).max()
        assert diff > 0.5 * np.abs(exact).max()                # measured 115 %, 141 %


# ------------------------------------------------------------------ a steady pan spin
SPIN = 0.4  # rad/s


def test_ur5_pan_spin(oracle):
    """Pan free (no torque) and spinning at 0.4 rad/s, the other joints held as above.

    T's origin is 0.487 m from the (vertical) pan axis along T's x and 0.109 m along T's y:
    its classical acceleration along T's x is the centripetal -Omega^2 r_x = -0.078 m/s^2, so
    the surface should tilt by about Omega^2 r_x / g (0.79 mm at the walls), and with no
    torque about the pan axis the pan rate stays (angular momentum about that axis).

    Against: the antisymmetric part of the wall elevations, against the linear modal
    equations driven by the run's own classical acceleration (ct.forced_wall_elevation, from
    the URDF directly), within 5 % of their peak (1.47 mm); the symmetric part, raised by
    the spin's own centrifugal force, against the paraboloid Omega^2 b^2 / (12 g) at the walls
    (mean over the last 2 s, within 5 %); the mean pan rate over the last 2 s within 1 % of
    the initial. Measured: 1.2 %, 0.6 %, and the pan rate 0.05 % off.
    This test found that the 2D liquid missed the in-plane part -omega_z v_y of T's
    acceleration and the centrifugal force of the rotation about T's z (the surface stayed
    level: 83 % off, and the free pan sped up by 4.0 %); both are now body forces of the
    planar frame (sloshpin.liquid.bem2d.PlaneKinematics).
    """
    ut = oracle["ut"]
    kp, kd = KP.copy(), KD.copy()
    kp[0] = kd[0] = 0.0
    v0 = np.zeros(6)
    v0[0] = SPIN
    res = _run(sloshpin.load(URDF), oracle, v0, elements=20,
               controller=_hold(oracle["G0"], kp, kd))
    t, linear = ct.forced_wall_elevation(ut, res, G)
    eta = res.probe_elevation[:t.size] - ut.fill
    peak = np.abs(linear).max()
    assert 1.2e-3 < peak < 1.8e-3
    # the linear equations carry the odd modes that the centripetal acceleration drives: the
    # antisymmetric part of the wall elevations
    odd = 0.5 * (eta[:, 1] - eta[:, 0])
    assert np.abs(odd - 0.5 * (linear[:, 1] - linear[:, 0])).max() < 0.05 * peak
    # the centrifugal force of the spin itself raises both walls: about the paraboloid
    # xi - h = Omega^2 (x^2 - b^2 / 12) / (2 g), Omega^2 b^2 / (12 g) at the walls, around
    # which the even modes oscillate
    even = 0.5 * (eta[:, 1] + eta[:, 0])
    paraboloid = SPIN ** 2 * ut.width ** 2 / (12.0 * G)
    late_t = t >= 0.5 * DURATION
    assert even[late_t].mean() == pytest.approx(paraboloid, rel=0.05)
    late = np.flatnonzero(res.t >= 0.5 * DURATION)
    i, j = late[0], late[-1]
    rate = (res.q[j, 0] - res.q[i, 0]) / (res.t[j] - res.t[i])
    assert rate == pytest.approx(SPIN, rel=0.01)
