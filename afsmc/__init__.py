"""afsmc: adaptive fuzzy sliding mode control of robot manipulators on Pinocchio.

The public API: load a robot, pick a scenario or build a controller, simulate, measure.
Plotting and visualization live in :mod:`afsmc.analysis.plotting` and are imported on demand.
"""

from afsmc.analysis.metrics import Metrics, at_log_rate, compute_metrics
from afsmc.control.controllers import (
    AdaptiveFuzzySlidingModeControl,
    BoundaryLayerSlidingModeControl,
    ComputedTorque,
    Controller,
    ControlOutput,
    FuzzySlidingModeControl,
    ObserverSlidingModeControl,
    SlidingModeControl,
    SuperTwistingControl,
    Tracking,
)
from afsmc.control.equivalent_control import equivalent_control, reference_acceleration
from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.control.sliding_surface import PIDSlidingSurface, SurfaceGains
from afsmc.control.supervisor import GainSupervisor
from afsmc.core.exceptions import (
    AfsmcError,
    InvalidParameterError,
    MissingDependencyError,
    ModelLoadError,
    ResultFileError,
    SimulationDivergedError,
    UnknownNameError,
)
from afsmc.design.certificate import Certificate, certify
from afsmc.design.normalization import normalization_from_inertia
from afsmc.design.paper import SCENARIOS, get_scenario
from afsmc.design.scenario import Scenario
from afsmc.design.sizing import Design, design
from afsmc.design.targets import DesignTargets
from afsmc.experiments.runner import CONTROLLERS, build_controller, build_plant, run_scenario
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.fitted_motion import (
    AroundHome,
    check_within_limits,
    cosine_around_home,
    pick_place_around_home,
)
from afsmc.model.grasp import Grasp
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.perturbed_urdf import perturbed_model_file, write_perturbed_urdf
from afsmc.model.registry import load_robot, robot_names
from afsmc.model.robot import PLANAR_GRAVITY, RobotModel, bundled_urdf
from afsmc.model.trajectories import CallableTrajectory, CosineTrajectory, QuinticTrajectory, TanhPickPlace
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.simulation.outcome import TrackingCheck
from afsmc.simulation.plants import PinocchioPlant, Plant, plant_class
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import simulate

__version__ = "0.1.0"

__all__ = [
    "CONTROLLERS",
    "PLANAR_GRAVITY",
    "SCENARIOS",
    "AdaptiveFuzzySlidingModeControl",
    "AfsmcError",
    "AroundHome",
    "BoundaryLayerSlidingModeControl",
    "CallableTrajectory",
    "Certificate",
    "ComputedTorque",
    "ControlOutput",
    "Controller",
    "CosineTrajectory",
    "Design",
    "DesignTargets",
    "DigitalLoop",
    "Friction",
    "FuzzyReachingLaw",
    "FuzzySlidingModeControl",
    "GainSupervisor",
    "Grasp",
    "InvalidParameterError",
    "Metrics",
    "MissingDependencyError",
    "ModelLoadError",
    "ModelMismatch",
    "ObserverSlidingModeControl",
    "PIDSlidingSurface",
    "PaperDisturbance",
    "PinocchioPlant",
    "Plant",
    "QuinticTrajectory",
    "ResultFileError",
    "RobotModel",
    "Scenario",
    "SimulationDivergedError",
    "SimulationResult",
    "SlidingModeControl",
    "SuperTwistingControl",
    "SurfaceGains",
    "TanhPickPlace",
    "Tracking",
    "TrackingCheck",
    "UnknownNameError",
    "at_log_rate",
    "build_controller",
    "build_plant",
    "bundled_urdf",
    "certify",
    "check_within_limits",
    "compute_metrics",
    "cosine_around_home",
    "design",
    "equivalent_control",
    "get_scenario",
    "load_robot",
    "normalization_from_inertia",
    "perturbed_model_file",
    "pick_place_around_home",
    "plant_class",
    "reference_acceleration",
    "robot_names",
    "run_scenario",
    "simulate",
    "write_perturbed_urdf",
]
