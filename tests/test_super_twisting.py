"""Tests of super-twisting: finite-time convergence within the Lyapunov bound, its gains and the design."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from double_integrator import D0, OMEGA, A, B, closed_loop, disturbance, rotor, settled_from, tracking

from afsmc import InvalidParameterError, RobotModel, SuperTwistingControl, design, get_scenario
from afsmc.design.super_twisting import (
    convergence_time,
    decay_rate,
    integral_gain_needed,
    lyapunov_matrices,
    peak_surface,
    root_and_integral_gains,
    super_twisting_gains,
)
from afsmc.design.tracking_bounds import error_bounds


def test_converges_in_finite_time_within_the_bound(tmp_path: Path) -> None:
    """With the design's gains s and ṡ reach zero before 2√V(0)/γ and stay there; |s| ≤ V(0)/(2k₂ + k₁²/4)."""
    rate = A * OMEGA
    alpha, beta = root_and_integral_gains(np.array([rate]), np.array([B]), 0.25)
    run = closed_loop(
        SuperTwistingControl(tracking(rotor(tmp_path)), alpha, beta), disturbance, 3.5, dt=5e-5, offset=0.0025
    )
    k1, k2 = B * alpha[0], B * beta[0]
    x2 = B * D0  # x₂ = −b (v + Δ) with v(0) = 0 and Δ = −d
    bound = convergence_time(k1, k2, B * rate, run.s[0], x2)
    assert abs(run.s[0]) == pytest.approx(0.1)
    assert bound < 3.0
    reached = max(settled_from(run.s, run.t, 1e-5), settled_from(run.s_rate, run.t, 5e-3))
    assert 0.05 < reached <= bound  # not at once, and within the bound
    late = run.t >= bound
    assert np.max(np.abs(run.s[late])) < 1e-5 and np.max(np.abs(run.s_rate[late])) < 5e-3
    assert np.max(np.abs(run.s)) <= peak_surface(k1, k2, run.s[0], x2)
    d = np.array([disturbance(float(t)) for t in run.t[late]])
    assert np.max(np.abs(run.u_r[late] - d)) < 0.02  # on s = ṡ = 0 the torque is the disturbance itself


def test_fails_below_the_condition(tmp_path: Path) -> None:
    """With β below the disturbance's rate the integral cannot follow it: s does not stay at zero."""
    rate = A * OMEGA
    alpha, _ = root_and_integral_gains(np.array([rate]), np.array([B]), 0.25)
    law = SuperTwistingControl(tracking(rotor(tmp_path)), alpha, 0.5 * rate)
    run = closed_loop(law, disturbance, 2.0, dt=1e-4, offset=0.0025)
    assert np.max(np.abs(run.s[run.t > 1.0])) > 1e-3


def test_torque_is_continuous(tmp_path: Path) -> None:
    """Once converged, u_r changes by at most β·dt plus the √ term's small jitter per step (no relay)."""
    rate = A * OMEGA
    alpha, beta = root_and_integral_gains(np.array([rate]), np.array([B]), 0.25)
    run = closed_loop(
        SuperTwistingControl(tracking(rotor(tmp_path)), alpha, beta), disturbance, 1.5, dt=1e-4, offset=0.0025
    )
    late = run.t > 1.2
    assert np.max(np.abs(np.diff(run.u_r[late]))) < 0.05 * 2.0 * A


@pytest.mark.parametrize(("k1", "rate"), [(1.0, 1.0), (2.0, 3.0), (10.0, 0.5)])
def test_lyapunov_condition(k1: float, rate: float) -> None:
    """Q̃ is positive definite exactly when k₂ > 3L + 2L²/k₁², and γ is positive exactly then."""
    needed = integral_gain_needed(k1, rate)
    for k2, positive in ((1.01 * needed, True), (0.99 * needed, False)):
        _, q = lyapunov_matrices(k1, k2, rate)
        assert bool(np.linalg.eigvalsh(q)[0] > 0.0) is positive
        assert bool(decay_rate(k1, k2, rate) > 0.0) is positive


def test_decay_rate_is_at_least_the_eigenvalue_bound() -> None:
    """γ from the directions is at least λ_min(Q̃)/√λ_max(P), the bound with the norms alone."""
    for k1, k2, rate in [(2.0, 5.0, 1.0), (25.0, 700.0, 160.0), (70.0, 5500.0, 1250.0)]:
        p, q = lyapunov_matrices(k1, k2, rate)
        norms = np.linalg.eigvalsh(q)[0] / np.sqrt(np.linalg.eigvalsh(p)[-1])
        assert decay_rate(k1, k2, rate) >= norms


@pytest.mark.parametrize("robot", ["planar_3dof", "ur5", "panda"])
def test_design_gains_meet_the_condition_over_the_coefficient_range(robot: str) -> None:
    """The designed α, β satisfy k₂ > (1 + μ)(3L + 2L²/k₁²)/(1 + μ) at every b in [b_min, b_max]."""
    from afsmc import load_robot

    plan = design(load_robot(robot), get_scenario("tracking").with_changes(duration=2.0), 1e-3)
    gains = super_twisting_gains(plan)
    dyn = gains.dynamics
    for j in range(plan.robot.nv):
        for b in np.geomspace(dyn.coefficient_low[j], dyn.coefficient_high[j], 5):
            needed = integral_gain_needed(b * gains.root_gain[j], b * dyn.uncertainty_rate[j])
            assert b * gains.integral_gain[j] > needed
    assert np.all(np.isfinite(gains.recovery_time)) and np.all(gains.recovery_time > 0.0)
    bound = error_bounds(plan)["smc-sta"].total
    assert np.all(np.isfinite(bound)) and np.all(bound > 0.0)


def test_bad_gains_raise(arm: RobotModel) -> None:
    """A gain that is not strictly positive, or sized for other joints, names its field."""
    from afsmc import CosineTrajectory, SurfaceGains, Tracking

    base = Tracking(arm, CosineTrajectory(3), SurfaceGains.create(300.0, 250.0, 20.0, 3))
    with pytest.raises(InvalidParameterError, match=r"^root_gain must be"):
        SuperTwistingControl(base, 0.0, 1.0)
    with pytest.raises(InvalidParameterError, match=r"^integral_gain must be"):
        SuperTwistingControl(base, 1.0, [1.0, 2.0])
