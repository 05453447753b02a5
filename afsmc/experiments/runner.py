"""Turn a scenario into a run: design it, build the controller by name and the plant, simulate.

Controllers are reached by name through :data:`CONTROLLER_BUILDERS`, a table from name to
a function of the :class:`~afsmc.design.sizing.Design`; adding a controller is one class in
``afsmc/control/controllers/`` and one entry here.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

from numpy.typing import ArrayLike

from afsmc.control.controllers import (
    AdaptiveFuzzySlidingModeControl,
    BoundaryLayerSlidingModeControl,
    ComputedTorque,
    Controller,
    FuzzySlidingModeControl,
    ObserverSlidingModeControl,
    SlidingModeControl,
    SuperTwistingControl,
)
from afsmc.core.exceptions import UnknownNameError
from afsmc.core.validation import instance, per_joint, positive_float, step_count, steps_per_period
from afsmc.design.disturbance_observer import observer_design
from afsmc.design.paper import get_scenario
from afsmc.design.scenario import Scenario
from afsmc.design.sizing import Design, design
from afsmc.design.super_twisting import super_twisting_gains
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.fitted_motion import check_within_limits
from afsmc.model.provenance import INFO_KEY, robot_record
from afsmc.model.robot import RobotModel
from afsmc.simulation.plants import plant_class
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import Engine, Integrator, OnDivergence, simulate
from afsmc.simulation.watch import RunWatch


def _super_twisting(plan: Design) -> Controller:
    gains = super_twisting_gains(plan)
    return SuperTwistingControl(plan.tracking(), gains.root_gain, gains.integral_gain)


def _observer_smc(plan: Design) -> Controller:
    o = observer_design(plan)
    return ObserverSlidingModeControl(
        plan.tracking(), plan.k_r, plan.boundary_layer, o.coefficient, o.bandwidth
    )


#: Every controller by name: how it is built from a design.
CONTROLLER_BUILDERS: dict[str, Callable[[Design], Controller]] = {
    "ctc": lambda d: ComputedTorque(d.tracking(), d.ctc.rate),
    "smc": lambda d: SlidingModeControl(d.tracking(), d.k_r),
    "smc-bl": lambda d: BoundaryLayerSlidingModeControl(d.tracking(), d.k_r, d.boundary_layer),
    "fsmc": lambda d: FuzzySlidingModeControl(d.tracking(), d.reaching_law(), d.k_f),
    "afsmc": lambda d: AdaptiveFuzzySlidingModeControl(d.tracking(), d.reaching_law(), d.supervisor()),
    "smc-sta": _super_twisting,
    "smc-dob": _observer_smc,
}
#: Controllers the scenarios can build.
CONTROLLERS = tuple(CONTROLLER_BUILDERS)
#: The three controllers the paper compares.
COMPARED = ("smc", "fsmc", "afsmc")


def build_controller(name: str, plan: Design) -> Controller:
    """The controller ``name`` of a design (see :data:`CONTROLLERS`), on the nominal model."""
    if name not in CONTROLLER_BUILDERS:
        raise UnknownNameError("controller", name, CONTROLLERS)
    return CONTROLLER_BUILDERS[name](plan)


def build_plant(
    scenario: Scenario, plan: Design, plant_model: RobotModel | None = None, backend: str = "pinocchio"
) -> Plant:
    """The uncertain plant of a design: its friction, disturbance and saturation, the scenario's mismatch
    and grasp.

    ``plant_model`` is the plant's own model (e.g. a perturbed URDF file); ``None`` perturbs
    the nominal model in memory by the scenario's mismatch. ``backend`` is the physics
    engine: ``"pinocchio"`` or ``"mujoco"`` (see :mod:`afsmc.simulation.plants`).
    """
    return plant_class(backend)(
        plan.robot,
        friction=plan.friction,
        disturbance=plan.disturbance,
        mismatch=scenario.mismatch,
        torque_limits=plan.torque_limits,
        actuators=scenario.actuators,
        model=plant_model,
        grasp=scenario.grasp,
    )


def design_record(plan: Design) -> dict[str, object]:
    """What a result records of its design: the mode and the scales that set the controllers."""
    return {
        "design": plan.mode,
        "supervisor_scale": plan.supervisor_scale,
        "supervisor": plan.supervisor_rules,
        "bandwidth": plan.bandwidth.tolist(),
        "loop_gain": plan.loop_gain,
        "loop_bandwidth": plan.loop_bandwidth.tolist(),
        "torque_limits": plan.torque_limits,
        "effort_limit": plan.effort.tolist(),
        "warnings": list(plan.warnings),
    }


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
    q0_offset: ArrayLike | None = None,
    plant_model: RobotModel | None = None,
    plant_backend: str = "pinocchio",
    digital_loop: DigitalLoop | None = None,
    engine: Engine = "fast",
    watch: RunWatch | None = None,
    controller_library: str | Path | None = None,
) -> SimulationResult:
    """Design and simulate one controller on one scenario; the planar arm unless ``robot`` is given.

    Args:
        scenario: A :class:`Scenario` or the name of a paper scenario.
        controller: One of :data:`CONTROLLERS`.
        robot: The nominal model (the controller's); the plant perturbs it per the scenario.
        dt: Physics step [s].
        control_dt: Control period [s]; ``None`` means every physics step.
        duration: Simulated time [s]; ``None`` keeps the scenario's.
        integrator: ``"euler"``, ``"rk4"`` or ``"native"`` (the MuJoCo plant's own step).
        on_divergence: ``"return"`` (default here) or ``"raise"``.
        q0: Initial configuration [rad]; ``None`` applies the scenario's start rule.
        q0_offset: Offset of q(0) from the start rule, per degree of freedom [rad]
            (ignored when ``q0`` is given).
        plant_model: The plant's own model, e.g. from a perturbed URDF file; ``None``
            perturbs ``robot`` in memory by the scenario's mismatch.
        plant_backend: Physics engine of the plant: ``"pinocchio"`` or ``"mujoco"``.
        digital_loop: Noise, quantization, delay and velocity estimation between plant and
            controller; ``None`` is the ideal loop. The design is sized for it.
        engine: ``"fast"`` (compiled, falling back to the reference for what it does not
            cover) or ``"reference"``: the same numbers (see :func:`afsmc.simulate`).
        watch: Filled in as the run goes, for a progress display (see :class:`RunWatch`).
        controller_library: A folder written by ``afsmc export`` for this run's design: its
            C library is the controller (:func:`afsmc.export.library_controller`; it runs on
            the reference engine).
    """
    run = prepare_run(
        scenario,
        controller,
        robot,
        dt,
        control_dt,
        duration,
        q0,
        q0_offset,
        plant_model,
        plant_backend,
        digital_loop,
    )
    chosen, loop, info = run.controller, run.digital_loop, run.info
    if controller_library is not None:
        from afsmc.export import library_controller  # numba (the kernels' numbers) only when asked

        chosen, loop = library_controller(
            controller_library, chosen, run.q0, loop, run.control_dt, run.plant.torque_limit
        )
        info = {**info, "controller_library": str(controller_library)}
    return simulate(
        chosen,
        run.plant,
        run.q0,
        run.duration,
        dt=dt,
        control_dt=run.control_dt,
        integrator=integrator,
        on_divergence=on_divergence,
        info=info,
        digital_loop=loop,
        engine=engine,
        watch=watch,
    )


#: Designs a run and checks its motion: (robot, scenario, control period [s], loop) -> design.
Designer = Callable[[RobotModel, Scenario, float, DigitalLoop | None], Design]


def checked_design(
    robot: RobotModel, scenario: Scenario, control_dt: float, digital_loop: DigitalLoop | None
) -> Design:
    """The scenario's design on the robot, its motion checked against the joint limits.

    Raises:
        InvalidParameterError: See :func:`~afsmc.design.sizing.design` and
            :func:`~afsmc.model.fitted_motion.check_within_limits`.
    """
    plan = design(robot, scenario, control_dt, digital_loop)
    check_within_limits(plan.trajectory, robot, scenario.duration)
    return plan


class PreparedRun(NamedTuple):
    """A designed run, ready for :func:`afsmc.simulate` (what :func:`run_scenario` simulates).

    Attributes:
        controller: The controller, on the nominal model.
        plant: The uncertain plant.
        q0: Initial configuration [rad].
        duration: Simulated time [s].
        control_dt: Control period [s].
        info: The result's metadata: scenario, robot record, design record.
        digital_loop: The design's digital loop, ``None`` for the ideal one.
    """

    controller: Controller
    plant: Plant
    q0: ArrayLike
    duration: float
    control_dt: float
    info: dict[str, object]
    digital_loop: DigitalLoop | None


def prepare_run(
    scenario: Scenario | str,
    controller: str,
    robot: RobotModel | None = None,
    dt: float = 1e-4,
    control_dt: float | None = None,
    duration: float | None = None,
    q0: ArrayLike | None = None,
    q0_offset: ArrayLike | None = None,
    plant_model: RobotModel | None = None,
    plant_backend: str = "pinocchio",
    digital_loop: DigitalLoop | None = None,
    designer: Designer | None = None,
) -> PreparedRun:
    """Design one run of :func:`run_scenario` (same arguments) without simulating it.

    ``designer`` designs and checks the motion (:func:`checked_design` by default); a
    campaign passes one that remembers the designs of its worker.
    """
    scenario = get_scenario(scenario) if isinstance(scenario, str) else scenario
    instance("scenario", scenario, Scenario, hint=" or the name of one")
    instance("robot", robot, RobotModel, optional=True, hint=" (afsmc.load_robot(name))")
    instance("digital_loop", digital_loop, DigitalLoop, optional=True)
    if duration is not None:
        scenario = scenario.with_changes(duration=duration)
    robot = robot or RobotModel.planar_arm()
    dt = positive_float("dt", dt)
    step_count(scenario.duration, dt)  # the run's own steps, before the design's control periods
    control_dt = dt if control_dt is None else positive_float("control_dt", control_dt)
    steps_per_period(control_dt, dt)
    if controller not in CONTROLLER_BUILDERS:
        raise UnknownNameError("controller", controller, CONTROLLERS)
    plan = (designer or checked_design)(robot, scenario, control_dt, digital_loop)
    start = (
        plan.start
        if q0_offset is None
        else robot.integrate(plan.start, per_joint("q0_offset", q0_offset, robot.nv, positive=False))
    )
    return PreparedRun(
        build_controller(controller, plan),
        build_plant(scenario, plan, plant_model, plant_backend),
        start if q0 is None else q0,
        scenario.duration,
        control_dt,
        {"scenario": scenario.name, INFO_KEY: robot_record(robot), **design_record(plan)},
        None if digital_loop is None else plan.loop,
    )
