"""Controllers on one interface: computed torque, SMC (relay, boundary layer, super-twisting,
disturbance observer), FSMC, AFSMC."""

from afsmc.control.controllers.afsmc import AdaptiveFuzzySlidingModeControl
from afsmc.control.controllers.boundary_layer_smc import BoundaryLayerSlidingModeControl
from afsmc.control.controllers.computed_torque import ComputedTorque
from afsmc.control.controllers.controller import Controller, ControlOutput, Tracking
from afsmc.control.controllers.fsmc import FuzzySlidingModeControl
from afsmc.control.controllers.observer_smc import ObserverSlidingModeControl
from afsmc.control.controllers.smc import SlidingModeControl
from afsmc.control.controllers.super_twisting import SuperTwistingControl

__all__ = [
    "AdaptiveFuzzySlidingModeControl",
    "BoundaryLayerSlidingModeControl",
    "ComputedTorque",
    "ControlOutput",
    "Controller",
    "FuzzySlidingModeControl",
    "ObserverSlidingModeControl",
    "SlidingModeControl",
    "SuperTwistingControl",
    "Tracking",
]
