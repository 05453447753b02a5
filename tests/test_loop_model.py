"""The certificate's sampled loop with an observer is the simulator's: LoopStep against the simulator's
own Sensor (observer, delay line) on a frozen plant, period by period."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from afsmc import design, get_scenario
from afsmc.core.types import Vector
from afsmc.design.loop_model import LoopStep
from afsmc.design.sizing import Design
from afsmc.model.digital_loop import OBSERVED_VELOCITY
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.registry import load_robot
from afsmc.model.trajectories import sample
from afsmc.simulation.sensor import Sensor

USER_ARM = str(Path(__file__).parent / "data" / "user_arm.urdf")
#: How closely LoopStep gives the simulated loop's e, of its largest value (rounding over the run).
AGREEMENT = 1e-9


class FrozenModel:
    """The nominal model's dynamics at one configuration, without its bias (which the error's
    coordinates take out): q̈ = B̂⁻¹τ, what the simulator's observer predicts with."""

    def __init__(self, inertia: np.ndarray) -> None:
        self.inertia, self.nv = inertia, inertia.shape[0]

    def forward_dynamics(self, q: Vector, v: Vector, tau: Vector) -> Vector:
        return np.asarray(np.linalg.solve(self.inertia, tau), dtype=float)


def simulated_errors(
    plan: Design, slope: Vector, model: np.ndarray, plant_inverse: np.ndarray, torque: Vector, steps: int
) -> np.ndarray:
    """e = q − q_d per period of the simulator's loop (``afsmc.simulation.simulator._reference``'s order:
    Sensor.measure, the surface, a_ref and u_r = slope·s on the measured state, Sensor.output, the
    plant under the held torque) on q_d = 0, the plant of inverse inertia ``plant_inverse`` pushed by
    ``torque``."""
    n, h, gains = model.shape[0], plan.control_dt, plan.gains
    sensor = Sensor(replace(plan.loop, noise_q=0.0, quantization=0.0), FrozenModel(model), h)  # type: ignore[arg-type]
    sensor.reset(np.zeros(n), np.zeros(n))
    q, v, integral, out = np.zeros(n), np.zeros(n), np.zeros(n), np.empty((steps, n))
    for k in range(steps):
        out[k] = q
        q_m, v_m = sensor.measure(q, v)
        e, de = -q_m, -v_m
        integral = integral + h * e
        s = gains.kp * e + gains.ki * integral + gains.kd * de
        applied = sensor.output(model @ ((gains.kp * de + gains.ki * e) / gains.kd) + slope * s)
        a = plant_inverse @ (applied + torque)
        q, v = q + h * v + 0.5 * h * h * a, v + h * a
    return out


@pytest.mark.parametrize(("robot", "at"), [("panda", 1.0), (USER_ARM, 0.5)])
def test_the_loop_model_runs_the_simulators_observer_and_delay(robot: str, at: float) -> None:
    """Realistic loop (observer, one sample of delay), masses ×1.1 with the set's largest payload, a
    constant torque from rest: LoopStep's e is the simulated loop's at every one of 2000 periods (within
    1e-9 of its largest)."""
    arm = load_robot(robot)
    plan = design(arm, get_scenario("tracking"), 1e-3, OBSERVED_VELOCITY)
    slope = plan.k_f / plan.surface_scale
    plant = arm.perturbed(ModelMismatch(1.1, plan.uncertainty_set.payload[1]))
    q = sample(plan.trajectory, np.array([at]))[0][0]
    model, plant_inverse = arm.mass_matrix(q), np.linalg.inv(plant.mass_matrix(q))
    torque, steps, n = np.linspace(1.0, 0.3, arm.nv), 2000, arm.nv
    expected = simulated_errors(plan, slope, model, plant_inverse, torque, steps)
    step = LoopStep(plan, slope)
    got = step.stepped(
        np.broadcast_to(torque, (1, 1, steps, n)).copy(),
        np.broadcast_to(model, (steps, n, n)).copy(),
        np.broadcast_to(np.linalg.inv(model), (steps, n, n)).copy(),
        np.broadcast_to(plant_inverse, (1, steps, n, n)).copy(),
    )[0, 0]
    assert np.max(np.abs(expected)) > 0.0
    assert np.max(np.abs(got - expected)) <= AGREEMENT * np.max(np.abs(expected))
