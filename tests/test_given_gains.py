"""Gains and loop settings given directly (afsmc.design.given_gains) meet the derived ones' limits or are
refused with the limit, through the API as through the command line."""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pytest

from afsmc import InvalidParameterError, design, get_scenario
from afsmc.design.conditions import SLOWEST_BANDWIDTH, TIME_SCALE_SEPARATION
from afsmc.design.given_gains import surface_bandwidth
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.registry import load_robot

TRACKING = get_scenario("tracking").with_changes(duration=1.0)


def test_a_given_surface_faster_than_the_loop_allows_is_refused_with_its_bound() -> None:
    """kp = 1e6 (λ = 5e5 rad/s) is refused with the K_p that gives the 900 rad/s a 10 kHz loop allows."""
    scenario = TRACKING.with_changes(design="derived", kp=1e6)
    with pytest.raises(
        InvalidParameterError, match=r"^kp must be at most 1800 \(.* between 0\.001 and 900 rad/s"
    ):
        design(load_robot("planar_3dof"), scenario)


@pytest.mark.parametrize(
    ("field", "value", "bound"), [("ki", 1e12, "at most"), ("kd", 1e-9, "at least"), ("kd", 1e12, "at most")]
)
def test_each_given_surface_gain_is_bounded_on_the_side_it_breaks(
    field: str, value: float, bound: str
) -> None:
    """K_i too large, K_d too small (too fast) or too large (slower than the floor): the gain is named."""
    with pytest.raises(InvalidParameterError, match=rf"^{field} must be {bound} "):
        design(load_robot("planar_3dof"), TRACKING.with_changes(**{field: value}))


def test_the_derived_surface_meets_the_limits_it_imposes_on_given_ones() -> None:
    """The derived bandwidth lies between the floor and a tenth of every joint's loop: the design's rule."""
    for name in ("planar_3dof", "ur5", "panda"):
        plan = design(load_robot(name), TRACKING.with_changes(design="derived"))
        lam = surface_bandwidth(plan.gains)
        assert np.all(lam >= SLOWEST_BANDWIDTH)
        assert np.all(lam <= TIME_SCALE_SEPARATION * plan.loop_bandwidth * (1 + 1e-9))


def test_a_given_gain_of_the_paper_design_within_the_limits_is_honoured() -> None:
    """A given K_p inside the range replaces the paper's and the design records its bandwidth."""
    plan = design(load_robot("planar_3dof"), TRACKING.with_changes(kp=600.0))
    np.testing.assert_allclose(plan.gains.kp, 600.0)
    np.testing.assert_allclose(plan.bandwidth, 600.0 / (2 * 20.0))


def test_a_reaching_gain_beyond_the_torque_budget_is_refused_where_the_urdf_states_an_effort() -> None:
    """K_r above τ̄ − max|u_eq| only saturates: refused naming the joint and its budget."""
    robot = load_robot("ur5")
    plan = design(robot, TRACKING)
    over = float(np.max(plan.budget)) * 1.5
    with pytest.raises(InvalidParameterError, match=r"^k_r must be at most the torque budget of joint "):
        design(robot, TRACKING.with_changes(k_r=over))
    low, high = float(np.min(plan.budget)) / 4, float(np.min(plan.budget)) / 2
    assert design(robot, TRACKING.with_changes(kf_range=(low, high))).kf_high[0] == high


@pytest.mark.parametrize(
    ("loop", "field"),
    [
        (DigitalLoop(velocity="difference", velocity_filter_time=100.0), "velocity_filter_time"),
        (DigitalLoop(velocity="observer", observer_bandwidth=1e-6), "observer_bandwidth"),
    ],
)
def test_an_estimator_slower_than_the_slowest_surface_is_refused(loop: DigitalLoop, field: str) -> None:
    """A filter whose lag or an observer whose bandwidth leaves no surface above 1e-3 rad/s is refused."""
    with pytest.raises(InvalidParameterError, match=rf"^{field} must be "):
        design(load_robot("planar_3dof"), TRACKING, 1e-3, loop)


@pytest.mark.parametrize(
    ("field", "value"),
    [("noise_q", 1e308), ("quantization", 1e308), ("noise_dq", 1e308), ("quantization", 5e-324)],
)
def test_a_loop_level_whose_square_the_design_cannot_take_is_refused(field: str, value: float) -> None:
    """DigitalLoop refuses noise and steps beyond half a turn (1000 rad/s) or below 2π/2^52, naming them."""
    with pytest.raises(InvalidParameterError, match=rf"^{field} must be .*; got {re.escape(repr(value))}$"):
        DigitalLoop(**{field: value})  # type: ignore[arg-type]


def test_a_gain_beyond_any_physical_magnitude_is_refused_by_the_scenario() -> None:
    """A gain of 1e154 (whose square times a noise overflows) is refused when the scenario is made."""
    with pytest.raises(InvalidParameterError, match=r"^kd must be at most 1e\+100 in magnitude"):
        TRACKING.with_changes(kd=1e154)
    with pytest.raises(InvalidParameterError, match=r"^kf_range must be at most 1e\+100"):
        replace(TRACKING, kf_range=(1.0, 1e200))
