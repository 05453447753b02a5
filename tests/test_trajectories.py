"""Tests of afsmc.model.trajectories: analytic derivatives and the paper's two reference motions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from afsmc import (
    CallableTrajectory,
    CosineTrajectory,
    InvalidParameterError,
    QuinticTrajectory,
    RobotModel,
    TanhPickPlace,
    cosine_around_home,
    pick_place_around_home,
)
from afsmc.model.trajectories import Trajectory, sample

H = 1e-5
TRAJECTORIES = {
    "cosine": (CosineTrajectory(3, amplitude=[1.0, 0.5, -0.3], omega=math.pi, offset=[0.0, 0.2, 1.0]), 4.0),
    "tanh": (TanhPickPlace(3, amplitude=[1.0, 0.8, 1.2], offset=1.0), 12.0),
    "quintic": (QuinticTrajectory(start=[0.0, 1.0, -0.5], goal=[1.0, -1.0, 0.5], duration=2.0, t0=0.5), 3.0),
}


def random_times(end: float, count: int = 40) -> np.ndarray:
    """Seeded random times inside (0, end)."""
    return np.random.default_rng(5).uniform(0.01 * end, 0.99 * end, count)


def central_difference(traj: Trajectory, t: float, k: int) -> np.ndarray:
    """Central difference of output k of the trajectory at time t."""
    return (traj(t + H)[k] - traj(t - H)[k]) / (2.0 * H)


@pytest.mark.parametrize("name", list(TRAJECTORIES))
def test_velocity_matches_finite_difference(name: str) -> None:
    """The analytic q̇_d equals the central difference of q_d."""
    traj, end = TRAJECTORIES[name]
    for t in random_times(end):
        _, dq, ddq = traj(t)
        tol = 1e-6 * (1.0 + np.max(np.abs(ddq)))
        np.testing.assert_allclose(dq, central_difference(traj, t, 0), atol=tol)


@pytest.mark.parametrize("name", list(TRAJECTORIES))
def test_acceleration_matches_finite_difference(name: str) -> None:
    """The analytic q̈_d equals the central difference of q̇_d."""
    traj, end = TRAJECTORIES[name]
    for t in random_times(end):
        _, _, ddq = traj(t)
        tol = 1e-6 * (1.0 + np.max(np.abs(ddq)))
        np.testing.assert_allclose(ddq, central_difference(traj, t, 1), atol=tol)


def test_cosine_defaults_are_paper_tracking() -> None:
    """CosineTrajectory with defaults is q_d = cos(π t) on every joint."""
    traj = CosineTrajectory(3)
    for t in random_times(4.0, 10):
        q, dq, ddq = traj(t)
        np.testing.assert_allclose(q, [math.cos(math.pi * t)] * 3, rtol=1e-15)
        np.testing.assert_allclose(dq, [-math.pi * math.sin(math.pi * t)] * 3, rtol=1e-14)
        np.testing.assert_allclose(ddq, [-(math.pi**2) * math.cos(math.pi * t)] * 3, rtol=1e-14)


def test_tanh_defaults_are_paper_pick_and_place() -> None:
    """TanhPickPlace with defaults is q_d = 2 + (−1 + tanh(10 cos(0.25 t))) on every joint."""
    traj = TanhPickPlace(3)
    for t in np.concatenate([[0.0, 2 * math.pi, 4 * math.pi], random_times(12.0, 20)]):
        expected = 2.0 + (-1.0 + math.tanh(10.0 * math.cos(0.25 * t)))
        np.testing.assert_allclose(traj(float(t))[0], [expected] * 3, rtol=1e-14, atol=1e-15)


def test_quintic_rests_at_start_and_goal() -> None:
    """The quintic rests at start at and before t0, and rests at goal at and after t0 + T."""
    start, goal = np.array([0.0, 1.0, -0.5]), np.array([1.0, -1.0, 0.5])
    traj = QuinticTrajectory(start=start, goal=goal, duration=2.0, t0=0.5)
    for t in (0.0, 0.5):
        q, dq, ddq = traj(t)
        np.testing.assert_allclose(q, start, atol=1e-15)
        np.testing.assert_allclose(dq, 0.0, atol=1e-15)
        np.testing.assert_allclose(ddq, 0.0, atol=1e-15)
    for t in (2.5, 10.0):
        q, dq, ddq = traj(t)
        np.testing.assert_allclose(q, goal, atol=1e-15)
        np.testing.assert_allclose(dq, 0.0, atol=1e-15)
        np.testing.assert_allclose(ddq, 0.0, atol=1e-15)


def test_quintic_midpoint_is_halfway() -> None:
    """Halfway through the move the quintic is at the midpoint with peak speed 15/8 · Δ / T."""
    traj = QuinticTrajectory(start=[0.0, 2.0], goal=[1.0, -2.0], duration=2.0)
    q, dq, ddq = traj(1.0)
    np.testing.assert_allclose(q, [0.5, 0.0], atol=1e-15)
    np.testing.assert_allclose(dq, [15.0 / 16.0, -15.0 / 4.0], rtol=1e-14)
    np.testing.assert_allclose(ddq, [0.0, 0.0], atol=1e-14)


def test_callable_trajectory_passes_values_through() -> None:
    """A well-formed user function is wrapped and returns float arrays of its values."""
    traj = CallableTrajectory(lambda t: ([t, 2 * t, 3 * t], [1, 2, 3], [0, 0, 0]), 3)
    q, dq, ddq = traj(0.5)
    np.testing.assert_allclose(q, [0.5, 1.0, 1.5])
    assert dq.dtype == np.float64 and ddq.shape == (3,)


def test_callable_trajectory_rejects_wrong_length() -> None:
    """A user function whose outputs have the wrong length raises InvalidParameterError naming the output."""
    with pytest.raises(
        InvalidParameterError, match=r"^trajectory q_d must be 3 finite values at t = 0 s"
    ) as info:
        CallableTrajectory(lambda t: (np.zeros(2), np.zeros(2), np.zeros(2)), 3)
    assert info.value.field == "trajectory q_d"
    with pytest.raises(InvalidParameterError, match=r"^trajectory ddq_d must be"):
        CallableTrajectory(lambda t: (np.zeros(3), np.zeros(3), np.zeros((3, 3))), 3)


def test_callable_trajectory_rejects_wrong_tuple() -> None:
    """A user function that does not return a (q_d, dq_d, ddq_d) triple raises InvalidParameterError."""
    with pytest.raises(InvalidParameterError, match=r"^trajectory must be a function returning") as info:
        CallableTrajectory(lambda t: (np.zeros(3), np.zeros(3)), 3)  # type: ignore[arg-type, return-value]
    assert info.value.field == "trajectory"


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda: CosineTrajectory(3, omega=0.0), "omega"),
        (lambda: CosineTrajectory(3, amplitude=[1.0, 2.0]), "amplitude"),
        (lambda: TanhPickPlace(3, sharpness=-1.0), "sharpness"),
        (lambda: QuinticTrajectory(start=[0.0, 0.0], goal=[1.0, 1.0, 1.0], duration=1.0), "goal"),
        (lambda: QuinticTrajectory(start=[0.0], goal=[1.0], duration=0.0), "duration"),
    ],
)
def test_bad_parameters_raise(build, field: str) -> None:  # type: ignore[no-untyped-def]
    """Invalid trajectory parameters raise InvalidParameterError naming the field."""
    with pytest.raises(InvalidParameterError, match=rf"^{field} must be") as info:
        build()
    assert info.value.field == field


def test_sample_stacks_time_by_joint() -> None:
    """sample() returns arrays indexed [time, joint] equal to pointwise evaluation."""
    traj = CosineTrajectory(3, amplitude=[1.0, 2.0, 3.0])
    times = np.linspace(0.0, 1.0, 11)
    q, dq, ddq = sample(traj, times)
    assert q.shape == dq.shape == ddq.shape == (11, 3)
    for k, t in enumerate(times):
        np.testing.assert_array_equal(q[k], traj(float(t))[0])


def test_callable_trajectory_outputs_have_joint_shape() -> None:
    """A user function that passes the construction check yields vectors of n entries (or is rejected)."""
    try:
        traj = CallableTrajectory(lambda t: (0.0, 0.0, 0.0), 3)
    except InvalidParameterError:
        return
    for value in traj(0.1):
        assert value.shape == (3,)


def test_sampling_gives_the_bits_of_one_call_per_time() -> None:
    """sample() of each analytic motion, around home and scaled, equals a call per time bit for bit."""
    robot = RobotModel.planar_arm()
    times = np.linspace(0.0, 13.0, 2601)
    motions = [
        CosineTrajectory(3, [0.3, -0.2, 1.0], 2.5, [0.1, 0.0, -0.4]),
        TanhPickPlace(3, [1.0, 0.5, -0.7], [0.2, 1.0, 0.0], 7.0, 0.4),
        cosine_around_home(robot).scaled([0.5, 1.0, 0.25]),
        pick_place_around_home(robot),
    ]
    for motion in motions:
        got = sample(motion, times)
        rows = [motion(float(t)) for t in times]
        for k in range(3):
            np.testing.assert_array_equal(got[k], np.array([row[k] for row in rows]))
