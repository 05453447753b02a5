"""The super-twisting algorithm: a second-order sliding mode with a continuous torque."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller, Tracking
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint


class SuperTwistingControl(Controller):
    """τ = u_eq + α |s|^{1/2} sign(s) + v, v̇ = β sign(s) (Levant, 1993).

    The discontinuity is under the integral, so the torque is continuous; against a
    perturbation whose rate is bounded, s and ṡ reach zero in finite time
    (:mod:`afsmc.design.super_twisting` derives α and β and bounds that time). The
    integral v is advanced with the time since the previous call and the current sign of s.

    Args:
        tracking: The model, motion and sliding surface.
        root_gain: α [N·m per unit of s^{1/2}], one or one per joint.
        integral_gain: β [N·m/s], one or one per joint.
    """

    name = "smc-sta"

    def __init__(self, tracking: Tracking, root_gain: ArrayLike, integral_gain: ArrayLike) -> None:
        super().__init__(tracking)
        self.root_gain = per_joint("root_gain", root_gain, self.robot.nv)
        self.integral_gain = per_joint("integral_gain", integral_gain, self.robot.nv)
        self.integral = np.zeros(self.robot.nv)

    def reset(self) -> None:
        """Forget the surface's state and empty the integral term."""
        super().reset()
        self.integral[:] = 0.0

    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        """u_r and, as the gain in effect, |v|: the torque the integral holds against Δ [N·m]."""
        sign = np.sign(s)
        if self.surface.last_step is not None:
            self.integral += self.surface.last_step * self.integral_gain * sign
        return self.root_gain * np.sqrt(np.abs(s)) * sign + self.integral, np.abs(self.integral)
