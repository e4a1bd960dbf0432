"""Liquid models behind one protocol (:mod:`.base`): "bem2d" (:mod:`.bem2d`), and "frozen" and
"none" (:mod:`.rigid`). :func:`make_liquid` builds the one a :class:`~sloshpin.params.Liquid`
names. Nothing in this package knows Pinocchio, meshcat or files."""

from __future__ import annotations

from ..params import Liquid, Tank
from ..settings import Simulation
from .base import Evaluation, LiquidModel, Report, TankKinematics
from .bem2d import Bem2dLiquid, Discretisation
from .rigid import FrozenLiquid, NoLiquid


def make_liquid(tank: Tank, liquid: Liquid, simulation: Simulation | None = None
                ) -> LiquidModel:
    """The model ``liquid.model`` for ``tank``, at the resolution of ``simulation``."""
    sim = simulation or Simulation()
    if liquid.model == "bem2d":
        return Bem2dLiquid(tank, liquid, sim.gravity, Discretisation(elements=sim.elements),
                           max_slope=sim.max_slope)
    if liquid.model == "frozen":
        return FrozenLiquid(tank, liquid, sim.gravity)
    if liquid.model == "none":
        return NoLiquid(tank, liquid, sim.gravity)
    raise AssertionError(f"Liquid validated its model, got {liquid.model!r}")  # unreachable


__all__ = ["Bem2dLiquid", "Discretisation", "Evaluation", "FrozenLiquid", "LiquidModel",
           "NoLiquid", "Report", "TankKinematics", "make_liquid"]
