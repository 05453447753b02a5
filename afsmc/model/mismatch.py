"""How a simulated plant differs from the controller's nominal model (eq. 4's ΔD, ΔE, ΔF)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import number, positive_float


@dataclass(frozen=True)
class ModelMismatch:
    """How a simulated plant differs from the controller's nominal model (eq. 4's ΔD, ΔE, ΔF).

    Attributes:
        mass_scale: Factor on every link's mass and rotational inertia [-].
        inertia_scale: Further factor on every link's rotational inertia about its centre of
            mass alone (the error of a CAD inertia, on top of ``mass_scale``) [-].
        payload: Point mass added at ``payload_frame`` [kg].
        payload_frame: Frame carrying the payload; ``None`` means the last frame of the
            model (the end effector of a serial chain).
    """

    mass_scale: float = 1.0
    payload: float = 0.0
    payload_frame: str | None = None
    inertia_scale: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass_scale", positive_float("mass_scale", self.mass_scale))
        object.__setattr__(self, "inertia_scale", positive_float("inertia_scale", self.inertia_scale))
        object.__setattr__(self, "payload", number("payload", self.payload, minimum=0.0))
        frame = self.payload_frame
        if frame is not None and (not isinstance(frame, str) or not frame):
            raise InvalidParameterError("payload_frame", self.payload_frame, "a frame name")

    @property
    def is_nominal(self) -> bool:
        """True when the plant equals the nominal model."""
        return self.mass_scale == 1.0 and self.payload == 0.0 and self.inertia_scale == 1.0

    @property
    def inertia_factor(self) -> float:
        """The factor on every link's rotational inertia: mass_scale x inertia_scale [-]."""
        return self.mass_scale * self.inertia_scale

    def describe(self) -> str:
        """One-line description, for reports."""
        parts = [f"mass x{self.mass_scale:g}"]
        if self.inertia_scale != 1.0:
            parts.append(f"inertia x{self.inertia_scale:g} more")
        if self.payload > 0.0:
            parts.append(f"payload {self.payload:g} kg at {self.payload_frame or 'end effector'}")
        return ", ".join(parts)

    def scaled_mass(self, link: str, mass: float) -> float:
        """``mass`` x :attr:`mass_scale` [kg], refusing a scale that makes it infinite."""
        scaled = float(mass) * self.mass_scale
        if not np.isfinite(scaled):
            raise InvalidParameterError(
                "mass_scale", self.mass_scale, f"small enough that {link}'s {mass:g} kg stays finite"
            )
        return scaled
