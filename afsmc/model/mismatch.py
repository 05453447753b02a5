"""How a simulated plant differs from the controller's nominal model (eq. 4's ΔD, ΔE, ΔF)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from afsmc.core.exceptions import InvalidParameterError


@dataclass(frozen=True)
class ModelMismatch:
    """How a simulated plant differs from the controller's nominal model (eq. 4's ΔD, ΔE, ΔF).

    Attributes:
        mass_scale: Factor on every link's mass and rotational inertia [-].
        payload: Point mass added at ``payload_frame`` [kg].
        payload_frame: Frame carrying the payload; ``None`` means the last frame of the
            model (the end effector of a serial chain).
    """

    mass_scale: float = 1.0
    payload: float = 0.0
    payload_frame: str | None = None

    def __post_init__(self) -> None:
        if not math.isfinite(self.mass_scale) or self.mass_scale <= 0.0:
            raise InvalidParameterError("mass_scale", self.mass_scale, "a positive number")
        if not math.isfinite(self.payload) or self.payload < 0.0:
            raise InvalidParameterError("payload", self.payload, "a non-negative mass in kg")

    @property
    def is_nominal(self) -> bool:
        """True when the plant equals the nominal model."""
        return self.mass_scale == 1.0 and self.payload == 0.0

    def describe(self) -> str:
        """One-line description, for reports."""
        parts = [f"mass x{self.mass_scale:g}"]
        if self.payload > 0.0:
            parts.append(f"payload {self.payload:g} kg at {self.payload_frame or 'end effector'}")
        return ", ".join(parts)
