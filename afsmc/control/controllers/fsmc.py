"""Fuzzy sliding mode control (eq. 13): u_r = K_f · FSMC(s/S, ṡ/Ṡ) with a fixed gain."""

from __future__ import annotations

from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller, Tracking
from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint


class FuzzySlidingModeControl(Controller):
    """τ = u_eq + K_f u_f(s, ṡ) with the fuzzy reaching law of Table 1.

    Args:
        tracking: The model, motion and sliding surface.
        reaching_law: Fuzzy reaching law with its normalization S, Ṡ.
        k_f: Output gain K_f [N·m], one or one per joint (paper: 5000, 5500).
    """

    name = "fsmc"

    def __init__(self, tracking: Tracking, reaching_law: FuzzyReachingLaw, k_f: ArrayLike) -> None:
        super().__init__(tracking)
        self.reaching_law = reaching_law
        self.k_f = per_joint("k_f", k_f, self.robot.nv)

    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        return self.k_f * self.reaching_law(s, s_rate), self.k_f.copy()
