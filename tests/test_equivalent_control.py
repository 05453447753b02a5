"""Tests of afsmc.control.equivalent_control: eq. 7 as one inverse-dynamics call."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from afsmc import RobotModel, SurfaceGains, bundled_urdf, equivalent_control, reference_acceleration
from afsmc.model.robot import PLANAR_GRAVITY

GAINS = SurfaceGains.create([300.0, 20.0, 7.0], [250.0, 15.0, 3.0], [20.0, 5.0, 2.0], 3)


def test_reference_acceleration_formula() -> None:
    """a_ref = q̈_d + K_d⁻¹ (K_p ė + K_i e), per joint."""
    ddq_d, e, de = np.array([1.0, -2.0, 3.0]), np.array([0.1, 0.2, -0.3]), np.array([-1.0, 0.5, 2.0])
    expected = [
        1.0 + (300.0 * -1.0 + 250.0 * 0.1) / 20.0,
        -2.0 + (20.0 * 0.5 + 15.0 * 0.2) / 5.0,
        3.0 + (7.0 * 2.0 + 3.0 * -0.3) / 2.0,
    ]
    np.testing.assert_allclose(reference_acceleration(GAINS, ddq_d, e, de), expected, rtol=1e-15)


def test_equivalent_control_matches_independent_dynamics(arm: RobotModel) -> None:
    """u_eq = B(q) a_ref + C(q, q̇) q̇ + g(q), with B by CRBA and C q̇ + g by Pinocchio's nonLinearEffects."""
    model = pin.buildModelFromUrdf(str(bundled_urdf()))
    model.gravity.linear = np.array(PLANAR_GRAVITY)
    data = model.createData()
    rng = np.random.default_rng(11)
    for _ in range(20):
        q, dq = rng.uniform(-np.pi, np.pi, 3), rng.uniform(-3.0, 3.0, 3)
        ddq_d, e, de = rng.uniform(-5.0, 5.0, 3), rng.uniform(-0.1, 0.1, 3), rng.uniform(-1.0, 1.0, 3)
        a_ref = ddq_d + (GAINS.kp * de + GAINS.ki * e) / GAINS.kd
        upper = pin.crba(model, data, q)
        b = np.triu(upper) + np.triu(upper, 1).T
        expected = b @ a_ref + pin.nonLinearEffects(model, data, q, dq)
        got = equivalent_control(arm, GAINS, q, dq, ddq_d, e, de)
        np.testing.assert_allclose(got, expected, atol=1e-9, rtol=1e-12)


def test_equivalent_control_makes_surface_rate_zero(arm: RobotModel) -> None:
    """Applying u_eq to the nominal model gives ë with K_p ė + K_i e + K_d ë = 0 (ṡ = 0, eq. 6)."""
    rng = np.random.default_rng(12)
    q, dq = rng.uniform(-np.pi, np.pi, 3), rng.uniform(-3.0, 3.0, 3)
    ddq_d, e, de = rng.uniform(-5.0, 5.0, 3), rng.uniform(-0.1, 0.1, 3), rng.uniform(-1.0, 1.0, 3)
    tau = equivalent_control(arm, GAINS, q, dq, ddq_d, e, de)
    dde = ddq_d - arm.forward_dynamics(q, dq, tau)
    np.testing.assert_allclose(GAINS.kp * de + GAINS.ki * e + GAINS.kd * dde, np.zeros(3), atol=1e-8)
