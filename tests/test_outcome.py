"""A run is ``ok`` only when it tracked: the verdicts of afsmc.simulation.outcome on real and built runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from afsmc.cli import main
from afsmc.design.paper import get_scenario
from afsmc.experiments.runner import run_scenario
from afsmc.model.robot import RobotModel
from afsmc.simulation.outcome import TrackingCheck, assess


def test_a_run_with_a_radian_level_error_is_lost_tracking_not_ok() -> None:
    """Computed torque on the paper's arm, disturbance on: |e| beyond 1 rad ends 'lost tracking'."""
    result = run_scenario(get_scenario("tracking").with_changes(duration=1.5), "ctc")
    late = np.abs(result.e[result.t >= 0.75]).max()
    assert late > 1.0 and result.status == "lost tracking" and not result.success
    assert "tolerance 0.5 rad" in result.message


def test_the_cli_exits_1_on_a_run_that_did_not_track(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """`afsmc run` writes the files of a failed run, says why, and exits 1."""
    argv = ["run", "--controller", "ctc", "--duration", "1.5", "--out", str(tmp_path), "--quiet"]
    assert main(argv) == 1
    assert "lost tracking (|e| of joint" in capsys.readouterr().out
    assert (tmp_path / "planar_3dof_tracking_ctc.json").is_file()


@pytest.fixture
def arm() -> RobotModel:
    return RobotModel.planar_arm()


def _run(steps: int = 101) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    t = np.linspace(0.0, 1.0, steps)
    return t, np.zeros((steps, 3)), np.full((steps, 3), 1e-3), np.zeros((steps, 3))


def test_verdicts_in_order_of_severity(arm: RobotModel) -> None:
    """Leaving the position limits, a late error above the tolerance, and saturation more than
    10 % of the time each give their own status; small errors early in the run do not count."""
    check, limit = TrackingCheck(), np.full(3, 100.0)
    t, q, e, tau = _run()
    assert assess(arm, t, q, e, tau, limit, check).status == "ok"
    e[:40] = 2.0  # the reaching phase: not held to the tolerance
    assert assess(arm, t, q, e, tau, limit, check).status == "ok"
    e[80, 1] = 0.6
    outcome = assess(arm, t, q, e, tau, limit, check)
    assert outcome.status == "lost tracking" and "joint2" in outcome.message
    e[80, 1] = 1e-3
    tau[:15, 2] = 100.0  # 15 % of the samples at the effort limit
    outcome = assess(arm, t, q, e, tau, limit, check)
    assert outcome.status == "saturated" and outcome.saturation_share[2] == pytest.approx(15 / 101)
    assert outcome.peak_torque_ratio[2] == pytest.approx(1.0)
    q[50, 0] = 4.0  # beyond ±π
    assert assess(arm, t, q, e, tau, limit, check).status == "joint limits"


def test_without_effort_limits_nothing_is_saturated(arm: RobotModel) -> None:
    """No limit: no saturation share and a peak ratio that is not a number (not 0, not inf)."""
    t, q, e, tau = _run()
    tau[:] = 1e9
    outcome = assess(arm, t, q, e, tau, None, TrackingCheck())
    assert outcome.status == "ok" and np.all(outcome.saturation_share == 0.0)
    assert np.all(np.isnan(outcome.peak_torque_ratio))
