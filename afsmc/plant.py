"""The simulated plant of eq. 1: rigid-body dynamics (possibly mismatched), friction, disturbance."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from afsmc.exceptions import InvalidParameterError
from afsmc.robot import ModelMismatch, RobotModel, describe_mismatch
from afsmc.uncertainty import Friction, PaperDisturbance

Vector = NDArray[np.float64]

#: Physics engines a plant can be simulated with (see :func:`afsmc.plants.make_plant`).
PLANT_BACKENDS = ("pinocchio", "mujoco")


class Plant:
    """B(q)q̈ + C(q,q̇)q̇ + F_d q̇ + F_s(q̇) + τ_d(t) + g(q) = τ, solved for q̈ by ABA.

    Args:
        robot: The nominal model; the plant uses ``robot.perturbed(mismatch)``.
        friction: Joint friction; ``None`` for none.
        disturbance: Torque disturbance τ_d; ``None`` for none.
        mismatch: Parameter mismatch between plant and controller model (eq. 4).
        torque_limits: Saturate the applied torque at the URDF's effort limits.
        model: The plant's own model (e.g. loaded from a perturbed URDF written by
            :func:`afsmc.urdf_io.write_perturbed_urdf`); overrides ``mismatch``'s in-memory copy.

    This is the Pinocchio backend; :class:`afsmc.plants.MujocoPlant` is the same plant on
    MuJoCo. The simulator uses only :attr:`nv`, :attr:`robot` (the configuration space),
    :meth:`acceleration`, :meth:`saturate`, :meth:`describe` and, for
    ``integrator="native"``, a ``native_step`` method, which this backend does not have.
    """

    #: Name of the physics engine, one of :data:`PLANT_BACKENDS`.
    backend = "pinocchio"

    def __init__(
        self,
        robot: RobotModel,
        friction: Friction | None = Friction(),
        disturbance: PaperDisturbance | None = PaperDisturbance(),
        mismatch: ModelMismatch = ModelMismatch(),
        torque_limits: bool = False,
        model: RobotModel | None = None,
    ) -> None:
        if model is not None and model.nv != robot.nv:
            raise InvalidParameterError(
                "model", model.nv, f"a plant model with {robot.nv} degrees of freedom"
            )
        self.robot = model or (robot if mismatch.is_nominal else robot.perturbed(mismatch))
        #: Torque bounds applied to every command [N·m], from the URDF's effort limits.
        self.torque_limit = robot.effort_limit if torque_limits else None
        self.friction = friction
        self.disturbance = disturbance
        self.mismatch = mismatch

    @property
    def nv(self) -> int:
        """Number of degrees of freedom."""
        return self.robot.nv

    def external_torque(self, t: float, dq: Vector) -> Vector:
        """Friction plus disturbance, the torques that oppose τ at time t [N·m]."""
        disturbance = 0.0 if self.disturbance is None else self.disturbance.value(t)
        if self.friction is None:
            return np.full(self.robot.nv, disturbance)
        return self.friction.torque(dq) + disturbance

    def saturate(self, tau: Vector) -> Vector:
        """The torque the actuators can apply for a command τ [N·m]."""
        if self.torque_limit is None:
            return tau
        return np.clip(tau, -self.torque_limit, self.torque_limit)

    def acceleration(self, t: float, q: Vector, dq: Vector, tau: Vector) -> Vector:
        """Joint accelerations q̈ under the applied torque τ [rad/s^2]."""
        return self.robot.forward_dynamics(q, dq, tau - self.external_torque(t, dq))

    def describe(self) -> str:
        """One-line description for reports."""
        parts = [describe_mismatch(self.mismatch)]
        parts.append(
            "no friction"
            if self.friction is None or self.friction.scale == 0.0
            else f"friction {self.friction.viscous * self.friction.scale:g} q̇ + "
            f"{self.friction.coulomb * self.friction.scale:g} sign(q̇) N·m"
        )
        if self.torque_limit is not None:
            parts.append("torque saturation at the effort limits")
        parts.append(
            "no disturbance"
            if self.disturbance is None or self.disturbance.scale == 0.0
            else f"paper disturbance x{self.disturbance.scale:g}"
        )
        return ", ".join(parts)
