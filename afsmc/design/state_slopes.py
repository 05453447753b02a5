"""How the set's uncertainty torque changes with the state, along the desired motion.

Δ at the state x = (q, q̇) = x_d − (e, ė) differs from Δ along the motion by

.. math:: \\Delta(x) - \\Delta(x_d) = -J(t)\\,(e, \\dot e) + R, \\qquad
          |R_j| \\le \\tfrac12 \\textstyle\\sum_{a,b} H_{jab}\\,|\\delta_a|\\,|\\delta_b|

with J = (∂Δ/∂q, ∂Δ/∂q̇) the signed Jacobian at the motion and H the largest |∂²Δ_j/∂x_a∂x_b|
over the set's corners and the motion. The inverse dynamics is linear in the set's inertial
factors (:mod:`afsmc.design.torque_set`), so J and H of a plant are the same combination of
three parts: the model's own inverse dynamics, its rotational inertias' share and a 1 kg
payload's. The loop's model (:mod:`afsmc.design.loop_model`) takes J in; the bound keeps R.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.types import Vector
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, sample

#: Step of the central differences of the analytic Jacobian that give H [rad, rad/s].
CURVATURE_STEP = 1e-5


@dataclass(frozen=True)
class StateSlopes:
    """J of Δ's three inertial parts at knots of the motion.

    Attributes:
        knots: Times [s].
        parts: ∂ID/∂(q, q̇) of the model, of its rotational share and of a 1 kg payload,
            [part, knot, joint, 2·joint] [N·m/rad, N·m·s/rad].
    """

    knots: Vector
    parts: np.ndarray

    def of(self, mass_scale: float, inertia_scale: float, payload: float) -> np.ndarray:
        """J of Δ of one inertial corner at the knots, [knot, joint, 2·joint]."""
        weights = (mass_scale - 1.0, mass_scale * (inertia_scale - 1.0), payload)
        return np.asarray(np.tensordot(weights, self.parts, axes=1), dtype=float)


def _robots(robot: RobotModel) -> list[RobotModel]:
    """The model and the two plants whose difference from it gives the rotational and payload parts."""
    return [
        robot,
        robot.perturbed(ModelMismatch(inertia_scale=2.0)),
        robot.perturbed(ModelMismatch(payload=1.0)),
    ]


def _parts(robots: list[RobotModel], states: list[tuple[Vector, Vector, Vector]]) -> np.ndarray:
    """J of the three parts at ``states``, [part, state, joint, 2·joint]."""
    values = [np.array([np.hstack(r.inverse_dynamics_slopes(*x)) for x in states]) for r in robots]
    return np.array([values[0], values[1] - values[0], values[2] - values[0]])


def state_slopes(robot: RobotModel, trajectory: Trajectory, knots: Vector) -> StateSlopes:
    """J of Δ's parts at the motion's ``knots`` [s]."""
    states = list(zip(*sample(trajectory, knots), strict=True))
    return StateSlopes(np.asarray(knots, dtype=float), _parts(_robots(robot), states))


def curvature(
    robot: RobotModel, trajectory: Trajectory, knots: Vector, corners: list[tuple[float, float, float]]
) -> np.ndarray:
    """H: max over the inertial ``corners`` (mass scale, inertia scale, payload) and the ``knots``
    of |∂²Δ_j/∂x_a∂x_b|, x = (q, q̇), [joint, 2·joint, 2·joint] (central differences of the
    analytic J)."""
    n, h, robots = robot.nv, CURVATURE_STEP, _robots(robot)
    q, v, a = sample(trajectory, knots)
    columns = []
    for b in range(2 * n):
        shift = np.eye(n)[b % n] * h
        if b < n:
            up = [(robot.integrate(x, shift), y, z) for x, y, z in zip(q, v, a, strict=True)]
            down = [(robot.integrate(x, -shift), y, z) for x, y, z in zip(q, v, a, strict=True)]
        else:
            up = [(x, y + shift, z) for x, y, z in zip(q, v, a, strict=True)]
            down = [(x, y - shift, z) for x, y, z in zip(q, v, a, strict=True)]
        columns.append((_parts(robots, up) - _parts(robots, down)) / (2.0 * h))
    second = np.stack(columns, axis=-1)  # [part, knot, joint, a, b]
    worst = np.zeros((n, 2 * n, 2 * n))
    for mass, inertia, payload in corners:
        weights = (mass - 1.0, mass * (inertia - 1.0), payload)
        combined = np.abs(np.tensordot(weights, second, axes=1))
        worst = np.maximum(worst, np.max(combined, axis=0))
    return worst
