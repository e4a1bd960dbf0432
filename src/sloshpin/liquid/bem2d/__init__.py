"""The paper's fully nonlinear 2D potential-flow liquid, solved by a boundary-element method:
mesh (the tank's boundary), bem (influence matrices, LU), surface (derivatives, smoothing),
model (the liquid protocol over them)."""

from .model import Bem2dLiquid, Discretisation, PlaneKinematics

__all__ = ["Bem2dLiquid", "Discretisation", "PlaneKinematics"]
