"""The supervisory fuzzy system of section V: it sets the reaching gain K_f of each joint online."""

from __future__ import annotations

from afsmc.core.types import Vector
from afsmc.fuzzy import TwoInputSystem, supervisor


class GainSupervisor:
    """K_f,j = SUP(e_j, ė_j): large errors raise the gain, large error rates lower it.

    Args:
        system: Fuzzy system from (e [rad], ė [rad/s]) to K_f [N·m]; defaults to the
            paper's Table 2 on [-0.01, 0.01]^2 with K_f in [4000, 7500].
    """

    def __init__(self, system: TwoInputSystem | None = None) -> None:
        self.system = system if system is not None else supervisor()

    @property
    def gain_range(self) -> tuple[float, float]:
        """Smallest and largest gain the supervisor can output [N·m]."""
        return self.system.output_range

    def __call__(self, e: Vector, de: Vector) -> Vector:
        """Gain K_f for each joint [N·m]; inputs beyond the universe are clamped."""
        return self.system.evaluate_each(e, de)
