"""Computed-torque control: the equivalent control alone, the baseline with no robust term."""

from __future__ import annotations

import numpy as np

from afsmc.control.controllers.controller import Controller
from afsmc.core.types import Vector


class ComputedTorque(Controller):
    """τ = u_eq: exact feedback linearization of the nominal model, PID error dynamics."""

    name = "ctc"

    def reaching(self, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        zero = np.zeros_like(s)
        return zero, zero
