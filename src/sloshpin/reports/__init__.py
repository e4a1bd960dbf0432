"""Reports for summary.json, computed after a run from its samples: the tank's motion
(planarity, tracking, a spring cart's constants) and the surface (slosh decay); and how far
a run is from a refined one (:func:`refinement_error`)."""

from .motion import planar_motion, spring_cart, tank_motion, tracking
from .refinement import refinement_error
from .surface import slosh_decay

__all__ = ["planar_motion", "refinement_error", "slosh_decay", "spring_cart", "tank_motion",
           "tracking"]
