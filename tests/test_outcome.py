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
    """The paper's relay SMC sampled at 1 kHz on its arm: a band beyond 0.5 rad ends 'lost tracking'."""
    result = run_scenario(get_scenario("tracking").with_changes(duration=1.5), "smc", control_dt=1e-3)
    late = np.abs(result.e[result.t >= 0.75]).max()
    assert late > 0.5 and result.status == "lost tracking" and not result.success
    assert "tolerance 0.5 rad" in result.message


def test_the_cli_exits_1_on_a_run_that_did_not_track(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """`afsmc run` writes the files of a failed run, says why, and exits 1."""
    argv = ["run", "--controller", "smc", "--control-dt", "1e-3", "--duration", "1.5"]
    argv += ["--out", str(tmp_path), "--quiet"]
    assert main(argv) == 1
    assert "lost tracking (|e| of joint" in capsys.readouterr().out
    assert (tmp_path / "planar_3dof_tracking_smc.json").is_file()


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


def _slider_arm(tmp_path: Path) -> RobotModel:
    """The planar arm with its last joint made prismatic along x, stroke [-0.5, 0.5] m."""
    from bad_input_files import ARM

    text = ARM.replace('<joint name="joint3" type="revolute">', '<joint name="joint3" type="prismatic">')
    limit = '<limit lower="-3.14159" upper="3.14159" velocity="10" effort="25000"/>'
    slider = '<limit lower="-0.5" upper="0.5" velocity="1" effort="25000"/>'
    anchor = '\n  </joint>\n\n  <link name="link3">'
    text = text.replace(limit + anchor, slider + anchor)
    assert 'type="prismatic"' in text and 'lower="-0.5"' in text
    path = tmp_path / "slider.urdf"
    path.write_text(text)
    return RobotModel.from_urdf(path)


def test_a_prismatic_joint_is_reported_in_metres(tmp_path: Path) -> None:
    """A late error on a prismatic joint is stated in m (its tolerance too), not rad."""
    robot = _slider_arm(tmp_path)
    assert robot.joint_units == ["rad", "rad", "m"]
    t, q, e, tau = _run()
    e[80, 2] = 0.7
    outcome = assess(robot, t, q, e, tau, None, TrackingCheck())
    assert outcome.status == "lost tracking"
    assert "|e| of joint joint3 reached 0.7 m" in outcome.message and "tolerance 0.5 m" in outcome.message


def test_a_joint_pushed_off_its_limits_is_named_with_the_joint_that_lost_tracking(tmp_path: Path) -> None:
    """The slider leaves its range by 2.5 mm while joint2 lost 0.8 rad: the status is joint limits, and the
    message names both, each in its unit."""
    robot = _slider_arm(tmp_path)
    t, q, e, tau = _run()
    q[60, 2] = 0.5025
    e[70:, 1] = 0.8
    outcome = assess(robot, t, q, e, tau, None, TrackingCheck())
    assert outcome.status == "joint limits"
    assert "joint joint3 left its limits [-0.5, 0.5] m by 0.0025 m at t = 0.6 s" in outcome.message
    assert "|e| of joint joint2 reached 0.8 rad" in outcome.message


def test_limits_are_checked_beside_continuous_joints(tmp_path: Path) -> None:
    """With a continuous joint (q holds its cos, sin), the ranged joints are still held to their limits."""
    from bad_input_files import ARM

    text = ARM.replace('<joint name="joint1" type="revolute">', '<joint name="joint1" type="continuous">')
    path = tmp_path / "continuous.urdf"
    path.write_text(text)
    robot = RobotModel.from_urdf(path)
    assert robot.nq == 4
    t = np.linspace(0.0, 1.0, 101)
    q = np.tile([1.0, 0.0, 0.0, 0.0], (101, 1))
    q[50, 2] = 3.5  # joint2 beyond 3.14159
    outcome = assess(robot, t, q, np.zeros((101, 3)), np.zeros((101, 3)), None, TrackingCheck())
    assert outcome.status == "joint limits" and "joint joint2" in outcome.message
