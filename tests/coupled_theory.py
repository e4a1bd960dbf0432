"""Linear coupled theory: a structure carrying a sloshing 2D rectangular tank (test oracle).

An independent implementation (numpy, scipy and Pinocchio; this module never imports
``sloshpin``) of the exact linear equivalent mechanical model of PHYSICS.md section 3, coupled
to a linear(ised) structure through a Lagrangian. It is what the coupled-simulation tests hold
the nonlinear BEM + Pinocchio coupling against at small amplitude, and it reproduces the
numbers that PHYSICS.md section 5 quotes (spring-cart 4.0823 / 7.3321 rad/s, M' = 606 kg;
pendulum 4.3648 / 18.035 rad/s, rigid-liquid pendulum 4.3638 rad/s).

What it shares with sloshpin, plainly:
- ``spring_cart``, ``pendulum``, ``equivalent_model``, ``couple``, ``response`` and the rest
  of the linear model: nothing (numbers typed from PHYSICS.md 5 and the URDF comments).
- ``read_urdf_tank``, ``urdf_structure``, ``rigid_liquid_model`` (a structure linearised
  about a pose, e.g. the UR5 of tests/test_ur5_linear.py): nothing; the URDF file is read
  by ``pin.buildModelFromUrdf`` and its ``<sloshpin:tank>`` element by ElementTree.
- ``forced_wall_elevation(system, res, ...)``: the run's t, q, v, qdd (by design: it drives
  the linear modal equations with the run's own tank motion). Given a ``UrdfTank`` it
  shares nothing else. Given a sloshpin ``System`` (as tests/test_carry.py and
  tests/test_coupled_runs.py pass it) it also takes from sloshpin the Pinocchio model
  (``system.model``), the tank frame (``system.tank_frame``) and the tank and liquid
  parameters (``system.tank``, ``system.liquid``); tests/test_ur5_linear.py checks that
  these equal ``read_urdf_tank``'s for every bundled URDF (and one with an xyz/rpy offset).

Conventions
-----------
Formula ("PHYSICS") coordinates of the tank: x from the centre line (left wall x = -b/2),
y up from the still surface, O the centre of the still surface; the tilt theta is
counter-clockwise when seen with x to the right and y up. In sloshpin's tank frame T
(origin at the bottom centre, z up, y out of the slosh plane) this view looks along +y, so
a positive rotation about T's +y axis is theta < 0 (theta = -theta_y). T's x axis and the
formula x axis are the same axis, and so are the slosh coordinates and the elevations.

The structure is described by its own generalized coordinates q (n of them, in whatever
sign convention its builder uses: the builders below use Pinocchio's, i.e. the URDF joint
coordinates) through the linearised kinematics of the tank about q = 0:

    u     = a . q        displacement of O along the tank x axis
    theta = beta . q     tilt (formula convention, counter-clockwise)
    w     = c . q        displacement of O along the tank y (up) axis
    Y_O   = Y_O(0) + (1/2) q^T Hy q + ...   world height of O (second order; q = 0 must be an
                                            equilibrium of the structure, so no linear term)

Equivalent mechanical model (Graham & Rodriguez 1952; Abramson 1966; Ibrahim 2005 ch. 3)
------------------------------------------------------------------------------------------
Odd modes n = 1, 3, 5, ... (the antisymmetric ones that sway and pitch excite), wavenumber
kappa_n = n pi / b, omega_n^2 = g kappa_n tanh(kappa_n h).

- Slosh mass m_n = 8 rho E b^2 tanh(kappa_n h) / (n pi)^3 on a spring k_n = m_n omega_n^2
  along the tank x axis, at depth d_n = (2 / kappa_n) tanh(kappa_n h / 2) below O (height
  H_n = h - d_n above the bottom). Its coordinate x_n is its displacement along the tank x
  axis relative to the tank; it relates to the modal amplitude of the surface
  eta = sum e_n sin(kappa_n x) by  x_n = c_n e_n,  c_n = s_n b kappa_n / (4 tanh(kappa_n h)),
  s_n = sin(n pi / 2). (The mass sits to the right, x_n > 0, when the liquid is up at the
  right wall.)
- Impulsive rigid body: mass m_0 = m_l - sum m_n, first moment S_x = m_0 d_0 about O (its
  centroid at depth d_0 below O), pitch inertia J_O about O (the series of PHYSICS.md 3).
  Only n <= 2 n_modes - 1 are kept as dynamic masses; the masses of the higher modes (whose
  frequencies lie far above any motion of interest, so they move with the tank) are
  folded into the impulsive body: m_0 += m_n, S_x += m_n d_n, J_O += m_n d_n^2 for those n.
  This keeps the liquid's total mass exact; the impulsive start (flat surface, every mode
  accelerating at once) then sees M + m_0 + sum_{n>N} m_n instead of the exact M' = M + m_0
  (606.010 kg instead of 606 for the spring-cart at 40 modes: 1.7e-5 relative; m_0_exact
  holds the unfolded value).

Substituting x_n = c_n e_n shows that this model reproduces PHYSICS.md section 2 exactly:
the mass equation below is e_n'' + mu e_n' + omega_n^2 e_n = -(omega_n^2/g)[(U' + g theta)
X_n + theta'' P_n] (c_n omega_n^2 X_n / g = 1, c_n omega_n^2 P_n / g = 2 t_n / kappa_n = d_n),
the spring force k_n x_n is the modal F_x term 2 rho E g s_n T_n e_n / kappa_n, and the
spring's moment about O plus that of the displaced weight, -k_n x_n (-d_n) - m_n g x_n =
m_n g (2 T_n t_n - 1) x_n, is the modal M_O term. (``tests/test_coupled_theory.py`` checks
this equivalence numerically against a direct implementation of section 2.)

Lagrangian (linear limit)
-------------------------
A point fixed in the tank at (x, -D) relative to O moves along the tank x axis with
u' + D theta' and along the tank y axis with w' + x theta'; its world height is
Y_O + x sin(theta) - D cos(theta). To second order, with generalized coordinates (q, x_n):

    T = T_s(q')
        + (1/2) m_0 u'^2 + S_x u' theta' + (1/2) J_O theta'^2          impulsive body
        + (1/2) m_l w'^2                                               all the liquid heaves
        + sum (1/2) m_n (u' + d_n theta' + x_n')^2                      slosh masses
    V = V_s(q) + sum (1/2) k_n x_n^2
        + g [ m_l (1/2) q^T Hy q + (1/2) (S_x + sum m_n d_n) theta^2 + sum m_n x_n theta ]

(the last bracket is the liquid's weight: the bodies hang below O and tilt with theta; a
displaced slosh mass is raised by x_n sin(theta)). With alpha_n = a + d_n beta this gives

    M_qq = M_s + m_0 a a^T + S_x (a beta^T + beta a^T) + J_O beta beta^T + m_l c c^T
           + sum m_n alpha_n alpha_n^T
    M_qn = m_n alpha_n,          M_nn = m_n
    K_qq = K_s + g m_l Hy + g (S_x + sum m_n d_n) beta beta^T
    K_qn = g m_n beta,           K_nn = k_n

The slosh damping (modified Rayleigh, paper eq. 26) is a body force -m_n mu x_n' along the
tank x axis on each slosh mass, the same mu for every mode, mu = damping * mu_crit with
mu_crit = 2 omega_1 (PHYSICS.md 4). As in the paper (eq. 12: the container feels only the
pressure) it is external to the liquid-container pair, so its generalized forces are
Q_n = -m_n mu x_n' and Q_q = -m_n mu x_n' alpha_n: C_nn = m_n mu, C_qn = m_n mu alpha_n,
C_nq = 0, plus the structure's own C_s. The damping matrix is therefore not symmetric.
``transmit_damping=True`` instead makes it a dashpot between the mass and the tank
(C_qn = 0), the alternative PHYSICS.md 2 warns about.

Written as the structure's equation plus the mass equations, the q rows say
M_s q'' + C_s q' + K_s q = a F_x + beta M_O (+ c F_y) with F_x, M_O the loads of PHYSICS.md
section 2 (the Lagrangian q rows are these plus sum alpha_n times the mass rows). For the
spring-cart (a = 1, beta = 0): (M + m_0) q'' + C q' + K q = sum k_n x_n once the mass rows
are subtracted. For the pendulum about the pivot, at r_O = l - h above O, with theta = -q:
a = -r_O, beta = -1, Hy = r_O, and

    I_tot = I + m_0 r_O^2 + 2 S_x r_O + J_O + sum m_n (r_O + d_n)^2
    K_qq  = M g d + g (m_l r_O + S_x + sum m_n d_n) = g [M d + m_l (l - h/2)]

(sum rule m_0 H_0 + sum m_n H_n = m_l h/2): the rigid liquid's weight moment. Condensing
out the slosh masses statically (x_n = g q / omega_n^2, the surface level in the world)
subtracts g sum m_n g / omega_n^2 = g m_l b^2 / (12 h), the free surface's metacentric
reduction. The pendulum needs every pitch term: the heights d_n (through alpha_n and the
moment of the springs), S_x and J_O about O, and the tilt coupling g m_n of each mass.

Out of the slosh plane (a 3D structure such as an arm, ``LinearStructure.out``)
-----------------------------------------------------------------------------------
The liquid is carried as a rigid box there, as sloshpin states its model: with
(v_y, w_x, w_z) = out . q the displacement of O along T's y and the rotations about T's x
and z, its centroid (h/2 below O) moves along T's y by v_y + (h/2) w_x, so

    T += (1/2) m_l (v_y' + (h/2) w_x')^2 + (1/2) m_l (E^2 + h^2)/12 w_x'^2
         + (1/2) m_l (b^2 + E^2)/12 w_z'^2
    V += (1/2) g m_l (h/2) w_x^2                       (a rolled box lifts its weight)

The box is symmetric about the slosh plane, so these terms do not couple with the in-plane
ones at linear order. ``urdf_structure`` builds a LinearStructure about a pose q0 from
Pinocchio alone (its docstring: M = crba, the LOCAL Jacobian of T moved to O, the Hessians of
the potential energy and of O's height by central differences), and ``couple`` of it with
the equivalent model has the mass and stiffness of Pinocchio's model with the still liquid
appended as a rigid box, but for the ideal liquid's pitch inertia (J_O + sum m_n d_n^2 in
place of the box's): tests/test_ur5_linear.py checks this to round-off.

Housner (1957, 1963): the same cart coupled to his approximate two-mass model (L = b/2,
PHYSICS.md 3), for comparison with Fig. 6 of the paper.

Numbers (PHYSICS.md 5 and how they are reproduced, see the tests): the spring-cart pair
4.0823 / 7.3321 rad/s are |lambda| of the damped system's complex eigenvalues (C = 266.83,
damping 0.05, pressure-only slosh damping); the undamped pair is 4.0832 / 7.3307. The
pendulum's 4.3648 / 18.035 rad/s are the undamped frequencies (the damped |lambda| agree to
the quoted digits); 4.3638 rad/s is a truly rigid liquid body (mass m_l at l - h/2 below
the pivot, inertia rho E b h (b^2 + h^2)/12 about its centroid).
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
import scipy.linalg
import scipy.signal

try:  # multi-threaded BLAS is many times slower on these small dense eigenproblems
    from threadpoolctl import threadpool_limits
except ImportError:  # pragma: no cover
    threadpool_limits = None

#: gravity of the paper's cases, m/s^2
G = 9.8


def _one_thread():
    if threadpool_limits is None:  # pragma: no cover
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api="blas")


# ----------------------------------------------------------------- the liquid model
@dataclass(frozen=True)
class EquivalentModel:
    """Equivalent mechanical model of the liquid (arrays over the dynamic odd modes).

    Attributes:
        b, h, E, rho, g: width, fill depth, out-of-plane depth, density, gravity.
        n: odd mode numbers kept as slosh masses.
        kappa: wavenumbers n pi / b.
        omega: slosh frequencies, rad/s.
        m_n, k_n: slosh masses (kg) and springs k_n = m_n omega_n^2 (N/m).
        d_n: depths of the slosh masses below O (m); H_n = h - d_n above the bottom.
        c_n: x_n = c_n e_n (slosh-mass displacement per modal surface amplitude).
        m_l: liquid mass.
        m_0, S_x, J_O: impulsive mass, first moment and pitch inertia about O, with the
            modes above n[-1] folded in (see the module docstring).
        m_0_exact, S_x_exact, J_O_exact: the series of PHYSICS.md 3 without folding.
        label: "exact" or "housner".
    """

    b: float
    h: float
    E: float
    rho: float
    g: float
    n: np.ndarray
    kappa: np.ndarray
    omega: np.ndarray
    m_n: np.ndarray
    k_n: np.ndarray
    d_n: np.ndarray
    c_n: np.ndarray
    m_l: float
    m_0: float
    S_x: float
    J_O: float
    m_0_exact: float
    S_x_exact: float
    J_O_exact: float
    label: str = "exact"

    @property
    def H_n(self) -> np.ndarray:
        """Heights of the slosh masses above the tank bottom, m."""
        return self.h - self.d_n

    @property
    def n_modes(self) -> int:
        return int(self.n.size)

    def mu(self, damping: float) -> float:
        """Modified Rayleigh coefficient mu = damping * 2 omega_1, 1/s (PHYSICS.md 4)."""
        return float(damping) * 2.0 * float(self.omega[0])


def _odd(count: int) -> np.ndarray:
    return 2 * np.arange(count) + 1


def equivalent_model(width: float, fill: float, depth: float, density: float = 1000.0,
                     g: float = G, n_modes: int = 40, n_series: int = 200000
                     ) -> EquivalentModel:
    """Exact linear equivalent mechanical model, the ``n_modes`` lowest odd modes dynamic.

    ``n_series`` odd terms are summed for m_0, S_x, J_O (tails below 1e-10 relative).
    """
    b, h, e_, rho = float(width), float(fill), float(depth), float(density)
    if min(b, h, e_, rho, g) <= 0 or n_modes < 1:
        raise ValueError("width, fill, depth, density, g must be > 0 and n_modes >= 1")
    n_all = _odd(max(int(n_series), int(n_modes)))
    k_all = n_all * math.pi / b
    big_t = np.tanh(k_all * h)
    t_half = np.tanh(0.5 * k_all * h)
    m_all = 8.0 * rho * e_ * b**2 * big_t / (n_all * math.pi) ** 3
    d_all = 2.0 * t_half / k_all
    m_l = rho * b * h * e_
    # sum the small terms first for round-off
    m_0 = m_l - float(np.sum(m_all[::-1]))
    s_x = rho * e_ * (b * h**2 / 2.0
                      - float(np.sum((16.0 * big_t * t_half / (b * k_all**4))[::-1])))
    j_o = rho * e_ * (b * h**3 / 3.0 - h * b**3 / 4.0
                      + float(np.sum((32.0 * big_t / (b * k_all**5))[::-1])))
    nd = int(n_modes)
    tail = slice(nd, None)
    m_tail = m_all[tail][::-1]
    d_tail = d_all[tail][::-1]
    n = n_all[:nd]
    k = k_all[:nd]
    omega = np.sqrt(g * k * big_t[:nd])
    s = np.sin(0.5 * math.pi * n).round()
    return EquivalentModel(
        b=b, h=h, E=e_, rho=rho, g=float(g), n=n, kappa=k, omega=omega,
        m_n=m_all[:nd], k_n=m_all[:nd] * omega**2, d_n=d_all[:nd],
        c_n=s * b * k / (4.0 * big_t[:nd]), m_l=m_l,
        m_0=m_0 + float(np.sum(m_tail)), S_x=s_x + float(np.sum(m_tail * d_tail)),
        J_O=j_o + float(np.sum(m_tail * d_tail**2)),
        m_0_exact=m_0, S_x_exact=s_x, J_O_exact=j_o, label="exact")


def housner_model(width: float, fill: float, depth: float, density: float = 1000.0,
                  g: float = G) -> EquivalentModel:
    """Housner's approximate two-mass model (sway only: its pitch terms are NaN).

    L = b/2: m_0 = m_l tanh(sqrt(3) L/h) / (sqrt(3) L/h),
    m_1 = m_l (1/3) sqrt(5/2) (L/h) tanh(sqrt(5/2) h/L),
    omega_1^2 = (g/L) sqrt(5/2) tanh(sqrt(5/2) h/L). Note m_0 + m_1 != m_l.
    """
    b, h, e_, rho = float(width), float(fill), float(depth), float(density)
    half = 0.5 * b
    m_l = rho * b * h * e_
    r3 = math.sqrt(3.0) * half / h
    r5 = math.sqrt(2.5)
    m_0 = m_l * math.tanh(r3) / r3
    m_1 = m_l * r5 * (half / h) * math.tanh(r5 * h / half) / 3.0
    w_1 = math.sqrt(g / half * r5 * math.tanh(r5 * h / half))
    nan = float("nan")
    return EquivalentModel(
        b=b, h=h, E=e_, rho=rho, g=float(g), n=np.array([1]),
        kappa=np.array([math.pi / b]), omega=np.array([w_1]), m_n=np.array([m_1]),
        k_n=np.array([m_1 * w_1**2]), d_n=np.array([nan]), c_n=np.array([nan]), m_l=m_l,
        m_0=m_0, S_x=nan, J_O=nan, m_0_exact=m_0, S_x_exact=nan, J_O_exact=nan,
        label="housner")


# ------------------------------------------------------------------ the structure
@dataclass(frozen=True)
class LinearStructure:
    """A linear(ised) structure and the tank's kinematics about q = 0 (module docstring).

    M, C, K: n x n structural mass, damping, stiffness (without the liquid).
    a, beta, c: tank-x displacement of O, tilt (formula, CCW) and tank-y displacement of O
        per unit q (length n each).
    Hy: Hessian of the world height of O with respect to q (n x n).
    names: coordinate names.
    out: None for a planar structure, else 3 x n: the motion out of the slosh plane per unit
        q, rows (displacement of O along the tank's out-of-plane axis, T's y; rotation about
        T's x; rotation about T's z), in which the liquid is carried as a rigid body (module
        docstring, "Out of the slosh plane").
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    a: np.ndarray
    beta: np.ndarray
    c: np.ndarray
    Hy: np.ndarray
    names: tuple[str, ...]
    out: np.ndarray | None = None


def _mat(x, n) -> np.ndarray:
    return np.asarray(x, float).reshape(n, n)


def linear_structure(M, C, K, a, beta, c=None, Hy=None, names=None, out=None
                     ) -> LinearStructure:
    """Builds a LinearStructure from array-likes (scalars allowed for one coordinate)."""
    a = np.atleast_1d(np.asarray(a, float))
    n = a.size
    return LinearStructure(
        M=_mat(M, n), C=_mat(C, n), K=_mat(K, n), a=a,
        beta=np.atleast_1d(np.asarray(beta, float)),
        c=np.zeros(n) if c is None else np.atleast_1d(np.asarray(c, float)),
        Hy=np.zeros((n, n)) if Hy is None else _mat(Hy, n),
        names=tuple(names) if names is not None else tuple(f"q{i}" for i in range(n)),
        out=None if out is None else np.asarray(out, float).reshape(3, n))


# ------------------------------------------------------------------ the coupled system
@dataclass(frozen=True)
class CoupledSystem:
    """Linear coupled system  M y'' + C y' + K y = 0,  y = (q, x_1, x_3, ...).

    The first ``n_q`` coordinates are the structure's, the rest the slosh-mass
    displacements along the tank x axis (m). ``liquid`` is None for a structure without
    liquid or with a rigid liquid (``rigid_liquid``).
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    n_q: int
    structure: LinearStructure
    liquid: EquivalentModel | None
    mu: float
    transmit_damping: bool
    names: tuple[str, ...] = field(default=())

    @property
    def n_dof(self) -> int:
        return int(self.M.shape[0])

    def state_matrix(self) -> np.ndarray:
        """A of z' = A z, z = (y, y'): the first-order form."""
        n = self.n_dof
        minv_k = np.linalg.solve(self.M, self.K)
        minv_c = np.linalg.solve(self.M, self.C)
        return np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_c]])


def couple(structure: LinearStructure, liquid: EquivalentModel | None, damping: float = 0.0,
           transmit_damping: bool = False) -> CoupledSystem:
    """Assembles M, C, K of the module docstring. ``damping``: the slosh damping ratio
    (fraction of mu_crit = 2 omega_1)."""
    s = structure
    nq = s.a.size
    if liquid is None:
        return CoupledSystem(M=s.M.copy(), C=s.C.copy(), K=s.K.copy(), n_q=nq, structure=s,
                             liquid=None, mu=0.0, transmit_damping=transmit_damping,
                             names=s.names)
    lq = liquid
    pitch = bool(np.any(s.beta != 0.0))
    if pitch and not (np.isfinite(lq.S_x) and np.isfinite(lq.J_O)):
        raise ValueError(f"the {lq.label} liquid model has no pitch terms; sway only")
    d = np.where(np.isfinite(lq.d_n), lq.d_n, 0.0)
    s_x = lq.S_x if pitch else 0.0
    j_o = lq.J_O if pitch else 0.0
    nm = lq.n_modes
    mu = lq.mu(damping)
    alpha = s.a[:, None] + s.beta[:, None] * d[None, :]      # nq x nm
    ab = np.outer(s.a, s.beta)
    m_qq = (s.M + lq.m_0 * np.outer(s.a, s.a) + s_x * (ab + ab.T)
            + j_o * np.outer(s.beta, s.beta) + lq.m_l * np.outer(s.c, s.c)
            + (alpha * lq.m_n[None, :]) @ alpha.T)
    k_qq = (s.K + lq.g * lq.m_l * s.Hy
            + lq.g * (s_x + float(np.sum(lq.m_n * d))) * np.outer(s.beta, s.beta))
    if s.out is not None:
        # out of the slosh plane the liquid is a rigid box: its centroid h/2 below O moves
        # along T's y with v_y + (h/2) omega_x; roll and yaw inertias about the centroid
        v_y, w_x, w_z = s.out
        d_c = 0.5 * lq.h
        lat = v_y + d_c * w_x
        m_qq = m_qq + lq.m_l * (np.outer(lat, lat)
                                + (lq.E ** 2 + lq.h ** 2) / 12.0 * np.outer(w_x, w_x)
                                + (lq.b ** 2 + lq.E ** 2) / 12.0 * np.outer(w_z, w_z))
        k_qq = k_qq + lq.g * lq.m_l * d_c * np.outer(w_x, w_x)   # a rolled box lifts its weight
    big_m = np.zeros((nq + nm, nq + nm))
    big_k = np.zeros_like(big_m)
    big_c = np.zeros_like(big_m)
    big_m[:nq, :nq] = m_qq
    big_m[:nq, nq:] = alpha * lq.m_n[None, :]
    big_m[nq:, :nq] = big_m[:nq, nq:].T
    big_m[nq:, nq:] = np.diag(lq.m_n)
    big_k[:nq, :nq] = k_qq
    big_k[:nq, nq:] = lq.g * np.outer(s.beta, lq.m_n)
    big_k[nq:, :nq] = big_k[:nq, nq:].T
    big_k[nq:, nq:] = np.diag(lq.k_n)
    big_c[:nq, :nq] = s.C
    big_c[nq:, nq:] = np.diag(mu * lq.m_n)
    if not transmit_damping:
        big_c[:nq, nq:] = mu * alpha * lq.m_n[None, :]
    names = s.names + tuple(f"x{k}" for k in lq.n)
    return CoupledSystem(M=big_m, C=big_c, K=big_k, n_q=nq, structure=s, liquid=lq, mu=mu,
                         transmit_damping=transmit_damping, names=names)


# ---------------------------------------------------------------- the paper's systems
def spring_cart(M: float = 356.0, K: float = 20000.0, C: float = 266.83, width: float = 1.0,
                fill: float = 0.5, depth: float = 1.0, density: float = 1000.0,
                damping: float = 0.05, g: float = G, n_modes: int = 40,
                transmit_damping: bool = False, model: str = "exact") -> CoupledSystem:
    """Fig. 6: the tank on a cart of mass M on a spring K and damper C; q = the slider
    (m, along world x = the tank x axis). ``model``: "exact" (equivalent mechanical model),
    "housner" (his two-mass approximation), "rigid" (liquid frozen as a rigid body), or
    "none" (no liquid)."""
    st = linear_structure(M, C, K, a=1.0, beta=0.0, names=("slider",))
    if model == "exact":
        return couple(st, equivalent_model(width, fill, depth, density, g, n_modes), damping,
                      transmit_damping)
    if model == "housner":
        return couple(st, housner_model(width, fill, depth, density, g), damping,
                      transmit_damping)
    m_l = density * width * fill * depth
    if model == "rigid":
        return couple(linear_structure(M + m_l, C, K, a=1.0, beta=0.0, names=("slider",)),
                      None)
    if model == "none":
        return couple(st, None)
    raise ValueError(f"model must be exact, housner, rigid or none, not {model!r}")


def pendulum(I: float = 0.4, M: float = 1.95, d: float = 0.4, C: float = 0.01,  # noqa: E741
             l: float = 0.543, width: float = 0.098, fill: float = 0.049,  # noqa: E741
             depth: float = 0.098, density: float = 1000.0, damping: float = 0.15,
             g: float = G, n_modes: int = 40, transmit_damping: bool = False,
             model: str = "exact") -> CoupledSystem:
    """The paper's pendulum (eqs. 47-49, PHYSICS.md 5) linearised about q = 0, q the pivot
    angle about +y (Pinocchio's, urdf/pendulum_tank.urdf: q > 0 swings the tank to -x).

    I: inertia about the pivot, M: mass, d: pivot to its centre of mass, C: viscous damping
    (N m s); l: pivot to the inside of the container bottom. Coulomb pin friction is not
    linear and is left out. ``model``: "exact", "rigid" (the liquid a rigid body: mass m_l at
    l - h/2, inertia rho E b h (b^2 + h^2)/12 about its centroid), or "none".
    """
    r_o = l - fill
    if model == "exact":
        st = linear_structure(I, C, M * g * d, a=-r_o, beta=-1.0, Hy=r_o, names=("pivot",))
        return couple(st, equivalent_model(width, fill, depth, density, g, n_modes), damping,
                      transmit_damping)
    m_l = density * width * fill * depth
    if model == "rigid":
        i_tot = (I + m_l * (l - 0.5 * fill) ** 2
                 + density * depth * width * fill * (width**2 + fill**2) / 12.0)
        k_tot = g * (M * d + m_l * (l - 0.5 * fill))
        return couple(linear_structure(i_tot, C, k_tot, a=-r_o, beta=-1.0, names=("pivot",)),
                      None)
    if model == "none":
        return couple(linear_structure(I, C, M * g * d, a=-r_o, beta=-1.0, names=("pivot",)),
                      None)
    raise ValueError(f"model must be exact, rigid or none, not {model!r}")


# ------------------------------------------------- structures read from a URDF (Pinocchio)
SLOSHPIN_NS = "https://sloshpin.dev/urdf"


@dataclass(frozen=True)
class UrdfTank:
    """A structure carrying a tank, read from the URDF file itself (not through sloshpin).

    model: ``pin.buildModelFromUrdf(urdf)`` (the structure and the tank's walls, no liquid),
        gravity along -z, with two frames added: "oracle_T" (the tank frame T: the link named
        by the ``<sloshpin:tank>`` element, offset by its xyz/rpy) and "oracle_O" (O, the
        centre of the still surface, ``fill`` above T's origin along T's z).
    frame_T, frame_O: their ids. width ... damping: the element's attributes (density
        defaults to 1000, damping to 0, as the README states).
    """

    urdf: str
    model: pin.Model
    frame_T: int
    frame_O: int
    width: float
    height: float
    depth: float
    fill: float
    density: float
    damping: float

    @property
    def mass(self) -> float:
        """The liquid's mass rho b h E, kg."""
        return self.density * self.width * self.fill * self.depth

    @property
    def joint_names(self) -> list[str]:
        m = self.model
        return [m.names[j] for j in range(1, m.njoints) if m.joints[j].nv > 0]

    def equivalent_model(self, g: float = G, n_modes: int = 40) -> EquivalentModel:
        return equivalent_model(self.width, self.fill, self.depth, self.density, g, n_modes)


def read_urdf_tank(urdf, g: float = G) -> UrdfTank:
    """Reads the structure with Pinocchio and the ``<sloshpin:tank>`` element with ElementTree.

    The tank frame is the element's link frame times (xyz, rpy) (URDF convention: fixed-axis
    roll, pitch, yaw).
    """
    import xml.etree.ElementTree as ET

    path = str(urdf)
    el = ET.parse(path).getroot().find(f"{{{SLOSHPIN_NS}}}tank")
    if el is None:
        raise ValueError(f"{path}: no <sloshpin:tank> element")

    def num(key, default=None):
        val = el.get(key)
        if val is None:
            if default is None:
                raise ValueError(f"{path}: <sloshpin:tank> needs {key}")
            return float(default)
        return float(val)

    def vec(key):
        return np.array([float(x) for x in el.get(key, "0 0 0").split()])

    model = pin.buildModelFromUrdf(path)
    model.gravity = pin.Motion(np.array([0.0, 0.0, -g]), np.zeros(3))
    link = model.frames[model.getFrameId(el.get("link"), pin.FrameType.BODY)]
    offset = pin.SE3(pin.rpy.rpyToMatrix(*vec("rpy")), vec("xyz"))
    fill = num("fill")
    place_t = link.placement * offset
    f_t = model.addFrame(pin.Frame("oracle_T", link.parentJoint, place_t,
                                   pin.FrameType.OP_FRAME), False)
    f_o = model.addFrame(pin.Frame("oracle_O", link.parentJoint,
                                   place_t * pin.SE3(np.eye(3), np.array([0.0, 0.0, fill])),
                                   pin.FrameType.OP_FRAME), False)
    return UrdfTank(urdf=path, model=model, frame_T=f_t, frame_O=f_o, width=num("width"),
                    height=num("height"), depth=num("depth"), fill=fill,
                    density=num("density", 1000.0), damping=num("damping", 0.0))


def rigid_liquid_model(ut: UrdfTank) -> pin.Model:
    """ut.model with the still liquid appended as a rigid box (b x E x h, centroid h/2 above
    T's origin) to the tank's joint (``appendBodyToJoint``)."""
    model = pin.Model(ut.model)
    frame = model.frames[ut.frame_T]
    b, e_, h, m = ut.width, ut.depth, ut.fill, ut.mass
    box = pin.Inertia(m, np.array([0.0, 0.0, 0.5 * h]),
                      m / 12.0 * np.diag([e_**2 + h**2, b**2 + h**2, b**2 + e_**2]))
    model.appendBodyToJoint(frame.parentJoint, box, frame.placement)
    return model


def mass_matrix(model: pin.Model, q) -> np.ndarray:
    """M(q) by ``pin.crba`` (upper triangle mirrored)."""
    m = np.array(pin.crba(model, model.createData(), np.asarray(q, float)))
    return np.triu(m) + np.triu(m, 1).T


def gravity_torque(model: pin.Model, q) -> np.ndarray:
    """The generalized gravity g(q) = dV/dq (``pin.computeGeneralizedGravity``)."""
    return np.array(pin.computeGeneralizedGravity(model, model.createData(),
                                                  np.asarray(q, float)))


def _symmetric_jacobian(gradient, q, step: float) -> np.ndarray:
    """d gradient / dq by central differences (q and v alike: revolute and prismatic
    joints), symmetrised: the Hessian of the function whose gradient is given. Truncation
    error ~ step^2 times the gradient's third derivative."""
    q = np.asarray(q, float)
    n = q.size
    hess = np.zeros((n, n))
    for i in range(n):
        dq = np.zeros(n)
        dq[i] = step
        hess[:, i] = (gradient(q + dq) - gradient(q - dq)) / (2 * step)
    return 0.5 * (hess + hess.T)


def gravity_hessian(model: pin.Model, q, step: float = 1e-6) -> np.ndarray:
    """The Hessian of the potential energy, d g / dq, from g(q) (``gravity_torque``)."""
    return _symmetric_jacobian(lambda x: gravity_torque(model, x), q, step)


def frame_jacobian(model: pin.Model, frame: int, q, ref=pin.LOCAL) -> np.ndarray:
    """The frame's 6 x n Jacobian (linear rows first) in ``ref``."""
    q = np.asarray(q, float)
    return np.array(pin.computeFrameJacobian(model, model.createData(), q, frame, ref)
                    ).reshape(6, model.nv)


def height_hessian(model: pin.Model, frame: int, q, step: float = 1e-6) -> np.ndarray:
    """The Hessian of the frame origin's world height, from the z row of its
    LOCAL_WORLD_ALIGNED Jacobian (the analytic gradient)."""
    return _symmetric_jacobian(
        lambda x: frame_jacobian(model, frame, x, pin.LOCAL_WORLD_ALIGNED)[2], q, step)


def urdf_structure(ut: UrdfTank, q0, K=None, C=None, step: float = 1e-6) -> LinearStructure:
    """The structure of ``ut`` linearised about q0, from Pinocchio only; coordinates q - q0.

    q0 must be an equilibrium with the still liquid (e.g. held there by a constant torque,
    ``gravity_torque(rigid_liquid_model(ut), q0)``), with T upright (its z axis vertical):
    the Lagrangian of the module docstring assumes it. Then

    - M = crba(q0) of the structure alone (the walls included, the liquid not: ``couple``
      adds it);
    - K = K (the joints' own springs, e.g. a servo's Kp) + the Hessian of the structure's
      potential energy (``gravity_hessian``: central differences of
      computeGeneralizedGravity); the liquid's weight is added by ``couple`` through Hy,
      beta and the out-of-plane roll row;
    - C = C (the joints' dampers);
    - from the LOCAL Jacobian J of T at q0 (rows v_x, v_y, v_z, w_x, w_y, w_z in T's axes),
      moved to O = T's origin + h z_T (v_O = v_T + w x h z_T): a = v_x + h w_y, beta = -w_y
      (the formulas' tilt is counter-clockwise seen along +y: theta = -theta_y),
      c = v_z; out = (v_y - h w_x, w_x, w_z);
    - Hy = ``height_hessian`` of O.
    """
    model = ut.model
    q0 = np.asarray(q0, float)
    n = model.nv
    data = model.createData()
    pin.framesForwardKinematics(model, data, q0)
    tilt = data.oMf[ut.frame_T].rotation[:, 2]
    if np.abs(tilt - [0.0, 0.0, 1.0]).max() > 1e-6:
        raise ValueError(f"T is not upright at q0 (its z axis is {tilt})")
    jac = frame_jacobian(model, ut.frame_T, q0, pin.LOCAL)
    h = ut.fill
    v_x, v_y, v_z, w_x, w_y, w_z = jac
    return linear_structure(
        M=mass_matrix(model, q0),
        C=np.zeros((n, n)) if C is None else C,
        K=(np.zeros((n, n)) if K is None else np.asarray(K, float))
        + gravity_hessian(model, q0, step),
        a=v_x + h * w_y, beta=-w_y, c=v_z, Hy=height_hessian(model, ut.frame_O, q0, step),
        names=ut.joint_names, out=np.vstack([v_y - h * w_x, w_x, w_z]))


# -------------------------------------------------------------------- frequencies
def natural_frequencies(system: CoupledSystem) -> np.ndarray:
    """Undamped natural frequencies (rad/s), ascending: sqrt(eig(K, M))."""
    with _one_thread():
        lam = scipy.linalg.eigh(system.K, system.M, eigvals_only=True)
    return np.sqrt(lam)


def damped_modes(system: CoupledSystem) -> tuple[np.ndarray, np.ndarray]:
    """(|lambda|, zeta) of the damped system's complex eigenvalue pairs, ascending |lambda|:
    |lambda| is the damped system's natural frequency (rad/s), zeta = -Re(lambda)/|lambda|.
    The damped (oscillation) frequency is |lambda| sqrt(1 - zeta^2)."""
    with _one_thread():
        lam = np.linalg.eigvals(system.state_matrix())
    lam = lam[lam.imag > 0.0]
    order = np.argsort(np.abs(lam))
    lam = lam[order]
    return np.abs(lam), -lam.real / np.abs(lam)


# ---------------------------------------------------------------- time response
@dataclass(frozen=True)
class Response:
    """q(t) and the slosh coordinates of a free response.

    t (T,); q, v (T x n_q): structure coordinates and velocities; x, xdot (T x N): slosh
    masses' displacements (m, along the tank x axis) and velocities; a (T x n_q): structure
    accelerations.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    x: np.ndarray
    xdot: np.ndarray
    system: CoupledSystem

    @property
    def e(self) -> np.ndarray:
        """Modal surface amplitudes e_n(t): eta = sum e_n sin(kappa_n x_formula)."""
        return modal_amplitudes(self.system, self.x)

    def elevation(self, x_from_left_wall) -> np.ndarray:
        """Linear elevation eta above the still level (m) at positions measured from the
        tank's left wall (T x P). sloshpin's xi = fill + eta."""
        return elevation(self.system, self.x, x_from_left_wall)

    def wall_elevation(self, side: str = "right") -> np.ndarray:
        """eta at the right (x = b) or left (x = 0) wall, (T,)."""
        if self.system.liquid is None:
            raise ValueError("no liquid in this system")
        b = self.system.liquid.b
        return self.elevation([b if side == "right" else 0.0])[:, 0]


def initial_state(system: CoupledSystem, q0, v0=None, surface: str = "flat") -> np.ndarray:
    """z(0) = (q0, x(0), v0, 0): the liquid at rest relative to the tank.

    surface: "flat" (x_n = 0: the surface flat in the tank) or "level" (horizontal in the
    world: eta = -theta0 x_formula, i.e. x_n = -g theta0 / omega_n^2, the slosh masses'
    static equilibrium at the initial tilt; the modes above N stay at 0).
    """
    nq, n = system.n_q, system.n_dof
    q0 = np.atleast_1d(np.asarray(q0, float))
    v0 = np.zeros(nq) if v0 is None else np.atleast_1d(np.asarray(v0, float))
    if q0.size != nq or v0.size != nq:
        raise ValueError(f"q0 and v0 need {nq} values")
    z = np.zeros(2 * n)
    z[:nq] = q0
    z[n:n + nq] = v0
    if system.liquid is not None:
        if surface == "level":
            theta0 = float(system.structure.beta @ q0)
            z[nq:n] = -system.liquid.g * theta0 / system.liquid.omega**2
        elif surface != "flat":
            raise ValueError(f"surface must be flat or level, not {surface!r}")
    return z


def initial_acceleration(system: CoupledSystem, q0, v0=None, surface: str = "flat"
                         ) -> np.ndarray:
    """q''(0) for the initial state of ``initial_state``."""
    z = initial_state(system, q0, v0, surface)
    return (system.state_matrix() @ z)[system.n_dof:system.n_dof + system.n_q]


def response(system: CoupledSystem, t, q0, v0=None, surface: str = "flat") -> Response:
    """Free response from ``initial_state`` by the eigen-solution of z' = A z (closed form).

    The eigenvector matrix is checked: its reconstruction of z(0) and of A must hold to
    1e-9 relative, else a ValueError (repeated eigenvalues); the imaginary part is dropped.
    """
    with _one_thread():
        return _response(system, np.asarray(t, float), q0, v0, surface)


def _response(system, t, q0, v0, surface):
    a_mat = system.state_matrix()
    z0 = initial_state(system, q0, v0, surface)
    lam, vec = np.linalg.eig(a_mat)
    coef = np.linalg.solve(vec, z0.astype(complex))
    scale = np.abs(vec).max(axis=0) * np.abs(coef)
    err_a = np.abs(a_mat @ vec - vec * lam[None, :]).max() / np.abs(lam).max()
    err_z = np.abs(vec @ coef - z0).max() / max(np.abs(z0).max(), 1e-300)
    if err_a > 1e-9 or err_z > 1e-9:
        raise ValueError(f"ill-conditioned eigen-solution ({err_a:.1e}, {err_z:.1e})")
    keep = scale > 1e-18 * scale.max()
    z = (np.exp(np.outer(t, lam[keep])) * coef[keep][None, :]) @ vec[:, keep].T
    zdot = z @ a_mat.T
    z, zdot = z.real, zdot.real
    n, nq = system.n_dof, system.n_q
    return Response(t=t, q=z[:, :nq], v=z[:, n:n + nq], a=zdot[:, n:n + nq],
                    x=z[:, nq:n], xdot=z[:, n + nq:], system=system)


# ---------------------------------------------------------------- liquid outputs
def modal_amplitudes(system: CoupledSystem, x) -> np.ndarray:
    """e_n = x_n / c_n (formula convention eta = sum e_n sin(kappa_n x_formula))."""
    return np.asarray(x, float) / system.liquid.c_n[None, :]


def elevation(system: CoupledSystem, x, x_from_left_wall) -> np.ndarray:
    """Linear elevation eta (m above the still level) for slosh coordinates x (T x N) at
    positions measured from the left wall (T x P). sloshpin's xi = fill + eta.

    The truncated series converges like n^-2 for a flat start at the walls (their e_n fall
    as n^-4 for a smooth start); a level start's missing high modes give about
    b / (pi^2 N) theta0 at the walls.
    """
    lq = system.liquid
    if lq is None or not np.all(np.isfinite(lq.c_n)):
        raise ValueError("no elevation for this liquid model")
    xf = np.atleast_1d(np.asarray(x_from_left_wall, float)) - 0.5 * lq.b
    return modal_amplitudes(system, np.atleast_2d(x)) @ np.sin(np.outer(lq.kappa, xf))


def liquid_loads(resp: Response) -> dict[str, np.ndarray]:
    """Linear loads of the liquid on the tank (PHYSICS.md 2 via the mechanical model).

    Returns F_x (N, along the tank x axis) and M_O (N m about O, counter-clockwise, formula
    convention), both without the static weight (F_y = -m_l g), and the same in sloshpin's
    tank frame: f_x = F_x and m_y = -M_O + h F_x (about +y at the tank origin, the bottom
    centre). They include the liquid weight's component along the tilted tank x axis.
    Spring-cart check: M q'' + C q' + K q = F_x.
    """
    sy = resp.system
    lq = sy.liquid
    s = sy.structure
    g = lq.g
    pitch = bool(np.any(s.beta != 0.0))
    # the moment of the impulsive part needs S_x under sway too (M_O = -S_x U' ...); only
    # Housner's model has no pitch terms (NaN), and then only sway is allowed
    if not (np.isfinite(lq.S_x) and np.isfinite(lq.J_O)):
        if pitch:
            raise ValueError("this liquid model has no pitch terms (Housner): sway only")
        s_x = j_o = 0.0
    else:
        s_x, j_o = lq.S_x, lq.J_O
    d = np.where(np.isfinite(lq.d_n), lq.d_n, 0.0)
    u_dd = resp.a @ s.a
    th = resp.q @ s.beta
    th_dd = resp.a @ s.beta
    eff = u_dd + g * th
    f_x = -lq.m_0 * eff - s_x * th_dd + resp.x @ lq.k_n
    m_o = -s_x * eff - j_o * th_dd + resp.x @ (lq.k_n * d - lq.m_n * g)
    return {"F_x": f_x, "M_O": m_o, "f_x": f_x, "m_y": -m_o + lq.h * f_x}


def _run_array(res, name: str) -> np.ndarray:
    """The run's q, v or qdd (T x n): an attribute of the result, else its ``extra`` dict."""
    val = getattr(res, name, None)
    if val is None:
        val = res.extra[name]
    return np.asarray(val, float)


def forced_wall_elevation(system, res, g: float = G, initial_tilt: float = 0.0):
    """Wall elevations of the linear modal equations (PHYSICS.md 2, as slosh-mass equations
    x_n'' + mu x_n' + omega_n^2 x_n = (g_T - a_O)_x + d_n alpha_y) driven by the run's own
    tank motion: a_O the classical acceleration of O (the still surface's centre), g_T the
    gravity, both in T. Inputs linear between samples (exact for that input).

    ``system``: where the kinematics and the tank come from, one of
      - a :class:`UrdfTank` (``read_urdf_tank``): the independent path, everything from the
        URDF file through Pinocchio and ElementTree;
      - a sloshpin ``System`` (``sloshpin.load``): then this function SHARES with sloshpin
        ``system.model`` (sloshpin's Pinocchio model of the URDF), ``system.tank_frame`` (the
        frame T sloshpin placed from the ``<sloshpin:tank>`` element), ``system.tank``
        (width, fill, depth) and ``system.liquid`` (density, damping). The modal equations,
        the frame O, the classical acceleration (Pinocchio) and the gravity are its own.
        tests/test_ur5_linear.py checks those shared parts against ``read_urdf_tank`` for
        the bundled URDFs (placements of T at random q, parameters).
    ``res``: the run; its t, q, v and qdd are the motion that drives the equations (they
    are sloshpin's output by design: this oracle checks the liquid given the tank's motion).
    ``initial_tilt``: the tank's tilt at t = 0 (rad, counter-clockwise about -y as the
    formulas take it) under a surface level in the world; 0 for a surface flat in T.
    Returns (t, elevation at the left and right walls, shape (T, 2)).
    """
    if isinstance(system, UrdfTank):
        model = pin.Model(system.model)
        o = system.frame_O
        width, fill, depth = system.width, system.fill, system.depth
        density, damping = system.density, system.damping
    else:                                    # a sloshpin System: the shared parts above
        tank, liquid = system.tank, system.liquid
        width, fill, depth = tank.width, tank.fill, tank.depth
        density, damping = liquid.density, liquid.damping
        model = pin.Model(system.model)
        f = system.model.frames[system.tank_frame]
        o = model.addFrame(pin.Frame("O", f.parentJoint, system.tank_frame,
                                     f.placement * pin.SE3(np.eye(3), np.array([0, 0, fill])),
                                     pin.FrameType.OP_FRAME), False)
    model.gravity = pin.Motion(np.array([0.0, 0.0, -g]), np.zeros(3))
    data = model.createData()
    # lsim needs equal steps: the run's last sample (at the end time) may be closer
    t = res.t
    m = 1 + int(np.flatnonzero(np.abs(np.diff(t) - (t[1] - t[0])) > 1e-9 * t[1]).min(
        initial=t.size - 1))
    t = t[:m]
    u = np.zeros((m, 2))
    run_q, run_v, run_a = (_run_array(res, key)[:m] for key in ("q", "v", "qdd"))
    for k, (q, v, a) in enumerate(zip(run_q, run_v, run_a, strict=True)):
        pin.forwardKinematics(model, data, q, v, a)
        pin.updateFramePlacements(model, data)
        acc = pin.getFrameClassicalAcceleration(model, data, o, pin.LOCAL)
        g_t = data.oMf[o].rotation.T @ np.array([0.0, 0.0, -g])
        u[k] = g_t[0] - acc.linear[0], acc.angular[1]
    lq = equivalent_model(width, fill, depth, density, g, n_modes=200)
    mu, n = lq.mu(damping), lq.n_modes
    a_mat = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-np.diag(lq.omega ** 2), -mu * np.eye(n)]])
    b_mat = np.vstack([np.zeros((n, 2)), np.column_stack([np.ones(n), lq.d_n])])
    walls = np.sin(np.outer(lq.kappa, [-0.5 * width, 0.5 * width])) / lq.c_n[:, None]
    c_mat = np.hstack([walls.T, np.zeros((2, n))])
    x0 = np.concatenate([-g * initial_tilt / lq.omega ** 2, np.zeros(n)])   # level start
    _, y, _ = scipy.signal.lsim((a_mat, b_mat, c_mat, np.zeros((2, 2))), u, t, X0=x0)
    return t, y
