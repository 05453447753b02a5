"""Tests of observer-based SMC on a double integrator: the estimate, a gain below |d|, a wrong b̂."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from double_integrator import OMEGA, A, B, closed_loop, disturbance, rotor, tracking

from afsmc import (
    BoundaryLayerSlidingModeControl,
    InvalidParameterError,
    ObserverSlidingModeControl,
    design,
    get_scenario,
    load_robot,
)
from afsmc.design.disturbance_observer import observer_design

#: The observer's bandwidth ℓ [rad/s] and the layer Φ.
BANDWIDTH, LAYER = 50.0, 0.05
#: K_r [N·m], a fifth of max|d| = 5 N·m.
GAIN = 1.0


def test_estimate_tracks_the_disturbance_and_holds_s_in_the_layer(tmp_path: Path) -> None:
    """After its transient Δ̂ stays within Aω/ℓ of Δ = −d, s within Φ (Aω/ℓ)/K_r; K_r is a fifth of max|d|."""
    law = ObserverSlidingModeControl(tracking(rotor(tmp_path)), GAIN, LAYER, B, BANDWIDTH)
    estimates: list[float] = []
    run = closed_loop(
        law, disturbance, 2.0, dt=1e-4, offset=0.0025, on_step=lambda t: estimates.append(law.estimate[0])
    )
    late = run.t > 0.5
    d = np.array([disturbance(float(t)) for t in run.t])
    error = np.abs(np.array(estimates) + d)
    bound = A * OMEGA / BANDWIDTH
    assert np.max(error[late]) <= 1.05 * bound
    assert np.max(np.abs(run.s[late])) <= 1.05 * LAYER * bound / GAIN
    plain = BoundaryLayerSlidingModeControl(tracking(rotor(tmp_path)), GAIN, LAYER)
    assert np.max(np.abs(closed_loop(plain, disturbance, 2.0, dt=1e-4, offset=0.0025).s[late])) > 10 * LAYER


@pytest.mark.parametrize("wrong", [0.5, 2.0])
def test_constant_disturbance_is_rejected_with_a_wrong_coefficient(wrong: float, tmp_path: Path) -> None:
    """With b̂ off by a factor of two either way, a constant disturbance five times K_r still leaves s → 0."""
    law = ObserverSlidingModeControl(tracking(rotor(tmp_path)), GAIN, LAYER, wrong * B, BANDWIDTH)
    run = closed_loop(law, lambda t: 5.0, 1.5, dt=1e-4, offset=0.0025)
    late = np.abs(run.s[run.t > 1.0])
    assert np.max(late) < 0.02 * LAYER and late[-1] < 0.5 * late[0]  # no offset: s keeps falling


@pytest.mark.parametrize("robot", ["planar_3dof", "ur5"])
def test_design_observer_is_faster_than_the_surface_within_the_loop_limit(robot: str) -> None:
    """ℓ is at most ten surface bandwidths, its per-period gain at b_max within ρ/2, its error below Δ̄."""
    from afsmc.design.sliding_dynamics import sliding_dynamics

    plan = design(load_robot(robot), get_scenario("tracking").with_changes(duration=2.0), 1e-3)
    o = observer_design(plan)
    dyn = sliding_dynamics(plan)
    assert np.all(o.bandwidth <= 10.0 * plan.bandwidth * (1 + 1e-12))
    assert np.all(
        plan.control_dt * o.bandwidth * dyn.coefficient_high / o.coefficient <= 0.5 * plan.loop_gain_limit
    )
    assert np.all(o.estimate_error < plan.uncertainty.total)


def test_bad_settings_raise(tmp_path: Path) -> None:
    """A setting that is not strictly positive names its field."""
    base = tracking(rotor(tmp_path))
    with pytest.raises(InvalidParameterError, match=r"^observer_bandwidth must be"):
        ObserverSlidingModeControl(base, GAIN, LAYER, B, 0.0)
    with pytest.raises(InvalidParameterError, match=r"^coefficient must be"):
        ObserverSlidingModeControl(base, GAIN, LAYER, -1.0, BANDWIDTH)
