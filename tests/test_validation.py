"""The validator module (afsmc.core.validation): bounds, overflow, and joint counts."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from afsmc.cli import main
from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core import memory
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


def test_a_run_that_cannot_fit_in_memory_is_refused_before_it_starts(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """With 100 MB available, a 64 s ur5 run (640 001 samples of 6 joints, about 0.49 GB at 16 doubles
    each) is refused on --duration at once, and nothing is written; a 4 s one runs (as the library's
    simulate does: it checks the same). Where the system does not say, nothing is refused."""
    assert memory.available_memory() is not None  # Linux: /proc/meminfo says
    monkeypatch.setattr(memory, "available_memory", lambda: 100_000_000)
    out = tmp_path / "runs"
    assert main(["run", "--robot", "ur5", "--duration", "64", "--out", str(out), "--quiet"]) == 2
    said = capsys.readouterr().err
    assert said.startswith("afsmc: error: --duration must be a run whose signals fit in memory: ")
    assert "6.4e+05 samples of 6 joints take about 0.492 GB and 0.1 GB is available" in said
    assert not out.exists()
    memory.check_run_fits(4.0, 40_000, 6)  # 0.031 GB
    with pytest.raises(InvalidParameterError, match="fit in memory"):
        memory.check_run_fits(64.0, 640_000, 6)
    monkeypatch.setattr(memory, "available_memory", lambda: None)
    memory.check_run_fits(1e4, 10**8, 6)
