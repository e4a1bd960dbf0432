"""The BEM alone (sloshpin.liquid.bem2d.bem + mesh), against exact harmonic functions.

The liquid polygon is the tank section with a wavy free surface
xi = h + a cos(pi (x + b/2)/b) + 0.3 a sin(2 pi x / b), b = 1, h = 0.5, a = 0.05; the surface
meets the walls at about 84 degrees, so the top corners are not right angles.

Checks:
* element integrals: G and K from ``assemble`` against adaptive quadrature (scipy quad) of
  G = -ln r / (2 pi) and dG/dn over every element (singular ones included), to 1e-10;
* constant-potential identity: K's rows sum to zero and its diagonal is the free term, the
  interior angle / (2 pi) of the polygon at each point: 1/2 on a straight side, 1/4 at the
  bottom corners (right angles);
* exactness: on the rectangle (flat surface) phi = 1, x, z, x z are linear along every side,
  so K phi - G q must vanish to round-off;
* mixed problem (Dirichlet on the surface, Neumann on the walls) for phi = x^2 - z^2, x z and
  exp(k (z - h)) cos(k x) (k = 1.5 pi / b): the recovered phi on the walls and q on the surface
  converge at second order.

Convergence study (N surface elements, h/dx elements per wall with the mesh's grading towards
the surface, N on the bottom; measured at commit fbfe13e), max errors:

    phi on walls     N=10      20        40        80       order
      x^2-z^2        1.2e-3    2.8e-4    6.7e-5    1.9e-5   2.08 2.04 1.84
      x z            1.1e-4    2.7e-5    6.8e-6    1.7e-6   2.02 2.01 2.01
      exp(kz)cos     1.3e-2    3.6e-3    9.3e-4    2.4e-4   1.90 1.96 1.98
    q on the surface, |x| <= b/4
      x^2-z^2        1.1e-3    3.2e-4    8.4e-5    2.1e-5   1.81 1.92 1.97
      x z            4.1e-4    7.1e-5    1.6e-5    3.9e-6   2.52 2.18 1.99
      exp(kz)cos     1.0e-1    2.6e-2    6.5e-3    1.6e-3   1.99 1.99 1.99
    q, L1 (trapezoid-weighted along the surface)
      x^2-z^2        3.1e-3    8.0e-4    2.0e-4    5.1e-5   1.95 1.99 1.97
      x z            1.3e-3    3.0e-4    7.4e-5    1.9e-5   2.07 2.02 1.99
      exp(kz)cos     6.3e-2    1.6e-2    4.0e-3    1.0e-3   1.97 1.99 1.97
    q at the two corner nodes
      x^2-z^2        2.3e-2    1.0e-2    4.5e-3    2.2e-3   1.18 1.21 1.01
      x z            9.0e-3    4.4e-3    2.2e-3    1.1e-3   1.02 1.03 1.02
      exp(kz)cos     7.0e-2    2.2e-2    1.0e-2    6.0e-3   1.68 1.08 0.80

q at the corner nodes converges only at FIRST order where the surface meets the wall away from
a right angle (here about 84 degrees): linear collocation has no super-convergence at a corner,
and the model takes this q for the corner's vertical velocity (see the report). On the flat
rectangle the corner error of x^2-z^2 is 5.0e-4 (N = 40) and 3.6e-5 (N = 80). The test pins
order >= 0.5 at the corners so that a change shows.

"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from sloshpin.liquid.bem2d.bem import MixedProblem, assemble
from sloshpin.liquid.bem2d.mesh import TankMesh

B, H, AMP = 1.0, 0.5, 0.05
K_WAVE = 1.5 * math.pi / B


def surface(x, amp=AMP):
    xi = H + amp * np.cos(math.pi * (x + B / 2) / B) + 0.3 * amp * np.sin(2 * math.pi * x / B)
    dxi = (-amp * math.pi / B * np.sin(math.pi * (x + B / 2) / B)
           + 0.3 * amp * 2 * math.pi / B * np.cos(2 * math.pi * x / B))
    return xi, dxi


def build(n, amp=AMP):
    """Mesh, slot and point coordinates, influence matrices for n surface elements."""
    x = np.linspace(-B / 2, B / 2, n + 1)
    xi, dxi = surface(x, amp)
    nw = max(2, int(round(H / (B / n))))
    mesh = TankMesh(x, nw, n)
    slot_xy = mesh.slot_coordinates(xi)
    point_xy = mesh.point_coordinates(slot_xy)
    infl = assemble(mesh.topology, slot_xy, point_xy)
    return mesh, x, xi, dxi, slot_xy, point_xy, infl


# exact harmonic functions: (phi, phi_x, phi_z)
FUNCTIONS = {
    "x2-z2": (lambda x, z: x * x - z * z, lambda x, z: 2 * x, lambda x, z: -2 * z),
    "xz": (lambda x, z: x * z, lambda x, z: z, lambda x, z: x),
    "expkz": (lambda x, z: np.exp(K_WAVE * (z - H)) * np.cos(K_WAVE * x),
              lambda x, z: -K_WAVE * np.exp(K_WAVE * (z - H)) * np.sin(K_WAVE * x),
              lambda x, z: K_WAVE * np.exp(K_WAVE * (z - H)) * np.cos(K_WAVE * x)),
}


def slot_normals(mesh, slot_xy, dxi):
    """Outward normals at every slot: exact walls, exact (curve) normal on the surface."""
    nrm = np.zeros_like(slot_xy)
    nrm[mesh.wall_slots] = mesh.wall_normals
    s = np.sqrt(1 + dxi**2)
    nrm[mesh.surface_slots, 0] = -dxi / s
    nrm[mesh.surface_slots, 1] = 1 / s
    return nrm


def _quad_element(p, a, b):
    """int G N_a, int G N_b, int dG/dn N_a, int dG/dn N_b over the straight element a -> b."""
    length = float(np.hypot(*(b - a)))
    t = (b - a) / length
    nrm = np.array([t[1], -t[0]])  # counter-clockwise boundary: outward = tangent turned cw
    opts = {"epsabs": 1e-14, "epsrel": 1e-12, "limit": 200}

    def g_kernel(s, end):
        r = a + s * t - p
        shape = s / length if end else 1 - s / length
        return -math.log(math.hypot(*r)) / (2 * math.pi) * shape

    def h_kernel(s, end):
        r = a + s * t - p
        shape = s / length if end else 1 - s / length
        return -(r @ nrm) / (2 * math.pi * (r @ r)) * shape

    g = [quad(g_kernel, 0, length, args=(end,), **opts)[0] for end in (False, True)]
    on_element = np.allclose(a, p) or np.allclose(b, p)
    # a point on the element's own line: dG/dn vanishes there
    hh = [0.0, 0.0] if on_element else [quad(h_kernel, 0, length, args=(end,), **opts)[0]
                                         for end in (False, True)]
    return g[0], g[1], hh[0], hh[1]


def test_element_integrals_match_quadrature():
    mesh, x, xi, dxi, slot_xy, point_xy, infl = build(8)
    topo = mesh.topology
    n_pts, n_slots = point_xy.shape[0], slot_xy.shape[0]
    g_ref = np.zeros((n_pts, n_slots))
    h_ref = np.zeros((n_pts, n_pts))  # double layer summed onto points, diagonal excluded
    for ea, eb in zip(topo.elem_a, topo.elem_b, strict=True):
        for i, p in enumerate(point_xy):
            ga, gb, ha, hb = _quad_element(p, slot_xy[ea], slot_xy[eb])
            g_ref[i, ea] += ga
            g_ref[i, eb] += gb
            h_ref[i, topo.slot_point[ea]] += ha
            h_ref[i, topo.slot_point[eb]] += hb
    err_g = np.max(np.abs(infl.g - g_ref))
    off = ~np.eye(n_pts, dtype=bool)
    err_k = np.max(np.abs(infl.k[off] - h_ref[off]))
    assert err_g < 1e-10, f"single-layer matrix differs from quadrature by {err_g:.2e}"
    assert err_k < 1e-10, f"double-layer matrix differs from quadrature by {err_k:.2e}"


def interior_angles(mesh, point_xy, slot_xy):
    """Interior angle of the boundary polygon at every point, rad."""
    topo = mesh.topology
    n_pts = point_xy.shape[0]
    prev = np.full(n_pts, -1)
    nxt = np.full(n_pts, -1)
    for ea, eb in zip(topo.elem_a, topo.elem_b, strict=True):
        pa, pb = topo.slot_point[ea], topo.slot_point[eb]
        nxt[pa] = pb
        prev[pb] = pa
    u = point_xy - point_xy[prev]
    v = point_xy[nxt] - point_xy
    turn = np.arctan2(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0], np.sum(u * v, axis=1))
    return math.pi - turn  # counter-clockwise traversal: left turns reduce the angle


@pytest.mark.parametrize("amp", [0.0, AMP])
def test_constant_potential_identity_and_free_term(amp):
    mesh, x, xi, dxi, slot_xy, point_xy, infl = build(20, amp)
    rows = np.abs(infl.k.sum(axis=1)).max()
    assert rows < 1e-12, f"rows of K must sum to zero (uniform phi has no flux): {rows:.1e}"
    c_expected = interior_angles(mesh, point_xy, slot_xy) / (2 * math.pi)
    err = np.max(np.abs(np.diag(infl.k) - c_expected))
    assert err < 1e-12, f"free term differs from interior angle / 2 pi by {err:.2e}"
    n1 = x.size
    bottom_corners = [n1, n1 + mesh.n_bottom]
    assert np.allclose(np.diag(infl.k)[bottom_corners], 0.25, atol=1e-12), \
        f"free term at the bottom corners: {np.diag(infl.k)[bottom_corners]}, expected 1/4"
    mid_bottom = n1 + mesh.n_bottom // 2
    assert abs(infl.k[mid_bottom, mid_bottom] - 0.5) < 1e-12
    if amp == 0.0:
        top = np.diag(infl.k)[[0, n1 - 1]]
        assert np.allclose(top, 0.25, atol=1e-12), f"free term at flat top corners: {top}"


@pytest.mark.parametrize("name", ["one", "x", "z", "xz"])
def test_exact_for_sidewise_linear_functions_on_rectangle(name):
    mesh, x, xi, dxi, slot_xy, point_xy, infl = build(12, amp=0.0)
    funcs = {"one": (lambda x, z: 1 + 0 * x, lambda x, z: 0 * x, lambda x, z: 0 * x),
             "x": (lambda x, z: x, lambda x, z: 1 + 0 * x, lambda x, z: 0 * x),
             "z": (lambda x, z: z, lambda x, z: 0 * x, lambda x, z: 1 + 0 * x),
             "xz": FUNCTIONS["xz"]}
    phi, gx, gz = funcs[name]
    nrm = slot_normals(mesh, slot_xy, np.zeros(x.size))
    q = gx(*slot_xy.T) * nrm[:, 0] + gz(*slot_xy.T) * nrm[:, 1]
    res = infl.k @ phi(*point_xy.T) - infl.g @ q
    assert np.max(np.abs(res)) < 1e-12, f"BIE residual for phi = {name}: {np.max(np.abs(res))}"


def mixed_errors(n, name):
    mesh, x, xi, dxi, slot_xy, point_xy, infl = build(n)
    phi, gx, gz = FUNCTIONS[name]
    prob = MixedProblem(infl, np.arange(x.size), mesh.surface_slots, mesh.wall_slots,
                        mesh.free_points)
    wall_xy = slot_xy[mesh.wall_slots]
    q_wall = gx(*wall_xy.T) * mesh.wall_normals[:, 0] + gz(*wall_xy.T) * mesh.wall_normals[:, 1]
    q_fs, phi_free = prob.solve(phi(x, xi), q_wall)
    s = np.sqrt(1 + dxi**2)
    q_exact = (-dxi * gx(x, xi) + gz(x, xi)) / s
    e_q = np.abs(q_fs - q_exact)
    e_phi = np.max(np.abs(phi_free - phi(*point_xy[mesh.free_points].T)))
    w = np.full(x.size, B / n)
    w[[0, -1]] *= 0.5
    mid = np.abs(x) <= B / 4 + 1e-12
    return {"phi_wall": e_phi, "q_mid": e_q[mid].max(), "q_l1": float(w @ e_q),
            "q_corner": max(e_q[0], e_q[-1])}


@pytest.fixture(scope="module")
def mixed_study():
    return {name: [mixed_errors(n, name) for n in (10, 20, 40, 80)] for name in FUNCTIONS}


@pytest.mark.parametrize("name", list(FUNCTIONS))
@pytest.mark.parametrize("metric,min_order", [("phi_wall", 1.7), ("q_mid", 1.7), ("q_l1", 1.7),
                                              ("q_corner", 0.5)])
def test_mixed_problem_converges(mixed_study, name, metric, min_order):
    errs = np.array([e[metric] for e in mixed_study[name]])
    orders = np.log2(errs[:-1] / errs[1:])
    assert np.all(orders[1:] >= min_order), (
        f"{metric} for phi = {name}: errors {np.array2string(errs, precision=3)} at N = 10, 20, "
        f"40, 80; observed orders {np.array2string(orders, precision=2)}, need >= {min_order}")
    if metric == "phi_wall":
        assert errs[2] < 2e-3, f"phi on the walls at N = 40: error {errs[2]:.2e}"
