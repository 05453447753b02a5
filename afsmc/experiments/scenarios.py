"""The paper's two test cases as data, and the builders that turn a scenario into a run."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers import (
    AdaptiveFuzzySlidingModeControl,
    ComputedTorque,
    Controller,
    FuzzySlidingModeControl,
    SlidingModeControl,
)
from afsmc.control.reaching_law import FuzzyReachingLaw, normalization_from_inertia
from afsmc.control.sliding_surface import SurfaceGains
from afsmc.control.supervisor import GainSupervisor
from afsmc.core.exceptions import UnknownNameError
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint, positive_float, steps_per_period
from afsmc.fuzzy import supervisor
from afsmc.model.fitted_motion import check_within_limits, cosine_around_home, pick_place_around_home
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.provenance import INFO_KEY, robot_record
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, sample
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.simulation.digital_loop import DigitalLoop
from afsmc.simulation.plants import make_plant
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import Integrator, OnDivergence, simulate

#: Controllers the scenarios can build, in the paper's order.
CONTROLLERS = ("ctc", "smc", "fsmc", "afsmc")
#: The three controllers the paper compares.
COMPARED = ("smc", "fsmc", "afsmc")


@dataclass(frozen=True)
class PaperTable:
    """A results table of the paper: IAE and ITAE per joint for each controller."""

    iae: dict[str, tuple[float, ...]]
    itae: dict[str, tuple[float, ...]]


@dataclass(frozen=True)
class Scenario:
    """Everything that defines one of the paper's test cases.

    Attributes:
        name: Scenario name.
        duration: Simulated time [s].
        trajectory: Factory ``robot -> Trajectory``: the motion around the robot's home.
        kp, ki, kd: PID sliding-surface gains, scalar or one per joint.
        k_r: SMC switching gain [N·m], scalar or one per joint.
        k_f: FSMC output gain [N·m], scalar or one per joint.
        kf_range: AFSMC supervisor output range [N·m].
        error_range: Half-width of the supervisor's input universes [rad, rad/s].
        start: ``"on-trajectory"`` starts at q_d(0) at rest; ``"home"`` at the robot's home
            configuration at rest (q = 0 for the planar arm).
        loop_gain, rate_loop_gain: Targets of :func:`normalization_from_inertia`.
        rate_filter_time: Time constant of the ṡ estimate [s].
        friction: Joint friction of the plant; ``None`` for none.
        disturbance: Torque disturbance of the plant; ``None`` for none.
        mismatch: Plant parameters relative to the controller's model (eq. 4).
        torque_limits: Saturate the plant's torque at the URDF's effort limits.
        paper: The paper's table for this scenario.
    """

    name: str
    duration: float
    trajectory: Callable[[RobotModel], Trajectory]
    kp: float | tuple[float, ...]
    ki: float | tuple[float, ...]
    kd: float | tuple[float, ...]
    k_r: float | tuple[float, ...]
    k_f: float | tuple[float, ...]
    kf_range: tuple[float, float] = (4000.0, 7500.0)
    error_range: float = 0.01
    start: str = "on-trajectory"
    loop_gain: float = 1.0
    rate_loop_gain: float = 0.25
    rate_filter_time: float = 2e-3
    friction: Friction | None = Friction()
    disturbance: PaperDisturbance | None = PaperDisturbance()
    mismatch: ModelMismatch = ModelMismatch()
    torque_limits: bool = False
    paper: PaperTable | None = field(default=None, compare=False)

    def with_changes(self, **changes: object) -> Scenario:
        """A copy with some fields replaced."""
        return replace(self, **changes)  # type: ignore[arg-type]


SCENARIOS: dict[str, Scenario] = {
    "tracking": Scenario(
        name="tracking",
        duration=4.0,
        trajectory=cosine_around_home,
        kp=300.0,
        ki=250.0,
        kd=20.0,
        k_r=15000.0,
        k_f=5000.0,
        start="on-trajectory",
        paper=PaperTable(
            iae={"smc": (3.92, 3.62, 5.01), "fsmc": (0.54, 0.54, 0.54), "afsmc": (0.17, 0.16, 0.17)},
            itae={"smc": (16.81, 11.41, 17.4), "fsmc": (2.51, 2.52, 2.52), "afsmc": (0.76, 0.74, 0.75)},
        ),
    ),
    "pick-place": Scenario(
        name="pick-place",
        duration=12.0,
        trajectory=pick_place_around_home,
        kp=20.0,
        ki=15.0,
        kd=5.0,
        k_r=20000.0,
        k_f=5500.0,
        start="home",
        paper=PaperTable(
            iae={
                "smc": (1395.7, 1194.0, 1336.7),
                "fsmc": (723.8, 725.8, 728.6),
                "afsmc": (446.6, 452.3, 461.4),
            },
            itae={
                "smc": (3235.9, 1829.9, 2293.0),
                "fsmc": (508.8, 531.9, 552.2),
                "afsmc": (298.7, 360.3, 420.8),
            },
        ),
    ),
}


def get_scenario(name: str) -> Scenario:
    """A paper scenario by name."""
    try:
        return SCENARIOS[name]
    except KeyError:
        raise UnknownNameError("scenario", name, list(SCENARIOS)) from None


def initial_state(scenario: Scenario, robot: RobotModel, trajectory: Trajectory) -> Vector:
    """q(0) for the scenario's start rule (the robot starts at rest)."""
    if scenario.start == "home":
        return np.array(robot.home, dtype=float)
    if scenario.start == "on-trajectory":
        return np.array(trajectory(0.0)[0], dtype=float)
    raise UnknownNameError("start", scenario.start, ("on-trajectory", "home"))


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
    return make_plant(
        backend,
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
