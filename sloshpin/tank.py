"""Tank and liquid parameters, validated at construction.

Tank frame T (DESIGN.md section 2): origin at the centre of the tank's bottom, x along the
width, z up, y out of the slosh plane (the depth). SI units throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


class InputError(ValueError):
    """Bad user input: the message names the key and the allowed range."""


def check_positive(key: str, value: float) -> float:
    """Return ``value`` as a float if it is finite and > 0, else raise :class:`InputError`."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{key} must be a number > 0, got {value!r}") from None
    if not math.isfinite(v) or v <= 0.0:
        raise InputError(f"{key} must be a finite number > 0, got {value!r}")
    return v


def check_range(key: str, value: float, lo: float, hi: float, *, lo_open: bool = False) -> float:
    """Return ``value`` as a float if it lies in [lo, hi] ((lo, hi] if ``lo_open``)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{key} must be a number in [{lo}, {hi}], got {value!r}") from None
    bad = not math.isfinite(v) or v > hi or (v <= lo if lo_open else v < lo)
    if bad:
        left = "(" if lo_open else "["
        raise InputError(f"{key} must be in {left}{lo}, {hi}], got {value!r}")
    return v


@dataclass(frozen=True)
class Tank:
    """Rigid rectangular tank.

    Attributes:
        width: inner width b along the tank's x axis (the slosh direction), m.
        height: inner height up to the lid, m. The free surface must stay below it.
        depth: inner depth E along y (out of the slosh plane), m.
        fill: still-liquid depth h above the bottom, m; 0 < fill < height.
    """

    width: float
    height: float
    depth: float
    fill: float

    def __post_init__(self) -> None:
        for key in ("width", "height", "depth", "fill"):
            object.__setattr__(self, key, check_positive(f"tank.{key}", getattr(self, key)))
        if self.fill >= self.height:
            raise InputError(
                f"tank.fill must be in (0, tank.height = {self.height}) m, got {self.fill}"
            )

    @property
    def area(self) -> float:
        """Liquid cross-section b h in the slosh plane, m^2."""
        return self.width * self.fill

    def wavenumber(self, n: int) -> float:
        """k_n = n pi / b of the n-th sloshing mode, 1/m."""
        return n * math.pi / self.width

    def natural_frequency(self, n: int = 1, gravity: float = 9.81) -> float:
        """Linear sloshing frequency omega_n = sqrt(g k_n tanh(k_n h)), rad/s."""
        k = self.wavenumber(n)
        return math.sqrt(gravity * k * math.tanh(k * self.fill))


@dataclass(frozen=True)
class Liquid:
    """Liquid properties.

    Attributes:
        density: rho, kg/m^3.
        damping: modified Rayleigh damping as a fraction of mu_crit = 2 omega_1, i.e. the
            first mode's damping ratio (PHYSICS.md section 4); 0 <= damping <= 1.
    """

    density: float = 1000.0
    damping: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "density", check_positive("liquid.density", self.density))
        object.__setattr__(self, "damping", check_range("liquid.damping", self.damping, 0.0, 1.0))

    def rayleigh_coefficient(self, tank: Tank, gravity: float = 9.81) -> float:
        """mu = damping * 2 omega_1 of ``tank``, 1/s."""
        return self.damping * 2.0 * tank.natural_frequency(1, gravity)

    def mass(self, tank: Tank) -> float:
        """Liquid mass rho b h E, kg."""
        return self.density * tank.area * tank.depth
