"""afsmc: adaptive fuzzy sliding mode control of robot manipulators on Pinocchio.

The public API: load a robot, pick a scenario or build a controller, simulate, measure.
Plotting and visualization live in :mod:`afsmc.plotting` and are imported on demand.
"""

from afsmc.controllers import (
    AdaptiveFuzzySlidingModeControl,
    ComputedTorque,
    Controller,
    ControlOutput,
    FuzzySlidingModeControl,
    SlidingModeControl,
)
from afsmc.equivalent_control import equivalent_control, reference_acceleration
from afsmc.exceptions import (
    AfsmcError,
    InvalidParameterError,
    ModelLoadError,
    ResultFileError,
    SimulationDivergedError,
    UnknownNameError,
)
from afsmc.metrics import Metrics, compute_metrics
from afsmc.plant import Plant
from afsmc.reaching_law import FuzzyReachingLaw, normalization_from_inertia
from afsmc.result import SimulationResult
from afsmc.robot import PLANAR_GRAVITY, ModelMismatch, RobotModel, bundled_urdf
from afsmc.scenarios import SCENARIOS, Scenario, build_controller, build_plant, get_scenario, run_scenario
from afsmc.simulator import simulate
from afsmc.sliding_surface import PIDSlidingSurface, SurfaceGains
from afsmc.supervisor import GainSupervisor
from afsmc.trajectories import CallableTrajectory, CosineTrajectory, QuinticTrajectory, TanhPickPlace
from afsmc.uncertainty import Friction, PaperDisturbance

__version__ = "0.1.0"

__all__ = [
    "PLANAR_GRAVITY",
    "SCENARIOS",
    "AdaptiveFuzzySlidingModeControl",
    "AfsmcError",
    "CallableTrajectory",
    "ComputedTorque",
    "ControlOutput",
    "Controller",
    "CosineTrajectory",
    "Friction",
    "FuzzyReachingLaw",
    "FuzzySlidingModeControl",
    "GainSupervisor",
    "InvalidParameterError",
    "Metrics",
    "ModelLoadError",
    "ModelMismatch",
    "PIDSlidingSurface",
    "PaperDisturbance",
    "Plant",
    "QuinticTrajectory",
    "ResultFileError",
    "RobotModel",
    "Scenario",
    "SimulationDivergedError",
    "SimulationResult",
    "SlidingModeControl",
    "SurfaceGains",
    "TanhPickPlace",
    "UnknownNameError",
    "build_controller",
    "build_plant",
    "bundled_urdf",
    "compute_metrics",
    "equivalent_control",
    "get_scenario",
    "normalization_from_inertia",
    "reference_acceleration",
    "run_scenario",
    "simulate",
]
