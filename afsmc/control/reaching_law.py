"""The fuzzy reaching law of eqs. 11-12 with its input normalization, shared by FSMC and AFSMC."""

from __future__ import annotations

from numpy.typing import ArrayLike

from afsmc.core.types import Vector
from afsmc.core.validation import per_joint
from afsmc.fuzzy import TwoInputSystem, reaching_law


class FuzzyReachingLaw:
    """u_f = FSMC(s / S, ṡ / Ṡ) per joint, in [-1, 1].

    Args:
        surface_scale: S, the value of s mapped to the edge of the fuzzy universe.
        rate_scale: Ṡ, the value of ṡ mapped to the edge of the fuzzy universe [units of s per s].
        system: Two-input fuzzy system on [-1, 1]^2 (any engine system with ``evaluate_each``,
            e.g. a MamdaniSystem with centroid defuzzification); defaults to the paper's Table 1.
        n: Number of joints (scales may be scalars or one value per joint).
    """

    def __init__(
        self,
        surface_scale: ArrayLike,
        rate_scale: ArrayLike,
        n: int,
        system: TwoInputSystem | None = None,
    ) -> None:
        self.surface_scale = per_joint("surface_scale", surface_scale, n)
        self.rate_scale = per_joint("rate_scale", rate_scale, n)
        self.system = system if system is not None else reaching_law()
        self._inv_s = 1.0 / self.surface_scale
        self._inv_rate = 1.0 / self.rate_scale

    def __call__(self, s: Vector, s_rate: Vector) -> Vector:
        """Normalized reaching action u_f for each joint."""
        return self.system.evaluate_each(s * self._inv_s, s_rate * self._inv_rate)
