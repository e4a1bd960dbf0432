"""The liquid section as a rigid body across its plane, compiled: its spatial inertia at the
current surface, and the 6 x 6 affine wrench that joins the BEM's in-plane block to the rigid
carriage out of the plane (DESIGN.md section 2).

Spatial vectors are (linear, angular) in T, as in Pinocchio; the in-plane components are
(0, 2, 4) = (x, z, about y), the out-of-plane ones (1, 3, 5). The rigid-body wrench is
:func:`sloshpin.liquid.rigid.rigid_wrench`'s: W = I6 (omega x v_O + g, 0) - v x* (I6 v) - I6 a.
"""

from __future__ import annotations

import numba
import numpy as np

from ..rigid import rigid_wrench_arrays


@numba.njit(cache=True, fastmath=True)
def section_inertia(xi, x, mom_x, mom_xx, weights, rho_e, depth):  # pragma: no cover
    """Spatial inertia (6, 6) about T's origin of the section z <= xi(x) (piecewise linear
    between the nodes x), extruded over ``depth`` (centred on y = 0), density times depth
    ``rho_e``. The moments of the region under the polygon are exact: per segment x and xi
    are linear, so int x^k xi^m dx has a closed form (``mom_x``, ``mom_xx``: the weights on
    xi of int x xi and int x^2 xi)."""
    area = 0.0
    sx = 0.0
    ixx = 0.0
    sz = 0.0
    izz = 0.0
    ixz = 0.0
    for k in range(xi.size):
        area += weights[k] * xi[k]
        sx += mom_x[k] * xi[k]
        ixx += mom_xx[k] * xi[k]
    for k in range(xi.size - 1):
        a = xi[k]
        b = xi[k + 1]
        d = x[k + 1] - x[k]
        sz += d * (a * a + a * b + b * b) / 6.0                        # int xi^2 / 2
        izz += d * (a + b) * (a * a + b * b) / 12.0                    # int xi^3 / 3
        ixz += d * (x[k] * (3 * a * a + 2 * a * b + b * b)             # int x xi^2 / 2
                    + x[k + 1] * (a * a + 2 * a * b + 3 * b * b)) / 24.0
    mass = rho_e * area
    cx = sx / area
    cz = sz / area
    # second moments about the centre of mass; y spread uniformly over the depth
    mxx = rho_e * ixx - mass * cx * cx
    mzz = rho_e * izz - mass * cz * cz
    mxz = rho_e * ixz - mass * cx * cz
    myy = mass * depth * depth / 12.0
    out = np.zeros((6, 6))
    for i in range(3):
        out[i, i] = mass
    # [c]x for c = (cx, 0, cz)
    c = np.array([[0.0, -cz, 0.0], [cz, 0.0, -cx], [0.0, cx, 0.0]])
    cc = c @ c
    inertia = np.array([[myy + mzz, 0.0, -mxz], [0.0, mxx + mzz, 0.0],
                        [-mxz, 0.0, mxx + myy]])
    for i in range(3):
        for j in range(3):
            out[i, 3 + j] = -mass * c[i, j]
            out[3 + i, j] = mass * c[i, j]
            out[3 + i, 3 + j] = inertia[i, j] - mass * cc[i, j]
    return out


@numba.njit(cache=True, fastmath=True)
def carried_wrench(i6, velocity, omega, gravity, w0_plane, h_plane, extra
                   ):  # pragma: no cover - compiled
    """(W0 (6,), H (6, 6)): the rigid section's wrench (:func:`~sloshpin.liquid.rigid.
    rigid_wrench_arrays`), its in-plane rows replaced by the BEM's own response
    ``w0_plane`` (3,) + ``h_plane`` (3, 3) (a_x, a_z, alpha_y), given for the planar frame's
    acceleration a' = a - ``extra`` (3,), plus the rigid coupling to the out-of-plane
    accelerations and gravity's out-of-plane part."""
    w0, h6 = rigid_wrench_arrays(i6, velocity, omega, gravity)
    bias_y = omega[2] * velocity[0] - omega[0] * velocity[2] + gravity[1]  # (omega x v + g)_y
    ip = (0, 2, 4)
    hx = h_plane @ extra
    for r in range(3):
        # the out-of-plane bias is (bias_y, 0, 0) in (1, 3, 5)
        w0[ip[r]] = w0_plane[r] - hx[r] + i6[ip[r], 1] * bias_y
        for c in range(3):
            h6[ip[r], ip[c]] = h_plane[r, c]
    return w0, h6
