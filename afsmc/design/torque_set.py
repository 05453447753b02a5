"""The torque the equivalent control cannot cancel, over the uncertainty set, along the motion.

With u_eq on the nominal model, joint j of a plant of the set is left with

.. math:: \\Delta = ID_{plant}(q_d, \\dot q_d, \\ddot q_d) - ID_{model}(q_d, \\dot q_d, \\ddot q_d)
          + f\\,F(\\dot q_d) + w\\,\\tau_d(t - \\phi)

The inverse dynamics is linear in the links' inertial parameters, so a plant whose masses are
scaled by a, rotational inertias by a b and which carries a payload m at the end effector has

.. math:: ID_{plant} - ID_{model} = (a - 1)\\,ID + a (b - 1)\\,ID_{rot} + m\\,ID_{1\\,kg}

with ID_rot the rotational inertias' share of the model's torque and ID_1kg that of a 1 kg
payload. :class:`TorqueBasis` holds these parts along the motion; any plant's Δ is a
combination of them, so the extremes of Δ over the set are at the set's corners.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.types import Mask, Vector
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, sample
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.model.uncertainty_set import PlantCase, StatedSet

#: Samples of the motion the inverse dynamics is evaluated at (and interpolated between).
KNOTS = 4001
#: Below this speed [rad/s] a joint may be at rest or moving either way, so the sign of its
#: Coulomb friction is unknown there (it is counted at either sign).
REST_SPEED = 1e-3
#: The friction bound is taken at this factor on the motion's largest speed [-].
FRICTION_SPEED_MARGIN = 1.2


def inertial_weights(mass_scale: float, inertia_scale: float, payload: float) -> tuple[float, float, float]:
    """How much of the model's ID, of its rotational share and of a 1 kg payload's make up
    ID_plant − ID_model for a plant of these masses, inertias and payload [-, -, kg]: the parts
    every bound of the inertia error combines."""
    return mass_scale - 1.0, mass_scale * (inertia_scale - 1.0), payload


@dataclass(frozen=True)
class TorqueBasis:
    """The parts the uncertainty torque Δ of any plant of the set is a combination of.

    Attributes:
        times: Sample times [s].
        speed: q̇_d at the samples [rad/s], indexed [sample, joint].
        acceleration: q̈_d at the samples [rad/s²].
        inverse_dynamics: The model's ID(q_d, q̇_d, q̈_d) [N·m].
        rotational: Its part from the links' rotational inertias [N·m].
        payload: ID of a 1 kg point mass at the end effector [N·m/kg].
        viscous, coulomb: The stated friction's coefficients per joint [N·m·s/rad, N·m].
        disturbance: The stated disturbance's weight per joint (its peak over the shape's 92) [-].
    """

    times: Vector
    speed: Vector
    acceleration: Vector
    inverse_dynamics: Vector
    rotational: Vector
    payload: Vector
    viscous: Vector
    coulomb: Vector
    disturbance: Vector

    @property
    def at_rest(self) -> Mask:
        """Samples where a joint's Coulomb friction may have either sign, [sample, joint]."""
        return np.abs(self.speed) < REST_SPEED

    @property
    def friction(self) -> Vector:
        """The stated friction along the motion, Coulomb counted only where its sign is known [N·m]."""
        known = np.where(self.at_rest, 0.0, np.sign(self.speed))
        return np.asarray(self.viscous * self.speed + self.coulomb * known, dtype=float)

    def inertia_torque(self, case: PlantCase) -> Vector:
        """ID_plant − ID_model along the motion for one plant [N·m], [sample, joint]."""
        model, rotational, payload = inertial_weights(case.mass_scale, case.inertia_scale, case.payload)
        return model * self.inverse_dynamics + rotational * self.rotational + payload * self.payload

    def plant_torque(self, case: PlantCase) -> Vector:
        """ID_plant along the motion: what the plant needs, friction and disturbance aside [N·m]."""
        return self.inverse_dynamics + self.inertia_torque(case)

    def model_torque(self, case: PlantCase) -> Vector:
        """Δ of one plant without its disturbance: inertia error and friction [N·m]."""
        return self.inertia_torque(case) + case.friction_scale * self.friction


def torque_basis(
    robot: RobotModel,
    trajectory: Trajectory,
    times: Vector,
    friction: Friction,
    disturbance: PaperDisturbance,
) -> TorqueBasis:
    """The parts of Δ at ``times`` [s], the inverse dynamics interpolated between :data:`KNOTS`."""
    n = robot.nv
    knots = np.linspace(times[0], times[-1], min(times.size, KNOTS))
    q, dq, ddq = sample(trajectory, knots)

    def along(model: RobotModel) -> Vector:
        torque = model.inverse_dynamics_along(q, dq, ddq)
        return np.column_stack([np.interp(times, knots, torque[:, j]) for j in range(n)])

    nominal = along(robot)
    rotational = along(robot.perturbed(ModelMismatch(inertia_scale=2.0))) - nominal
    payload = along(robot.perturbed(ModelMismatch(payload=1.0))) - nominal
    _, speed, acceleration = sample(trajectory, times)
    viscous, coulomb = (np.broadcast_to(c, (n,)).astype(float) for c in friction.coefficients)
    weight = np.broadcast_to(np.asarray(disturbance.weight, dtype=float), (n,)).astype(float)
    return TorqueBasis(times, speed, acceleration, nominal, rotational, payload, viscous, coulomb, weight)


@dataclass(frozen=True)
class UncertaintyBound:
    """The torque u_eq cannot cancel over the set, per joint [N·m], by source.

    Attributes:
        disturbance: Peak of the disturbance at the set's largest scale.
        friction: Friction at the set's largest scale and 1.2 times the motion's top speed.
        model: Largest inertia error over the set's corners and the motion.
    """

    disturbance: Vector
    friction: Vector
    model: Vector

    @property
    def total(self) -> Vector:
        """Δ̄ = disturbance + friction + model [N·m]."""
        return self.disturbance + self.friction + self.model


def uncertainty_bound(basis: TorqueBasis, stated: StatedSet) -> UncertaintyBound:
    """Bound each joint's Δ over the set and the motion, by source."""
    model = np.max([np.max(np.abs(basis.inertia_torque(c)), axis=0) for c in stated.corners()], axis=0)
    speed = FRICTION_SPEED_MARGIN * np.max(np.abs(basis.speed), axis=0) + REST_SPEED
    friction = stated.friction_scale[1] * (basis.viscous * speed + basis.coulomb)
    disturbance = stated.disturbance_scale[1] * basis.disturbance * PaperDisturbance().bound()
    return UncertaintyBound(np.asarray(disturbance), np.asarray(friction), np.asarray(model))
