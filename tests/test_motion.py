"""Tests of afsmc.model.fitted_motion: the paper's motions around a robot's home, fitted to its limits."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import CosineTrajectory, InvalidParameterError, RobotModel, get_scenario
from afsmc.model.fitted_motion import (
    LIMIT_MARGIN,
    AroundHome,
    check_within_limits,
    cosine_around_home,
    pick_place_around_home,
    room_to_limits,
)
from afsmc.model.registry import load_robot
from afsmc.model.trajectories import sample

TRACKING_DURATION = get_scenario("tracking").duration  # 4 s
PICK_PLACE_DURATION = get_scenario("pick-place").duration  # 12 s


def unit_pairs(robot: RobotModel, q: np.ndarray) -> np.ndarray:
    """Norms of the (cos, sin) pairs of the continuous joints in configurations q[step, :]."""
    pairs = [j.idx_q for j in robot.model.joints[1:] if j.nq == 2]
    return np.array([np.hypot(q[:, i], q[:, i + 1]) for i in pairs]).T


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_fitted_cosine_stays_within_the_limits(name: str) -> None:
    """The cosine around home, amplitude shrunk where needed, stays inside the limits for 4 s."""
    robot = load_robot(name)
    check_within_limits(cosine_around_home(robot), robot, TRACKING_DURATION)


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_fitted_pick_place_stays_within_the_limits(name: str) -> None:
    """The pick-and-place around home, toward the roomier side, stays inside the limits for 12 s."""
    robot = load_robot(name)
    check_within_limits(pick_place_around_home(robot), robot, PICK_PLACE_DURATION, samples=2000)


def test_fitted_amplitude_uses_the_margin_of_the_tightest_side() -> None:
    """On panda the cosine amplitude is min(1 rad, LIMIT_MARGIN × the nearer limit's distance)."""
    robot = load_robot("panda")
    low, high = robot.position_limits
    room = np.minimum(robot.home - low, high - robot.home)
    expected = np.minimum(1.0, LIMIT_MARGIN * room)
    assert np.any(expected < 1.0)  # panda_joint4 at -2.356 rad is 0.715 rad from its lower limit
    np.testing.assert_allclose(cosine_around_home(robot).offsets.amplitude, expected, rtol=1e-15)


def test_pick_place_heads_toward_the_roomier_side() -> None:
    """Each pick-and-place joint moves from home toward whichever limit is farther away."""
    robot = load_robot("panda")
    below, above = room_to_limits(robot, robot.home)
    amplitude = pick_place_around_home(robot).offsets.amplitude
    np.testing.assert_array_equal(np.sign(amplitude), np.where(above >= below, 1.0, -1.0))


def test_planar_arm_keeps_the_paper_cosine() -> None:
    """On the planar arm (limits ±π, home 0) the cosine is the paper's q_d = cos(π t) on each joint."""
    robot = load_robot("planar_3dof")
    times = np.linspace(0.0, TRACKING_DURATION, 101)
    q_d = sample(cosine_around_home(robot), times)[0]
    np.testing.assert_allclose(q_d, np.cos(np.pi * times)[:, None].repeat(3, axis=1), atol=1e-15)


def test_planar_arm_keeps_the_paper_pick_place() -> None:
    """On the planar arm the pick-and-place is the paper's q_d = 2 + (-1 + tanh(10 cos(0.25 t)))."""
    robot = load_robot("planar_3dof")
    times = np.linspace(0.0, PICK_PLACE_DURATION, 101)
    q_d = sample(pick_place_around_home(robot), times)[0]
    paper = 2.0 + (-1.0 + np.tanh(10.0 * np.cos(0.25 * times)))
    np.testing.assert_allclose(q_d, paper[:, None].repeat(3, axis=1), atol=1e-14)


def test_leaving_the_limits_names_the_joint_and_the_time() -> None:
    """A motion past ur5's elbow limit (π rad) raises InvalidParameterError naming the joint and when.

    q_elbow = π/2 − 2 cos(π t) first exceeds π at t = arccos(−0.7854)/π ≈ 0.7875 s; the first
    of 400 samples on [0, 2] s beyond it is sample 158, t = 0.792 s; the farthest sample, 3.5707 rad, is
    beside t = 1 s where q = π/2 + 2 (the first sample past, 3.1587 rad, read as inside the rounded limit).
    """
    robot = load_robot("ur5")
    amplitude = np.zeros(6)
    amplitude[2] = -2.0
    motion = AroundHome(robot, CosineTrajectory(6, amplitude))
    with pytest.raises(InvalidParameterError) as exc:
        check_within_limits(motion, robot, 2.0)
    assert exc.value.field == "trajectory of joint elbow_joint"
    assert str(exc.value) == (
        "trajectory of joint elbow_joint must be within its limits [-3.142, 3.142] "
        "(it leaves them at t = 0.792 s and goes as far as the value given); got 3.5707"
    )


def test_around_home_adds_offsets_for_revolute_joints() -> None:
    """For revolute joints q_d(t) = home + δ(t), with δ's velocity and acceleration unchanged."""
    robot = load_robot("ur5")
    offsets = CosineTrajectory(6, 0.3, omega=2.0)
    q, dq, ddq = AroundHome(robot, offsets)(0.4)
    delta, d_delta, dd_delta = offsets(0.4)
    np.testing.assert_array_equal(q, robot.home + delta)
    np.testing.assert_array_equal(dq, d_delta)
    np.testing.assert_array_equal(ddq, dd_delta)


@pytest.mark.parametrize("name", ["double_pendulum_continuous", "kinova"])
def test_continuous_joints_move_on_the_unit_circle(name: str) -> None:
    """With continuous joints (nq ≠ nv) q_d = integrate(home, δ(t)): every (cos, sin) pair has unit norm."""
    robot = load_robot(name)
    assert robot.nq > robot.nv
    times = np.linspace(0.0, TRACKING_DURATION, 201)
    q_d = sample(cosine_around_home(robot), times)[0]
    assert q_d.shape == (times.size, robot.nq)
    np.testing.assert_allclose(unit_pairs(robot, q_d), 1.0, atol=1e-12)


def test_continuous_joint_angle_is_home_plus_offset() -> None:
    """A continuous joint's angle atan2(sin, cos) along q_d is its home angle plus δ(t), wrapped."""
    robot = load_robot("kinova")
    motion = cosine_around_home(robot)
    joint = robot.model.joints[robot.model.getJointId("j2s6s200_joint_1")]
    i, k = joint.idx_q, joint.idx_v
    home_angle = np.arctan2(robot.home[i + 1], robot.home[i])
    for t in np.linspace(0.0, 2.0, 9):
        q = motion(t)[0]
        delta = motion.offsets(t)[0][k]
        expected = np.angle(np.exp(1j * (home_angle + delta)))
        assert np.arctan2(q[i + 1], q[i]) == pytest.approx(expected, abs=1e-12)


def test_continuous_joints_are_not_limit_checked_as_angles() -> None:
    """A continuous joint has no angle limit: a 3 rad cosine is kept whole and passes the check."""
    robot = load_robot("double_pendulum_continuous")
    below, above = room_to_limits(robot, robot.home)
    assert np.all(np.isinf(below)) and np.all(np.isinf(above))
    motion = cosine_around_home(robot, amplitude=3.0)
    np.testing.assert_array_equal(motion.offsets.amplitude, [3.0, 3.0])
    check_within_limits(motion, robot, TRACKING_DURATION)


def test_within_limits_rejects_a_trajectory_of_the_wrong_size() -> None:
    """A trajectory whose configurations are not of size nq is rejected with the expected size."""
    robot = load_robot("ur5")
    with pytest.raises(InvalidParameterError) as exc:
        check_within_limits(CosineTrajectory(3), robot, 1.0)
    assert str(exc.value) == "trajectory must be configurations of size nq = 6; got 3"


def test_home_outside_the_limits_is_reported() -> None:
    """Fitting a motion at a home outside a joint's limits raises InvalidParameterError naming the joint.

    example-robot-data's kinova SRDF posture 'arm_up' puts j2s6s200_joint_3 at -1.5707 rad,
    below its URDF range [0.3316, 5.9516] rad (afsmc's kinova preset wraps it by 2π).
    """
    robot = load_robot("kinova")
    robot.home = robot.home.copy()
    robot.home[3] = -1.5707
    with pytest.raises(InvalidParameterError, match="home of joint j2s6s200_joint_3"):
        cosine_around_home(robot)
