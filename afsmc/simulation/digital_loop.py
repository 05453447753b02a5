"""A realistic digital control loop: what the controller board sees and when its torque lands.

The ideal loop hands the controller the exact state (q, q̇) and applies its torque at
once. A :class:`DigitalLoop` makes the loop look like a real controller board, each effect
switchable on its own:

- **sample and hold**: the control period is separate from the physics step
  (``control_dt`` of :func:`afsmc.simulate`, a whole multiple of ``dt``);
- **measurement noise**: seeded Gaussian noise on q and on q̇ (``noise_q``, ``noise_dq``);
- **encoder quantization**: measured positions rounded to a multiple of ``quantization``;
- **computation delay**: the torque computed from sample k is applied at sample k+1
  (``delay``); until the first computation the first command is applied;
- **torque saturation**: at the URDF's effort limits (``Plant(torque_limits=True)``);
- **velocity estimation**: q̇ from a filtered difference of the measured (noisy,
  quantized) positions instead of read exactly (``estimate_velocity``).

:class:`Sensor` is the small stateful part: it measures the state at each control sample
and holds the delayed torque; :func:`afsmc.simulate` builds one per run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import flag, integer, non_negative_float


@dataclass(frozen=True)
class DigitalLoop:
    """Settings of the digital control loop; the defaults are the ideal loop.

    Attributes:
        noise_q: Standard deviation of the Gaussian noise on measured positions [rad];
            0 switches it off.
        noise_dq: Standard deviation of the noise on measured velocities [rad/s]; 0 off.
            Must be 0 when the velocity is estimated (there is no velocity reading then).
        quantization: Encoder resolution: measured positions are rounded to a multiple of
            it [rad] (e.g. 2π/2^16 for a 16-bit encoder); 0 off.
        delay: Apply each torque one control period after its sample (one-sample
            computation delay).
        estimate_velocity: Estimate q̇ by a filtered difference of the measured positions
            instead of reading it.
        velocity_filter_time: Time constant of the first-order low-pass on the position
            difference [s]; 0 uses the raw difference.
        seed: Seed of the measurement noise.
    """

    noise_q: float = 0.0
    noise_dq: float = 0.0
    quantization: float = 0.0
    delay: bool = False
    estimate_velocity: bool = False
    velocity_filter_time: float = 1e-3
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("noise_q", "noise_dq", "quantization", "velocity_filter_time"):
            object.__setattr__(self, name, non_negative_float(name, getattr(self, name)))
        if self.estimate_velocity and self.noise_dq > 0.0:
            raise InvalidParameterError(
                "noise_dq", self.noise_dq, "0 when the velocity is estimated (there is no velocity reading)"
            )
        integer("seed", self.seed, minimum=0)
        flag("delay", self.delay)
        flag("estimate_velocity", self.estimate_velocity)

    @property
    def is_ideal(self) -> bool:
        """True when the loop measures the exact state and applies the torque at once."""
        return (
            self.noise_q == 0.0
            and self.noise_dq == 0.0
            and self.quantization == 0.0
            and not self.delay
            and not self.estimate_velocity
        )

    def describe(self) -> str:
        """One-line description for reports."""
        if self.is_ideal:
            return "ideal measurement, no delay"
        parts = []
        if self.noise_q > 0.0:
            parts.append(f"noise on q σ={self.noise_q:g} rad")
        if self.noise_dq > 0.0:
            parts.append(f"noise on q̇ σ={self.noise_dq:g} rad/s")
        if self.quantization > 0.0:
            parts.append(f"encoder step {self.quantization:.3g} rad")
        if self.estimate_velocity:
            parts.append(f"q̇ by filtered difference (τ={self.velocity_filter_time:g} s)")
        if self.delay:
            parts.append("one-sample delay")
        parts.append(f"seed {self.seed}")
        return ", ".join(parts)


#: The loop of the report's digital section (run at 1 kHz control): position noise σ = 1e-5 rad,
#: velocity noise σ = 1e-3 rad/s, a 16-bit encoder (2π/2^16 rad) and a one-sample delay.
TYPICAL = DigitalLoop(noise_q=1e-5, noise_dq=1e-3, quantization=2.0 * math.pi / 2**16, delay=True)
#: :data:`TYPICAL` with q̇ estimated from the encoder by a filtered difference (τ = 1 ms).
ESTIMATED_VELOCITY = DigitalLoop(
    noise_q=1e-5, quantization=2.0 * math.pi / 2**16, delay=True, estimate_velocity=True
)


class Sensor:
    """The stateful part of a :class:`DigitalLoop`: measurements and the delayed torque.

    Args:
        loop: The settings.
        n: Number of joints (q and q̇ both of size n).
        period: Control period [s] (the sample time of the velocity estimate).
    """

    def __init__(self, loop: DigitalLoop, n: int, period: float) -> None:
        self.loop = loop
        self.n = n
        self.period = period
        #: Weight of a new difference in the velocity low-pass [-].
        self.alpha = period / (loop.velocity_filter_time + period)
        self._rng = np.random.default_rng(loop.seed)
        self._previous_q = np.zeros(n)
        self._velocity = np.zeros(n)
        self._pending: Vector | None = None

    def reset(self, q0: Vector, dq0: Vector) -> None:
        """Restart the noise and the estimator from the known initial state (as after homing)."""
        self._rng = np.random.default_rng(self.loop.seed)
        self._previous_q = self._encoder(np.asarray(q0, dtype=float))
        self._velocity = np.array(dq0, dtype=float)
        self._pending = None

    def _encoder(self, q: Vector) -> Vector:
        """Exact positions through the encoder: quantized, without noise."""
        step = self.loop.quantization
        return q if step == 0.0 else step * np.round(q / step)

    def measure(self, q: Vector, dq: Vector) -> tuple[Vector, Vector]:
        """Measured positions [rad] and velocities [rad/s] at a control sample."""
        loop = self.loop
        q_m = q + self._rng.normal(0.0, loop.noise_q, self.n) if loop.noise_q > 0.0 else q
        q_m = self._encoder(q_m)
        if loop.estimate_velocity:
            raw = (q_m - self._previous_q) / self.period
            self._velocity = self._velocity + self.alpha * (raw - self._velocity)
            self._previous_q = q_m
            return q_m, self._velocity.copy()
        if loop.noise_dq > 0.0:
            return q_m, dq + self._rng.normal(0.0, loop.noise_dq, self.n)
        return q_m, dq

    def output(self, tau: Vector) -> Vector:
        """The torque applied now for the command τ just computed [N·m] (delayed if set)."""
        if not self.loop.delay:
            return tau
        applied = tau if self._pending is None else self._pending
        self._pending = tau
        return applied
