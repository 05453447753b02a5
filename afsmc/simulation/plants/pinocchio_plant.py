"""The Pinocchio plant: accelerations by the articulated-body algorithm on the plant's model."""

from __future__ import annotations

from afsmc.core.types import Vector
from afsmc.simulation.plants.plant import Plant


class PinocchioPlant(Plant):
    """B(q)q̈ + C(q,q̇)q̇ + F_d q̇ + F_s(q̇) + τ_d(t) + g(q) = τ, solved for q̈ by Pinocchio's ABA.

    Takes the arguments of :class:`~afsmc.simulation.plants.plant.Plant`. It has no
    integrator of its own: the simulator steps it ("euler" or "rk4"). With a grasp, ABA runs
    on the model of the moment (:meth:`~afsmc.simulation.plants.plant.Plant.model_at`).
    """

    backend = "pinocchio"

    def acceleration(self, t: float, q: Vector, dq: Vector, tau: Vector) -> Vector:
        """Joint accelerations q̈ under the applied torque τ [rad/s^2]."""
        return self.model_at(t).forward_dynamics(q, dq, tau - self.external_torque(t, dq))
