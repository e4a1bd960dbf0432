"""urdf/spring_tank.urdf and urdf/pendulum_tank.urdf: what Pinocchio reads from them, the
tank frame T (DESIGN.md 2), the <sloshpin:tank> element (DESIGN.md 5), and the paper's
linear coupled frequencies computed from what the files say (tests/coupled_theory.py).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import coupled_theory as ct
import numpy as np
import pinocchio as pin
import pytest

URDF = Path(__file__).resolve().parents[1] / "urdf"
CART = URDF / "spring_tank.urdf"
PEND = URDF / "pendulum_tank.urdf"
NS = "https://sloshpin.dev/urdf"
G = 9.8


def _load(path: Path):
    model = pin.buildModelFromUrdf(str(path))
    model.gravity.linear = np.array([0.0, 0.0, -G])
    return model, model.createData()


def _tank_element(path: Path) -> dict[str, str]:
    root = ET.parse(path).getroot()
    assert root.tag == "robot"
    found = root.findall(f"{{{NS}}}tank")            # top level only
    assert len(found) == 1
    assert not root.findall(f".//*/{{{NS}}}tank")    # and nowhere deeper
    return dict(found[0].attrib)


def _tank_placement(model, data, q):
    pin.framesForwardKinematics(model, data, np.atleast_1d(np.asarray(q, float)))
    return pin.SE3(data.oMf[model.getFrameId("tank")])   # a copy: data is reused


# ------------------------------------------------------------------ spring cart
def test_cart_joint_and_mass():
    model, data = _load(CART)
    assert model.nq == model.nv == 1
    assert model.names[1] == "slider"
    assert model.joints[1].shortname() == "JointModelPX"
    assert model.inertias[1].mass == pytest.approx(356.0)
    assert pin.crba(model, data, np.zeros(1))[0, 0] == pytest.approx(356.0, rel=1e-12)
    for q in (-0.5, 0.0, 0.3):
        assert pin.crba(model, data, np.array([q]))[0, 0] == pytest.approx(356.0, rel=1e-12)
    lo, hi = model.lowerPositionLimit[0], model.upperPositionLimit[0]
    assert lo <= -1.0 and hi >= 1.0
    assert model.effortLimit[0] >= 1e5
    np.testing.assert_allclose(pin.computeGeneralizedGravity(model, data, np.array([0.2])), 0.0,
                               atol=1e-12)
    inertia = model.inertias[1].inertia
    assert np.all(np.linalg.eigvalsh(inertia) > 0)


def test_cart_tank_frame_moves_along_x_with_the_slider():
    model, data = _load(CART)
    assert model.existFrame("tank")
    base = _tank_placement(model, data, 0.0)
    np.testing.assert_allclose(base.rotation, np.eye(3), atol=1e-15)
    for q in (-0.4, 0.1, 0.9):
        m = _tank_placement(model, data, q)
        np.testing.assert_allclose(m.translation - base.translation, [q, 0.0, 0.0], atol=1e-15)
        np.testing.assert_allclose(m.rotation, np.eye(3), atol=1e-15)
    # the tank's inner bottom sits on the 10 mm bottom plate, at the centre
    np.testing.assert_allclose(base.translation, [0.0, 0.0, 0.01], atol=1e-15)
    jac = pin.computeFrameJacobian(model, data, np.zeros(1), model.getFrameId("tank"), pin.LOCAL)
    np.testing.assert_allclose(jac.reshape(6), [1, 0, 0, 0, 0, 0], atol=1e-15)


def test_cart_tank_element():
    attrs = _tank_element(CART)
    assert attrs == {"link": "tank", "width": "1.0", "height": "1.0", "depth": "1.0",
                     "fill": "0.5", "density": "1000", "damping": "0.05"}
    _check_tank_link(CART, attrs["link"])


def test_cart_has_walls_to_draw():
    model, _ = _load(CART)
    geom = pin.buildGeomFromUrdf(model, str(CART), pin.GeometryType.VISUAL)
    on_cart = [g for g in geom.geometryObjects if g.parentJoint == 1]
    assert len(on_cart) >= 5      # bottom and four walls move with the slider


def test_cart_file_gives_the_papers_frequencies():
    """Mass from Pinocchio, tank and liquid from the element, K and C from PHYSICS.md 5."""
    model, data = _load(CART)
    attrs = {k: float(v) for k, v in _tank_element(CART).items() if k != "link"}
    mass = pin.crba(model, data, np.zeros(1))[0, 0]
    sy = ct.spring_cart(M=mass, K=20000.0, C=266.83, width=attrs["width"], fill=attrs["fill"],
                        depth=attrs["depth"], density=attrs["density"],
                        damping=attrs["damping"], g=G)
    wabs, _ = ct.damped_modes(sy)
    np.testing.assert_allclose(wabs[:2], [4.0823, 7.3321], rtol=2e-5)


# ------------------------------------------------------------------ pendulum
def test_pendulum_joint_mass_com_and_inertia_about_the_pivot():
    model, data = _load(PEND)
    assert model.nq == model.nv == 1
    assert model.names[1] == "pivot"
    assert model.joints[1].shortname() == "JointModelRY"
    body = model.inertias[1]
    assert body.mass == pytest.approx(1.95)
    np.testing.assert_allclose(body.lever, [0.0, 0.0, -0.4], atol=1e-15)
    np.testing.assert_allclose(np.diag(body.inertia), [0.088, 0.088, 0.003], atol=1e-15)
    assert pin.crba(model, data, np.zeros(1))[0, 0] == pytest.approx(0.4, rel=1e-12)
    pin.forwardKinematics(model, data, np.zeros(1))
    pivot = data.oMi[1].translation.copy()
    com = pin.centerOfMass(model, data, np.zeros(1))
    np.testing.assert_allclose(com - pivot, [0.0, 0.0, -0.4], atol=1e-15)
    # the gravity torque of eq. 47: g M d sin(q)
    for q in (-0.45, 0.1, 0.7):
        tau = pin.computeGeneralizedGravity(model, data, np.array([q]))[0]
        assert tau == pytest.approx(G * 1.95 * 0.4 * math.sin(q), rel=1e-12)


def test_pendulum_principal_inertias_are_physical():
    model, _ = _load(PEND)
    ixx, iyy, izz = np.diag(model.inertias[1].inertia)
    assert ixx + iyy >= izz and iyy + izz >= ixx and izz + ixx >= iyy
    assert iyy == pytest.approx(0.4 - 1.95 * 0.4**2, rel=1e-12)


def test_pendulum_tank_frame_and_sign_convention():
    """T is 0.543 m below the pivot at q = 0, z up towards the pivot, x along the swing,
    y the joint axis. q > 0 (right-handed about +y) swings the tank towards -x and tips its
    x axis (the right wall) down."""
    model, data = _load(PEND)
    m0 = _tank_placement(model, data, 0.0)
    pivot = data.oMi[1].translation.copy()
    np.testing.assert_allclose(data.oMi[1].rotation, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(m0.translation - pivot, [0.0, 0.0, -0.543], atol=1e-15)
    np.testing.assert_allclose(m0.rotation, np.eye(3), atol=1e-15)
    el = 0.543
    for q in (0.3, -math.radians(26.0)):
        m = _tank_placement(model, data, q)
        r = m.translation - pivot
        np.testing.assert_allclose(r, [-el * math.sin(q), 0.0, -el * math.cos(q)], atol=1e-15)
        np.testing.assert_allclose(m.rotation[:, 2], -r / el, atol=1e-15)     # z to the pivot
        np.testing.assert_allclose(m.rotation[:, 0], [math.cos(q), 0, -math.sin(q)], atol=1e-15)
        np.testing.assert_allclose(m.rotation[:, 1], [0.0, 1.0, 0.0], atol=1e-15)
        assert np.sign(r[0]) == -np.sign(q)
    # the oracle's kinematics: O (h above T's origin) moves along T's x by -(l - h) per q
    h = 0.049
    fid = model.addFrame(pin.Frame("O", 1, model.getFrameId("tank"),
                                   pin.SE3(np.eye(3), np.array([0.0, 0.0, h - el])),
                                   pin.FrameType.OP_FRAME))
    data = model.createData()
    jac = pin.computeFrameJacobian(model, data, np.zeros(1), fid, pin.LOCAL).reshape(6)
    sy = ct.pendulum()
    np.testing.assert_allclose(jac[:3], [sy.structure.a[0], 0.0, 0.0], atol=1e-15)
    # pitch about +y is theta_y = q, i.e. the formula tilt theta = -q = beta q
    np.testing.assert_allclose(jac[3:], [0.0, 1.0, 0.0], atol=1e-15)
    assert sy.structure.beta[0] == -1.0


def test_pendulum_tank_element():
    attrs = _tank_element(PEND)
    assert attrs == {"link": "tank", "width": "0.098", "height": "0.1", "depth": "0.098",
                     "fill": "0.049", "density": "1000", "damping": "0.15"}
    _check_tank_link(PEND, attrs["link"])
    # room for the level start at -26 deg: 0.049 tan(26 deg) = 24 mm at the walls
    height, fill, width = (float(attrs[k]) for k in ("height", "fill", "width"))
    assert height - fill > 2.0 * 0.5 * width * math.tan(math.radians(26.0))


def test_pendulum_file_gives_the_papers_frequencies():
    """I, M, d and l read from the URDF through Pinocchio, tank from the element."""
    model, data = _load(PEND)
    attrs = {k: float(v) for k, v in _tank_element(PEND).items() if k != "link"}
    q = np.zeros(1)
    inertia = pin.crba(model, data, q)[0, 0]
    mass = model.inertias[1].mass
    d = -model.inertias[1].lever[2]
    el = -(_tank_placement(model, data, q).translation - data.oMi[1].translation)[2]
    # the gravity stiffness Pinocchio gives equals M g d
    dq = 1e-6
    k_grav = pin.computeGeneralizedGravity(model, data, np.array([dq]))[0] / dq
    assert k_grav == pytest.approx(mass * G * d, rel=1e-9)
    kw = dict(I=inertia, M=mass, d=d, C=0.01, l=el, width=attrs["width"], fill=attrs["fill"],
              depth=attrs["depth"], density=attrs["density"], damping=attrs["damping"], g=G)
    w = ct.natural_frequencies(ct.pendulum(**kw))
    assert w[0] == pytest.approx(4.3648, abs=5e-5)
    assert w[1] == pytest.approx(18.035, abs=5e-4)
    assert ct.natural_frequencies(ct.pendulum(model="rigid", **kw))[0] == pytest.approx(
        4.3638, abs=5e-5)


def test_pendulum_has_a_container_to_draw():
    model, _ = _load(PEND)
    geom = pin.buildGeomFromUrdf(model, str(PEND), pin.GeometryType.VISUAL)
    assert len([g for g in geom.geometryObjects if g.parentJoint == 1]) >= 6


# ------------------------------------------------------------------ shared checks
def _check_tank_link(path: Path, link: str) -> None:
    """The named link exists, is massless and hangs on a fixed joint."""
    root = ET.parse(path).getroot()
    links = {e.get("name"): e for e in root.findall("link")}
    assert link in links
    assert links[link].find("inertial") is None
    joints = [j for j in root.findall("joint") if j.find("child").get("link") == link]
    assert len(joints) == 1 and joints[0].get("type") == "fixed"
    assert root.get(f"{{{NS}}}tank") is None    # an element, not an attribute
    model, _ = _load(path)
    assert model.existFrame(link)
    frame = model.frames[model.getFrameId(link)]
    assert frame.inertia.mass == 0.0
