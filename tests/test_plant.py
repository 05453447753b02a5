"""Tests of afsmc.simulation.plants.plant: eq. 1 with friction and disturbance opposing τ."""

from __future__ import annotations

import numpy as np

from afsmc import Friction, ModelMismatch, PaperDisturbance, PinocchioPlant, RobotModel
from afsmc.model.actuators import Actuators


def test_external_torque_is_friction_plus_disturbance(arm: RobotModel) -> None:
    """The external torque is F_d q̇ + F_s sign(q̇) + τ_d(t) on each joint."""
    plant = PinocchioPlant(arm)
    dq = np.array([1.0, -2.0, 0.0])
    expected = Friction().torque(dq) + PaperDisturbance().value(0.8)
    np.testing.assert_allclose(plant.external_torque(0.8, dq), expected, rtol=1e-15)


def test_acceleration_solves_equation_one(arm: RobotModel) -> None:
    """q̈ satisfies B q̈ + C q̇ + g + friction + τ_d = τ."""
    plant = PinocchioPlant(arm)
    rng = np.random.default_rng(8)
    q, dq, tau = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3), rng.uniform(-500, 500, 3)
    ddq = plant.acceleration(1.2, q, dq, tau)
    lhs = arm.inverse_dynamics(q, dq, ddq) + plant.external_torque(1.2, dq)
    np.testing.assert_allclose(lhs, tau, atol=1e-9)


def test_no_friction_no_disturbance_is_rigid_body(arm: RobotModel) -> None:
    """Without friction and disturbance the plant is the nominal forward dynamics."""
    plant = PinocchioPlant(arm, friction=None, disturbance=None)
    q, dq, tau = np.array([0.1, 0.2, 0.3]), np.array([1.0, 0.0, -1.0]), np.array([100.0, 50.0, 10.0])
    np.testing.assert_array_equal(plant.acceleration(0.0, q, dq, tau), arm.forward_dynamics(q, dq, tau))
    assert plant.robot is arm


def test_mismatch_makes_plant_heavier(arm: RobotModel) -> None:
    """With a mismatch the plant's model is the perturbed one, the controller's model untouched."""
    plant = PinocchioPlant(arm, mismatch=ModelMismatch(mass_scale=1.5))
    q = np.array([0.3, -0.2, 0.5])
    np.testing.assert_allclose(plant.robot.mass_matrix(q), 1.5 * arm.mass_matrix(q), rtol=1e-12)
    assert "mass x1.5" in plant.describe()


def test_an_actuator_lag_is_a_first_order_response(arm: RobotModel) -> None:
    """With a lag τ the applied torque moves toward a step command by dt/(τ + dt) per step."""
    plant = PinocchioPlant(arm, actuators=Actuators(lag=0.01))
    plant.reset_actuators()
    first = plant.actuate(np.zeros(3), 1e-3)
    step = plant.actuate(np.full(3, 11.0), 1e-3)
    np.testing.assert_array_equal(first, np.zeros(3))
    np.testing.assert_allclose(step, np.full(3, 11.0 * 1e-3 / 0.011), rtol=1e-12)


def test_torque_noise_is_seeded_and_saturated(arm: RobotModel) -> None:
    """Torque noise repeats with its seed, has the requested spread, and never exceeds the effort limit."""
    plant = PinocchioPlant(arm, torque_limits=True, actuators=Actuators(noise=(10.0, 20.0, 30.0), seed=3))
    samples = []
    for _ in range(2):
        plant.reset_actuators()
        samples.append(np.array([plant.actuate(np.zeros(3), 1e-4) for _ in range(4000)]))
    np.testing.assert_array_equal(samples[0], samples[1])
    np.testing.assert_allclose(samples[0].std(axis=0), [10.0, 20.0, 30.0], rtol=0.05)
    plant.reset_actuators()
    near_limit = np.array([plant.actuate(np.full(3, 25000.0), 1e-4) for _ in range(100)])
    assert np.all(near_limit <= 25000.0)
