"""Tank and liquid parameters, validated at construction.

Tank frame T (DESIGN.md section 2): origin at the centre of the tank's bottom, x along the
width, z up, y along the depth (out of the 2D liquids' slosh plane). SI units throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from . import checks
from .errors import InputError
from .settings import LIQUID_MODELS, key


@dataclass(frozen=True)
class Tank:
    """Rigid rectangular tank (a box).

    Attributes:
        width: inner width b along the tank's x axis (the slosh direction), m.
        height: inner height up to the lid, m. The free surface must stay below it.
        depth: inner depth E along y (out of the slosh plane), m.
        fill: still-liquid depth h above the bottom, m; 0 < fill < height.
    """

    width: float = key(units="m", allowed="> 0; the inner width b along the tank's x axis "
                                          "(the slosh direction)")
    height: float = key(units="m", allowed="> 0; the inner height up to the lid")
    depth: float = key(units="m", allowed="> 0; the inner depth E along y (out of the slosh "
                                          "plane)")
    fill: float = key(units="m", allowed="0 < fill < height; the still-liquid depth h")

    def __post_init__(self) -> None:
        for name in ("width", "height", "depth", "fill"):
            object.__setattr__(self, name, checks.positive(f"tank.{name}", getattr(self, name),
                                                           "m"))
        if self.fill >= self.height:
            raise InputError(f"tank.fill must be in (0, tank.height = {self.height:g}) m, "
                             f"got {self.fill:g}")

    @property
    def area(self) -> float:
        """Liquid cross-section b h in the slosh plane, m^2."""
        return self.width * self.fill

    @property
    def volume(self) -> float:
        """Still-liquid volume b h E, m^3."""
        return self.width * self.fill * self.depth

    def wavenumber(self, n: int) -> float:
        """k_n = n pi / b of the n-th sloshing mode, 1/m."""
        return n * math.pi / self.width

    def natural_frequency(self, n: int = 1, gravity: float = 9.81) -> float:
        """Linear sloshing frequency omega_n = sqrt(g k_n tanh(k_n h)), rad/s."""
        k = self.wavenumber(n)
        return math.sqrt(gravity * k * math.tanh(k * self.fill))


@dataclass(frozen=True)
class Liquid:
    """Liquid properties, and the model that represents it.

    Attributes:
        density: rho, kg/m^3.
        damping: modified Rayleigh damping as a fraction of mu_crit = 2 omega_1, i.e. the
            first mode's damping ratio (PHYSICS.md section 4); 0 <= damping <= 1.
        model: the liquid model: "bem2d" (nonlinear potential flow in T's x-z plane),
            "frozen" (carried as a rigid body at its still shape) or "none" (no liquid).
    """

    density: float = key(1000.0, units="kg/m^3", allowed="> 0")
    damping: float = key(0.0, units="-", allowed="0 to 1; the first sloshing mode's damping "
                                                 "ratio: mu = damping * 2 omega_1")
    model: str = key("bem2d", units="-", allowed=(
        '"bem2d": nonlinear potential flow (BEM) in the tank\'s x-z plane; "frozen": the '
        'liquid carried as a rigid body at its still shape; "none": no liquid (to see what '
        'the sloshing changes)'))

    def __post_init__(self) -> None:
        object.__setattr__(self, "density",
                           checks.positive("liquid.density", self.density, "kg/m^3"))
        object.__setattr__(self, "damping",
                           checks.number("liquid.damping", self.damping, 0.0, 1.0))
        checks.choice("liquid.model", self.model, LIQUID_MODELS)

    def rayleigh_coefficient(self, tank: Tank, gravity: float = 9.81) -> float:
        """mu = damping * 2 omega_1 of ``tank``, 1/s."""
        return self.damping * 2.0 * tank.natural_frequency(1, gravity)

    def mass(self, tank: Tank) -> float:
        """Liquid mass rho b h E, kg."""
        return self.density * tank.volume
