"""Computed-torque control: the equivalent control alone, the baseline with no robust term."""

from __future__ import annotations

import numpy as np

from afsmc.control.controllers.controller import Controller
from afsmc.core.types import Vector


class ComputedTorque(Controller):
    """τ = u_eq: exact feedback linearization of the nominal model, PID error dynamics.

    With the surface gains, the error obeys K_d ë + K_p ė + K_i e = 0 on the nominal plant:
    a PD law on the error with stiffness K_i/K_d and damping K_p/K_d.
    """

    name = "ctc"

    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        zero = np.zeros_like(s)
        return zero, zero
