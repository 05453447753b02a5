"""The paper's motions around a robot's home posture, fitted into and checked against joint limits."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import count, per_joint, positive_float
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import (
    CosineTrajectory,
    Reference,
    TanhPickPlace,
    Trajectory,
    check_trajectory,
    sample,
)

#: Fraction of the room between home and a joint limit that a fitted motion may use.
LIMIT_MARGIN = 0.9
#: Smallest factor on the paper's amplitude that an actuator fit may choose [-].
MIN_AMPLITUDE = 0.05


class AroundHome:
    """A motion given as joint offsets δ(t) from a home configuration: q_d = home ⊕ δ(t).

    ⊕ is Pinocchio's ``integrate``, so continuous joints (whose configuration is a unit
    complex number) are handled; for revolute and prismatic joints it is home + δ.
    """

    def __init__(self, robot: RobotModel, offsets: Trajectory, home: ArrayLike | None = None) -> None:
        self.robot = robot
        self.offsets = offsets
        check_trajectory(offsets, robot.nv, robot.nv, robot.name)  # offsets δ are velocities' size
        self.home = robot.home if home is None else robot.check_configuration("home", home)
        self._flat = robot.nq == robot.nv

    def __call__(self, t: float) -> Reference:
        delta, d_delta, dd_delta = self.offsets(t)
        q = self.home + delta if self._flat else self.robot.integrate(self.home, delta)
        return q, d_delta, dd_delta

    def sample(self, times: Vector) -> Reference:
        """What ``__call__`` gives at each time, arrays [time, joint], bit for bit."""
        delta, d_delta, dd_delta = sample(self.offsets, times)
        if self._flat:
            return self.home + delta, d_delta, dd_delta
        return np.array([self.robot.integrate(self.home, row) for row in delta]), d_delta, dd_delta

    def scaled(self, factor: ArrayLike) -> AroundHome:
        """The same motion with each joint's offsets (and their derivatives) times ``factor``."""
        gain = per_joint("factor", factor, self.robot.nv, positive=False)
        return AroundHome(self.robot, ScaledOffsets(self.offsets, gain), self.home)


class ScaledOffsets:
    """Offsets δ(t) of another trajectory times a factor per joint (with their derivatives).

    A class rather than a closure so that the compiled control step can read ``offsets``
    and ``factor`` (:mod:`afsmc.control.kernels`).

    Args:
        offsets: The offsets to scale.
        factor: Factor on each joint [-].
    """

    def __init__(self, offsets: Trajectory, factor: Vector) -> None:
        self.offsets = offsets
        self.factor = factor

    def __call__(self, t: float) -> Reference:
        delta, d_delta, dd_delta = self.offsets(t)
        gain = self.factor
        return gain * delta, gain * d_delta, gain * dd_delta

    def sample(self, times: Vector) -> Reference:
        """What ``__call__`` gives at each time, arrays [time, joint], bit for bit."""
        delta, d_delta, dd_delta = sample(self.offsets, times)
        gain = self.factor
        return gain * delta, gain * d_delta, gain * dd_delta


def room_to_limits(robot: RobotModel, home: Vector) -> tuple[Vector, Vector]:
    """Distance from home to the lower and upper limit of each degree of freedom (inf if none).

    Raises:
        InvalidParameterError: Home is outside a joint's limits (the joint is named).
    """
    check_configuration_within_limits("home", robot, home)
    low, high = robot.position_limits
    below, above = np.full(robot.nv, np.inf), np.full(robot.nv, np.inf)
    for joint in robot.model.joints[1:]:
        if joint.nq == joint.nv:  # continuous joints (nq = 2, nv = 1) have no angle limit
            span = slice(joint.idx_q, joint.idx_q + joint.nq)
            below[joint.idx_v : joint.idx_v + joint.nv] = home[span] - low[span]
            above[joint.idx_v : joint.idx_v + joint.nv] = high[span] - home[span]
    return below, above


def cosine_around_home(robot: RobotModel, amplitude: ArrayLike = 1.0, omega: float = np.pi) -> AroundHome:
    """q_d = home ⊕ A cos(ω t): the paper's tracking shape, A shrunk to fit each joint's limits."""
    below, above = room_to_limits(robot, robot.home)
    wanted = per_joint("amplitude", amplitude, robot.nv)
    fitted = np.minimum(wanted, LIMIT_MARGIN * np.minimum(below, above))
    return AroundHome(robot, CosineTrajectory(robot.nv, fitted, omega))


def pick_place_around_home(robot: RobotModel, amplitude: ArrayLike = 1.0) -> AroundHome:
    """q_d = home ⊕ A (1 + tanh(10 cos(0.25 t))): the paper's pick-and-place, toward the roomier side.

    Each joint moves between home and home + 2A; A is shrunk to fit the limits and points
    toward the side of home with more room.
    """
    below, above = room_to_limits(robot, robot.home)
    wanted = per_joint("amplitude", amplitude, robot.nv)
    sign = np.where(above >= below, 1.0, -1.0)
    fitted = sign * np.minimum(wanted, LIMIT_MARGIN * np.maximum(below, above) / 2.0)
    return AroundHome(robot, TanhPickPlace(robot.nv, fitted, fitted))


def check_configuration_within_limits(field: str, robot: RobotModel, q: Vector) -> None:
    """Raise unless configuration q lies inside the robot's position limits, naming the joint."""
    low, high = robot.position_limits
    outside = np.nonzero((q < low - 1e-9) | (q > high + 1e-9))[0]
    if outside.size:
        i = int(outside[0])
        raise InvalidParameterError(
            f"{field} of joint {_joint_of_coordinate(robot, i)}",
            round(float(q[i]), 4),
            f"within its limits [{low[i]:.4g}, {high[i]:.4g}]",
        )


def check_within_limits(
    trajectory: Trajectory, robot: RobotModel, duration: float, samples: int = 400
) -> None:
    """Raise unless the trajectory stays inside the robot's position limits over [0, duration].

    Raises:
        InvalidParameterError: Names the first joint that leaves its range, when, and the range.
    """
    duration = positive_float("duration", duration)
    times = np.linspace(0.0, duration, count("samples", samples))
    q = sample(trajectory, times)[0]
    low, high = robot.position_limits
    if q.shape[1] != robot.nq:
        raise InvalidParameterError("trajectory", q.shape[1], f"configurations of size nq = {robot.nq}")
    outside = (q < low - 1e-9) | (q > high + 1e-9)
    if outside.any():
        k, i = (int(x[0]) for x in np.nonzero(outside))
        joint = _joint_of_coordinate(robot, i)
        farthest = np.max(q[:, i]) if q[k, i] > high[i] else np.min(q[:, i])  # the sample at k is just past
        raise InvalidParameterError(
            f"trajectory of joint {joint}",
            round(float(farthest), 4),
            f"within its limits [{low[i]:.4g}, {high[i]:.4g}] (it leaves them at t = {times[k]:.3g} s "
            "and goes as far as the value given)",
        )


def _joint_of_coordinate(robot: RobotModel, index: int) -> str:
    for name, joint in zip(robot.joint_names, robot.model.joints[1:], strict=True):
        if joint.idx_q <= index < joint.idx_q + joint.nq:
            return name
    return str(index)


def peak_torque(robot: RobotModel, trajectory: Trajectory, times: Vector) -> Vector:
    """max over ``times`` of |B(q_d)q̈_d + C(q_d, q̇_d)q̇_d + g(q_d)| per joint [N·m]."""
    q, dq, ddq = sample(trajectory, times)
    return np.max(np.abs(robot.inverse_dynamics_along(q, dq, ddq)), axis=0)


def fit_to_actuators(
    robot: RobotModel,
    motion: AroundHome,
    duration: float,
    effort: Vector,
    torque_fraction: float,
    speed_fraction: float,
    samples: int = 201,
) -> tuple[AroundHome, Vector]:
    """``motion`` shrunk so that its torque and speed stay within fractions of the limits.

    Each joint's amplitude is first capped so that max |q̇_d| is at most ``speed_fraction``
    of its velocity limit; then one factor α ∈ [α_min, 1] for all joints is found by
    bisection so that max |u(q_d, q̇_d, q̈_d)| ≤ ``torque_fraction`` · effort on every joint
    (gravity does not shrink with the amplitude, so the torque is not linear in α).
    Joints with no effort or velocity limit (0 or infinite) constrain nothing.

    Returns:
        The fitted motion and the factor of each joint's amplitude [-].
    """
    times = np.linspace(0.0, duration, samples)
    speed = np.max(np.abs(sample(motion, times)[1]), axis=0)
    limit = robot.velocity_limit
    bounded = (limit > 0.0) & np.isfinite(limit) & (speed > 0.0)
    cap = np.ones(robot.nv)
    cap[bounded] = np.minimum(1.0, speed_fraction * limit[bounded] / speed[bounded])
    limited = (effort > 0.0) & np.isfinite(effort)

    def fits(alpha: float) -> bool:
        torque = peak_torque(robot, motion.scaled(alpha * cap), times)
        return bool(np.all(torque[limited] <= torque_fraction * effort[limited]))

    low, high = MIN_AMPLITUDE, 1.0
    if fits(high):
        low = high
    elif fits(low):
        for _ in range(12):
            middle = 0.5 * (low + high)
            low, high = (middle, high) if fits(middle) else (low, middle)
    factor = low * cap
    return motion.scaled(factor), factor
