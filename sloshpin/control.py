"""Joint torque sources: none, constant, a callable, and PD with gravity compensation."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .tank import InputError


class Controller:
    """Joint torques tau(t, q, v), shape (nv,), in N or N m."""

    def torque(self, t: float, q: np.ndarray, v: np.ndarray, model: pin.Model,
               data: pin.Data) -> np.ndarray:
        raise NotImplementedError


@dataclass(frozen=True)
class NoTorque(Controller):
    """No actuation: the structure is passive."""

    def torque(self, t, q, v, model, data):
        return np.zeros(model.nv)


@dataclass(frozen=True)
class ConstantTorque(Controller):
    """A constant torque vector, shape (nv,)."""

    tau: tuple[float, ...]

    def torque(self, t, q, v, model, data):
        tau = np.asarray(self.tau, float)
        if tau.shape != (model.nv,):
            raise InputError(f"controller.torque must have {model.nv} values, got {tau.size}")
        return tau


@dataclass(frozen=True)
class CallableTorque(Controller):
    """``fn(t, q, v, state)`` returning the torques; ``state`` is a dict the callable may use."""

    fn: Callable
    state: dict | None = None

    def torque(self, t, q, v, model, data):
        tau = np.asarray(self.fn(t, q, v, self.state if self.state is not None else {}), float)
        if tau.shape != (model.nv,):
            raise InputError(f"the torque callable must return {model.nv} values, "
                             f"got shape {tau.shape}")
        return tau


class JointPD(Controller):
    """Joint PD with gravity compensation tracking q_ref(t):

        tau = Kp (q_ref - q) + Kd (v_ref - v) + g(q)

    Args:
        kp, kd: gains per joint (N m/rad, N m s/rad), shape (nv,) or scalars.
        reference: callable t -> (q_ref, v_ref), or None to hold ``hold`` (shape (nq,)).
    """

    def __init__(self, kp, kd, reference: Callable | None = None,
                 hold: Sequence[float] | None = None):
        self.kp = np.atleast_1d(np.asarray(kp, float))
        self.kd = np.atleast_1d(np.asarray(kd, float))
        if np.any(self.kp < 0) or np.any(self.kd < 0):
            raise InputError("controller gains kp and kd must be >= 0")
        self.reference = reference
        self.hold = None if hold is None else np.asarray(hold, float)

    def torque(self, t, q, v, model, data):
        if self.reference is not None:
            q_ref, v_ref = self.reference(t)
        else:
            q_ref, v_ref = (self.hold if self.hold is not None else q), np.zeros(model.nv)
        gravity = pin.computeGeneralizedGravity(model, data, q)
        return self.kp * (q_ref - q) + self.kd * (v_ref - v) + gravity
