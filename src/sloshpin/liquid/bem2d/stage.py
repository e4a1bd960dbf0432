"""One stage of the tank's BEM, compiled: the boundary at the current surface, the mixed
problem's LU, the free-surface rates and the wall pressure's integrals.

This is :class:`~sloshpin.liquid.bem2d.bem.MixedProblem` and the arithmetic of
:class:`~sloshpin.liquid.bem2d.model.Bem2dLiquid` fused for the one mesh a tank has (free
surface Dirichlet, walls Neumann): the influence matrices are accumulated straight into the
LU's Fortran-ordered matrix, LAPACK is called without wrappers' checks, and the O(N) work of
a stage runs in a few compiled passes instead of dozens of small numpy calls. Buffers are
kept between stages; the arrays a stage returns are its own.

Point numbering is :class:`~sloshpin.liquid.bem2d.mesh.TankMesh`'s: the N + 1 free-surface
points (left to right), the bottom's, the right wall's interior points (upwards), the left
wall's (downwards).
"""

from __future__ import annotations

import numba
import numpy as np
from scipy.linalg.lapack import dgetrf, dgetrs

from .bem import LayerWork, layers
from .mesh import TankMesh

# the Neumann problem's iterative refinement: residual (max norm) over the right-hand
# side's, reached within this many sweeps, or the matrix is factorised again
NEUMANN_TOLERANCE = 1e-12
NEUMANN_SWEEPS = 6


@numba.njit(cache=True)
def _point_heights(xi, n_bottom, frac, pz):  # pragma: no cover - compiled
    """z of every point for the surface heights xi (the walls' nodes at fixed fractions of
    their wetted heights)."""
    n1 = xi.size
    nw = frac.size - 1
    pz[:n1] = xi
    pz[n1:n1 + n_bottom + 1] = 0.0
    r0 = n1 + n_bottom + 1
    l0 = r0 + nw - 1
    for k in range(1, nw):
        pz[r0 + k - 1] = xi[n1 - 1] * frac[k]
        pz[l0 + k - 1] = xi[0] * frac[nw - k]


@numba.njit(cache=True, fastmath=True)
def _mixed_matrix(gt, kt, surface_slots, n1, at):  # pragma: no cover - compiled
    """The mixed problem's matrix [-G_s | K_f], transposed (C order: at.T is it in Fortran
    order): unknowns q at the surface slots, then phi at the other points."""
    m = kt.shape[0]
    for c in range(n1):
        row = gt[surface_slots[c]]
        for i in range(m):
            at[c, i] = -row[i]
    for c in range(n1, m):
        at[c] = kt[c]


@numba.njit(cache=True, fastmath=True)
def _rates(xi, phi, sol, x, px, pz, slot_point, elem_a, elem_b, fs_first, wall_slots,
           wall_normals, wall_ea, wall_eb, d_dx, weights, compatibility, ux, uz, om, mu,
           fx, fz, sx, sz, fill, chi, rates, vel, phi_all, big_l, gpot, q_fs, q_wall,
           elen):  # pragma: no cover - compiled
    """Free-surface rates [xi_t, Phi_t] (eqs. 33-34) from the mixed solution ``sol`` (M,)
    of phi' = Phi - U.r; fills vel (2, N + 1) (absolute velocity), phi_all, big_l (the
    damping potential L), gpot (gravity's potential, per unit mass), q_fs and q_wall (the
    absolute normal velocities) and elen (element lengths). ``chi`` (M,) is the rotation
    potential, or empty when it is not needed. Returns the surface's psi = dPhi/dt at fixed
    tank coordinates (Dirichlet data of the pressure problem)."""
    n1 = xi.size
    m = px.size
    nwall = wall_slots.size
    for e in range(elem_a.size):
        a = slot_point[elem_a[e]]
        b = slot_point[elem_b[e]]
        elen[e] = np.sqrt((px[b] - px[a]) ** 2 + (pz[b] - pz[a]) ** 2)
    # the walls' normal velocity relative to the translating frame: the rotation's (eq. 24)
    q_rel_wall = np.empty(nwall)
    for w in range(nwall):
        p = slot_point[wall_slots[w]]
        q_rel_wall[w] = om * (pz[p] * wall_normals[w, 0] - px[p] * wall_normals[w, 1])
    q_rel = sol[:n1].copy()
    if compatibility:
        # eq. 40: zero net flux, corrected on the free surface where q is unknown; the
        # surface's N elements follow the bottom's and the right wall's, right to left
        fs_count = n1 - 1
        flux = 0.0
        total = 0.0
        for k in range(n1 - 1):
            le = elen[fs_first + (n1 - 2 - k)]
            flux += le * (q_rel[k] + q_rel[k + 1])
            total += le
        for j in range(wall_ea.size):
            e = j if j < fs_first else j + fs_count
            flux += elen[e] * (q_rel_wall[wall_ea[j]] + q_rel_wall[wall_eb[j]])
        q_rel -= 0.5 * flux / total
    phi_rel = np.empty(n1)
    for k in range(n1):
        phi_rel[k] = phi[k] - ux * x[k] - uz * xi[k]
    xi_x = d_dx @ xi
    dphi = d_dx @ phi_rel
    vx = vel[0]
    vz = vel[1]
    for k in range(n1):
        s2 = 1.0 + xi_x[k] * xi_x[k]
        s1 = np.sqrt(s2)
        qs = q_rel[k] * s1
        if k == 0 or k == n1 - 1:
            # at the walls the normal velocity is known exactly (eq. 24): the rotation's
            vxk = om * xi[k]
            vzk = qs + xi_x[k] * vxk
        else:
            vxk = (dphi[k] - xi_x[k] * qs) / s2
            vzk = (xi_x[k] * dphi[k] + qs) / s2
        vx[k] = vxk + ux
        vz[k] = vzk + uz
        q_fs[k] = q_rel[k] + (uz - ux * xi_x[k]) / s1
    for w in range(nwall):
        q_wall[w] = q_rel_wall[w] + ux * wall_normals[w, 0] + uz * wall_normals[w, 1]
    for i in range(m):
        if i < n1:
            phi_all[i] = phi[i]
            big_l[i] = phi_rel[i]
        else:
            phi_all[i] = sol[i] + ux * px[i] + uz * pz[i]
            big_l[i] = sol[i]
        if chi.size:
            big_l[i] -= om * chi[i]
        # gravity's potential relative to the still surface's centre (a Bernoulli
        # constant), with the centrifugal one of a rotation about x and z
        g = -(fx * px[i] + fz * (pz[i] - fill))
        if sx != 0.0 or sz != 0.0:
            g -= 0.5 * ((sz * px[i] - sx * pz[i]) ** 2 - (sx * fill) ** 2)
        gpot[i] = g
    xi_t = rates[:n1]
    for k in range(n1):
        wxk = ux + om * xi[k]
        wzk = uz - om * x[k]
        xi_t[k] = (vz[k] - wzk) - (vx[k] - wxk) * xi_x[k]
    mean = (weights @ xi_t) / weights.sum()
    psi = np.empty(n1)
    for k in range(n1):
        xi_t[k] -= mean  # constant volume (eq. 40)
        wxk = ux + om * xi[k]
        wzk = uz - om * x[k]
        psi[k] = (wxk * vx[k] + wzk * vz[k] - 0.5 * (vx[k] * vx[k] + vz[k] * vz[k])
                  - gpot[k] - mu * big_l[k])
        rates[n1 + k] = psi[k] + vz[k] * xi_t[k]
    return psi


@numba.njit(cache=True, fastmath=True)
def _pressure_loads(sol, psi_fs, phi_all, big_l, gpot, px, pz, slot_point, wall_slots,
                    wall_normals, wall_ea, wall_eb, n_bottom, n_wall, d_bottom, d_frac,
                    ux, uz, om, mu, rho, depth, out):  # pragma: no cover - compiled
    """The in-plane wrench (f_x, f_z, m_y) of the wall pressure as out (3, 4): column 0 for
    zero acceleration, columns 1-3 per unit (a_x, a_z, alpha_y). ``sol`` (4, M) holds
    the pressure problem's solutions (psi at the points off the surface)."""
    n1 = psi_fs.size
    nwall = wall_slots.size
    p = np.empty((nwall, 4))
    nb1 = n_bottom + 1
    nw1 = n_wall + 1
    xi_right = pz[slot_point[wall_slots[nb1 + nw1 - 1]]]
    xi_left = pz[slot_point[wall_slots[nb1 + nw1]]]
    for w in range(nwall):
        pt = slot_point[wall_slots[w]]
        # tangential velocity along each side, from phi along it (t along the traversal:
        # bottom +x, right wall +z, left wall -z)
        dphi = 0.0
        if w < nb1:
            for k in range(nb1):
                dphi += d_bottom[w, k] * phi_all[slot_point[wall_slots[k]]]
            tx, tz = 1.0, 0.0
        elif w < nb1 + nw1:
            r = w - nb1
            for k in range(nw1):
                dphi += d_frac[r, k] * phi_all[slot_point[wall_slots[nb1 + k]]]
            dphi /= xi_right
            tx, tz = 0.0, 1.0
        else:
            r = nw1 - 1 - (w - nb1 - nw1)
            for k in range(nw1):
                dphi += d_frac[r, k] * phi_all[slot_point[wall_slots[nb1 + nw1 + nw1 - 1 - k]]]
            dphi = -dphi / xi_left
            tx, tz = 0.0, -1.0
        wx = ux + om * pz[pt]
        wz = uz - om * px[pt]
        ut = dphi - (wx * tx + wz * tz)
        psi0 = psi_fs[pt] if pt < n1 else sol[0, pt]
        p[w, 0] = -rho * (psi0 + 0.5 * ut * ut - 0.5 * (wx * wx + wz * wz) + gpot[pt]
                          + mu * big_l[pt])
        for c in range(1, 4):
            p[w, c] = 0.0 if pt < n1 else -rho * sol[c, pt]
    out[:, :] = 0.0
    for j in range(wall_ea.size):
        ea = wall_ea[j]
        eb = wall_eb[j]
        pa = slot_point[wall_slots[ea]]
        pb = slot_point[wall_slots[eb]]
        ax, az, bx, bz = px[pa], pz[pa], px[pb], pz[pb]
        ln = np.sqrt((bx - ax) ** 2 + (bz - az) ** 2)
        nx = wall_normals[ea, 0]
        nz = wall_normals[ea, 1]
        for c in range(4):
            f = ln * 0.5 * (p[ea, c] + p[eb, c])
            mx = ln / 6.0 * ((2 * p[ea, c] + p[eb, c]) * ax + (p[ea, c] + 2 * p[eb, c]) * bx)
            mz = ln / 6.0 * ((2 * p[ea, c] + p[eb, c]) * az + (p[ea, c] + 2 * p[eb, c]) * bz)
            out[0, c] += depth * nx * f
            out[1, c] += depth * nz * f
            out[2, c] += depth * (nx * mz - nz * mx)


class TankStage:
    """The compiled stage of a :class:`~sloshpin.liquid.bem2d.mesh.TankMesh`.

    Args:
        mesh: the boundary mesh.
        d_dx: d/dx on the surface nodes, (N + 1, N + 1).
        weights: trapezoid weights on the surface nodes, (N + 1,).
        d_bottom, d_frac: d/ds along the bottom, and d/dfrac along a side wall, on their
            nodes.
        compatibility: correct the free-surface flux to zero net flux (eq. 40).
    """

    def __init__(self, mesh: TankMesh, d_dx: np.ndarray, weights: np.ndarray,
                 d_bottom: np.ndarray, d_frac: np.ndarray, compatibility: bool = True):
        topo = mesh.topology
        self.mesh, self.topo = mesh, topo
        self.n1 = mesh.n_surface
        self.m = topo.n_points
        self.x = np.ascontiguousarray(mesh.x, float)
        xy = mesh.point_coordinates(mesh.slot_coordinates(np.ones(self.n1)))
        self.px = np.ascontiguousarray(xy[:, 0])  # fixed: the nodes move in z only
        self.pz = np.empty(self.m)
        self.frac = np.ascontiguousarray(mesh._frac)
        self.d_dx = np.ascontiguousarray(d_dx)
        self.weights = np.ascontiguousarray(weights)
        self.d_bottom = np.ascontiguousarray(d_bottom)
        self.d_frac = np.ascontiguousarray(d_frac)
        self.compatibility = bool(compatibility)
        self.wall_slots = np.ascontiguousarray(mesh.wall_slots)
        self.wall_normals = np.ascontiguousarray(mesh.wall_normals)
        self.wall_points = topo.slot_point[mesh.wall_slots]  # the point of each wall slot
        self.wall_px_nz = self.px[self.wall_points] * self.wall_normals[:, 1]  # fixed: x n_z
        self.surface_slots = np.ascontiguousarray(mesh.surface_slots)
        pos = np.empty(topo.slot_point.size, int)
        pos[mesh.wall_slots] = np.arange(mesh.wall_slots.size)
        wall_e = mesh.wall_elements
        self.wall_ea = np.ascontiguousarray(pos[topo.elem_a[wall_e]])
        self.wall_eb = np.ascontiguousarray(pos[topo.elem_b[wall_e]])
        self.fs_first = mesh.n_bottom + mesh.n_wall  # the first surface element
        self.work = LayerWork(self.m, topo.slot_point.size)
        self._at = np.empty((self.m, self.m))
        self._kn = np.empty((self.m, self.m))
        self._kn_lu = self._kn_piv = None  # the last factors of the Neumann matrix
        # wall slots in traversal order: bottom and right wall (slots 0 .. k - 1), then the
        # left wall (a contiguous range at the end)
        k = mesh.n_bottom + mesh.n_wall + 2
        ws = mesh.wall_slots
        if not (np.array_equal(ws[:k], np.arange(k))
                and np.array_equal(ws[k:], np.arange(ws[k], ws[k] + ws.size - k))):
            raise AssertionError("TankMesh's wall slots are not in traversal order")
        self._first_walls = k
        self._left_slots = slice(int(ws[k]), int(ws[k]) + ws.size - k)
        self.lu = self.piv = None

    def factor(self, xi: np.ndarray) -> None:
        """Boundary at heights ``xi`` (N + 1,): G, K and the LU of the mixed matrix."""
        _point_heights(xi, self.mesh.n_bottom, self.frac, self.pz)
        gt, kt = layers(self.topo, self.px, self.pz, self.work)
        _mixed_matrix(gt, kt, self.surface_slots, self.n1, self._at)
        lu, piv, info = dgetrf(self._at.T, overwrite_a=1)
        if info != 0:  # a singular BEM matrix: a degenerate boundary
            raise np.linalg.LinAlgError(f"the BEM matrix is singular (LAPACK dgetrf info "
                                        f"= {info})")
        self.lu, self.piv = lu, piv

    def solve(self, q_wall: np.ndarray, phi_surface: np.ndarray) -> np.ndarray:
        """The mixed problem for load cases q_wall (C, W), phi_surface (C, N + 1): (C, M),
        q at the surface slots then phi at the other points."""
        gt, kt = self.work.gt, self.work.kt
        # G_n q - K_d phi as three products over contiguous rows: the bottom's and the
        # right wall's slots come first in the traversal, the left wall's last
        k = self._first_walls
        rhs = q_wall[:, :k] @ gt[:k]
        rhs += q_wall[:, k:] @ gt[self._left_slots]
        rhs -= phi_surface @ kt[:self.n1]
        x, info = dgetrs(self.lu, self.piv, rhs.T, overwrite_b=1)
        return x.T

    def neumann(self, q: np.ndarray) -> np.ndarray:
        """phi at all points (mean zero) for dphi/dn = ``q`` (S,) everywhere, with the
        current G and K (a rank-one term removes K's constant null space).

        The boundary moves little from stage to stage, so the matrix is factorised again
        only when iterative refinement with the last factors does not bring the residual
        to NEUMANN_TOLERANCE of the right-hand side within NEUMANN_SWEEPS sweeps (each a
        product and a back-substitution, a tenth of an LU; a sweep cuts the residual about
        a hundredfold in a carry): the solution then differs from the direct solve's by
        about 1e-12 of it, and the runs' results by less (1e-13 in ur5-carry).
        """
        a = self._kn
        np.add(self.work.kt, 1.0 / self.m, out=a)  # K^T in C order: K in Fortran order
        rhs = q @ self.work.gt
        scale = np.abs(rhs).max()
        if self._kn_lu is not None and scale > 0.0:
            x, _ = dgetrs(self._kn_lu, self._kn_piv, rhs)
            for _ in range(NEUMANN_SWEEPS):
                r = rhs - a.T @ x
                if np.abs(r).max() <= NEUMANN_TOLERANCE * scale:
                    return x
                dx, _ = dgetrs(self._kn_lu, self._kn_piv, r)
                x += dx
        lu, piv, info = dgetrf(a.T.copy(order="F"), overwrite_a=1)
        if info != 0:
            raise np.linalg.LinAlgError(f"the BEM's Neumann matrix is singular (LAPACK "
                                        f"dgetrf info = {info})")
        self._kn_lu, self._kn_piv = lu, piv
        x, _ = dgetrs(lu, piv, rhs)
        return x

    def rotation_potential(self, xi: np.ndarray, xi_x: np.ndarray) -> np.ndarray:
        """chi at every point (M,), on the boundary last factored (heights ``xi``, slopes
        ``xi_x``): harmonic, dchi/dn = (z, -x).n on the whole boundary, the surface's normal
        from the spline slope."""
        q = np.empty(self.topo.slot_point.size)
        wp = self.topo.slot_point[self.wall_slots]
        wn = self.wall_normals
        q[self.wall_slots] = self.pz[wp] * wn[:, 0] - self.px[wp] * wn[:, 1]
        q[self.surface_slots] = (-xi * xi_x - self.x) / np.sqrt(1.0 + xi_x * xi_x)
        return self.neumann(q)
