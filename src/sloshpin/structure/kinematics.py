"""The tank frame's kinematics from Pinocchio, in the liquid protocol's terms."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..liquid.base import TankKinematics


@dataclass(frozen=True)
class TankFrameState:
    """The tank frame T at one configuration and velocity.

    Attributes:
        jacobian: T's LOCAL frame Jacobian (the paper's [D]^T), shape (6, nv): the spatial
            velocity (v, omega) of T in T is jacobian @ v.
        kinematics: T's velocity and gravity in T, for the liquid.
        drift: the classical acceleration of T (of its origin, and angular) in T at zero
            joint acceleration, shape (6,): a = jacobian @ qdd + drift.
        placement: T's placement in the world (oMf).
    """

    jacobian: np.ndarray
    kinematics: TankKinematics
    drift: np.ndarray
    placement: pin.SE3


def tank_frame_state(model: pin.Model, data: pin.Data, frame: int, q: np.ndarray,
                     v: np.ndarray, gravity: float) -> TankFrameState:
    """Forward kinematics of the tank frame ``frame`` at (q, v); ``data`` is overwritten."""
    # (6, nv) even for nv = 1, which the binding returns as a flat (6,)
    jac = np.asarray(pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL)).reshape(
        6, model.nv)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    placement = pin.updateFramePlacement(model, data, frame)
    vf = pin.getFrameVelocity(model, data, frame, pin.LOCAL)
    # the classical acceleration of T's origin is what the liquid's wall condition needs
    drift = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL).vector
    rt = placement.rotation.T
    kin = TankKinematics(velocity=np.array(vf.linear), omega=np.array(vf.angular),
                         gravity=rt @ np.array([0.0, 0.0, -float(gravity)]),
                         height=float(placement.translation[2]))
    return TankFrameState(jac, kin, np.array(drift), pin.SE3(placement))


def tank_pose(placement: pin.SE3) -> np.ndarray:
    """World pose of T for the result: x, y, z (m), then the rotation as a quaternion
    (qx, qy, qz, qw), shape (7,)."""
    return np.array(pin.SE3ToXYZQUAT(placement), float)


def tilt_from_upright(placement: pin.SE3) -> float:
    """The angle between T's z axis and the world's up, rad."""
    return float(np.arccos(np.clip(placement.rotation[2, 2], -1.0, 1.0)))
