"""Conventional sliding mode control with a PID surface (eq. 10 with u_r = K_r sign(s))."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller, Tracking
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint


class SlidingModeControl(Controller):
    """τ = u_eq + K_r sign(s): the relay the paper compares against.

    Args:
        tracking: The model, motion and sliding surface.
        k_r: Switching gain K_r [N·m], one or one per joint (paper: 15000, 20000).
    """

    name = "smc"

    def __init__(self, tracking: Tracking, k_r: ArrayLike) -> None:
        super().__init__(tracking)
        self.k_r = per_joint("k_r", k_r, self.robot.nv)

    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        return self.k_r * np.sign(s), self.k_r.copy()
