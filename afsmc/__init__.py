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
from afsmc.digital_loop import DigitalLoop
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
from afsmc.motion import AroundHome, check_within_limits, cosine_around_home, pick_place_around_home
from afsmc.plant import Plant
from afsmc.reaching_law import FuzzyReachingLaw, normalization_from_inertia
from afsmc.result import SimulationResult
from afsmc.robot import PLANAR_GRAVITY, ModelMismatch, RobotModel, bundled_urdf
from afsmc.robots import load_robot, robot_names
from afsmc.scenarios import SCENARIOS, Scenario, build_controller, build_plant, get_scenario, run_scenario
from afsmc.simulator import simulate
from afsmc.sliding_surface import PIDSlidingSurface, SurfaceGains
from afsmc.supervisor import GainSupervisor
from afsmc.trajectories import CallableTrajectory, CosineTrajectory, QuinticTrajectory, TanhPickPlace
from afsmc.uncertainty import Friction, PaperDisturbance
from afsmc.urdf_io import perturbed_model_file, write_perturbed_urdf

__version__ = "0.1.0"

__all__ = [
    "PLANAR_GRAVITY",
    "SCENARIOS",
    "AdaptiveFuzzySlidingModeControl",
    "AfsmcError",
    "AroundHome",
    "CallableTrajectory",
    "ComputedTorque",
    "ControlOutput",
    "Controller",
    "CosineTrajectory",
    "DigitalLoop",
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
    "check_within_limits",
    "compute_metrics",
    "cosine_around_home",
    "equivalent_control",
    "get_scenario",
    "load_robot",
    "normalization_from_inertia",
    "perturbed_model_file",
    "pick_place_around_home",
    "reference_acceleration",
    "robot_names",
    "run_scenario",
    "simulate",
    "write_perturbed_urdf",
]
