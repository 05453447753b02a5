"""The validator module (afsmc.core.validation): bounds, overflow, and joint counts."""

from __future__ import annotations

import math

import pytest

from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import MAX_STEPS, step_count, steps_per_period
from afsmc.model.trajectories import CosineTrajectory


@pytest.mark.parametrize(
    ("duration", "dt", "message"),
    [
        (1e308, 1e-4, "at most 5e\\+07 steps"),
        (1.0, 1e-300, "at most 5e\\+07 steps"),
        (1e-9, 1e-4, "at least 10 steps"),
        (4.0, 1e308, "at least 10 steps of dt = 1e\\+308 s"),
        (math.nan, 1e-4, "duration must be a finite positive number"),
        (1.0, math.inf, "dt must be a finite positive number"),
    ],
)
def test_step_count_refuses_degenerate_and_huge_runs(duration: float, dt: float, message: str) -> None:
    """A run of fewer than 10 steps, or more than MAX_STEPS (even an infinite number), is refused."""
    with pytest.raises(InvalidParameterError, match=message):
        step_count(duration, dt)


def test_step_count_accepts_the_bounds() -> None:
    """10 steps and MAX_STEPS steps are both accepted."""
    assert step_count(1e-3, 1e-4) == 10
    assert step_count(MAX_STEPS * 1e-4, 1e-4) == MAX_STEPS


@pytest.mark.parametrize("period", [1e308, 1.5e-4, 1e-5])
def test_a_control_period_must_be_a_bounded_whole_multiple(period: float) -> None:
    """A control period that is not a whole multiple of dt, or an overflowing one, names control_dt."""
    with pytest.raises(InvalidParameterError, match="control_dt must be a whole multiple"):
        steps_per_period(period, 1e-4)


@pytest.mark.parametrize(
    "build",
    [
        lambda: SurfaceGains.create(1.0, 1.0, 1.0, 0),
        lambda: FuzzyReachingLaw(1.0, 1.0, n=-1),
        lambda: CosineTrajectory(-1),
        lambda: CosineTrajectory(2.5),  # type: ignore[arg-type]
    ],
    ids=["gains-n0", "reaching-n-1", "trajectory-n-1", "trajectory-n-float"],
)
def test_a_joint_count_below_one_is_refused_by_name(build: object) -> None:
    """Per-joint values for 0, -1 or 2.5 joints raise naming n, not numpy's 'negative dimensions'."""
    with pytest.raises(InvalidParameterError, match=r"^n must be"):
        build()  # type: ignore[operator]
