"""Controllers: computed torque, SMC, FSMC and AFSMC behind one interface."""

from afsmc.control.controllers.afsmc import AdaptiveFuzzySlidingModeControl
from afsmc.control.controllers.computed_torque import ComputedTorque
from afsmc.control.controllers.controller import Controller, ControlOutput
from afsmc.control.controllers.fsmc import FuzzySlidingModeControl
from afsmc.control.controllers.smc import SlidingModeControl

__all__ = [
    "AdaptiveFuzzySlidingModeControl",
    "ComputedTorque",
    "ControlOutput",
    "Controller",
    "FuzzySlidingModeControl",
    "SlidingModeControl",
]
