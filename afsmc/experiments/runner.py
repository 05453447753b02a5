"""Turn a scenario into a run: the controller by name, the uncertain plant, the initial state."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers import (
    AdaptiveFuzzySlidingModeControl,
    ComputedTorque,
    Controller,
    FuzzySlidingModeControl,
    SlidingModeControl,
)
from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.control.sliding_surface import SurfaceGains
from afsmc.control.supervisor import GainSupervisor
from afsmc.core.exceptions import UnknownNameError
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint, positive_float, steps_per_period
from afsmc.design.normalization import normalization_from_inertia
from afsmc.design.paper import get_scenario
from afsmc.design.scenario import START_RULES, Scenario
from afsmc.fuzzy import supervisor
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.fitted_motion import check_within_limits
from afsmc.model.provenance import INFO_KEY, robot_record
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, sample
from afsmc.simulation.plants import plant_class
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import Integrator, OnDivergence, simulate

#: Controllers the scenarios can build, in the paper's order.
CONTROLLERS = ("ctc", "smc", "fsmc", "afsmc")
#: The three controllers the paper compares.
COMPARED = ("smc", "fsmc", "afsmc")


def initial_state(scenario: Scenario, robot: RobotModel, trajectory: Trajectory) -> Vector:
    """q(0) for the scenario's start rule (the robot starts at rest)."""
    if scenario.start == "home":
        return np.array(robot.home, dtype=float)
    if scenario.start == "on-trajectory":
        return np.array(trajectory(0.0)[0], dtype=float)
    raise UnknownNameError("start", scenario.start, START_RULES)


def build_controller(
    name: str, scenario: Scenario, robot: RobotModel, control_dt: float, trajectory: Trajectory | None = None
) -> Controller:
    """A controller of the scenario, by name (ctc, smc, fsmc, afsmc), on the nominal model.

    FSMC and AFSMC get the same surface, reaching law and normalization; only K_f differs.
    """
    if name not in CONTROLLERS:
        raise UnknownNameError("controller", name, CONTROLLERS)
    n = robot.nv
    trajectory = trajectory or scenario.trajectory(robot)
    gains = SurfaceGains.create(scenario.kp, scenario.ki, scenario.kd, n)
    per_joint("k_r", scenario.k_r, n)  # checked for every controller: a wrong length is a mistake
    per_joint("k_f", scenario.k_f, n)
    common = {"rate_filter_time": scenario.rate_filter_time}
    if name == "ctc":
        return ComputedTorque(robot, trajectory, gains, **common)
    if name == "smc":
        return SlidingModeControl(robot, trajectory, gains, scenario.k_r, **common)
    reaching = fuzzy_reaching_law(scenario, robot, control_dt, trajectory)
    if name == "fsmc":
        return FuzzySlidingModeControl(robot, trajectory, gains, reaching, scenario.k_f, **common)
    gain_supervisor = GainSupervisor(supervisor(scenario.error_range, *scenario.kf_range))
    return AdaptiveFuzzySlidingModeControl(robot, trajectory, gains, reaching, gain_supervisor, **common)


def fuzzy_reaching_law(
    scenario: Scenario, robot: RobotModel, control_dt: float, trajectory: Trajectory
) -> FuzzyReachingLaw:
    """The reaching law shared by FSMC and AFSMC, normalized for the largest gain of either."""
    times = np.linspace(0.0, scenario.duration, 201)
    configurations = [*list(sample(trajectory, times)[0]), initial_state(scenario, robot, trajectory)]
    surface_scale, rate_scale = normalization_from_inertia(
        robot,
        configurations,
        scenario.kd,
        max(float(np.max(scenario.k_f)), scenario.kf_range[1]),
        control_dt,
        scenario.loop_gain,
        scenario.rate_loop_gain,
    )
    return FuzzyReachingLaw(surface_scale, rate_scale, robot.nv)


def build_plant(
    scenario: Scenario, robot: RobotModel, plant_model: RobotModel | None = None, backend: str = "pinocchio"
) -> Plant:
    """The scenario's uncertain plant around the nominal model (or on ``plant_model``).

    ``backend`` is the physics engine: ``"pinocchio"`` or ``"mujoco"`` (see :mod:`afsmc.simulation.plants`).
    """
    return plant_class(backend)(
        robot,
        friction=scenario.friction,
        disturbance=scenario.disturbance,
        mismatch=scenario.mismatch,
        torque_limits=scenario.torque_limits,
        model=plant_model,
    )


def run_scenario(
    scenario: Scenario | str,
    controller: str,
    robot: RobotModel | None = None,
    dt: float = 1e-4,
    control_dt: float | None = None,
    duration: float | None = None,
    integrator: Integrator = "euler",
    on_divergence: OnDivergence = "return",
    q0: ArrayLike | None = None,
    plant_model: RobotModel | None = None,
    plant_backend: str = "pinocchio",
    digital_loop: DigitalLoop | None = None,
) -> SimulationResult:
    """Simulate one controller on one scenario; the planar arm unless ``robot`` is given.

    Args:
        scenario: A :class:`Scenario` or the name of a paper scenario.
        controller: ``ctc``, ``smc``, ``fsmc`` or ``afsmc``.
        robot: The nominal model (the controller's); the plant perturbs it per the scenario.
        dt: Physics step [s].
        control_dt: Control period [s]; ``None`` means every physics step.
        duration: Simulated time [s]; ``None`` keeps the scenario's.
        integrator: ``"euler"``, ``"rk4"`` or ``"native"`` (the MuJoCo plant's own step).
        on_divergence: ``"return"`` (default here) or ``"raise"``.
        q0: Initial configuration [rad]; ``None`` applies the scenario's start rule.
        plant_model: The plant's own model, e.g. from a perturbed URDF file; ``None``
            perturbs ``robot`` in memory by the scenario's mismatch.
        plant_backend: Physics engine of the plant: ``"pinocchio"`` or ``"mujoco"``.
        digital_loop: Noise, quantization, delay and velocity estimation between plant and
            controller; ``None`` is the ideal loop.
    """
    scenario = get_scenario(scenario) if isinstance(scenario, str) else scenario
    if duration is not None:
        scenario = scenario.with_changes(duration=duration)
    robot = robot or RobotModel.planar_arm()
    dt = positive_float("dt", dt)
    control_dt = dt if control_dt is None else positive_float("control_dt", control_dt)
    steps_per_period(control_dt, dt)
    positive_float("duration", scenario.duration)
    trajectory = scenario.trajectory(robot)
    check_within_limits(trajectory, robot, scenario.duration)
    ctrl = build_controller(controller, scenario, robot, control_dt, trajectory)
    return simulate(
        ctrl,
        build_plant(scenario, robot, plant_model, plant_backend),
        initial_state(scenario, robot, trajectory) if q0 is None else q0,
        scenario.duration,
        dt=dt,
        control_dt=control_dt,
        integrator=integrator,
        on_divergence=on_divergence,
        info={"scenario": scenario.name, INFO_KEY: robot_record(robot)},
        digital_loop=digital_loop,
    )
