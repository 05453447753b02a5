"""Adaptive fuzzy sliding mode control (section V): FSMC whose gain K_f a fuzzy supervisor sets."""

from __future__ import annotations

from afsmc.control.controllers.controller import Controller, Tracking
from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.control.supervisor import GainSupervisor
from afsmc.core.types import Vector


class AdaptiveFuzzySlidingModeControl(Controller):
    """τ = u_eq + K_f u_f(s, ṡ): Table 1's reaching law, the supervisor's gain per joint.

    Args:
        tracking: The model, motion and sliding surface.
        reaching_law: Fuzzy reaching law with its normalization S, Ṡ (shared with FSMC).
        supervisor: Fuzzy gain supervisor with its input scales, gain range and filter.
    """

    name = "afsmc"

    def __init__(
        self, tracking: Tracking, reaching_law: FuzzyReachingLaw, supervisor: GainSupervisor
    ) -> None:
        super().__init__(tracking)
        self.reaching_law = reaching_law
        self.supervisor = supervisor

    def reset(self) -> None:
        """Forget the surface's state and the supervisor's filtered gain."""
        super().reset()
        self.supervisor.reset()

    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        k_f = self.supervisor(t, e, de)
        u_r = k_f * self.reaching_law(s, s_rate)
        self.supervisor.observe(u_r)
        return u_r, k_f
