"""Closed loops on robots with continuous joints (nq ≠ nv), and torque saturation at the effort limits."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import (
    SimulationResult,
    SlidingModeControl,
    build_controller,
    build_plant,
    design,
    get_scenario,
    run_scenario,
    simulate,
)
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel

DURATION = 0.5  # [s]
#: The tracking scenario on an exact plant: no friction, no disturbance, no mismatch.
EXACT = get_scenario("tracking").with_changes(duration=DURATION, friction=None, disturbance=None)


def continuous_pairs(robot: RobotModel) -> list[int]:
    """Index in q of the cosine of each continuous joint (its sine follows)."""
    return [j.idx_q for j in robot.model.joints[1:] if j.nq == 2 and j.nv == 1]


@pytest.fixture(scope="module", params=["double_pendulum_continuous", "kinova"])
def ctc_run(request: pytest.FixtureRequest) -> tuple[RobotModel, SimulationResult]:
    """Computed torque on the exact tracking plant for 0.5 s, built by build_controller and simulate."""
    robot = load_robot(request.param)
    plan = design(robot, EXACT)
    controller = build_controller("ctc", plan)
    result = simulate(controller, build_plant(EXACT, plan), plan.trajectory(0.0)[0], DURATION, dt=1e-4)
    return robot, result


def test_configuration_stays_on_the_manifold(ctc_run: tuple[RobotModel, SimulationResult]) -> None:
    """Every (cos, sin) pair of a continuous joint keeps unit norm to 1e-9 over the whole run.

    q (size nq) cannot take q + v dt (v has size nv); Pinocchio's integrate rotates each pair
    along the circle, so 5000 steps leave its norm at 1 up to rounding.
    """
    robot, result = ctc_run
    assert result.success and result.q.shape == (result.t.size, robot.nq)
    pairs = continuous_pairs(robot)
    assert pairs
    for i in pairs:
        np.testing.assert_allclose(np.hypot(result.q[:, i], result.q[:, i + 1]), 1.0, rtol=0.0, atol=1e-9)


def test_errors_have_one_column_per_degree_of_freedom(ctc_run: tuple[RobotModel, SimulationResult]) -> None:
    """e, q̇, s and τ have nv columns while q and q_d have nq."""
    robot, result = ctc_run
    assert robot.nq > robot.nv
    for name in ("e", "dq", "s", "tau"):
        assert getattr(result, name).shape == (result.t.size, robot.nv), name
    assert result.q_d.shape == (result.t.size, robot.nq)


def test_error_is_the_tangent_difference(ctc_run: tuple[RobotModel, SimulationResult]) -> None:
    """e[k] is Pinocchio's difference from q[k] to q_d[k] (the wrapped angle error on the circle)."""
    robot, result = ctc_run
    for k in range(0, result.t.size, 500):
        np.testing.assert_allclose(result.e[k], robot.difference(result.q[k], result.q_d[k]), atol=1e-12)


def test_computed_torque_tracks_on_the_exact_plant(ctc_run: tuple[RobotModel, SimulationResult]) -> None:
    """On the exact plant computed torque keeps |e| below 1e-3 rad.

    With u_eq cancelling the dynamics exactly, the only error source is the discretization
    (semi-implicit Euler with the torque held over dt = 1e-4 s), of order dt × the
    trajectory's speed and acceleration (π, π² rad/s, rad/s²): about 1e-4 rad.
    """
    _, result = ctc_run
    assert np.abs(result.e).max() < 1e-3


def test_run_scenario_handles_continuous_joints() -> None:
    """run_scenario on double_pendulum_continuous with computed torque succeeds and keeps the manifold."""
    robot = load_robot("double_pendulum_continuous")
    result = run_scenario(EXACT, "ctc", robot)
    assert result.success and result.e.shape[1] == 2
    for i in continuous_pairs(robot):
        np.testing.assert_allclose(np.hypot(result.q[:, i], result.q[:, i + 1]), 1.0, atol=1e-9)


def test_torque_saturation_respects_the_effort_limits() -> None:
    """With torque_limits, SMC on ur5 (K_r = 15000 N·m) applies at most, and reaches, 150/28 N·m.

    The design refuses a K_r beyond the torque budget of a saturating plant (issue 29), so the
    controller is built with it directly, below the design."""
    robot = load_robot("ur5")
    scenario = get_scenario("tracking").with_changes(duration=0.2, torque_limits=True)
    plan = design(robot, scenario)
    controller = SlidingModeControl(plan.tracking(), np.full(robot.nv, 15000.0))
    result = simulate(controller, build_plant(scenario, plan), plan.start, scenario.duration)
    applied = np.abs(result.tau).max(axis=0)
    assert np.all(applied <= robot.effort_limit)
    np.testing.assert_array_equal(applied, robot.effort_limit)  # saturated, so the check is not vacuous
    np.testing.assert_array_equal(robot.effort_limit, [150.0, 150.0, 150.0, 28.0, 28.0, 28.0])


def test_without_torque_limits_the_command_is_applied_whole() -> None:
    """Without torque_limits the same SMC run applies torques far above ur5's effort limits."""
    robot = load_robot("ur5")
    scenario = get_scenario("tracking").with_changes(duration=0.2, k_r=15000.0, torque_limits=False)
    result = run_scenario(scenario, "smc", robot)
    assert np.all(np.abs(result.tau).max(axis=0) > 10.0 * robot.effort_limit)
