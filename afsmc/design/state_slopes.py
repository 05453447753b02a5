"""How the set's uncertainty torque changes with the state, along the desired motion.

Δ at the state x = (q, q̇) = x_d − (e, ė) differs from Δ along the motion by

.. math:: \\Delta(x) - \\Delta(x_d) = -J(t)\\,\\delta + R, \\qquad
          |R_j| \\le \\textstyle\\sum_a \\big(\\tfrac12 \\sum_b H_{jab}\\bar\\delta_b
          + \\tfrac16 \\sum_{b,c} T_{jabc}\\bar\\delta_b\\bar\\delta_c\\big)|\\delta_a|

for δ = (e, ė) within a box δ̄, with J = (∂Δ/∂q, ∂Δ/∂q̇) the signed Jacobian at the motion and
H, T the largest |∂²Δ| and |∂³Δ| over the set's corners and the motion (Taylor's remainder,
the fourth order left out). The inverse dynamics is linear in the set's inertial
factors (:mod:`afsmc.design.torque_set`), so J, H and T of a plant are the same combination of
three parts: the model's own inverse dynamics, its rotational inertias' share and a 1 kg
payload's. The loop's model (:mod:`afsmc.design.loop_model`) takes J in; the bound keeps R.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.torque_set import inertial_weights
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, sample

#: Step of the central differences of the analytic Jacobian that give H [rad, rad/s].
CURVATURE_STEP = 1e-5
#: Step of the forward differences of H that give T [rad, rad/s].
TORSION_STEP = 1e-3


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
        weights = inertial_weights(mass_scale, inertia_scale, payload)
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
    values = [_slopes(r, states) for r in robots]
    return np.array([values[0], values[1] - values[0], values[2] - values[0]])


def _slopes(robot: RobotModel, states: list[tuple[Vector, Vector, Vector]]) -> np.ndarray:
    """(∂τ/∂q, ∂τ/∂q̇) of ``robot``'s inverse dynamics at each state side by side, [state, joint,
    2·joint], written in place (the states are many: the curvature's differences take thousands)."""
    n = robot.nv
    out = np.empty((len(states), n, 2 * n))
    for i, x in enumerate(states):
        out[i, :, :n], out[i, :, n:] = robot.inverse_dynamics_slopes(*x)
    return out


def state_slopes(robot: RobotModel, trajectory: Trajectory, knots: Vector) -> StateSlopes:
    """J of Δ's parts at the motion's ``knots`` [s]."""
    states = list(zip(*sample(trajectory, knots), strict=True))
    return StateSlopes(np.asarray(knots, dtype=float), _parts(_robots(robot), states))


States = list[tuple[Vector, Vector, Vector]]


def _shifted(robot: RobotModel, states: States, b: int, step: float) -> States:
    """``states`` (q, q̇, q̈_d) moved by ``step`` along entry b of x = (q, q̇)."""
    n = robot.nv
    shift = np.eye(n)[b % n] * step
    if b < n:
        return [(robot.integrate(q, shift), v, a) for q, v, a in states]
    return [(q, v + shift, a) for q, v, a in states]


def curvature(
    robot: RobotModel, trajectory: Trajectory, knots: Vector, corners: list[tuple[float, float, float]]
) -> tuple[np.ndarray, np.ndarray]:
    """(H, T): max over the inertial ``corners`` (mass scale, inertia scale, payload) and the
    ``knots`` of |∂²Δ_j/∂x_a∂x_b| and |∂³Δ_j/∂x_a∂x_b∂x_c|, x = (q, q̇), [joint, 2·joint, ...]
    (central differences of :data:`CURVATURE_STEP` of the analytic J, then forward ones of
    :data:`TORSION_STEP` of H)."""
    robots, h, size = _robots(robot), CURVATURE_STEP, 2 * robot.nv

    def second(states: States) -> np.ndarray:
        """[part, knot, joint, a, b]."""
        columns = [
            _parts(robots, _shifted(robot, states, b, h)) - _parts(robots, _shifted(robot, states, b, -h))
            for b in range(size)
        ]
        return np.stack(columns, axis=-1) / (2.0 * h)

    states = list(zip(*sample(trajectory, knots), strict=True))
    at_motion = second(states)
    moved = [second(_shifted(robot, states, c, TORSION_STEP)) - at_motion for c in range(size)]
    out = []
    for derivative in (at_motion, np.stack(moved, axis=-1) / TORSION_STEP):
        worst = np.zeros(derivative.shape[2:])
        for corner in corners:
            weights = inertial_weights(*corner)
            worst = np.maximum(worst, np.max(np.abs(np.tensordot(weights, derivative, axes=1)), axis=0))
        out.append(worst)
    return out[0], out[1]
