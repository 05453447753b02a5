"""Unmodelled effects of the paper's plant (section VI): joint friction and the torque disturbance."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afsmc.core.types import Vector
from afsmc.core.validation import non_negative_float


@dataclass(frozen=True)
class Friction:
    """F_d q̇ + F_s sign(q̇), the same on every joint (paper: f_d = 5 N·m·s/rad, f_s = 5 N·m).

    Attributes:
        viscous: Viscous coefficient f_d [N·m·s/rad].
        coulomb: Coulomb (static) level f_s [N·m].
        scale: Factor on both terms; 0 switches friction off.
    """

    viscous: float = 5.0
    coulomb: float = 5.0
    scale: float = 1.0

    def __post_init__(self) -> None:
        for name in ("viscous", "coulomb", "scale"):
            non_negative_float(f"friction.{name}", getattr(self, name))

    def torque(self, dq: Vector) -> Vector:
        """Friction torque opposing the motion, to be subtracted from τ [N·m]."""
        return (self.scale * self.viscous) * dq + (self.scale * self.coulomb) * np.sign(dq)


@dataclass(frozen=True)
class PaperDisturbance:
    """τ_d(t) = 20 + 2 sin(20(t−1)) + 30 sin(10(t−0.5)) + 20 u(t−0.5) + 20 u(t−1) on every joint [N·m].

    The disturbance enters eq. 1 on the left-hand side, so it opposes τ.

    Attributes:
        scale: Factor on the whole signal; 0 switches it off.
    """

    scale: float = 1.0

    def __post_init__(self) -> None:
        non_negative_float("disturbance.scale", self.scale)

    def value(self, t: float) -> float:
        """τ_d(t) of one joint [N·m]."""
        steps = (20.0 if t >= 0.5 else 0.0) + (20.0 if t >= 1.0 else 0.0)
        return self.scale * (
            20.0 + 2.0 * math.sin(20.0 * (t - 1.0)) + 30.0 * math.sin(10.0 * (t - 0.5)) + steps
        )
