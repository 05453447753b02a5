"""Tests of afsmc.control.supervisor and the frontier supervisor: the gain from e and the chattering."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import GainSupervisor, InvalidParameterError, RobotModel, design, get_scenario
from afsmc.control.kernels import ControlKernel
from afsmc.experiments.runner import build_controller
from afsmc.fuzzy import (
    CHATTERING_TERMS,
    FRONTIER_SUPERVISOR_TABLE,
    GAIN_TERMS,
    SIGNED_TERMS,
    frontier_supervisor,
)

#: Gain range [N·m] and chattering scale C [N·m/s] of the unit cases.
LOW, HIGH, SCALE = 1000.0, 3000.0, 500.0


def chattering_supervisor(filter_time: float = 0.0, chattering_filter_time: float = 0.01) -> GainSupervisor:
    """The frontier supervisor on one joint: E = 0.1 rad, C = 500 N·m/s."""
    return GainSupervisor(
        0.1, 1.0, (LOW, HIGH), 1, filter_time, frontier_supervisor(), SCALE, chattering_filter_time
    )


def test_every_cell_of_the_frontier_table_is_its_rule() -> None:
    """Each cell is round(6 (1 − c (1 − |e|))) of the gain terms, |e| and c at the nodes 0, ⅓, ⅔, 1."""
    for i, row in enumerate(FRONTIER_SUPERVISOR_TABLE.labels):
        for j, label in enumerate(row):
            c, e = i / 3.0, abs(j - 3) / 3.0
            assert label == GAIN_TERMS[round(6.0 * (1.0 - c * (1.0 - e)))], (
                CHATTERING_TERMS[i],
                SIGNED_TERMS[j],
            )


def test_a_calm_torque_takes_the_top_gain_and_a_chattering_one_the_bottom() -> None:
    """No chattering: K_high at any error; chattering at C: K_low at e = 0, K_high again at |e| = E."""
    system = frontier_supervisor()
    values = system.evaluate_each(np.array([0.0, 0.4, 0.0, -1.0, 0.0]), np.array([0.0, 0.0, 1.0, 1.0, 5.0]))
    np.testing.assert_allclose(values, [1.0, 1.0, 0.0, 1.0, 0.0], atol=1e-15)


def test_the_chattering_is_the_low_passed_rate_of_change_of_the_reaching_torque() -> None:
    """c_k = c_{k−1} + h/(τ_c + h) (|u_k − u_{k−1}|/h − c_{k−1}), the first torque setting no rate."""
    supervisor = chattering_supervisor(chattering_filter_time=0.01)
    torques = [0.0, 2.0, -1.0, -1.0, 4.0]
    h, c = 1e-3, 0.0
    for k, u in enumerate(torques):
        supervisor(k * h, np.zeros(1), np.zeros(1))
        supervisor.observe(np.array([u]))
        if k:
            c += h / (0.01 + h) * (abs(u - torques[k - 1]) / h - c)
        assert supervisor.chattering[0] == pytest.approx(c, rel=1e-14)
    supervisor.reset()
    assert supervisor.chattering[0] == 0.0


def test_the_gain_falls_while_the_reaching_torque_chatters() -> None:
    """At e = 0 a torque alternating by ±200 N·m every ms drives the gain from K_high toward K_low."""
    supervisor = chattering_supervisor()
    gains = []
    for k in range(200):
        gains.append(supervisor(k * 1e-3, np.zeros(1), np.zeros(1))[0])
        supervisor.observe(np.array([100.0 * (-1) ** k]))
    assert gains[0] == HIGH
    assert gains[-1] == pytest.approx(LOW, abs=1.0)


def test_a_chattering_supervisor_needs_a_positive_filter_time() -> None:
    """A zero chattering filter time is refused naming the field."""
    with pytest.raises(InvalidParameterError, match="chattering_filter_time must be a positive number"):
        chattering_supervisor(chattering_filter_time=0.0)


@pytest.mark.parametrize("rules", ["frontier", "paper"])
def test_the_kernel_gives_the_supervisors_bits(arm: RobotModel, rules: str) -> None:
    """AFSMC's kernel reproduces the controller's steps with either supervisor, chattering state included."""
    plan = design(arm, get_scenario("pick-place").with_changes(supervisor=rules))
    controller, kernel = build_controller("afsmc", plan), ControlKernel([build_controller("afsmc", plan)])
    controller.reset()
    rng = np.random.default_rng(3)
    for k in range(300):
        t = 1e-3 * k
        q_d, dq_d, _ = plan.trajectory(t)
        q, dq = q_d + rng.normal(0.0, 0.01, 3), dq_d + rng.normal(0.0, 0.1, 3)
        for expected, got in zip(controller.step(t, q, dq), kernel.step(t, q, dq), strict=True):
            np.testing.assert_array_equal(got, expected, err_msg=f"step {k}")
    assert (plan.supervisor_rules, np.any(controller.supervisor.chattering > 0)) == (
        rules,
        rules == "frontier",
    )
