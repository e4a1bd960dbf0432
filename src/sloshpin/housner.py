"""Housner's approximate two-mass model of a tank on a spring-mounted cart (for comparison).

Housner (1957, 1963), with L = b/2 (PHYSICS.md section 3): an impulsive mass m_0 moving with
the tank and one sloshing mass m_1 on a spring k_1 = m_1 omega_1^2,

    m_0 = m_l tanh(sqrt(3) L/h) / (sqrt(3) L/h),
    m_1 = m_l (1/3) sqrt(5/2) (L/h) tanh(sqrt(5/2) h/L),
    omega_1^2 = (g/L) sqrt(5/2) tanh(sqrt(5/2) h/L).

It differs from exact linear theory by a few per cent (m_0 more); the paper compares its
Fig. 6 with it. Coupled to a cart of mass M on a spring K and damper C, with the modified
Rayleigh damping mu acting on the sloshing mass's motion relative to the tank and, like the
BEM's, not transmitted to the tank (only the pressure acts on it):

    (M + m_0) x'' = -K x - C x' + k_1 (y - x),    m_1 y'' = -k_1 (y - x) - m_1 mu (y' - x').
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from .params import Liquid, Tank


@dataclass(frozen=True)
class HousnerModel:
    """Impulsive mass m0 (kg), sloshing mass m1 (kg) and its frequency omega1 (rad/s)."""

    m0: float
    m1: float
    omega1: float

    @classmethod
    def of(cls, tank: Tank, liquid: Liquid, gravity: float = 9.81) -> HousnerModel:
        ml = liquid.mass(tank)
        half, h = 0.5 * tank.width, tank.fill
        a = math.sqrt(3.0) * half / h
        c = math.sqrt(2.5)
        m0 = ml * math.tanh(a) / a
        m1 = ml / 3.0 * c * (half / h) * math.tanh(c * h / half)
        w1 = math.sqrt(gravity / half * c * math.tanh(c * h / half))
        return cls(m0, m1, w1)


def spring_cart_response(model: HousnerModel, mass: float, stiffness: float, damping: float,
                         mu: float, q0: float, t: np.ndarray, v0: float = 0.0) -> np.ndarray:
    """Cart position x(t) (m) of Housner's model on a cart, released at x = q0 with the
    sloshing mass at rest relative to the tank; ``t`` (s), shape (T,), from 0."""
    k1 = model.m1 * model.omega1 ** 2
    m_c = mass + model.m0
    # state (x, y, x', y')
    a = np.zeros((4, 4))
    a[0, 2] = a[1, 3] = 1.0
    a[2, 0] = -(stiffness + k1) / m_c
    a[2, 1] = k1 / m_c
    a[2, 2] = -damping / m_c
    a[3, 0] = k1 / model.m1
    a[3, 1] = -k1 / model.m1
    a[3, 2] = mu
    a[3, 3] = -mu
    z0 = np.array([q0, q0, v0, v0])
    t = np.asarray(t, float)
    dt = np.diff(t, prepend=t[0])
    out = np.empty(t.size)
    z = z0
    for i, h in enumerate(dt):
        z = expm(a * h) @ z if h > 0 else z
        out[i] = z[0]
    return out
