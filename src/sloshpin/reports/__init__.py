"""Reports for summary.json, computed after a run from its samples: the tank's motion
(planarity, tracking, a spring cart's constants) and the surface (slosh decay)."""

from .motion import planar_motion, spring_cart, tank_motion, tracking
from .surface import slosh_decay

__all__ = ["planar_motion", "slosh_decay", "spring_cart", "tank_motion", "tracking"]
