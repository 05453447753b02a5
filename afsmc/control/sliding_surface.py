"""The PID sliding surface of eq. 5 and a causal estimate of its rate (eq. 6)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.types import Vector
from afsmc.core.validation import per_joint, positive_float


@dataclass(frozen=True)
class SurfaceGains:
    """Diagonal gains of the PID sliding surface, one value per joint.

    Attributes:
        kp: Proportional gain K_p (paper: 300 for tracking, 20 for pick-and-place).
        ki: Integral gain K_i [1/s relative to K_p] (paper: 250, 15).
        kd: Derivative gain K_d [s relative to K_p] (paper: 20, 5).
    """

    kp: Vector
    ki: Vector
    kd: Vector

    def __post_init__(self) -> None:
        """Each gain as a float vector of positive values, as long as ``kp``.

        Raises:
            InvalidParameterError: A gain of another length, not finite or not positive.
        """
        n = int(np.size(self.kp))
        for name in ("kp", "ki", "kd"):
            object.__setattr__(self, name, per_joint(name, getattr(self, name), n))

    @classmethod
    def create(cls, kp: ArrayLike, ki: ArrayLike, kd: ArrayLike, n: int) -> SurfaceGains:
        """Scalar or per-joint gains for ``n`` joints (validated by the constructor)."""
        return cls(per_joint("kp", kp, n), ki, kd)  # type: ignore[arg-type]

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.kp.shape[0])


class PIDSlidingSurface:
    """s = K_p e + K_i ∫e dt + K_d ė, with its integral state and a filtered rate ṡ.

    The exact rate ṡ = K_p ė + K_i e + K_d ë contains the acceleration error, which
    responds to the torque applied one step before; feeding a raw difference of s back
    into the reaching law closes an algebraic loop through that torque and chatters.
    Here ṡ is a first-order filtered difference of s with time constant
    ``rate_filter_time``, so its high-frequency loop gain is bounded (see docs/decisions).

    Args:
        gains: Surface gains.
        rate_filter_time: Time constant of the ṡ filter [s].
    """

    def __init__(self, gains: SurfaceGains, rate_filter_time: float = 2e-3) -> None:
        self.gains = gains
        self.rate_filter_time = positive_float("rate_filter_time", rate_filter_time)
        self.integral = np.zeros(gains.n)
        self.rate = np.zeros(gains.n)
        self._last_s = np.zeros(gains.n)
        self._last_t: float | None = None
        #: Time since the previous update [s]; ``None`` at the first (what the reaching laws integrate over).
        self.last_step: float | None = None

    def reset(self) -> None:
        """Forget the integral, the rate estimate and the time of the last update."""
        self.integral[:] = 0.0
        self.rate[:] = 0.0
        self._last_s[:] = 0.0
        self._last_t = self.last_step = None

    def update(self, t: float, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        """Advance to time ``t`` with error e [rad] and its rate ė [rad/s]; return (s, ṡ)."""
        g = self.gains
        if self._last_t is None:
            s = g.kp * e + g.kd * de
        else:
            h = self.last_step = t - self._last_t
            self.integral += e * h
            s = g.kp * e + g.ki * self.integral + g.kd * de
            if h > 0.0:
                self.rate += (h / (self.rate_filter_time + h)) * ((s - self._last_s) / h - self.rate)
        self._last_t = t
        self._last_s = s
        return s, self.rate.copy()
