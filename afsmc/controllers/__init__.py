"""Controllers: computed torque, SMC, FSMC and AFSMC behind one interface."""

from afsmc.controllers.afsmc import AdaptiveFuzzySlidingModeControl
from afsmc.controllers.computed_torque import ComputedTorque
from afsmc.controllers.controller import Controller, ControlOutput
from afsmc.controllers.fsmc import FuzzySlidingModeControl
from afsmc.controllers.smc import SlidingModeControl

__all__ = [
    "AdaptiveFuzzySlidingModeControl",
    "ComputedTorque",
    "ControlOutput",
    "Controller",
    "FuzzySlidingModeControl",
    "SlidingModeControl",
]
