"""The fully nonlinear potential-flow liquid (paper section II.B, eqs. 22-40).

State on the free surface: xi (height above the bottom) and Phi (the potential of the
absolute velocity, as a function of the tank coordinates) at the N + 1 nodes fixed in x.
One right-hand-side evaluation:

1. BEM for Phi: Dirichlet on the free surface, dPhi/dn = (U + Omega x r).n on the walls.
2. Free-surface rates (eqs. 33-34): xi_t = v - u xi_x and
   dPhi/dt = psi + Phi_z xi_t, psi = W.V - |V|^2/2 - g Z - mu L on the surface,
   where V = grad Phi, W = U + Omega x r, (u, v) = V - W (PHYSICS.md section 7).
3. On request, the wrench: psi = dPhi/dt at fixed tank coordinates is harmonic, known on the
   surface and with dpsi/dn = (a - Omega x U + alpha x r).n on the walls, linear in the
   acceleration (a, alpha). The same LU gives psi_0 and one field per acceleration component,
   so the pressure, and its wall integral (eqs. 12-13), is W0 + H [a_x, a_z, alpha_y].

The container feels the pressure only: the damping body force -rho mu u is not transmitted.
Planar vectors are (x, z) in T; rotations and moments are about T's y axis, so
Omega x r = omega (z, -x) and the moment of a force f at r is z f_x - x f_z.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..tank import InputError, Liquid, Tank
from .bem import MixedProblem, assemble, solve_neumann
from .mesh import TankMesh
from .surface import derivative_matrix, mode_shape, smoothing_matrix, trapezoid_weights


@dataclass(frozen=True)
class Discretisation:
    """BEM resolution.

    Attributes:
        elements: free-surface elements N (>= 8); the nodes are evenly spaced in x.
        wall_elements: elements on each side wall; None gives the free-surface spacing
            over the still depth, and at least 0.4 N (a shallow tank's impulsive mass needs
            them: at h/b = 0.2, N = 40, m_0 is 0.81 % off with 8, 0.42 % with 16).
        bottom_elements: elements on the bottom; None gives N.
        compatibility: correct the free-surface flux so the net boundary flux is zero (eq. 40).
    """

    elements: int = 40
    wall_elements: int | None = None
    bottom_elements: int | None = None
    compatibility: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.elements, int) or isinstance(self.elements, bool) \
                or not 8 <= self.elements <= 2000:
            raise InputError(f"simulation.elements must be an integer in [8, 2000], "
                             f"got {self.elements!r}")
        for key in ("wall_elements", "bottom_elements"):
            v = getattr(self, key)
            if v is not None and (not isinstance(v, int) or isinstance(v, bool)
                                  or not 2 <= v <= 2000):
                raise InputError(f"simulation.{key} must be an integer in [2, 2000], got {v!r}")


@dataclass(frozen=True)
class Kinematics:
    """Motion of the tank frame T at one instant, in T's components (planar part).

    Attributes:
        velocity: velocity U of T's origin, (u_x, u_z), m/s.
        omega: angular velocity about y, rad/s.
        up: the world's upward unit vector in T, (x, z) (gravity is -g times it).
        height: world height of T's origin, m (potential energy only).
    """

    velocity: np.ndarray
    omega: float
    up: np.ndarray
    height: float = 0.0

    @classmethod
    def from_pose(cls, pose, velocity) -> Kinematics:
        """From a world pose (x, z, theta) and its rate (m, m, rad; per s)."""
        c, s = np.cos(pose[2]), np.sin(pose[2])
        # T's axes in the world: x_T = (c, -s), z_T = (s, c) (rotation about y by theta)
        v = np.array([c * velocity[0] - s * velocity[1], s * velocity[0] + c * velocity[1]])
        return cls(velocity=v, omega=float(velocity[2]), up=np.array([-s, c]),
                   height=float(pose[1]))


def acceleration_in_tank(pose, acceleration) -> np.ndarray:
    """World acceleration (a_x, a_z, alpha) of T's origin as (a_x, a_z, alpha_y) in T."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return np.array([c * acceleration[0] - s * acceleration[1],
                     s * acceleration[0] + c * acceleration[1], acceleration[2]])


@dataclass
class Evaluation:
    """One right-hand-side evaluation.

    Attributes:
        rates: d/dt of the state [xi, Phi], shape (2 (N + 1),).
        w0, h: in-plane wrench of the liquid on the tank, (f_x, f_z, m_y) in T (N, N, N m),
            is w0 + h @ [a_x, a_z, alpha_y] (classical acceleration of T's origin in T,
            m/s^2, and angular acceleration, rad/s^2). None unless the wrench was asked for.
        kinetic, potential: liquid energy, J (PHYSICS.md section 6; potential relative to
            the still liquid in the tank at the world origin).
        volume: liquid area times depth, m^3.
        max_slope: max |dxi/dx| on the surface.
    """

    rates: np.ndarray
    w0: np.ndarray | None
    h: np.ndarray | None
    kinetic: float
    potential: float
    volume: float
    max_slope: float


class PotentialFlowLiquid:
    """Nonlinear potential-flow liquid in a rectangular tank (no Pinocchio, no files).

    Args:
        tank, liquid: parameters.
        gravity: g, m/s^2 (> 0).
        discretisation: BEM resolution.
    """

    def __init__(self, tank: Tank, liquid: Liquid, gravity: float = 9.81,
                 discretisation: Discretisation | None = None):
        disc = discretisation or Discretisation()
        self.tank, self.liquid, self.gravity, self.disc = tank, liquid, float(gravity), disc
        b, h = tank.width, tank.fill
        n = disc.elements
        self.x = np.linspace(-0.5 * b, 0.5 * b, n + 1)
        dx = b / n
        nw = disc.wall_elements or max(int(round(h / dx)), int(math.ceil(0.4 * n)))
        nb = disc.bottom_elements or n
        self.mesh = TankMesh(self.x, nw, nb)
        self.d_dx = derivative_matrix(self.x)
        self.smoother = smoothing_matrix(self.x.size)
        self.weights = trapezoid_weights(self.x)
        self.mu = liquid.rayleigh_coefficient(tank, self.gravity)
        self._rho_e = liquid.density * tank.depth
        self.volume0 = tank.area * tank.depth
        m = self.mesh
        topo = m.topology
        wall_e = m.wall_elements
        fs_mask = np.ones(topo.elem_a.size, bool)
        fs_mask[wall_e] = False
        self._fs_elems = np.flatnonzero(fs_mask)[::-1]  # left to right
        pos = np.empty(topo.slot_point.size, int)
        pos[m.wall_slots] = np.arange(m.wall_slots.size)
        self._wall_ea = pos[topo.elem_a[wall_e]]  # element ends as positions in wall_slots
        self._wall_eb = pos[topo.elem_b[wall_e]]
        self._wall_pts = topo.slot_point[m.wall_slots]
        self._surface_points = np.arange(self.x.size)
        self._dx = np.diff(self.x)
        # d/ds along each wall side as fixed matrices: the side walls' nodes sit at fixed
        # fractions of the wetted height, so d/dz there is (d/dfrac) / xi_wall
        eye_w = np.eye(m.n_wall + 1)
        self._d_frac = np.gradient(eye_w, m._frac, axis=0, edge_order=2)
        xb = m._xb
        self._d_bottom = np.gradient(np.eye(xb.size), xb, axis=0, edge_order=2)

    # ------------------------------------------------------------------ state
    @property
    def n_nodes(self) -> int:
        """Free-surface nodes N + 1; the state has twice as many entries."""
        return self.x.size

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(xi, Phi) views of a state vector."""
        n1 = self.x.size
        return y[:n1], y[n1:]

    def initial_surface(self, kind: str = "flat", amplitude: float = 0.0, mode: int = 1,
                        theta: float = 0.0) -> np.ndarray:
        """Initial xi, shape (N + 1,).

        Args:
            kind: "flat" (xi = h), "level" (horizontal in the world for a tank tilted by
                ``theta`` rad about y) or "mode" (h + amplitude * mode_shape(n = mode)).
            amplitude: m, for "mode" (elevation at the left wall).
        """
        h = self.tank.fill
        if kind == "flat":
            xi = np.full(self.x.size, h)
        elif kind == "level":
            # world height -sin(theta) x + cos(theta) z constant; keeps the area
            xi = h + np.tan(theta) * self.x
        elif kind == "mode":
            xi = h + amplitude * mode_shape(self.x, self.tank.width, mode)
        else:
            raise InputError(f"initial.surface must be 'flat', 'level' or 'mode1', got {kind!r}")
        lo, hi = xi.min(), xi.max()
        if lo <= 0.0 or hi >= self.tank.height:
            raise InputError(
                f"initial surface spans z = {lo:.4g} .. {hi:.4g} m: it must stay inside "
                f"(0, tank.height = {self.tank.height}) m (reduce initial.surface_amplitude "
                f"or the tilt)")
        return xi

    def initial_state(self, xi: np.ndarray, kin: Kinematics, velocity: str = "with-tank"):
        """State [xi, Phi] for a liquid moving with the tank or at absolute rest.

        "with-tank" is the paper's "zero local velocities": Phi = U.r + omega chi, chi the
        potential whose normal velocity equals that of the rigid rotation, so no point of the
        boundary moves relative to the tank at t = 0. "rest": Phi = 0 (an impulsive start
        when the tank already moves).
        """
        if velocity == "rest":
            phi = np.zeros(self.x.size)
        elif velocity == "with-tank":
            phi = kin.velocity[0] * self.x + kin.velocity[1] * xi
            if kin.omega != 0.0:
                slot_xy = self.mesh.slot_coordinates(xi)
                infl = assemble(self.mesh.topology, slot_xy, self.mesh.point_coordinates(slot_xy))
                phi = phi + kin.omega * self._rotation_potential(infl, slot_xy, xi)[:self.x.size]
        else:
            raise InputError(f"initial.velocity must be 'with-tank' or 'rest', got {velocity!r}")
        return np.concatenate([xi, phi])

    def load_kernel(self) -> None:
        """Load the compiled BEM kernel now (about a second from numba's cache, the first
        time in a process), so that it is not charged to the first time step."""
        slot_xy = self.mesh.slot_coordinates(np.full(self.x.size, self.tank.fill))
        assemble(self.mesh.topology, slot_xy, self.mesh.point_coordinates(slot_xy))

    def smooth(self, y: np.ndarray) -> np.ndarray:
        """Apply the paper's smoothing to xi and Phi, keeping the volume."""
        xi, phi = self.split(y)
        xs = self.smoother @ xi
        xs += (self.weights @ (xi - xs)) / self.weights.sum()
        return np.concatenate([xs, self.smoother @ phi])

    def volume(self, xi: np.ndarray) -> float:
        """Liquid volume, m^3 (area under the surface polygon times depth)."""
        return float(self.weights @ xi) * self.tank.depth

    # ------------------------------------------------------------------ core
    def _slot_normals(self, slot_xy, xi_x):
        """Outward normals at every slot: walls exact, surface from the spline slope."""
        m = self.mesh
        nrm = np.zeros_like(slot_xy)
        nrm[m.wall_slots] = m.wall_normals
        s = np.sqrt(1.0 + xi_x * xi_x)
        nrm[m.surface_slots, 0] = -xi_x / s
        nrm[m.surface_slots, 1] = 1.0 / s
        return nrm

    def _rotation_potential(self, infl, slot_xy, xi):
        """chi at every point: harmonic, dchi/dn = (z, -x).n on the whole boundary.

        omega chi is the potential whose normal velocity matches the rigid rotation's
        (Stokes-Joukowski); the damping potential L needs it when the tank rotates (eqs. 38-39).
        """
        nrm = self._slot_normals(slot_xy, self.d_dx @ xi)
        q = slot_xy[:, 1] * nrm[:, 0] - slot_xy[:, 0] * nrm[:, 1]
        return solve_neumann(infl, q)

    def evaluate(self, y: np.ndarray, kin: Kinematics, wrench: bool = False,
                 energy: bool | None = None) -> Evaluation:
        """Rates of the state, and optionally the wrench decomposition W0 + H a.

        ``energy`` (default: as ``wrench``) also computes the energies and the volume.
        """
        m = self.mesh
        n1 = self.x.size
        xi, phi = self.split(y)
        g, mu = self.gravity, self.mu
        ux, uz = kin.velocity
        om = kin.omega

        slot_xy = m.slot_coordinates(xi)
        point_xy = m.point_coordinates(slot_xy)
        infl = assemble(m.topology, slot_xy, point_xy)
        prob = MixedProblem(infl, self._surface_points, m.surface_slots, m.wall_slots,
                            m.free_points)

        wall_xy = slot_xy[m.wall_slots]
        wn = m.wall_normals
        # Galilean split: the BEM solves for phi' = Phi - U.r, which the tank's translation
        # leaves alone (a uniformly moving tank has phi' = 0 exactly, whatever the mesh);
        # on the walls only the rotation's normal velocity (Omega x r).n drives it (eq. 24)
        q_wall_rel = om * (wall_xy[:, 1] * wn[:, 0] - wall_xy[:, 0] * wn[:, 1])
        phi_rel = phi - ux * self.x - uz * xi
        q_fs_rel, phi_free_rel = prob.solve(phi_rel, q_wall_rel)

        elen = np.hypot(*(slot_xy[m.topology.elem_b] - slot_xy[m.topology.elem_a]).T)
        if self.disc.compatibility:
            # eq. 40: zero net flux, corrected on the free surface where q is unknown
            e_fs = elen[self._fs_elems]
            e_w = elen[m.wall_elements]
            flux = 0.5 * (e_fs @ (q_fs_rel[:-1] + q_fs_rel[1:])
                          + e_w @ (q_wall_rel[self._wall_ea] + q_wall_rel[self._wall_eb]))
            q_fs_rel = q_fs_rel - flux / e_fs.sum()

        xi_x = self.d_dx @ xi
        dphi_dx = self.d_dx @ phi_rel
        s2 = 1.0 + xi_x * xi_x
        s1 = np.sqrt(s2)
        qs = q_fs_rel * s1
        vx = (dphi_dx - xi_x * qs) / s2
        # at the walls the normal velocity is known exactly (eq. 24): here, the rotation's
        vx[0] = om * xi[0]
        vx[-1] = om * xi[-1]
        vz = qs + xi_x * vx
        vz[1:-1] = (xi_x[1:-1] * dphi_dx[1:-1] + qs[1:-1]) / s2[1:-1]
        # back to the absolute velocity, potential and fluxes
        vx += ux
        vz += uz
        q_wall = q_wall_rel + ux * wn[:, 0] + uz * wn[:, 1]
        q_fs = q_fs_rel + (uz - ux * xi_x) / s1
        phi_free = phi_free_rel + ux * point_xy[n1:, 0] + uz * point_xy[n1:, 1]
        wx = ux + om * xi
        wz = uz - om * self.x
        ur, vr = vx - wx, vz - wz

        # damping potential L with grad L ~ u (eqs. 37-39)
        phi_all = np.concatenate([phi, phi_free])
        big_l = phi_all - ux * point_xy[:, 0] - uz * point_xy[:, 1]
        if om != 0.0 and mu != 0.0:
            big_l = big_l - om * self._rotation_potential(infl, slot_xy, xi)
        # gravity relative to the still surface's centre (a Bernoulli constant)
        zrel = kin.up[0] * point_xy[:, 0] + kin.up[1] * (point_xy[:, 1] - self.tank.fill)

        xi_t = vr - ur * xi_x
        xi_t -= (self.weights @ xi_t) / self.weights.sum()  # constant volume (eq. 40)
        psi_fs = wx * vx + wz * vz - 0.5 * (vx * vx + vz * vz) - g * zrel[:n1] - mu * big_l[:n1]
        phi_t = psi_fs + vz * xi_t

        rates = np.concatenate([xi_t, phi_t])
        if not wrench:
            return Evaluation(rates=rates, w0=None, h=None, kinetic=np.nan, potential=np.nan,
                              volume=np.nan, max_slope=np.nan)
        w0, hmat = self._wrench(prob, psi_fs, phi_all, big_l, zrel, slot_xy, kin)
        if energy is False:
            return Evaluation(rates=rates, w0=w0, h=hmat, kinetic=np.nan, potential=np.nan,
                              volume=np.nan, max_slope=np.nan)
        kinetic, potential, area = self._energy(xi, phi_all, q_fs, q_wall, elen, kin)
        return Evaluation(rates=rates, w0=w0, h=hmat, kinetic=kinetic, potential=potential,
                          volume=area * self.tank.depth, max_slope=float(np.max(np.abs(xi_x))))

    def _energy(self, xi, phi_all, q_fs, q_wall, elen, kin):
        """Liquid kinetic and potential energy (J) and area (m^2), PHYSICS.md section 6."""
        m = self.mesh
        g, rho_e = self.gravity, self._rho_e
        q_slots = np.empty(m.topology.slot_point.size)
        q_slots[m.wall_slots] = q_wall
        q_slots[m.surface_slots] = q_fs
        phi_slots = phi_all[m.topology.slot_point]
        kinetic = 0.5 * rho_e * self._product_integral(phi_slots, q_slots, elen)
        area = float(self.weights @ xi)
        sx = float(np.sum(self._dx / 6.0 * (
            2 * self.x[:-1] * xi[:-1] + self.x[:-1] * xi[1:] + self.x[1:] * xi[:-1]
            + 2 * self.x[1:] * xi[1:])))
        sz = float(np.sum(self._dx / 6.0 * (xi[:-1] ** 2 + xi[:-1] * xi[1:] + xi[1:] ** 2)))
        potential = g * rho_e * (kin.height * area + kin.up[0] * sx + kin.up[1] * sz
                                 - 0.5 * self.tank.width * self.tank.fill ** 2)
        return kinetic, potential, area

    # ------------------------------------------------------------------ helpers
    def _product_integral(self, f, q, elen):
        a, b = self.mesh.topology.elem_a, self.mesh.topology.elem_b
        return float(np.sum(elen / 6.0 * (2 * f[a] * q[a] + f[a] * q[b] + f[b] * q[a]
                                          + 2 * f[b] * q[b])))

    def _wrench(self, prob, psi_fs, phi_all, big_l, zrel, slot_xy, kin):
        """W0 (3,) and H (3, 3) of the in-plane wrench (f_x, f_z, m_y) on the tank."""
        m = self.mesh
        n1 = self.x.size
        ux, uz = kin.velocity
        om = kin.omega
        wall_xy = slot_xy[m.wall_slots]
        wn = m.wall_normals
        # Neumann data of psi on the walls: (dU/dt + alpha x r).n, dU/dt = a - Omega x U
        qn = np.empty((m.wall_slots.size, 4))
        qn[:, 0] = -om * (uz * wn[:, 0] - ux * wn[:, 1])
        qn[:, 1] = wn[:, 0]
        qn[:, 2] = wn[:, 1]
        qn[:, 3] = wall_xy[:, 1] * wn[:, 0] - wall_xy[:, 0] * wn[:, 1]
        pd = np.zeros((n1, 4))
        pd[:, 0] = psi_fs
        _, psi_free = prob.solve(pd, qn)
        psi_pts = np.vstack([pd, psi_free])

        sp = m.topology.slot_point
        psi_w = psi_pts[sp[m.wall_slots]]
        # tangential velocity on each wall side, from phi along the side (t along the
        # traversal: bottom +x, right wall +z, left wall -z)
        xi = slot_xy[m.side_slots["right"][-1], 1], slot_xy[m.side_slots["left"][0], 1]
        ut2 = np.empty(m.wall_slots.size)
        start = 0
        for side, d_op, t_vec in (("bottom", self._d_bottom, (1.0, 0.0)),
                                  ("right", self._d_frac / xi[0], (0.0, 1.0)),
                                  ("left", -self._d_frac[::-1, ::-1] / xi[1], (0.0, -1.0))):
            slots = m.side_slots[side]
            xy = slot_xy[slots]
            dphi = d_op @ phi_all[sp[slots]]
            wt = (ux + om * xy[:, 1]) * t_vec[0] + (uz - om * xy[:, 0]) * t_vec[1]
            ut2[start:start + slots.size] = (dphi - wt) ** 2
            start += slots.size
        w2 = (ux + om * wall_xy[:, 1]) ** 2 + (uz - om * wall_xy[:, 0]) ** 2
        wpt = self._wall_pts
        rho = self.liquid.density
        p = -rho * psi_w
        p[:, 0] = -rho * (psi_w[:, 0] + 0.5 * ut2 - 0.5 * w2 + self.gravity * zrel[wpt]
                          + self.mu * big_l[wpt])
        # integrate p n and p (r x n)_y over the wall elements, linear p and r
        ea, eb = self._wall_ea, self._wall_eb
        ra, rb = wall_xy[ea], wall_xy[eb]
        ln = np.hypot(*(rb - ra).T)[:, None]
        nrm = wn[ea]
        pa, pb = p[ea], p[eb]
        f_int = ln * 0.5 * (pa + pb)  # int p dS per element, (E_w, 4)
        px_int = ln / 6.0 * ((2 * pa + pb) * ra[:, :1] + (pa + 2 * pb) * rb[:, :1])
        pz_int = ln / 6.0 * ((2 * pa + pb) * ra[:, 1:] + (pa + 2 * pb) * rb[:, 1:])
        fx = nrm[:, :1] * f_int
        fz = nrm[:, 1:] * f_int
        my = nrm[:, :1] * pz_int - nrm[:, 1:] * px_int
        w = self.tank.depth * np.array([fx.sum(0), fz.sum(0), my.sum(0)])  # (3, 4)
        return w[:, 0], w[:, 1:]
