"""Sliding mode control with a disturbance observer on the sliding dynamics."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller, Tracking
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint


class ObserverSlidingModeControl(Controller):
    """τ = u_eq − Δ̂ + K_r sat(s/Φ), with Δ̂ a first-order observer of the lumped uncertainty.

    On the nominal sliding dynamics ṡ = −b̂ (u_r + Δ) the observer Δ̂ = z − (ℓ/b̂) s,
    ż = −ℓ (u_r + Δ̂) gives d(Δ̂)/dt = ℓ (Δ − Δ̂): the saturated term only has to hold the
    observer's error, not Δ itself (Chen et al., IEEE TIE 63(2), 2016, survey the family).
    It needs neither ṡ nor a model beyond b̂; :mod:`afsmc.design.disturbance_observer` sizes
    it.

    Args:
        tracking: The model, motion and sliding surface.
        k_r: Switching gain K_r [N·m], one or one per joint.
        boundary_layer: Width Φ of the layer (units of s), one or one per joint.
        coefficient: b̂, the nominal K_d (B⁻¹)_jj [units of s per N·m·s], one or one per joint.
        observer_bandwidth: ℓ [rad/s], one or one per joint.
    """

    name = "smc-dob"

    def __init__(
        self,
        tracking: Tracking,
        k_r: ArrayLike,
        boundary_layer: ArrayLike,
        coefficient: ArrayLike,
        observer_bandwidth: ArrayLike,
    ) -> None:
        super().__init__(tracking)
        n = self.robot.nv
        self.k_r = per_joint("k_r", k_r, n)
        self.boundary_layer = per_joint("boundary_layer", boundary_layer, n)
        self.coefficient = per_joint("coefficient", coefficient, n)
        self.observer_bandwidth = per_joint("observer_bandwidth", observer_bandwidth, n)
        self._inv_layer = 1.0 / self.boundary_layer
        self._injection = self.observer_bandwidth / self.coefficient
        self.estimate = np.zeros(n)
        self._state = np.zeros(n)
        self._last_u = np.zeros(n)

    def reset(self) -> None:
        """Forget the surface's state and the observer's estimate."""
        super().reset()
        self.estimate[:] = 0.0
        self._state[:] = 0.0
        self._last_u[:] = 0.0

    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        """u_r and, as the gain in effect, |Δ̂| + K_r [N·m]."""
        step = self.surface.last_step
        if step is None:
            self._state = self._injection * s  # Δ̂ = 0 at the first sample
        else:
            self._state -= step * self.observer_bandwidth * (self._last_u + self.estimate)
        self.estimate = self._state - self._injection * s
        u = self.k_r * np.clip(s * self._inv_layer, -1.0, 1.0) - self.estimate
        self._last_u = u
        return u.copy(), np.abs(self.estimate) + self.k_r
