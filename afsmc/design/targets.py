"""What a design is asked to guarantee: the stated bounds and fractions it sizes against.

Every number here is a fraction of something the robot states (its effort and velocity
limits) or a requirement on the closed loop; ``docs/decisions.md`` derives each gain from
them. They are data, so a campaign can vary them and a TOML file can set them
(``[scenario.targets]``).
"""

from __future__ import annotations

from dataclasses import dataclass

from afsmc.core.validation import number, positive_float
from afsmc.model.digital_loop import MAX_POSITION_ERROR

#: Surface bandwidth asked for when none is given [rad/s]: about 3 Hz, the position-loop
#: bandwidth of industrial arms, well below their structural modes.
DEFAULT_BANDWIDTH = 20.0


def tolerance(field: str, value: float) -> float:
    """A tracking tolerance [rad]: positive and at most half a turn (:data:`MAX_POSITION_ERROR`)."""
    return number(field, value, positive=True, maximum=MAX_POSITION_ERROR)


@dataclass(frozen=True)
class DesignTargets:
    """Bounds and requirements of the design step (all fractions are of the effort limit τ̄).

    Attributes:
        bandwidth: Requested bandwidth λ of the sliding surface [rad/s] (the error decays
            like (1 + λt)e^{-λt} on s = 0); ``None`` asks for :data:`DEFAULT_BANDWIDTH`,
            lowered where the control rate or the torque budget cannot give it. A number
            that they cannot give is an error.
        disturbance_fraction: Peak of the paper's disturbance shape on each joint [-].
        friction_fraction: Coulomb friction, and viscous friction at the velocity limit [-].
        disturbance_acceleration: Largest acceleration the disturbance, or the friction,
            may cause on a joint by itself: each is capped at this times the joint's
            smallest B_jj over the motion [rad/s²] (the paper's own disturbance gives its
            arm at most 77 rad/s², on joint 3).
        motion_torque_fraction: Largest share of τ̄ the motion's own torque may take; the
            paper's motion is shrunk to fit [-].
        motion_speed_fraction: Largest share of the velocity limit the motion may use [-].
        sliding_margin: The smallest reaching gain exceeds the uncertainty bound by this
            factor minus one (0.25: 25 % above it) [-].
        noise_fraction: Largest RMS of the noise-induced reaching torque, as a share of the
            torque budget [-].
        tolerance: The tracking the certificate's ``ok`` promises: every joint's error bound
            after the settling time at most this [rad].
        noise_variation_fraction: Largest torque variation the noise may add, as a share of
            the variation the task needs anyway (the motion's u_eq and the disturbance): 3
            keeps the chattering index of a noisy loop within 4 times the exact-state
            loop's [-].
    """

    bandwidth: float | None = None
    disturbance_fraction: float = 0.2
    friction_fraction: float = 0.02
    disturbance_acceleration: float = 100.0
    motion_torque_fraction: float = 0.5
    motion_speed_fraction: float = 0.5
    sliding_margin: float = 0.25
    noise_fraction: float = 0.05
    noise_variation_fraction: float = 3.0
    tolerance: float = 0.01

    def __post_init__(self) -> None:
        if self.bandwidth is not None:
            positive_float("targets.bandwidth", self.bandwidth)
        positive_float("targets.noise_variation_fraction", self.noise_variation_fraction)
        tolerance("targets.tolerance", self.tolerance)
        positive_float("targets.disturbance_acceleration", self.disturbance_acceleration)
        for name in ("disturbance_fraction", "friction_fraction", "sliding_margin"):
            number(f"targets.{name}", getattr(self, name), minimum=0.0, maximum=1.0)
        for name in ("motion_torque_fraction", "motion_speed_fraction", "noise_fraction"):
            number(f"targets.{name}", getattr(self, name), positive=True, maximum=1.0)
