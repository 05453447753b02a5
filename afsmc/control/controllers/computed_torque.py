"""Computed-torque control: the model's inverse dynamics with linear feedback on the surface."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller, Tracking
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint


class ComputedTorque(Controller):
    """τ = RNEA(q, q̇, a_ref + (ω/K_d) s): exact linearization of the nominal model, no robust term.

    On the nominal plant ṡ = −ω s, and the error obeys a PID law with the surface's poles
    and ω (:mod:`afsmc.design.computed_torque`). With ω = 0 it is u_eq alone: the error then
    obeys K_d ë + K_p ė + K_i e = 0. Its feedback rides in the acceleration, so its reaching
    torque u_r and its gain are zero.

    Args:
        tracking: The model, motion and sliding surface.
        rate: ω, the rate s decays at on the nominal model [rad/s], one or one per joint.
    """

    name = "ctc"

    def __init__(self, tracking: Tracking, rate: ArrayLike = 0.0) -> None:
        super().__init__(tracking)
        self.rate = per_joint("rate", rate, self.robot.nv, positive=False)
        if np.any(self.rate < 0.0):
            raise InvalidParameterError("rate", rate, "non-negative (one value or one per joint)")
        #: ω/K_d, the acceleration per unit of s [rad/s² per unit of s].
        self.feedback = self.rate / self.gains.kd

    def acceleration(self, ddq_d: Vector, e: Vector, de: Vector, s: Vector) -> Vector:
        """a_ref + (ω/K_d) s [rad/s²]."""
        return super().acceleration(ddq_d, e, de, s) + self.feedback * s

    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        zero = np.zeros_like(s)
        return zero, zero
