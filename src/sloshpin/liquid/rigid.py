"""The liquid as a rigid body ("frozen"), no liquid ("none"), and the rigid-body wrench both
use and the 2D models use for the part of a 3D motion out of their plane.

Spatial vectors are (linear, angular), as in Pinocchio. For a rigid body of mass m, centre of
mass c and rotational inertia I_c about c, moving with the tank, the wrench it exerts on the
tank is minus its rate of momentum plus its weight:

    W = -I6 (a_s - (g, 0)) - v x* (I6 v),     a_s = a - (omega x v_O, 0)

with I6 its spatial inertia about T's origin, v = (v_O, omega), a the classical and a_s the
spatial acceleration of T. So H = -I6 and W0 = I6 (omega x v_O + g, 0) - v x* (I6 v).
"""

from __future__ import annotations

import numba
import numpy as np

from ..errors import InputError
from ..params import Liquid, Tank
from ..settings import Initial
from .base import Evaluation, LiquidModel, TankKinematics


def cross3(a, b) -> np.ndarray:
    """a x b for 3-vectors (np.cross costs 15 us a call; this, 1)."""
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def skew(r: np.ndarray) -> np.ndarray:
    """[r]x, so that skew(r) @ u = r x u."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def spatial_inertia(mass: float, com: np.ndarray, inertia_com: np.ndarray) -> np.ndarray:
    """The 6 x 6 spatial inertia about the frame's origin (kg, kg m, kg m^2)."""
    c = skew(np.asarray(com, float))
    out = np.empty((6, 6))
    out[:3, :3] = mass * np.eye(3)
    out[:3, 3:] = -mass * c
    out[3:, :3] = mass * c
    out[3:, 3:] = np.asarray(inertia_com, float) - mass * c @ c
    return out


def rigid_wrench(i6: np.ndarray, kin: TankKinematics) -> tuple[np.ndarray, np.ndarray]:
    """(W0, H) of a rigid body of spatial inertia ``i6`` carried by the tank."""
    return rigid_wrench_arrays(np.asarray(i6, float), np.asarray(kin.velocity, float),
                               np.asarray(kin.omega, float), np.asarray(kin.gravity, float))


@numba.njit(cache=True, fastmath=True)
def _cross(a, b):  # pragma: no cover - compiled
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


@numba.njit(cache=True, fastmath=True)
def rigid_wrench_arrays(i6, velocity, omega, gravity):  # pragma: no cover - compiled
    """(W0 (6,), H (6, 6)) of a rigid body of spatial inertia ``i6`` carried by a frame of
    ``velocity`` and ``omega`` (3,) in ``gravity`` (3,), all in the frame's axes:
    W0 = I6 (omega x v_O + g, 0) - v x* (I6 v), H = -I6 (the module's docstring); compiled,
    as the 2D liquids call it at every stage."""
    v = np.empty(6)
    v[:3] = velocity
    v[3:] = omega
    bias = np.zeros(6)
    bias[:3] = _cross(omega, velocity) + gravity
    iv = i6 @ v
    # v x* f = (omega x f_lin, v_O x f_lin + omega x f_ang)
    w0 = i6 @ bias
    w0[:3] -= _cross(omega, iv[:3])
    w0[3:] -= _cross(velocity, iv[:3]) + _cross(omega, iv[3:])
    return w0, -i6


def box_inertia(tank: Tank, liquid: Liquid) -> np.ndarray:
    """Spatial inertia about T's origin of the still liquid: a box b x E x h on the bottom,
    or a cylinder of radius R and height h."""
    h = tank.fill
    m = liquid.mass(tank)
    if tank.is_box:
        b, e = tank.width, tank.depth
        ic = m / 12.0 * np.diag([e * e + h * h, b * b + h * h, b * b + e * e])
    else:
        r2 = tank.radius ** 2
        side = m * (3.0 * r2 + h * h) / 12.0
        ic = np.diag([side, side, 0.5 * m * r2])
    return spatial_inertia(m, np.array([0.0, 0.0, 0.5 * h]), ic)


def rigid_energy(i6: np.ndarray, kin: TankKinematics, fill: float) -> tuple[float, float]:
    """(kinetic, potential) of a carried rigid body, J; the potential relative to the still
    liquid's centre of mass (height fill / 2) in the upright tank at the world origin."""
    v = kin.spatial_velocity
    m = i6[0, 0]
    c = np.array([i6[5, 1], i6[3, 2], i6[4, 0]]) / m if m > 0 else np.zeros(3)
    g = float(np.linalg.norm(kin.gravity))
    return 0.5 * float(v @ i6 @ v), m * (g * kin.height - float(kin.gravity @ c) - g * 0.5 * fill)


class _StillSurface(LiquidModel):
    """Shared by the stateless models: the surface stays at the fill level."""

    def __init__(self, tank: Tank, liquid: Liquid, gravity: float = 9.81):
        self.tank, self.liquid, self.gravity = tank, liquid, float(gravity)
        # a box keeps the 2D outputs; a cylinder has no slosh plane: 3D outputs
        self.three_d = not tank.is_box
        if self.three_d:
            r = tank.radius
            self.surface_xy = np.array([[0.0, 0.0], [r, 0.0], [0.0, r], [-r, 0.0], [0.0, -r]])
            self.surface_x = None
        else:
            self.surface_x = np.array([0.0, tank.width])

    @property
    def state_size(self) -> int:
        return 0

    def state0(self, initial: Initial, kin: TankKinematics) -> np.ndarray:
        if initial != Initial():
            raise InputError(f"[initial] applies to a free surface: liquid.model = "
                             f"{self.name!r} keeps the liquid still (leave out [initial], or "
                             f"use liquid.model = 'bem2d' or 'modal3d'); got {initial}")
        return np.zeros(0)

    def surface(self, state: np.ndarray) -> np.ndarray:
        points = self.surface_xy if self.three_d else self.surface_x
        return np.full(len(points), self.tank.fill)

    def probe_matrix(self, probes: np.ndarray) -> np.ndarray:
        # a flat surface: any convex weights of the surface points give the fill
        if self.three_d:
            p = np.asarray(probes, float).reshape(-1, 2)
            out = np.zeros((p.shape[0], len(self.surface_xy)))
            out[:, 0] = 1.0
            return out
        p = np.asarray(probes, float) / self.tank.width
        return np.stack([1.0 - p, p], axis=1).reshape(-1, 2)


class FrozenLiquid(_StillSurface):
    """The liquid carried as a rigid body at its still shape (model "frozen")."""

    name = "frozen"

    def __init__(self, tank: Tank, liquid: Liquid, gravity: float = 9.81):
        super().__init__(tank, liquid, gravity)
        self.inertia = box_inertia(tank, liquid)

    def evaluate(self, state, kin, *, wrench=False, energy=False) -> Evaluation:
        ev = Evaluation(rates=np.zeros(0))
        if wrench or energy:
            ev.w0, ev.h = rigid_wrench(self.inertia, kin)
        if energy:
            ev.kinetic, ev.potential = rigid_energy(self.inertia, kin, self.tank.fill)
            ev.volume = self.tank.volume
        return ev


class NoLiquid(_StillSurface):
    """No liquid (model "none"): zero wrench, zero energy."""

    name = "none"

    @property
    def mass(self) -> float:
        return 0.0

    def evaluate(self, state, kin, *, wrench=False, energy=False) -> Evaluation:
        ev = Evaluation(rates=np.zeros(0))
        if wrench or energy:
            ev.w0, ev.h = np.zeros(6), np.zeros((6, 6))
        if energy:
            ev.kinetic, ev.potential, ev.volume = 0.0, 0.0, 0.0
        return ev
