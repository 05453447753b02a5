"""The actuators between the commanded and the applied torque: saturation, a lag, torque noise.

Saturation at the URDF's effort limits is a setting of the plant (``torque_limits``); an
:class:`Actuators` adds what a real drive does besides: a first-order response of time
constant ``lag`` (the current loop and the motor's electrical time constant) and seeded
Gaussian torque noise (current ripple, cogging). The defaults are ideal actuators.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.validation import integer, non_negative_float, one_or_per_joint


@dataclass(frozen=True)
class Actuators:
    """Settings of the actuators; the defaults apply the (saturated) command at once.

    Attributes:
        lag: Time constant of each actuator's first-order response [s]; 0 switches it off.
        noise: Standard deviation of the Gaussian noise added to the applied torque [N·m],
            one or one per joint; 0 switches it off.
        seed: Seed of the torque noise.
    """

    lag: float = 0.0
    noise: float | tuple[float, ...] = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "lag", non_negative_float("actuators.lag", self.lag))
        object.__setattr__(self, "noise", one_or_per_joint("actuators.noise", self.noise, minimum=0.0))
        integer("actuators.seed", self.seed, minimum=0)

    @property
    def joints(self) -> int | None:
        """Number of per-joint noise levels, ``None`` when one is for every joint."""
        return len(self.noise) if isinstance(self.noise, tuple) else None

    @property
    def is_ideal(self) -> bool:
        """True when the applied torque is the (saturated) command itself."""
        return self.lag == 0.0 and not np.any(self.noise)

    def describe(self) -> str:
        """One line for reports."""
        if self.is_ideal:
            return "ideal actuators"
        parts = []
        if self.lag > 0.0:
            parts.append(f"actuator lag {self.lag:g} s")
        if np.any(self.noise):
            noise = self.noise if isinstance(self.noise, float) else max(self.noise)
            parts.append(f"torque noise σ up to {noise:.3g} N·m (seed {self.seed})")
        return ", ".join(parts)
