"""Sliding mode control with a boundary layer: the relay replaced by a saturation of s/Φ."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller, Tracking
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint


class BoundaryLayerSlidingModeControl(Controller):
    """τ = u_eq + K_r sat(s/Φ): the classic cure for chattering (Slotine and Li, 1991).

    Outside the layer |s| ≤ Φ it is the relay of :class:`SlidingModeControl`; inside, a
    linear feedback of slope K_r/Φ, so that the torque is continuous and s stays within
    Φ·Δ/K_r of zero against a bounded uncertainty Δ < K_r.

    Args:
        tracking: The model, motion and sliding surface.
        k_r: Switching gain K_r [N·m], one or one per joint.
        boundary_layer: Width Φ of the layer (units of s), one or one per joint.
    """

    name = "smc-bl"

    def __init__(self, tracking: Tracking, k_r: ArrayLike, boundary_layer: ArrayLike) -> None:
        super().__init__(tracking)
        self.k_r = per_joint("k_r", k_r, self.robot.nv)
        self.boundary_layer = per_joint("boundary_layer", boundary_layer, self.robot.nv)
        self._inv_layer = 1.0 / self.boundary_layer

    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        return self.k_r * np.clip(s * self._inv_layer, -1.0, 1.0), self.k_r.copy()
