"""Tests of afsmc.design.equal_terms: one gain rule for every controller of a comparison."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import InvalidParameterError, RobotModel, design, get_scenario, load_robot
from afsmc.design.equal_terms import Shares, equal_terms
from afsmc.design.normalization import inverse_inertias, spectral_loop_gain
from afsmc.design.sizing import Design
from afsmc.design.super_twisting import super_twisting_gains
from afsmc.model.trajectories import sample


@pytest.fixture(scope="module", params=["planar_3dof", "ur5"])
def plan(request: pytest.FixtureRequest) -> Design:
    """The paper's arm (paper preset) and ur5 (derived), tracking at 1 kHz."""
    robot = RobotModel.planar_arm() if request.param == "planar_3dof" else load_robot(request.param)
    return design(robot, get_scenario("tracking").with_changes(duration=2.0), 1e-3)


def _loop_gain(plan: Design, gain: np.ndarray, layer: np.ndarray) -> float:
    times = np.linspace(0.0, plan.scenario.duration, 201)
    inverses = inverse_inertias(plan.robot, [*sample(plan.trajectory, times)[0], plan.start])
    return spectral_loop_gain(inverses, plan.gains.kd, gain, layer, plan.control_dt)


def test_every_law_reaches_the_budget_at_the_layers_edge_with_the_same_slope(plan: Design) -> None:
    """K_r = K_f = K̄; smc-dob's K_r + Δ̄ = K̄ at the slope K̄/S; STA's α√S + Δ̄ = K̄ (above its own α)."""
    g = equal_terms(plan)
    top, layer, delta = plan.kf_high, plan.surface_scale, plan.uncertainty.total
    np.testing.assert_allclose(g.plan.k_r, top)
    np.testing.assert_allclose(g.plan.k_f, top)
    np.testing.assert_allclose(g.observer_gain + delta, top)
    np.testing.assert_allclose(g.observer_gain / g.observer_layer, top / layer)
    alpha = super_twisting_gains(plan).root_gain
    assert np.all(g.root_gain >= alpha)
    np.testing.assert_allclose(g.root_gain * np.sqrt(layer) + delta, top, rtol=1e-12)
    np.testing.assert_allclose(g.integral_gain, super_twisting_gains(plan).integral_gain)
    np.testing.assert_allclose(g.plan.ctc.rate, plan.loop_bandwidth)


def test_the_linear_laws_share_the_loop_gain_limit(plan: Design) -> None:
    """smc-bl, fsmc, afsmc at the top and ctc reach the same per-period loop gain, at most ρ."""
    g = equal_terms(plan)
    reached = _loop_gain(plan, g.plan.k_r, g.plan.boundary_layer)
    loops = g.loop_gains()
    assert reached == pytest.approx(plan.loop_gain, rel=1e-9)
    assert reached <= plan.loop_gain_limit * (1 + 1e-9)
    for name in ("smc-bl", "fsmc", "afsmc", "ctc", "smc-dob"):
        assert loops[name] == pytest.approx(plan.loop_gain_limit, rel=1e-6), name
    assert loops["smc-sta"] < plan.loop_gain_limit and np.isnan(loops["smc"])


def test_the_design_keeps_its_own_gains(plan: Design) -> None:
    """The rule changes a copy: the paper preset keeps K_r = 15000, AFSMC's supervisor is the design's."""
    g = equal_terms(plan)
    if plan.mode == "paper":
        np.testing.assert_array_equal(plan.k_r, 15000.0)
        np.testing.assert_array_equal(g.plan.k_r, 7500.0)
    for field in ("kf_low", "kf_high", "surface_scale", "rate_scale", "error_scale", "error_rate_scale"):
        np.testing.assert_allclose(getattr(g.plan, field), getattr(plan, field), rtol=1e-12, err_msg=field)


def test_a_share_of_the_budget_keeps_the_slope(plan: Design) -> None:
    """Half the budget halves K and the layer, so the loop gains stay; K_low stays within K."""
    half = equal_terms(plan, Shares(gain=0.5, low=2.0, observer=2.0))
    whole = equal_terms(plan)
    np.testing.assert_allclose(half.plan.k_r, 0.5 * plan.kf_high)
    np.testing.assert_allclose(half.plan.boundary_layer, 0.5 * plan.surface_scale)
    np.testing.assert_allclose(half.plan.kf_low, np.minimum(2.0 * plan.kf_low, 0.5 * plan.kf_high))
    assert np.all(half.observer.bandwidth >= whole.observer.bandwidth)
    for name in ("smc-bl", "fsmc", "afsmc"):
        assert half.loop_gains()[name] == pytest.approx(whole.loop_gains()[name])


@pytest.mark.parametrize(("field", "value"), [("gain", 1.5), ("gain", 0.0), ("low", -1.0), ("observer", 0.0)])
def test_shares_outside_the_limits_are_refused(field: str, value: float) -> None:
    """A share beyond the budget, or a non-positive multiple, raises naming the share."""
    with pytest.raises(InvalidParameterError, match=f"shares.{field}"):
        Shares(**{field: value})
