"""Linear potential theory of sloshing in a 2D rectangular tank: the test oracle.

An implementation of PHYSICS.md sections 1-3 that shares no code with ``sloshpin`` (only
numpy/scipy). It is what the validation tests hold the nonlinear BEM model against.

Two coordinate systems appear here; every function says which one it uses.

* PHYSICS.md ("formula") coordinates: x from the tank's centre line, y up from the still
  surface, the tilt theta counter-clockwise (right wall up), loads of the liquid on the
  container, moment M_O about O (the still-surface centre), counter-clockwise positive.
* sloshpin's tank frame: origin at the centre of the bottom, z up, pitch theta_code about +y
  (right-handed with y out of the slosh plane: a positive theta_code turns the x axis towards
  -z, the right wall goes down), moment m_y about the tank origin, about +y
  (m_y = z f_x - x f_z).

The conversions (first order in the motion) are

    theta = -theta_code,                      theta'' = -alpha_code,
    U'_O  = a_x + h alpha_code                (x-acceleration of O, h above the origin),
    F_x   = f_x,                              F_y = f_z,
    m_y   = -M_O + h F_x                      (moment about +y, transported from O to the origin).

Surface elevations are eta(x) = sum_n e_n sin(k_n x) with n odd (formula x); sloshpin's
"mode n" surface cos(n pi (x_code + b/2)/b) equals -s_n sin(k_n x), s_n = sin(n pi / 2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


# --------------------------------------------------------------------------- modes
def wavenumbers(b: float, modes) -> np.ndarray:
    """k_n = n pi / b."""
    return np.asarray(modes, float) * math.pi / b


def omega(b: float, h: float, modes, g: float) -> np.ndarray:
    """omega_n = sqrt(g k_n tanh(k_n h)), rad/s (PHYSICS.md section 1)."""
    k = wavenumbers(b, modes)
    return np.sqrt(g * k * np.tanh(k * h))


def odd_modes(n_max: int) -> np.ndarray:
    """1, 3, 5, ... <= n_max: the antisymmetric modes that sway and pitch excite."""
    return np.arange(1, n_max + 1, 2)


@dataclass(frozen=True)
class Coefficients:
    """Per-mode coefficients of PHYSICS.md section 2 for odd modes n (arrays over n)."""

    n: np.ndarray
    k: np.ndarray
    omega: np.ndarray
    s: np.ndarray   # sin(n pi / 2)
    t: np.ndarray   # tanh(k h / 2)
    T: np.ndarray   # tanh(k h)
    X: np.ndarray   # 4 s / (b k^2): sway forcing
    P: np.ndarray   # 8 s t / (b k^3): pitch-acceleration forcing
    Fe: np.ndarray  # F_x = ... + sum Fe_n e_n  (per unit rho E)
    Me: np.ndarray  # M_O = ... + sum Me_n e_n  (per unit rho E)


def coefficients(b: float, h: float, g: float, n_max: int = 401) -> Coefficients:
    """Modal coefficients for the odd modes up to ``n_max``."""
    n = odd_modes(n_max)
    k = wavenumbers(b, n)
    s = np.sin(0.5 * math.pi * n).round()
    t = np.tanh(0.5 * k * h)
    big_t = np.tanh(k * h)
    return Coefficients(
        n=n, k=k, omega=np.sqrt(g * k * big_t), s=s, t=t, T=big_t,
        X=4.0 * s / (b * k**2), P=8.0 * s * t / (b * k**3),
        Fe=2.0 * g * s * big_t / k, Me=2.0 * g * s * (2.0 * big_t * t - 1.0) / k**2)


# --------------------------------------------------------------- mechanical model
@dataclass(frozen=True)
class MechanicalModel:
    """Equivalent mechanical model (PHYSICS.md section 3), kg, kg m, kg m^2, m."""

    m_l: float
    m_n: np.ndarray      # sloshing masses, odd n
    m_0: float           # impulsive mass
    H_n: np.ndarray      # heights of the sloshing masses above the bottom
    S_x: float           # impulsive first moment about O
    J_O: float           # impulsive pitch inertia about O


def mechanical_model(b: float, h: float, depth: float, rho: float,
                     n_max: int = 100001) -> MechanicalModel:
    """Masses, heights and the impulsive S_x, J_O about O (series summed to ``n_max``).

    The series terms fall as n^-3 (m_n), n^-4 (S_x) and n^-5 (J_O); the tails beyond
    n_max = 100001 are below 1e-10 relative.
    """
    n = odd_modes(n_max)
    k = wavenumbers(b, n)
    big_t = np.tanh(k * h)
    t = np.tanh(0.5 * k * h)
    m_l = rho * b * h * depth
    m_n = 8.0 * rho * depth * b**2 * big_t / (n * math.pi) ** 3
    m_0 = m_l - float(m_n.sum())
    h_n = h - (2.0 / k) * t
    s_x = rho * depth * (b * h**2 / 2.0 - float(np.sum(16.0 * big_t * t / (b * k**4))))
    j_o = rho * depth * (b * h**3 / 3.0 - h * b**3 / 4.0 + float(np.sum(32.0 * big_t / (b * k**5))))
    return MechanicalModel(m_l=m_l, m_n=m_n, m_0=m_0, H_n=h_n, S_x=s_x, J_O=j_o)


def added_mass_about_O(b: float, h: float, depth: float, rho: float) -> np.ndarray:
    """A of PHYSICS.md section 3: (F_x, F_y, M_O) = -A (U', V', theta''), formula frame."""
    mm = mechanical_model(b, h, depth, rho)
    return np.array([[mm.m_0, 0.0, mm.S_x], [0.0, mm.m_l, 0.0], [mm.S_x, 0.0, mm.J_O]])


def added_mass_tank_origin(b: float, h: float, depth: float, rho: float) -> np.ndarray:
    """A in sloshpin's convention: (f_x, f_z, m_y) = -A (a_x, a_z, alpha_code).

    With (U', V', theta'') = Tm (a_x, a_z, alpha_code), Tm = [[1, 0, h], [0, 1, 0], [0, 0, -1]],
    and (f_x, f_z, m_y) = Tm^T (F_x, F_y, M_O) (m_y = -M_O + h F_x), A_code = Tm^T A_O Tm:

        [[m_0, 0, m_0 h - S_x], [0, m_l, 0], [m_0 h - S_x, 0, J_O - 2 h S_x + m_0 h^2]].
    """
    tm = np.array([[1.0, 0.0, h], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
    return tm.T @ added_mass_about_O(b, h, depth, rho) @ tm


def impulsive_moments_by_series(b: float, h: float, n_max: int = 4001) -> tuple[float, float]:
    """(S_x, J_O) per unit rho E, from the explicit impulsive pressure fields.

    A check on the closed forms above, derived separately: at rest with a flat surface,
    psi = dPhi/dt is harmonic with psi = 0 on y = 0 and dpsi/dn = (accel).n on the walls.
    For unit U': psi = x - sum X_n sin(k x) C(y), C = cosh(k (y + h)) / cosh(k h).
    For unit theta'' (CCW): psi = -x y + Psi2 + Psi3 with
    Psi2 = -2 sum X_n sin(k x) cosh(k y) / (k sinh(k h)) (bottom condition) and
    Psi3 = +2 sum X_n sin(k x) C(y) / (k sinh(k h)) (psi = 0 on the surface).
    The moment about O (CCW) is M_O = rho E [int y dpsi_side dy + int x psi(x, -h) dx] per unit
    acceleration (p = -rho psi), dpsi_side = psi(b/2, y) - psi(-b/2, y); the results are
    -S_x (unit U') and -J_O (unit theta''). Integrals along the walls by Gauss-Legendre.
    """
    n = odd_modes(n_max)
    k = wavenumbers(b, n)
    s = np.sin(0.5 * math.pi * n).round()
    x_n = 4.0 * s / (b * k**2)
    yq, wq = np.polynomial.legendre.leggauss(200)
    y = -0.5 * h * (1.0 - yq)  # in (-h, 0)
    wy = 0.5 * h * wq
    xq = 0.5 * b * yq
    wx = 0.5 * b * wq

    def c_of(yy):
        # cosh(k (y + h)) / cosh(k h), overflow-safe
        return np.exp(-k[:, None] * (-yy[None, :])) * (1 + np.exp(-2 * k[:, None] * (yy + h)))\
            / (1 + np.exp(-2 * k[:, None] * h))

    def ch_over_sh(yy):
        # cosh(k y) / sinh(k h)
        return np.exp(k[:, None] * (np.abs(yy)[None, :] - h)) * (
            1 + np.exp(-2 * k[:, None] * np.abs(yy)[None, :])) / (1 - np.exp(-2 * k[:, None] * h))

    # unit U'
    d_side = b - 2.0 * (x_n * s) @ c_of(y)
    sech = 2.0 * np.exp(-k * h) / (1.0 + np.exp(-2.0 * k * h))
    bottom = xq - np.sin(np.outer(xq, k)) @ (x_n * sech)
    m_u = float(wy @ (y * d_side) + wx @ (xq * bottom))
    # unit theta''
    inv_ksh = 1.0 / (k * np.sinh(np.minimum(k * h, 700.0)))
    d_side = (-b * y - 4.0 * (x_n * s / k) @ ch_over_sh(y)
              + 4.0 * (x_n * s * inv_ksh) @ c_of(y))
    coth = 1.0 / np.tanh(k * h)
    bottom = (xq * h - np.sin(np.outer(xq, k)) @ (2.0 * x_n * coth / k)
              + np.sin(np.outer(xq, k)) @ (2.0 * x_n * inv_ksh * sech))
    m_t = float(wy @ (y * d_side) + wx @ (xq * bottom))
    return -m_u, -m_t


# ------------------------------------------------------------------ forced response
def harmonic_modal_response(c: np.ndarray, omega_n: np.ndarray, mu: float, big_omega: float,
                            t: np.ndarray, e_dot0=0.0):
    """Solution of e'' + mu e' + omega_n^2 e = c sin(Omega t), e(0) = 0, e'(0) = e_dot0.

    Exact (particular plus homogeneous), vectorised over modes: returns (e, e_dot), each of
    shape (len(t), len(c)).
    """
    t = np.asarray(t, float)[:, None]
    c = np.asarray(c, float)[None, :]
    w = np.asarray(omega_n, float)[None, :]
    z = c / (w**2 - big_omega**2 + 1j * mu * big_omega)  # e_p = Im(z exp(i Omega t))
    e_p = np.imag(z * np.exp(1j * big_omega * t))
    ed_p = np.imag(1j * big_omega * z * np.exp(1j * big_omega * t))
    e_p0 = np.imag(z)
    ed_p0 = np.real(big_omega * z)
    wd = np.sqrt(w**2 - 0.25 * mu**2)
    c1 = -e_p0
    c2 = (np.asarray(e_dot0, float)[None] - ed_p0 + 0.5 * mu * c1) / wd
    env = np.exp(-0.5 * mu * t)
    cs, sn = np.cos(wd * t), np.sin(wd * t)
    e_h = env * (c1 * cs + c2 * sn)
    ed_h = env * (-0.5 * mu * (c1 * cs + c2 * sn) + wd * (-c1 * sn + c2 * cs))
    return e_p + e_h, ed_p + ed_h


@dataclass(frozen=True)
class LinearResponse:
    """Linear response to a prescribed harmonic motion, in sloshpin's tank frame.

    Attributes:
        t: times, s.
        coef: the modal coefficients.
        e: modal amplitudes e_n(t) (formula convention), shape (len(t), modes).
        f_x, m_y: load of the liquid on the tank along the tank x axis (N) and its moment
            about the tank origin about +y (N m), without the hydrostatic weight (zero for
            f_x, zero for m_y at rest).
        F_x, M_O: the same in the formula convention.
    """

    t: np.ndarray
    coef: Coefficients
    e: np.ndarray
    f_x: np.ndarray
    m_y: np.ndarray
    F_x: np.ndarray
    M_O: np.ndarray
    b: float
    h: float

    def elevation(self, x_from_left_wall) -> np.ndarray:
        """eta at the given positions (m from the left wall), shape (len(t), len(x))."""
        xf = np.atleast_1d(np.asarray(x_from_left_wall, float)) - 0.5 * self.b
        return self.e @ np.sin(np.outer(self.coef.k, xf))


def prescribed_harmonic(b: float, h: float, depth: float, rho: float, g: float,
                        damping: float, axis: str, amplitude: float, period: float,
                        t: np.ndarray, n_max: int = 401,
                        velocity: str = "with-tank") -> LinearResponse:
    """Linear response to sloshpin's ``sway`` or ``pitch`` (about the tank origin).

    Motion q(t) = amplitude sin(2 pi t / period) in sloshpin's convention: sway moves the tank
    origin along world x (m); pitch rotates the tank about its origin, theta_code = q (rad).
    Initial condition: flat surface (e_n = 0); ``velocity`` "with-tank": no motion relative
    to the tank (e_n' = 0); "rest": the liquid at absolute rest (Phi = 0 on the surface) while
    the tank already moves with U_O = the x-velocity of O and theta' (CCW). With
    Phi = U_O x + theta' Psi + sum a_n sin(k x) C(y), Psi = -x y + Psi2 (see
    ``impulsive_moments_by_series``), Phi(x, 0) = 0 gives a_n = X_n (2 theta' / (k sinh(k h))
    - U_O), and e_n' = k T a_n - 2 theta' X_n (the relative vertical velocity of the surface).
    Damping: modified Rayleigh, mu = damping * 2 omega_1, the same for every mode.
    """
    cf = coefficients(b, h, g, n_max)
    w = 2.0 * math.pi / period
    mu = damping * 2.0 * cf.omega[0]
    t = np.asarray(t, float)
    sn = np.sin(w * t)
    # (U'_O + g theta) = ga sin(w t), theta'' = ta sin(w t), formula convention
    if axis == "sway":
        ga, ta = -amplitude * w**2, 0.0
    elif axis == "pitch":
        alpha = -amplitude * w**2          # alpha_code / sin
        ga = h * alpha - g * amplitude     # a_x = 0 at the tank origin; theta = -theta_code
        ta = -alpha
    else:
        raise ValueError(axis)
    c = -(cf.omega**2 / g) * (ga * cf.X + ta * cf.P)
    if velocity == "with-tank":
        e_dot0 = np.zeros(cf.n.size)
    elif velocity == "rest":
        rate = amplitude * w  # d/dt of the motion at t = 0
        u_o, th_dot = (rate, 0.0) if axis == "sway" else (h * rate, -rate)
        inv_ksh = 1.0 / (cf.k * np.sinh(np.minimum(cf.k * h, 700.0)))
        a_n = cf.X * (2.0 * th_dot * inv_ksh - u_o)
        e_dot0 = cf.k * cf.T * a_n - 2.0 * th_dot * cf.X
    else:
        raise ValueError(velocity)
    e, _ = harmonic_modal_response(c, cf.omega, mu, w, t, e_dot0)
    mm = mechanical_model(b, h, depth, rho)
    rho_e = rho * depth
    big_f = -mm.m_0 * ga * sn - mm.S_x * ta * sn + rho_e * e @ cf.Fe
    big_m = -mm.S_x * ga * sn - mm.J_O * ta * sn + rho_e * e @ cf.Me
    return LinearResponse(t=t, coef=cf, e=e, f_x=big_f, m_y=-big_m + h * big_f, F_x=big_f,
                          M_O=big_m, b=b, h=h)


# ------------------------------------------------------------------ signal analysis
def modal_amplitude(surface_x, elevation, fill, width, n):
    """Projection of xi - fill onto sloshpin's mode n, cos(n pi x / b) (x from the left wall).

    Trapezoid quadrature over the nodes; shape (T,). For a pure mode-n surface this is its
    amplitude at the left wall.
    """
    x = np.asarray(surface_x, float)
    shape = np.cos(n * math.pi * x / width)
    w = np.zeros(x.size)
    dx = np.diff(x)
    w[:-1] += 0.5 * dx
    w[1:] += 0.5 * dx
    return (np.asarray(elevation) - fill) @ (w * shape) / (w @ shape**2)


def zero_crossings(t, a):
    """Times where the sampled signal a(t) crosses zero, from its cubic-spline interpolant."""
    from scipy.interpolate import CubicSpline

    return CubicSpline(t, a).roots(extrapolate=False)


def period_from_crossings(t, a):
    """Period of an oscillation from a least-squares line through its zero crossings."""
    tz = zero_crossings(t, a)
    k = np.arange(tz.size)
    return 2.0 * np.polyfit(k, tz, 1)[0], tz
