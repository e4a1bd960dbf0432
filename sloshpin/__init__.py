"""sloshpin: liquid sloshing in containers carried by robots and structures.

The liquid is 2D fully nonlinear potential flow solved by a boundary-element method
(Ortiz & Barhorst, "Modeling Fluid-Structure Interaction"). SI units throughout; the tank
frame has its origin at the centre of the tank's bottom, x along the width, z up.
"""

from .added_mass import impulsive_added_mass
from .control import (
    CallableTorque,
    ComputedTorque,
    ConstantTorque,
    Controller,
    Hold,
    JointPD,
    MinimumJerk,
    NoTorque,
    Waypoint,
    payload_model,
)
from .liquid.model import Discretisation, Kinematics, PotentialFlowLiquid
from .motion import Harmonic, Motion, MotionSum, Still, TableMotion, heave, pitch, sway
from .result import Result
from .scenario import Scenario, load_scenario, run
from .simulate import Breakdown, Initial, Output, Simulation, run_coupled, run_prescribed
from .structure import JointElements, System, load
from .tank import InputError, Liquid, Tank

__version__ = "0.1.0"

__all__ = [
    "Breakdown", "Discretisation", "Harmonic", "Initial", "InputError", "Kinematics", "Liquid",
    "Motion", "MotionSum", "Output", "PotentialFlowLiquid", "Result", "Simulation", "Still",
    "TableMotion", "Tank", "heave", "impulsive_added_mass", "pitch", "run_prescribed", "sway",
    "Scenario", "load_scenario", "run", "load", "System", "JointElements", "run_coupled",
    "Controller", "NoTorque", "ConstantTorque", "CallableTorque", "JointPD",
    "ComputedTorque", "MinimumJerk", "Waypoint", "Hold", "payload_model",
]
