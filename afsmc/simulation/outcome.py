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
        tolerance: Largest |e| allowed after the settling time [rad].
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
    low, high = robot.position_limits
    outside = (q < low - 1e-6) | (q > high + 1e-6)
    if robot.nq == robot.nv and outside.any():
        k, j = (int(x[0]) for x in np.nonzero(outside))
        message = (
            f"joint {robot.joint_names[j]} left its limits [{low[j]:.4g}, {high[j]:.4g}] at t = {t[k]:.4g} s"
        )
        return Outcome("joint limits", message, share, ratio)
    late = settle_window(t, check.settle_fraction)
    worst = np.max(np.abs(e[late]), axis=0)
    if np.any(worst > check.tolerance):
        j = int(np.argmax(worst))
        message = (
            f"|e| of joint {robot.joint_names[j]} reached {worst[j]:.3g} rad after t = "
            f"{t[late][0]:.3g} s (tolerance {check.tolerance:g} rad)"
        )
        return Outcome("lost tracking", message, share, ratio)
    if np.any(share > check.saturation_share):
        j = int(np.argmax(share))
        message = (
            f"joint {robot.joint_names[j]} was at its effort limit {100 * share[j]:.3g} % of the time "
            f"(more than {100 * check.saturation_share:g} %)"
        )
        return Outcome("saturated", message, share, ratio)
    return Outcome("ok", "", share, ratio)
