"""The design step: every gain, scale and filter of the controllers, and the plant's conditions,
from the robot, the control loop and the stated bounds (``docs/decisions.md`` derives each).

``design="paper"`` takes the paper's gains, friction and disturbance; ``"derived"`` sizes
them from the URDF's effort and velocity limits; either way the reaching law's
normalization, the supervisor's scales and the filters are derived, since the paper does
not give them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from afsmc.control.controllers.controller import Tracking
from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.control.sliding_surface import SurfaceGains
from afsmc.control.supervisor import GainSupervisor
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Mask, Vector
from afsmc.core.validation import instance, positive_float, step_count
from afsmc.design.applicability import check_design
from afsmc.design.bounds import (
    inverse_inertia_bound,
    sliding_error_bound,
    surface_to_error_gain,
    task_variation,
)
from afsmc.design.computed_torque import ComputedTorqueGains, computed_torque_gains
from afsmc.design.conditions import (
    TIME_SCALE_SEPARATION,
    capped_surface,
    derived_conditions,
    design_mode,
    paper_conditions,
    start_torque,
)
from afsmc.design.estimation import ErrorPrediction
from afsmc.design.gains import derived_gains, loop_gain_rule, paper_gains, supervisor_scales
from afsmc.design.given_gains import check_loop, check_reaching, check_surface, surface_bandwidth
from afsmc.design.noise import noise_allowance, sensing_options, with_coupling
from afsmc.design.normalization import (
    coupling_factor,
    cross_coupling,
    inverse_inertias,
    size_reaching_law,
    spectral_loop_gain,
)
from afsmc.design.scenario import Scenario
from afsmc.design.torque_set import UncertaintyBound, torque_basis, uncertainty_bound
from afsmc.fuzzy import frontier_supervisor
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.fitted_motion import peak_torque
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, sample
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.model.uncertainty_set import StatedSet

#: Samples of the motion the design takes its worst cases over.
MOTION_SAMPLES = 201
#: Static loop gain of the reaching law's ṡ channel (ρ_ṡ) when the scenario gives none.
RATE_LOOP_GAIN = 0.25
#: Samples the ṡ estimate averages over when the scenario gives no filter time.
RATE_FILTER_SAMPLES = 20


@dataclass(frozen=True)
class Design:
    """Everything the controllers and the plant of a run are built from, per joint.

    Attributes:
        mode: ``"paper"`` or ``"derived"``.
        scenario: The scenario it was designed for.
        robot: The controller's nominal model.
        trajectory: The desired motion (fitted to the actuators in derived mode).
        start: Initial configuration [rad].
        control_dt: Control period T [s].
        delay: Computation delay [control periods].
        gains: PID sliding-surface gains.
        bandwidth: λ of each joint's surface [rad/s] (for the paper's gains, K_p/(2 K_d)).
        rate_filter_time: Time constant of the ṡ estimate [s].
        k_r: SMC switching gain [N·m].
        k_f: FSMC output gain [N·m].
        kf_low, kf_high: AFSMC supervisor range [N·m].
        surface_scale, rate_scale: S and Ṡ of the fuzzy reaching law.
        error_scale, error_rate_scale: E [rad] and Ė [rad/s] of the supervisor's inputs.
        supervisor_scale: ``"derived"`` or ``"paper"``: where E and Ė came from.
        supervisor_rules: ``"frontier"`` (gain from e and the reaching torque's chattering)
            or ``"paper"`` (Table 2, from e and ė).
        chattering_scale: C, the chattering allowance of the frontier supervisor: ν_c times
            the torque variation the task needs [N·m/s].
        gain_filter_time: Time constant of the supervisor's gain filter (and of its
            chattering's) [s].
        friction, disturbance: The plant's unmodelled torques.
        stated_friction, stated_disturbance: What the design states of them (at scale 1): the
            uncertainty set's scales are factors on these.
        uncertainty_set: The set the certificate covers, in numbers for this robot and loop.
        torque_limits: Whether the plant saturates at ``effort``.
        effort: τ̄, the effort limit [N·m] (assumed where the URDF gives none).
        effort_stated: True where the URDF gives the effort limit.
        motion_torque: max |u_eq| over the motion and the start [N·m].
        uncertainty: The bound on the torque u_eq cannot cancel.
        loop_gain_limit: ρ, the largest allowed per-period loop gain.
        loop_gain: The loop gain reached at kf_high (≤ ρ by construction) [-].
        loop: The digital loop with the estimator setting the design chose.
        loop_bandwidth: Worst-mode bandwidth of each joint's s loop [rad/s].
        noise_torque: Predicted RMS reaching torque from sensor noise, its own and what it
            takes to reject the others' (a bound) [N·m].
        noise_change: Predicted RMS of its sample-to-sample change, likewise [N·m].
        compensated: True when the observer predicts the delay away.
        rate_loop_gain: ρ_ṡ, the static loop gain of the ṡ channel [-].
        amplitude: Factor on each joint's amplitude of the scenario's motion [-].
        ctc: The computed-torque baseline's law: the surface and the rate ω its s decays at
            (:mod:`afsmc.design.computed_torque`).

        inverse_diagonal: diag B⁻¹(q) at the :data:`MOTION_SAMPLES` samples of the motion,
            then at the start, by posture and joint [1/(kg·m²)].
        inverse_bound: max |(B⁻¹)_jk| over those postures, element by element [1/(kg·m²)].
        warnings: One line per thing the user should know (assumed limits, ...).
    """

    mode: str
    scenario: Scenario = field(repr=False, compare=False)
    robot: RobotModel = field(repr=False, compare=False)
    trajectory: Trajectory = field(repr=False, compare=False)
    start: Vector
    control_dt: float
    delay: int
    gains: SurfaceGains
    bandwidth: Vector
    rate_filter_time: float
    k_r: Vector
    k_f: Vector
    kf_low: Vector
    kf_high: Vector
    surface_scale: Vector
    rate_scale: Vector
    error_scale: Vector
    error_rate_scale: Vector
    supervisor_scale: str
    supervisor_rules: str
    chattering_scale: Vector
    gain_filter_time: float
    friction: Friction | None
    disturbance: PaperDisturbance | None
    stated_friction: Friction
    stated_disturbance: PaperDisturbance
    uncertainty_set: StatedSet
    torque_limits: bool
    effort: Vector
    effort_stated: Mask
    motion_torque: Vector
    uncertainty: UncertaintyBound
    loop_gain_limit: float
    loop_gain: float
    loop: DigitalLoop
    loop_bandwidth: Vector
    noise_torque: Vector
    noise_change: Vector
    compensated: bool
    rate_loop_gain: float
    amplitude: Vector
    ctc: ComputedTorqueGains

    inverse_diagonal: np.ndarray = field(repr=False, compare=False)
    inverse_bound: np.ndarray = field(repr=False, compare=False)
    warnings: tuple[str, ...] = ()

    @property
    def boundary_layer(self) -> Vector:
        """Φ of boundary-layer SMC (units of s): the fuzzy reaching law's S."""
        return self.surface_scale

    @property
    def budget(self) -> Vector:
        """Torque left for the reaching law after u_eq: τ̄ − max |u_eq| [N·m]."""
        return self.effort - self.motion_torque

    def tracking(self) -> Tracking:
        """The model, motion and surface every controller of this design shares."""
        return Tracking(self.robot, self.trajectory, self.gains, self.rate_filter_time)

    def reaching_law(self) -> FuzzyReachingLaw:
        """The fuzzy reaching law with this design's S and Ṡ (shared by FSMC and AFSMC)."""
        return FuzzyReachingLaw(self.surface_scale, self.rate_scale, self.robot.nv)

    def supervisor(self) -> GainSupervisor:
        """The gain supervisor with this design's rules, scales, range and filters."""
        scales = (self.error_scale, self.error_rate_scale, (self.kf_low, self.kf_high), self.robot.nv)
        if self.supervisor_rules == "paper":
            return GainSupervisor(*scales, self.gain_filter_time)
        return GainSupervisor(
            *scales,
            self.gain_filter_time,
            frontier_supervisor(),
            chattering_scale=self.chattering_scale,
            chattering_filter_time=self.gain_filter_time,
        )


def design(
    robot: RobotModel,
    scenario: Scenario,
    control_dt: float = 1e-4,
    loop: DigitalLoop | None = None,
    progress: Callable[[str], None] | None = None,
) -> Design:
    """Design the controllers and the plant conditions of ``scenario`` on ``robot``.

    With an observer left to the design whose sampled loop would be unstable on a plant of the
    set, the design is made again with the slowest observer that keeps it stable
    (:mod:`afsmc.design.stable_observer`).

    Args:
        robot: The controller's nominal model.
        scenario: The task, its conditions, and any gains the user fixes.
        control_dt: Control period T [s].
        loop: The controller board (delay, sensor); ``None`` is the ideal loop.
        progress: Called with the name of each stage as it starts (a long design of a
            robot with many joints says what it is doing).

    Raises:
        InvalidParameterError: A requested bandwidth the control rate or the actuators
            cannot give, effort limits that cannot hold the arm at its start, or a run of
            fewer than 10 control periods.
        ModelLoadError: A joint has several degrees of freedom (planar, floating).
    """
    instance("robot", robot, RobotModel, hint=" (afsmc.load_robot(name))")
    instance("scenario", scenario, Scenario, hint=" (afsmc.get_scenario(name))")
    instance("loop", loop, DigitalLoop, optional=True)
    if progress is not None and not callable(progress):
        raise InvalidParameterError("progress", progress, "a function of the stage's name, or None")
    robot.check_one_dof()
    control_dt = positive_float("control_dt", control_dt)
    step_count(scenario.duration, control_dt, name="control_dt")  # a motion sampled by the loop
    stage = progress or (lambda _: None)
    stage("the motion and the surface")
    mode = design_mode(scenario, robot)
    loop = loop or DigitalLoop()
    targets = scenario.targets
    stated = scenario.uncertainty.resolve(robot, scenario.duration, loop)

    def limit_for(delay: int) -> float:
        return scenario.loop_gain or loop_gain_rule(delay, 1.0 - stated.lightest_inertia)

    rate_loop_gain = scenario.rate_loop_gain or RATE_LOOP_GAIN
    rate_filter_time = scenario.rate_filter_time or RATE_FILTER_SAMPLES * control_dt
    check_design(scenario, mode)
    check_loop(loop)
    fastest = max(
        min(limit_for(0 if o.compensated else loop.delay) / control_dt, o.lag_limit)
        for o in sensing_options(loop, control_dt)
    )
    if mode == "paper":
        conditions = paper_conditions(robot, scenario)
    else:
        conditions = derived_conditions(robot, scenario, fastest)
    check_surface(scenario, conditions.gains, TIME_SCALE_SEPARATION * fastest, robot)
    times = np.linspace(0.0, scenario.duration, MOTION_SAMPLES)
    trajectory, start = conditions.trajectory, conditions.start
    configurations = [*sample(trajectory, times)[0], start]
    stage(f"B(q) and its inverse at {len(configurations)} postures")
    inverses = inverse_inertias(robot, configurations)
    radius, mobility = coupling_factor(inverses)
    gains = conditions.gains
    n = robot.nv
    motion_torque = np.maximum(
        peak_torque(robot, trajectory, times), start_torque(robot, trajectory, start, gains)
    )
    friction, disturbance = conditions.nominal_friction, conditions.nominal_disturbance
    uncertainty = uncertainty_bound(torque_basis(robot, trajectory, times, friction, disturbance), stated)
    budget = conditions.effort - motion_torque
    stage(f"the reaching gains and the noise and normalization of {n} joints")
    if mode == "paper":
        k_r, k_f, kf_low, kf_high = paper_gains(scenario, n)
    else:
        k_r, k_f, kf_low, kf_high = derived_gains(scenario, budget, uncertainty, n)
    torque_limits = (
        bool(np.any(conditions.effort_stated)) if scenario.torque_limits is None else scenario.torque_limits
    )
    check_reaching(scenario, budget, conditions.effort_stated & torque_limits, kf_high, robot)
    normalized_gain = np.maximum(kf_high, k_f)  # S must hold for every gain the law is used with
    lam = float(np.max(surface_bandwidth(gains)))
    predicted = None
    if loop.velocity == "observer":  # each joint's observer bandwidth by the error it lets through
        predicted = ErrorPrediction(robot, conditions, k_f, control_dt, scenario.duration, loop.delay)
    variation = task_variation(robot, trajectory, friction, disturbance, scenario.duration)
    scales = size_reaching_law(
        gains.kd * normalized_gain * mobility * radius,
        gains,
        normalized_gain,
        noise_allowance(
            np.maximum(budget, 1e-9 * conditions.effort),
            variation,
            control_dt,
            targets.noise_fraction,
            targets.noise_variation_fraction,
        ),
        loop,
        control_dt,
        limit_for,
        rate_loop_gain,
        rate_filter_time,
        lam,
        predicted,
    )
    if mode == "derived":
        gains = capped_surface(scenario, gains, scales.bandwidth)
    check_surface(scenario, gains, TIME_SCALE_SEPARATION * scales.bandwidth, robot)
    surface_scale = scales.surface_scale
    coupling = cross_coupling(inverses)
    reached = spectral_loop_gain(inverses, gains.kd, normalized_gain, surface_scale, control_dt)
    error_scale, error_rate_scale = supervisor_scales(
        scenario,
        gains,
        sliding_error_bound(
            surface_to_error_gain(gains.kp, gains.ki, gains.kd), surface_scale, uncertainty.total, kf_low
        ),
    )
    plan = Design(
        mode=mode,
        scenario=scenario,
        robot=robot,
        trajectory=trajectory,
        start=start,
        control_dt=control_dt,
        delay=loop.delay,
        gains=gains,
        bandwidth=gains.kp / (2.0 * gains.kd),
        rate_filter_time=rate_filter_time,
        k_r=k_r,
        k_f=k_f,
        kf_low=kf_low,
        kf_high=kf_high,
        surface_scale=surface_scale,
        rate_scale=scales.rate_scale,
        error_scale=error_scale,
        error_rate_scale=error_rate_scale,
        supervisor_scale="given" if scenario.error_scale is not None else scenario.supervisor_scale,
        supervisor_rules=scenario.supervisor,
        chattering_scale=targets.noise_variation_fraction * np.maximum(variation, 1e-9 * conditions.effort),
        gain_filter_time=float(np.max(gains.kd / gains.kp)),
        friction=conditions.friction,
        disturbance=conditions.disturbance,
        stated_friction=friction,
        stated_disturbance=disturbance,
        uncertainty_set=stated,
        torque_limits=torque_limits,
        effort=conditions.effort,
        effort_stated=conditions.effort_stated,
        motion_torque=motion_torque,
        uncertainty=uncertainty,
        loop_gain_limit=scales.loop_gain_limit,
        loop_gain=reached,
        loop=scales.loop,
        loop_bandwidth=scales.bandwidth,
        noise_torque=with_coupling(scales.noise_torque, coupling),
        noise_change=with_coupling(scales.noise_change, coupling),
        compensated=scales.compensated,
        rate_loop_gain=rate_loop_gain,
        amplitude=conditions.amplitude,
        ctc=computed_torque_gains(gains, scales.bandwidth),
        inverse_diagonal=np.diagonal(inverses, axis1=1, axis2=2).copy(),
        inverse_bound=inverse_inertia_bound(inverses),
        warnings=conditions.warnings,
    )
    if loop.velocity != "observer" or loop.observer_bandwidth is not None:
        return plan
    # the sampled loop's model is built on a Design: imported here, where this module is loaded
    from afsmc.design.loop_model import runs_looped
    from afsmc.design.stable_observer import loop_is_stable, reaching_slopes, stable_observer

    if not runs_looped(plan) or loop_is_stable(plan, reaching_slopes(plan)):
        return plan
    stage("an observer fast enough for the sampled loop")
    faster = stable_observer(
        plan, lambda width: design(robot, scenario, control_dt, replace(loop, observer_bandwidth=width))
    )
    return faster or plan
