"""Whether a run did what it was for: ``ok`` means it tracked, within its limits.

A run that reached its final time is still not ``ok`` when, after its first part (the
reaching phase from a start off the motion), the tracking error exceeds a stated
tolerance (``lost tracking``), when a joint left its position limits (``joint limits``),
or when the actuators were saturated for more than a stated share of the time
(``saturated``). Divergence is decided while simulating (``diverged``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.types import Mask, Vector
from afsmc.core.validation import number, positive_float
from afsmc.model.robot import RobotModel

#: Statuses a run can end with, from the worst.
STATUSES = ("diverged", "joint limits", "lost tracking", "saturated", "ok")


@dataclass(frozen=True)
class TrackingCheck:
    """What ``ok`` requires of a run that reached its final time.

    Attributes:
        tolerance: Largest |e| allowed after the settling time [rad, or m for prismatic joints].
        settle_fraction: Share of the run, from its start, not held to the tolerance [-].
        saturation_share: Largest share of the time any actuator may be saturated [-].
    """

    tolerance: float = 0.5
    settle_fraction: float = 0.5
    saturation_share: float = 0.1

    def __post_init__(self) -> None:
        positive_float("tolerance", self.tolerance)
        number("settle_fraction", self.settle_fraction, minimum=0.0, maximum=0.99)
        number("saturation_share", self.saturation_share, minimum=0.0, maximum=1.0)


@dataclass(frozen=True)
class Outcome:
    """The verdict on a run and the numbers behind it.

    Attributes:
        status: One of :data:`STATUSES`.
        message: Why, empty when ``ok``.
        saturation_share: Share of samples at the effort limit, per joint [-].
        peak_torque_ratio: max |τ| / effort limit per joint (NaN where there is none) [-].
    """

    status: str
    message: str
    saturation_share: Vector
    peak_torque_ratio: Vector


def settle_window(t: Vector, settle_fraction: float) -> Mask:
    """The samples from ``settle_fraction`` of the run on: where its error is held to account."""
    return np.asarray(t >= t[0] + settle_fraction * (t[-1] - t[0]))


def assess(
    robot: RobotModel,
    t: Vector,
    q: Vector,
    e: Vector,
    tau: Vector,
    torque_limit: Vector | None,
    check: TrackingCheck,
) -> Outcome:
    """The outcome of a run that reached its final time (see the module docstring)."""
    n = robot.nv
    limit = np.full(n, np.inf) if torque_limit is None else np.asarray(torque_limit, dtype=float)
    bounded = np.isfinite(limit) & (limit > 0.0)
    peak = np.max(np.abs(tau), axis=0)
    ratio = np.where(bounded, peak / np.where(bounded, limit, 1.0), np.nan)
    at_limit = np.abs(tau) >= limit * (1.0 - 1e-9)
    share = np.where(bounded, at_limit.mean(axis=0), 0.0)
    late = settle_window(t, check.settle_fraction)
    worst = np.max(np.abs(e[late]), axis=0)
    units = robot.joint_units
    lost = ""
    if np.any(worst > check.tolerance):
        j = int(np.argmax(worst))
        lost = (
            f"|e| of joint {robot.joint_names[j]} reached {worst[j]:.3g} {units[j]} after t = "
            f"{t[late][0]:.3g} s (tolerance {check.tolerance:g} {units[j]})"
        )
    left = _left_limits(robot, t, q)
    if left:
        return Outcome("joint limits", f"{left}; {lost}" if lost else left, share, ratio)
    if lost:
        return Outcome("lost tracking", lost, share, ratio)
    if np.any(share > check.saturation_share):
        j = int(np.argmax(share))
        message = (
            f"joint {robot.joint_names[j]} was at its effort limit {100 * share[j]:.3g} % of the time "
            f"(more than {100 * check.saturation_share:g} %)"
        )
        return Outcome("saturated", message, share, ratio)
    return Outcome("ok", "", share, ratio)


def _left_limits(robot: RobotModel, t: Vector, q: Vector) -> str:
    """Which joint first left its position range, when and by how much (empty if none did)."""
    low, high = robot.position_limits
    coordinates = robot.coordinate_joints()
    ranged = np.array([name is not None for name in coordinates])
    outside = ranged & ((q < low - 1e-6) | (q > high + 1e-6))
    if not outside.any():
        return ""
    k, i = (int(x[0]) for x in np.nonzero(outside))
    name = str(coordinates[i])
    unit = robot.joint_units[robot.joint_names.index(name)]
    beyond = max(low[i] - q[k, i], q[k, i] - high[i])
    return (
        f"joint {name} left its limits [{low[i]:.4g}, {high[i]:.4g}] {unit} by {beyond:.3g} {unit} "
        f"at t = {t[k]:.4g} s"
    )
