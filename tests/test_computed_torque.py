"""Tests of the computed-torque baseline: its gains from the design, its law, its loop."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import ComputedTorque, InvalidParameterError, RobotModel, Tracking, design, get_scenario, simulate
from afsmc.control.sliding_surface import SurfaceGains
from afsmc.design.computed_torque import computed_torque_gains
from afsmc.model.trajectories import CosineTrajectory
from afsmc.simulation.plants import PinocchioPlant


def test_the_design_gives_ctc_its_loop_bandwidth() -> None:
    """Design.ctc feeds back the design's surface at ω = the loop bandwidth: T ω is the loop-gain limit ρ."""
    plan = design(RobotModel.planar_arm(), get_scenario("tracking"), 1e-3)
    np.testing.assert_array_equal(plan.ctc.rate, plan.loop_bandwidth)
    assert plan.ctc.surface == plan.gains
    assert plan.ctc.loop_gain(plan.control_dt) == pytest.approx(plan.loop_gain_limit)


def test_the_law_is_a_pid_on_the_error() -> None:
    """a_ref + (ω/K_d) s equals q̈_d + K_D ė + K_P e + K_I ∫e with the gains the design reports."""
    arm = RobotModel.planar_arm()
    gains = SurfaceGains.create(300.0, 250.0, 20.0, 3)
    law = computed_torque_gains(gains, np.array([900.0, 600.0, 300.0]))
    controller = ComputedTorque(Tracking(arm, CosineTrajectory(3), gains), law.rate)
    rng = np.random.default_rng(3)
    ddq_d, e, de, integral = (rng.normal(size=3) for _ in range(4))
    s = gains.kp * e + gains.ki * integral + gains.kd * de
    expected = ddq_d + law.derivative * de + law.proportional * e + law.integral * integral
    np.testing.assert_allclose(controller.acceleration(ddq_d, e, de, s), expected, rtol=1e-12)


def test_on_the_exact_model_s_decays_at_the_rate_omega() -> None:
    """With the plant equal to the model, each control period multiplies s by about 1 − T ω."""
    arm = RobotModel.planar_arm()
    gains = SurfaceGains.create(300.0, 250.0, 20.0, 3)
    omega, period = 200.0, 1e-3
    controller = ComputedTorque(Tracking(arm, CosineTrajectory(3), gains), omega)
    plant = PinocchioPlant(arm, friction=None, disturbance=None)
    q0 = np.array([0.95, 1.02, 0.97])
    result = simulate(controller, plant, q0, 0.02, dt=1e-5, control_dt=period)
    per_period = round(period / 1e-5)
    s = result.s[::per_period][2:8]
    np.testing.assert_allclose(s[1:] / s[:-1], 1.0 - period * omega, rtol=0.05)


def test_zero_rate_is_the_equivalent_control_and_a_negative_one_is_refused() -> None:
    """ω = 0 leaves u_eq alone; a negative ω raises naming the rate."""
    arm = RobotModel.planar_arm()
    tracking = Tracking(arm, CosineTrajectory(3), SurfaceGains.create(300.0, 250.0, 20.0, 3))
    assert np.all(ComputedTorque(tracking).feedback == 0.0)
    with pytest.raises(InvalidParameterError, match="rate"):
        ComputedTorque(tracking, -1.0)


def test_the_bound_s_kernel_is_the_matrix_exponential_at_every_sample() -> None:
    """The certificate's CTC kernel h(t_k) is e's entry of e^{A t_k} (0, 0, 1) at every sample, A the
    companion form of H = K_d p / ((K_d p² + K_p p + K_i)(p + ω)): to 1e-12 of its largest, at 40
    samples spread over a long grid (the doubling that fills it must not drift)."""
    from scipy.linalg import expm

    from afsmc.design.ctc_bound import _ctc_kernels

    plan = design(RobotModel.planar_arm(), get_scenario("tracking"), 1e-3)
    times = np.arange(12001) * 1e-3
    kernel = _ctc_kernels(plan, times)[0]
    surface, rate = plan.ctc.surface, plan.ctc.rate
    for j in range(3):
        kp, ki, kd, w = surface.kp[j], surface.ki[j], surface.kd[j], rate[j]
        a = np.array(
            [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-w * ki / kd, -(ki / kd + w * kp / kd), -(kp / kd + w)]]
        )
        for k in np.linspace(0, times.size - 1, 40).astype(int):
            exact = (expm(a * times[k]) @ [0.0, 0.0, 1.0])[1]
            assert abs(kernel[k, j] - exact) <= 1e-12 * np.max(np.abs(kernel[:, j]))
