"""The sliding variable's own dynamics, per joint, as the second-order laws are designed on them.

With the equivalent control on the nominal model, each joint's sliding variable obeys

.. math:: \\dot s_j = -b_j(q)\\,\\big(u_{r,j} + \\Delta_j(t)\\big), \\qquad
          b_j = K_{d,j}\\,[B^{-1}(q)]_{jj}

when the coupling through the off-diagonal terms of B⁻¹ is neglected. Super-twisting needs
the range of the control coefficient b and a bound on the rate of the perturbation b Δ;
the disturbance observer needs a nominal b. All of it comes from a :class:`Design`: its
surface gains, the nominal model along the motion, the plants of the uncertainty set and the
uncertainty bound Δ̄ by source.

The rate bound D̄ [N·m/s] counts what varies smoothly: the sinusoids of the paper's
disturbance shape, viscous friction along the motion's accelerations, the largest mass error δ
times the rate of u_eq, and Δ̄ times the relative rate of b. The steps of the disturbance and
the switch of Coulomb friction at a velocity reversal are jumps; no rate bounds them, and
:attr:`SlidingDynamics.jump` bounds their size: twice the friction bound (a reversal) plus one
step of the disturbance (the paper's shape steps by 20/92 of its peak at t = 0.5 s and
t = 1 s, the second at a reversal of the cosine motion).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.sizing import MOTION_SAMPLES, Design
from afsmc.design.torque_set import FRICTION_SPEED_MARGIN
from afsmc.model.trajectories import sample

#: Largest rate of the smooth part 2 sin 20(t−1) + 30 sin 10(t−0.5) of the paper's disturbance
#: shape, per unit of its 92 N·m peak: (2·20 + 30·10)/92 [1/s].
DISTURBANCE_RATE_PER_PEAK = 340.0 / 92.0
#: Each step of the paper's disturbance shape, per unit of its peak: 20/92 [-].
DISTURBANCE_STEP_PER_PEAK = 20.0 / 92.0


@dataclass(frozen=True)
class SlidingDynamics:
    """ṡ = −b (u_r + Δ) per joint: what the design knows of b and of Δ.

    Attributes:
        coefficient_low: b_min, the smallest control coefficient on the plants of the
            uncertainty set: the smallest K_d (B⁻¹)_jj over the motion and the set's corners
            [units of s per N·m·s].
        coefficient_high: b_max, the largest.
        coefficient_nominal: b̂, the geometric mean of the model's range [units of s per N·m·s].
        uncertainty: Δ̄, the bound on |Δ| [N·m].
        uncertainty_rate: D̄, the bound on the rate of the smooth part of b Δ, in torque
            units (divided by b) [N·m/s].
        jump: The largest jump of Δ: a reversal of Coulomb friction with a disturbance step [N·m].
    """

    coefficient_low: Vector
    coefficient_high: Vector
    coefficient_nominal: Vector
    uncertainty: Vector
    uncertainty_rate: Vector
    jump: Vector


def _rate(values: Vector, times: Vector) -> Vector:
    """Largest |d/dt| of samples indexed [time, joint], by finite differences."""
    return np.asarray(np.max(np.abs(np.diff(values, axis=0)) / np.diff(times)[:, None], axis=0))


def sliding_dynamics(plan: Design) -> SlidingDynamics:
    """The control coefficient range and the perturbation's bounds of a design, per joint, over the
    design's :data:`MOTION_SAMPLES` samples of the motion and the corners of its uncertainty set."""
    robot, gains, bound = plan.robot, plan.gains, plan.uncertainty
    stated = plan.uncertainty_set
    delta = max(1.0 - stated.mass_scale[0], stated.mass_scale[1] - 1.0)
    times = np.linspace(0.0, plan.scenario.duration, MOTION_SAMPLES)
    q, dq, ddq = sample(plan.trajectory, times)
    diagonal, start = plan.inverse_diagonal[:-1], plan.inverse_diagonal[-1]
    plants = {c.mismatch for c in stated.corners()}
    postures = np.array([*q, plan.start])
    plant_diagonals = np.concatenate(
        [
            np.diagonal(np.linalg.inv(robot.perturbed(m).mass_matrices(postures)), axis1=1, axis2=2)
            for m in plants
        ]
    )
    low = np.min(plant_diagonals, axis=0)
    high = np.max(plant_diagonals, axis=0)
    nominal_low = np.minimum(diagonal.min(axis=0), start)
    nominal_high = np.maximum(diagonal.max(axis=0), start)
    torque = robot.inverse_dynamics_along(q, dq, ddq)
    speed = np.max(np.abs(dq), axis=0)
    viscous_share = np.divide(
        np.max(np.abs(ddq), axis=0),
        FRICTION_SPEED_MARGIN * speed,
        out=np.zeros_like(speed),
        where=speed > 0.0,
    )
    total = bound.total
    rate = (
        DISTURBANCE_RATE_PER_PEAK * bound.disturbance
        + viscous_share * bound.friction
        + delta * _rate(torque, times)
        + _rate(np.log(diagonal), times) * total
    )
    return SlidingDynamics(
        coefficient_low=gains.kd * low,
        coefficient_high=gains.kd * high,
        coefficient_nominal=gains.kd * np.sqrt(nominal_low * nominal_high),
        uncertainty=total,
        uncertainty_rate=np.asarray(rate, dtype=float),
        jump=2.0 * bound.friction + DISTURBANCE_STEP_PER_PEAK * bound.disturbance,
    )
