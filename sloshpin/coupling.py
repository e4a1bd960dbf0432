"""The coupled right-hand side: structure and liquid found together (paper eqs. 11-17).

With J the tank frame's 6 x n LOCAL Jacobian (the paper's [D]^T) and the liquid's wrench on
the tank, in T, written as W = Wb + H J q-dd (H 6 x 6, Wb the part independent of q-dd),

    (M - J^T H J) q-dd = tau - b + J^T Wb                                  (eqs. 15-17)

one n x n solve per stage. The in-plane block of H (rows and columns f_x, f_z, m_y against
a_x, a_z, alpha_y) is the BEM's; everything out of the slosh plane is the liquid carried as a
rigid body at its current shape (DESIGN.md section 2). The BEM's H multiplies the classical
acceleration of T's origin, the rigid part Pinocchio's spatial acceleration; both are J q-dd
plus a drift of their own kind, so each part takes its own drift.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .control import Controller, NoTorque
from .liquid.model import Kinematics, PotentialFlowLiquid
from .structure import System, friction_limits, spring_energy

IN_PLANE = np.array([0, 2, 4])  # f_x, f_z, m_y / a_x, a_z, alpha_y in a 6-vector
LIQUID_MODES = ("bem", "frozen", "none")
_GX, _GW = np.polynomial.legendre.leggauss(3)
_GAUSS_S, _GAUSS_W = 0.5 * (1.0 + _GX), 0.5 * _GW  # nodes and weights on [0, 1]


@dataclass
class Stage:
    """One evaluation of the coupled system."""

    qdd: np.ndarray
    liquid_rates: np.ndarray | None
    wrench: np.ndarray
    kinetic: float
    potential: float
    liquid_kinetic: float
    liquid_potential: float
    volume: float


def liquid_inertia(model: PotentialFlowLiquid, xi: np.ndarray) -> pin.Inertia:
    """Spatial inertia about T's origin of the liquid at its current shape, as a rigid body.

    The 2D section z <= xi(x), extruded over the depth E (centred on y = 0).
    """
    tank = model.tank
    rho_e = model.liquid.density * tank.depth
    x = model.x
    # exact moments of the region under the polygon: 3-point Gauss per segment (the
    # integrands are cubic there)
    x0, x1 = x[:-1, None], x[1:, None]
    xs = x0 + (x1 - x0) * _GAUSS_S
    zs = xi[:-1, None] + (xi[1:, None] - xi[:-1, None]) * _GAUSS_S
    w = (x1 - x0) * _GAUSS_W
    area = np.sum(w * zs)
    sx, sz = np.sum(w * xs * zs), np.sum(w * zs * zs / 2)
    ixx, izz, ixz = np.sum(w * xs * xs * zs), np.sum(w * zs ** 3 / 3), np.sum(w * xs * zs ** 2 / 2)
    mass = rho_e * area
    c = np.array([sx / area, 0.0, sz / area])
    e2 = tank.depth ** 2 / 12.0
    # second moments about the centre of mass (x, y, z); y spread over the depth
    mxx = rho_e * ixx - mass * c[0] ** 2
    mzz = rho_e * izz - mass * c[2] ** 2
    mxz = rho_e * ixz - mass * c[0] * c[2]
    myy = mass * e2
    inertia = np.array([[myy + mzz, 0.0, -mxz], [0.0, mxx + mzz, 0.0], [-mxz, 0.0, mxx + myy]])
    return pin.Inertia(mass, c, inertia)


class CoupledModel:
    """Structure from Pinocchio, liquid from the BEM (or frozen, or absent).

    Args:
        system: the loaded structure (with passive joint elements).
        liquid: the liquid model for the tank (needed for mode "bem" and "frozen").
        mode: "bem" (true interaction), "frozen" (the liquid carried as a rigid body at its
            still shape) or "none" (no liquid).
        controller: joint torques (default none).
        gravity: g, m/s^2, along the world's -z (sets ``model.gravity``).
    """

    def __init__(self, system: System, liquid: PotentialFlowLiquid, mode: str = "bem",
                 controller: Controller | None = None, gravity: float = 9.81):
        if mode not in LIQUID_MODES:
            raise ValueError(f"liquid mode must be one of {LIQUID_MODES}, got {mode!r}")
        self.system, self.liquid, self.mode = system, liquid, mode
        self.controller = controller or NoTorque()
        self.g = float(gravity)
        system.model.gravity = pin.Motion(np.array([0.0, 0.0, -self.g]), np.zeros(3))
        m_liquid = 0.0 if mode == "none" else liquid.liquid.mass(liquid.tank)
        self.friction = friction_limits(system, m_liquid, self.g)
        self.nv = system.nv
        self._rigid = liquid_inertia(liquid, np.full(liquid.n_nodes, liquid.tank.fill))
        # relaxation time of a sticking joint's velocity, s; run_coupled sets it to 2 dt
        self.relax = 0.02
        # passive springs and dampers as vectors over v (looked up by name once)
        self._k = np.zeros(self.nv)
        self._rest = np.zeros(self.nv)
        self._c = np.zeros(self.nv)
        for name, el in system.joints.items():
            i = system.joint_index(name)
            self._k[i], self._rest[i], self._c[i] = el.stiffness, el.rest, el.damping

    @property
    def has_liquid_state(self) -> bool:
        return self.mode == "bem"

    def split(self, y: np.ndarray):
        n = self.nv
        return y[:n], y[n:2 * n], y[2 * n:]

    def tank_kinematics(self, q: np.ndarray, v: np.ndarray):
        """Forward kinematics: (J, frame velocity, spatial drift, classical drift, placement)."""
        s = self.system
        model, data, fid = s.model, s.data, s.tank_frame
        # (6, nv) even for nv = 1, which the binding returns as a flat (6,)
        jac = np.asarray(pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL)).reshape(
            6, model.nv)
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        pin.updateFramePlacement(model, data, fid)
        vf = pin.getFrameVelocity(model, data, fid, pin.LOCAL)
        d_s = pin.getFrameAcceleration(model, data, fid, pin.LOCAL).vector
        d_c = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL).vector
        return jac, vf, d_s, d_c, data.oMf[fid]

    def evaluate(self, t: float, y: np.ndarray, energy: bool = False) -> Stage:
        """Accelerations of the structure and rates of the liquid at (t, y)."""
        s = self.system
        model, data = s.model, s.data
        q, v, yl = self.split(y)
        jac, vf, d_s, d_c, placement = self.tank_kinematics(q, v)
        mass = np.asarray(pin.crba(model, data, q)).reshape(self.nv, self.nv)
        bias = np.asarray(pin.nonLinearEffects(model, data, q, v)).reshape(self.nv)
        tau = (self.controller.torque(t, q, v, model, data)
               - self._k * (q - self._rest) - self._c * v)

        g_t = placement.rotation.T @ model.gravity.linear  # gravity in T, m/s^2
        a_g = np.concatenate([g_t, np.zeros(3)])
        rates = None
        lk = lp = vol = 0.0
        if self.mode == "none":
            h6 = np.zeros((6, 6))
            wb = np.zeros(6)
        else:
            if self.mode == "bem":
                xi = self.liquid.split(yl)[0]
                inertia = liquid_inertia(self.liquid, xi)
            else:
                inertia = self._rigid
            # the liquid as a rigid body: its wrench on T is -(I (a - a_g) + v x* I v)
            i6 = inertia.matrix()
            h6 = -i6
            wb = -(i6 @ (d_s - a_g) + inertia.vxiv(vf).vector)
            if self.mode == "bem":
                up = -g_t / self.g
                kin = Kinematics(velocity=vf.linear[[0, 2]], omega=float(vf.angular[1]),
                                 up=up[[0, 2]], height=float(placement.translation[2]))
                ev = self.liquid.evaluate(yl, kin, wrench=True, energy=energy)
                rates = ev.rates
                ip = IN_PLANE
                h6[np.ix_(ip, ip)] = ev.h
                # in-plane rows: the BEM, with the classical drift; its gravity is in W0
                wb[ip] = ev.w0 + ev.h @ d_c[ip] - i6[np.ix_(ip, [1, 3, 5])] @ (
                    d_s - a_g)[[1, 3, 5]]
                lk, lp, vol = ev.kinetic, ev.potential, ev.volume
            elif energy:
                lk = 0.5 * float(vf.vector @ (i6 @ vf.vector))
                c_world = placement.act(inertia.lever)
                lp = inertia.mass * self.g * (c_world[2] - 0.5 * self.liquid.tank.fill)
                vol = self.liquid.volume0
        a_mat = mass - jac.T @ h6 @ jac
        rhs = tau - bias + jac.T @ wb
        qdd = self._solve_with_friction(a_mat, rhs, v)
        wrench = wb + h6 @ (jac @ qdd)
        ke = pe = 0.0
        if energy:
            ke = float(pin.computeKineticEnergy(model, data, q, v))
            pe = float(pin.computePotentialEnergy(model, data, q)) + spring_energy(s, q)
        return Stage(qdd=qdd, liquid_rates=rates, wrench=wrench, kinetic=ke, potential=pe,
                     liquid_kinetic=lk, liquid_potential=lp, volume=vol)

    def _solve_with_friction(self, a_mat: np.ndarray, rhs: np.ndarray,
                             v: np.ndarray) -> np.ndarray:
        """q-dd with Coulomb friction, sticking when the friction can hold the joint.

        Karnopp's model: a joint slower than a small band |v| < v_eps sticks if the friction
        needed to hold it (q-dd = 0 there, the other joints free) is within its limit; then
        its velocity is relaxed to zero instead of switching sign every step (no chatter).
        """
        fr = self.friction
        if not np.any(fr > 0.0):
            return np.linalg.solve(a_mat, rhs)
        rhs = rhs.copy()
        moving = (fr > 0.0) & (np.abs(v) > self.v_eps(a_mat))
        rhs[moving] -= fr[moving] * np.sign(v[moving])
        stuck = np.flatnonzero((fr > 0.0) & ~moving)
        for _ in range(stuck.size + 1):
            if stuck.size == 0:
                return np.linalg.solve(a_mat, rhs)
            # unknowns: q-dd of the free dofs and friction f of the stuck ones, with the
            # stuck dofs' acceleration set to bring their small velocity to zero
            aug = a_mat.copy()
            target = -v[stuck] / self.relax
            r = rhs - a_mat[:, stuck] @ target
            aug[:, stuck] = 0.0
            aug[stuck, stuck] = -1.0  # column of f for each stuck dof (rhs + f)
            sol = np.linalg.solve(aug, r)
            f = sol[stuck]
            over = np.abs(f) > fr[stuck]
            if not np.any(over):
                qdd = sol.copy()
                qdd[stuck] = target
                return qdd
            # friction cannot hold these: they slip, friction saturates against the push
            i = stuck[over]
            rhs[i] += fr[i] * np.sign(f[over])
            stuck = stuck[~over]
        return np.linalg.solve(a_mat, rhs)

    def v_eps(self, a_mat: np.ndarray) -> np.ndarray:
        """Stick band per dof: the velocity the friction alone changes in a relaxation time."""
        return self.friction / np.maximum(np.diag(a_mat), 1e-12) * self.relax
