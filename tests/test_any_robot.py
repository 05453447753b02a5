"""The same controllers on manipulators nobody here wrote: ur5 and panda from example-robot-data."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc.design.paper import get_scenario
from afsmc.design.scenario import Scenario
from afsmc.experiments.runner import fuzzy_reaching_law, run_scenario
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import sample

#: Peak of the paper's disturbance τ_d: 20 + 2 + 30 + 20 + 20 [N·m].
PAPER_DISTURBANCE_PEAK = 92.0


def _scenario_with_payload(robot: RobotModel) -> Scenario:
    """Tracking with friction, the paper's disturbance and a payload of 20 % of the arm's mass."""
    arm_mass = sum(inertia.mass for inertia in robot.model.inertias)
    return get_scenario("tracking").with_changes(mismatch=ModelMismatch(payload=0.2 * arm_mass))


def _error_bound(robot: RobotModel, scenario: Scenario) -> np.ndarray:
    """Per-joint bound on |e| from the fuzzy law's linear region (see the test's docstring)."""
    trajectory = scenario.trajectory(robot)
    law = fuzzy_reaching_law(scenario, robot, 1e-4, trajectory)
    plant = robot.perturbed(scenario.mismatch)
    q, dq, ddq = sample(trajectory, np.linspace(0.0, scenario.duration, 401))
    mismatch = np.max(
        [
            np.abs(plant.inverse_dynamics(*x) - robot.inverse_dynamics(*x))
            for x in zip(q, dq, ddq, strict=True)
        ],
        axis=0,
    )
    assert scenario.friction is not None
    friction = scenario.friction.viscous * np.abs(dq).max(axis=0) + scenario.friction.coulomb
    d_max = mismatch + friction + PAPER_DISTURBANCE_PEAK
    return law.surface_scale * d_max / (scenario.kf_range[0] * float(np.min(scenario.kp)))


@pytest.mark.parametrize("name, dof", [("ur5", 6), ("panda", 7)])
def test_afsmc_tracks_with_payload_friction_and_disturbance(name: str, dof: int) -> None:
    """AFSMC tracks the cosine on ur5 and panda (fingers locked) within a bound derived from its design.

    The bound: in the fuzzy law's linear region u_r ≈ K_f s / S, so a torque d that the
    equivalent control does not cancel (model mismatch, friction, τ_d) leaves |s| ≤ S d / K_f.
    For every frequency ω, |K_p + i(ω K_d − K_i/ω)| ≥ K_p, so |e| ≤ |s| / K_p. Hence
    |e_j| ≤ S_j d_max,j / (K_f,min K_p), with d_max,j the largest mismatch torque along q_d
    (RNEA of plant minus model) plus the largest friction plus the disturbance's peak.
    """
    robot = load_robot(name)
    assert robot.nv == dof
    scenario = _scenario_with_payload(robot)
    result = run_scenario(scenario, "afsmc", robot)
    assert result.success
    after_first_second = np.abs(result.e[result.t >= 1.0]).max(axis=0)
    bound = _error_bound(robot, scenario)
    assert np.all(after_first_second <= bound), (after_first_second, bound)
