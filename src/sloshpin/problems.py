"""The state equations of the two kinds of run, for :func:`sloshpin.integrate.integrate`.

- :class:`PrescribedProblem`: the liquid alone, the tank's motion prescribed; state = the
  liquid's.
- :class:`CoupledProblem`: structure and liquid together; state = [dq, v, liquid], where the
  configuration is q = integrate(q_base, dq) (Pinocchio's, so free-flyers, continuous and
  planar joints work): dq lives in the tangent space at q_base, which moves to the new point
  after every step, so the integrator sees a plain vector ODE.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .coupling import CoupledModel
from .errors import Breakdown
from .liquid.base import LiquidModel, TankKinematics
from .motion import Motion
from .structure.kinematics import tank_pose


def _evaluate(t: float, liquid: LiquidModel, y: np.ndarray, kin: TankKinematics, **kw):
    """The liquid's evaluation; a singular BEM matrix is a breakdown of the liquid."""
    try:
        return liquid.evaluate(y, kin, **kw)
    except np.linalg.LinAlgError as e:
        raise Breakdown(t, f"the liquid's linear solve failed ({e}): its boundary-element "
                           f"matrix became singular") from None


class PrescribedProblem:
    """The liquid in a tank moving as ``motion``."""

    def __init__(self, liquid: LiquidModel, motion: Motion, probes: np.ndarray,
                 gravity: float):
        self.liquid, self.motion, self.g = liquid, motion, float(gravity)
        self.probes = liquid.probe_matrix(probes)

    def kinematics(self, t: float) -> tuple[TankKinematics, np.ndarray, np.ndarray]:
        """(kinematics, classical acceleration (6,) in T, world pose (7,)) at t."""
        return self.motion.tank_state(t, self.g)

    def rates(self, t: float, y: np.ndarray) -> np.ndarray:
        return _evaluate(t, self.liquid, y, self.kinematics(t)[0]).rates

    def sample(self, t: float, y: np.ndarray) -> tuple[dict, np.ndarray]:
        kin, acc, pose = self.kinematics(t)
        self.liquid.check_motion(t, kin, acc)
        ev = _evaluate(t, self.liquid, y, kin, wrench=True, energy=True)
        xi = self.liquid.surface(y)
        return {"surface_elevation": xi, "probe_elevation": self.probes @ xi,
                "wrench": ev.wrench(acc),
                "energy": np.array([0.0, 0.0, ev.kinetic, ev.potential]),
                "volume": ev.volume, "tank_pose": pose}, ev.rates

    def end_step(self, t: float, y: np.ndarray, smooth: bool) -> np.ndarray:
        if smooth:
            y = self.liquid.smooth(y)
        self.liquid.check(t, y)
        return y

    def full_state(self, y: np.ndarray) -> np.ndarray:
        return y


class CoupledProblem:
    """The structure ``cm`` and its liquid; starts at (q0, v0, liquid0)."""

    def __init__(self, cm: CoupledModel, q0: np.ndarray, probes: np.ndarray):
        self.cm = cm
        self.q_base = np.array(q0, float)
        self.nv = cm.nv
        self.probes = cm.liquid.probe_matrix(probes)
        # Lie groups whose integrate is not a plain sum (free-flyer, planar, spherical)
        # need the chart's Jacobian; for all other joints dq' = v exactly
        self._chart = any(
            cm.model.joints[j].shortname().startswith(
                ("JointModelFreeFlyer", "JointModelPlanar", "JointModelSpherical"))
            for j in range(1, cm.model.njoints))

    def initial_state(self, v0: np.ndarray, liquid0: np.ndarray) -> np.ndarray:
        return np.concatenate([np.zeros(self.nv), v0, liquid0])

    def _split(self, y: np.ndarray):
        n = self.nv
        dq = y[:n]
        q = self.q_base if not dq.any() else np.array(
            pin.integrate(self.cm.model, self.q_base, dq))
        return q, dq, y[n:2 * n], y[2 * n:]

    def _rates(self, stage, dq: np.ndarray, v: np.ndarray) -> np.ndarray:
        dq_t = v
        if self._chart:
            jac = pin.dIntegrate(self.cm.model, self.q_base, dq, pin.ArgumentPosition.ARG1)
            dq_t = np.linalg.solve(jac, v)
        return np.concatenate([dq_t, stage.qdd, stage.liquid_rates])

    def rates(self, t: float, y: np.ndarray) -> np.ndarray:
        q, dq, v, yl = self._split(y)
        return self._rates(self.cm.evaluate(t, q, v, yl), dq, v)

    def sample(self, t: float, y: np.ndarray) -> tuple[dict, np.ndarray]:
        q, dq, v, yl = self._split(y)
        st = self.cm.evaluate(t, q, v, yl, energy=True)
        self.cm.liquid.check_motion(t, st.frame.kinematics, st.acceleration)
        xi = self.cm.liquid.surface(yl)
        return {"surface_elevation": xi, "probe_elevation": self.probes @ xi,
                "wrench": st.wrench,
                "energy": np.array([st.kinetic, st.potential, st.liquid_kinetic,
                                    st.liquid_potential]),
                "volume": st.volume, "tank_pose": tank_pose(st.frame.placement),
                "q": q.copy(), "v": v.copy(), "qdd": st.qdd.copy()}, self._rates(st, dq, v)

    def end_step(self, t: float, y: np.ndarray, smooth: bool) -> np.ndarray:
        n = self.nv
        if not np.all(np.isfinite(y[:2 * n])):
            raise Breakdown(t, "the structure's state became non-finite (the solution blew "
                               "up)")
        q = np.array(pin.integrate(self.cm.model, self.q_base, y[:n]))
        yl = y[2 * n:]
        if smooth:
            yl = self.cm.liquid.smooth(yl)
        self.cm.liquid.check(t, yl)
        self.q_base = q
        return np.concatenate([np.zeros(n), y[n:2 * n], yl])

    def full_state(self, y: np.ndarray) -> np.ndarray:
        q, _, v, yl = self._split(y)
        return np.concatenate([q, v, yl])
