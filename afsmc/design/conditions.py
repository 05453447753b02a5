"""What a design fixes before its gains: the motion, the surface, the effort and the plant's torques.

In ``paper`` mode these are the paper's (its amplitude, gains, 5 N·m friction terms and
92 N·m disturbance peak). In ``derived`` mode they come from the robot: the motion is
shrunk to a share of the effort and velocity limits, the surface bandwidth is the one asked
for within what the loop and the actuators allow, and friction and disturbance are stated
shares of each joint's effort limit, each capped at the torque that would accelerate the
joint's lightest inertia over the motion by a stated acceleration (URDFs often give wrists
a rated torque thousands of times their link inertia, and no rotor inertia).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Mask, Vector
from afsmc.core.validation import per_joint
from afsmc.design.scenario import Scenario, paper_values
from afsmc.design.targets import DEFAULT_BANDWIDTH
from afsmc.model.fitted_motion import AroundHome, fit_to_actuators, peak_torque
from afsmc.model.robot import RobotModel, bundled_urdf
from afsmc.model.trajectories import Trajectory, sample
from afsmc.model.uncertainty import Friction, PaperDisturbance

#: The surface may be at most this fraction as fast as the reaching law's loop [-].
TIME_SCALE_SEPARATION = 0.1
#: The slowest surface bandwidth a design takes [rad/s].
SLOWEST_BANDWIDTH = 1e-3


@dataclass(frozen=True)
class Conditions:
    """The motion, surface, effort and unmodelled torques a design's gains are sized for.

    Attributes:
        trajectory: The desired motion.
        start: Initial configuration [rad].
        gains: PID sliding-surface gains.
        friction, disturbance: The plant's unmodelled torques.
        nominal_friction, nominal_disturbance: What the design assumes of them: the stated
            bounds, at scale 1 (scale factors and explicit values perturb the plant only).
        effort: τ̄ per joint [N·m]; assumed where the URDF gives none.
        effort_stated: True where the URDF gives the effort limit.
        amplitude: Factor on each joint's amplitude of the scenario's motion [-].
        warnings: One line per assumption the user should know about.
    """

    trajectory: Trajectory
    start: Vector
    gains: SurfaceGains
    friction: Friction | None
    disturbance: PaperDisturbance | None
    nominal_friction: Friction
    nominal_disturbance: PaperDisturbance
    effort: Vector
    effort_stated: Mask
    amplitude: Vector
    warnings: tuple[str, ...] = ()


def stated_effort(robot: RobotModel) -> tuple[Vector, Mask]:
    """The URDF's effort limits and a mask of the joints that state one (> 0 and finite)."""
    return robot.effort_limit, np.isfinite(robot.saturation_limit)


def start_torque(robot: RobotModel, trajectory: Trajectory, start: Vector, gains: SurfaceGains) -> Vector:
    """|u_eq| at t = 0 from rest at ``start``: the torque of the initial error [N·m]."""
    q_d, dq_d, ddq_d = trajectory(0.0)
    e = q_d - start if robot.nq == robot.nv else robot.difference(start, q_d)
    a_ref = ddq_d + (gains.kp * dq_d + gains.ki * e) / gains.kd
    return np.abs(robot.inverse_dynamics(start, np.zeros(robot.nv), a_ref))


def is_paper_arm(robot: RobotModel) -> bool:
    """True for the bundled planar arm with all its joints (the paper's robot)."""
    urdf = robot.urdf
    return urdf is not None and robot.reduction is None and urdf.resolve() == bundled_urdf().resolve()


def design_mode(scenario: Scenario, robot: RobotModel) -> str:
    """``"paper"`` or ``"derived"``: the scenario's mode, with ``"auto"`` resolved for the robot."""
    if scenario.design != "auto":
        return scenario.design
    return "paper" if scenario.paper is not None and is_paper_arm(robot) else "derived"


def paper_conditions(robot: RobotModel, scenario: Scenario) -> Conditions:
    """The paper's motion, surface gains, friction and disturbance (with the scenario's overrides)."""
    paper = paper_values(scenario)
    trajectory = scenario.motion(robot)
    gains = SurfaceGains.create(
        paper.kp if scenario.kp is None else scenario.kp,
        paper.ki if scenario.ki is None else scenario.ki,
        paper.kd if scenario.kd is None else scenario.kd,
        robot.nv,
    )
    effort, stated = stated_effort(robot)
    return Conditions(
        trajectory=trajectory,
        start=scenario.initial_state(robot, trajectory),
        gains=gains,
        friction=scenario.friction,
        disturbance=scenario.disturbance,
        nominal_friction=Friction(),
        nominal_disturbance=PaperDisturbance(),
        effort=np.where(stated, effort, np.inf),
        effort_stated=stated,
        amplitude=np.ones(robot.nv),
    )


def derived_conditions(robot: RobotModel, scenario: Scenario, loop_rate: float) -> Conditions:
    """The motion, surface, effort and unmodelled torques sized from the robot (see module docstring).

    Raises:
        InvalidParameterError: A requested bandwidth above what the loop or the actuators
            allow, or an effort limit below the gravity torque at the start.
    """
    targets = scenario.targets
    effort, stated = stated_effort(robot)
    motion = scenario.motion(robot)
    amplitude = np.ones(robot.nv)
    if isinstance(motion, AroundHome):
        motion, amplitude = fit_to_actuators(
            robot,
            motion,
            scenario.duration,
            np.where(stated, effort, np.inf),
            targets.motion_torque_fraction,
            targets.motion_speed_fraction,
        )
    times = np.linspace(0.0, scenario.duration, 201)
    warnings = []
    if not np.all(stated):
        assumed = np.maximum(peak_torque(robot, motion, times), 1e-3) / targets.motion_torque_fraction
        effort = np.where(stated, effort, assumed)
        names = ", ".join(n for n, s in zip(robot.joint_names, stated, strict=True) if not s)
        warnings.append(
            f"the URDF gives no effort limit for {names}: no saturation; the design assumes one "
            f"of {1.0 / targets.motion_torque_fraction:g}x the motion's torque"
        )
    start = scenario.initial_state(robot, motion)
    _check_gravity(robot, start, effort, stated)
    lam = _bandwidth(robot, scenario, motion, start, effort, loop_rate)
    kd = per_joint("kd", 1.0 if scenario.kd is None else scenario.kd, robot.nv)
    gains = SurfaceGains.create(
        2.0 * lam * kd if scenario.kp is None else scenario.kp,
        lam * lam * kd if scenario.ki is None else scenario.ki,
        kd,
        robot.nv,
    )
    speed_limit = robot.velocity_limit
    speed = np.max(np.abs(sample(motion, times)[1]), axis=0)
    known_speed = (speed_limit > 0.0) & np.isfinite(speed_limit)
    speed_scale = np.where(known_speed, speed_limit, np.maximum(speed / targets.motion_speed_fraction, 1.0))
    inertia = np.min(
        np.diagonal(robot.mass_matrices(sample(motion, times)[0][::10]), axis1=1, axis2=2), axis=0
    )
    ceiling = targets.disturbance_acceleration * inertia
    share = np.minimum(targets.friction_fraction * effort, ceiling)
    nominal_friction = Friction(viscous=tuple(share / speed_scale), coulomb=tuple(share))
    nominal_disturbance = PaperDisturbance(
        peak=tuple(np.minimum(targets.disturbance_fraction * effort, ceiling))
    )
    friction = scenario.friction
    if friction is not None:
        friction = Friction(
            viscous=nominal_friction.viscous if friction.viscous is None else friction.viscous,
            coulomb=nominal_friction.coulomb if friction.coulomb is None else friction.coulomb,
            scale=friction.scale,
        )
    disturbance = scenario.disturbance
    if disturbance is not None and disturbance.peak is None:
        disturbance = replace(disturbance, peak=nominal_disturbance.peak)
    return Conditions(
        motion,
        start,
        gains,
        friction,
        disturbance,
        nominal_friction,
        nominal_disturbance,
        effort,
        stated,
        amplitude,
        tuple(warnings),
    )


def capped_surface(scenario: Scenario, gains: SurfaceGains, loop_bandwidth: Vector) -> SurfaceGains:
    """Each joint's surface slowed to a tenth of its loop's bandwidth, where it is faster.

    Only the gains the design chose change; a bandwidth the user asked for that the loop
    cannot give is an error.

    Raises:
        InvalidParameterError: The requested bandwidth is above the cap.
    """
    cap = TIME_SCALE_SEPARATION * loop_bandwidth
    lam = gains.kp / (2.0 * gains.kd)
    if np.all(lam <= cap * (1 + 1e-9)):
        return gains
    requested = scenario.targets.bandwidth
    if requested is not None:
        raise InvalidParameterError(
            "bandwidth", requested, f"at most {np.min(cap):.4g} rad/s with this control rate and sensor"
        )
    lam = np.minimum(lam, cap)
    kp = 2.0 * lam * gains.kd if scenario.kp is None else gains.kp
    ki = lam * lam * gains.kd if scenario.ki is None else gains.ki
    return SurfaceGains.create(kp, ki, gains.kd, gains.n)


def _check_gravity(robot: RobotModel, start: Vector, effort: Vector, stated: Mask) -> None:
    """Raise when an effort limit cannot even hold the arm still at its start."""
    gravity = np.abs(robot.gravity_torque(start))
    weak = np.nonzero(stated & (gravity > effort))[0]
    if weak.size:
        j = int(weak[0])
        raise InvalidParameterError(
            f"effort limit of joint {robot.joint_names[j]}",
            float(effort[j]),
            f"at least the gravity torque at the start, {gravity[j]:.4g} N·m",
        )


def _bandwidth(
    robot: RobotModel, scenario: Scenario, motion: Trajectory, start: Vector, effort: Vector, loop_rate: float
) -> float:
    """λ [rad/s]: the requested (or default) surface bandwidth, within the loop's and the actuators'.

    The surface must be at least ten times slower than the reaching law's loop (whose
    worst mode moves at ``loop_rate`` = ρ/T); from a start off the motion, the torque of the
    initial error, B λ² e(0), must fit in the motion's share of the effort.
    """
    requested = scenario.targets.bandwidth
    fastest = TIME_SCALE_SEPARATION * loop_rate
    if requested is not None and requested > fastest:
        raise InvalidParameterError(
            "bandwidth", requested, f"at most {fastest:.4g} rad/s at this control rate (a tenth of ρ/T)"
        )
    lam = min(requested or DEFAULT_BANDWIDTH, fastest)
    cap = scenario.targets.motion_torque_fraction * effort

    def fits(value: float) -> bool:
        gains = SurfaceGains.create(2.0 * value, value * value, 1.0, robot.nv)
        return bool(np.all(start_torque(robot, motion, start, gains) <= cap))

    if fits(lam):
        return lam
    if requested is not None:
        raise InvalidParameterError(
            "bandwidth", requested, "low enough that the torque of the initial error fits the effort limits"
        )
    low, high = 0.0, lam
    for _ in range(30):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if fits(middle) else (low, middle)
    return max(low, SLOWEST_BANDWIDTH)
