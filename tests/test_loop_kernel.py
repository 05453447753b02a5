"""The compiled sampled loop of the certificate's short runs against LoopStep.advance, period by period."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import design, get_scenario
from afsmc.design.loop_model import LoopStep
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.registry import load_robot

#: How closely the compiled loop gives LoopStep.advance's e, of its largest value.
KERNEL_AGREEMENT = 1e-10


@pytest.mark.parametrize(
    ("velocity", "delay", "state"),
    [
        ("measured", 0, False),
        ("measured", 2, False),
        ("observer", 0, False),
        ("observer", 1, True),
        ("observer", 3, False),
    ],
)
def test_the_compiled_loop_is_the_python_step_at_every_period(velocity: str, delay: int, state: bool) -> None:
    """Random torques on three plants: the compiled run gives LoopStep.advance's e at every period
    (within 1e-10 of its largest), with the delay's queue, the observer's handed estimates and Δ's
    slopes J in the loop (linear between knots)."""
    robot = load_robot("planar_3dof")
    plan = design(robot, get_scenario("tracking"), 1e-3, DigitalLoop(delay=delay, velocity=velocity))
    step = LoopStep(plan, 0.5 * plan.kf_high / plan.surface_scale)
    corners, lanes, count, n = 3, 2, 400, robot.nv
    torque = np.random.default_rng(3).normal(size=(corners, lanes, count, n))
    angles = np.linspace(0.0, 1.0, count)[:, None] * np.ones(n)
    model = np.array([robot.mass_matrix(robot.home + q) for q in angles])
    model_inverse = np.linalg.inv(model)
    inverse = np.array([model_inverse * scale for scale in (0.9, 1.0, 1.1)])
    knots = np.random.default_rng(4).normal(size=(corners, 5, 1, n, 2 * n)) * (0.5 if state else 0.0)
    index = np.linspace(0.0, 4.0, count)
    low = np.floor(index).astype(int)
    between = (low, np.minimum(low + 1, 4), index - low)
    compiled = step.run(torque, model, model_inverse, inverse, (knots, between) if state else None)
    expected = step.stepped(torque, model, model_inverse, inverse, (knots, between) if state else None)
    assert np.all(np.isfinite(expected)) and np.max(np.abs(expected)) > 0.0
    assert np.max(np.abs(compiled - expected)) <= KERNEL_AGREEMENT * np.max(np.abs(expected))
