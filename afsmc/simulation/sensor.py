"""The stateful part of a digital loop: measurements at each control sample, delayed torques."""

from __future__ import annotations

from collections import deque

import numpy as np

from afsmc.core.types import Vector
from afsmc.model.digital_loop import DigitalLoop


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
        self._pending: deque[Vector] = deque()

    def reset(self, q0: Vector, dq0: Vector) -> None:
        """Restart the noise and the estimator from the known initial state (as after homing)."""
        self._rng = np.random.default_rng(self.loop.seed)
        self._previous_q = self._encoder(np.asarray(q0, dtype=float))
        self._velocity = np.array(dq0, dtype=float)
        self._pending.clear()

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
        """The torque applied now for the command τ just computed [N·m] (delayed if set).

        With a delay of d samples the command of sample k is applied at sample k + d;
        until d commands have been computed, the first one is applied.
        """
        delay = self.loop.delay
        if delay == 0:
            return tau
        self._pending.append(tau)
        return self._pending.popleft() if len(self._pending) > delay else self._pending[0]
