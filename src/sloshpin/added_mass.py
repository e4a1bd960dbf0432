"""The impulsive added-mass matrix of the liquid, from the BEM (minus the first stage's H)."""

from __future__ import annotations

import numpy as np

from .liquid.base import TankKinematics
from .liquid.bem2d import Bem2dLiquid, Discretisation
from .params import Liquid, Tank
from .settings import Initial


def impulsive_added_mass(tank: Tank, liquid: Liquid, elements: int = 40) -> np.ndarray:
    """In-plane added-mass matrix A of the liquid at rest with a flat surface, shape (3, 3).

    The liquid's wrench on the tank is -A @ (a_x, a_z, alpha_y) plus terms independent of the
    acceleration, with (a_x, a_z) the acceleration of the tank origin (centre of the bottom,
    m/s^2) and alpha_y the angular acceleration about the tank's y axis (rad/s^2); A is in
    kg, kg m and kg m^2 and is taken about the tank origin. A = -H of the BEM's first stage;
    linear theory gives it exactly (PHYSICS.md section 3): A_xx = m_0, A_zz = m_l.

    Args:
        tank, liquid: parameters (the damping and the model do not enter).
        elements: free-surface elements of the BEM (walls and bottom at the same spacing).
    """
    model = Bem2dLiquid(tank, liquid, 9.81, Discretisation(elements=elements))
    kin = TankKinematics.at_rest(9.81)
    h = model.wrench_affine(model.state0(Initial(), kin), kin)[1]
    ip = [0, 2, 4]
    return -h[np.ix_(ip, ip)]
