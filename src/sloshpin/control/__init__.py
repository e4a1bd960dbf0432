"""Joint torques (controllers), the references they follow (references), and a controller's
model of the structure with the liquid as a rigid payload (payload)."""

from .controllers import (
    CallableTorque,
    ComputedTorque,
    ConstantTorque,
    Controller,
    JointPD,
    NoTorque,
)
from .payload import payload_model
from .references import Hold, MinimumJerk, Waypoint, minimum_jerk_profile

__all__ = ["CallableTorque", "ComputedTorque", "ConstantTorque", "Controller", "Hold",
           "JointPD", "MinimumJerk", "NoTorque", "Waypoint", "minimum_jerk_profile",
           "payload_model"]
