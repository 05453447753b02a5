"""The stateful part of a digital loop: measurements at each control sample, delayed torques.

With ``velocity="observer"`` the sensor runs a state observer on the nominal model: at each
sample it predicts (q, q̇, d, ḋ) over the last period from the torque that was applied (d
is the unmodelled acceleration, a ramp over the period), corrects the prediction with the measured
position through the gain of :func:`afsmc.model.observer.observer_gain`, and hands the
controller the state predicted ``delay`` periods ahead with the torques already sent, so
that the torque it computes fits the state at the time it lands. That state is the one at
``lead`` seconds after the sample, and the controller takes its reference at that time too:
pairing it with the reference at the sample would make the arm trail the motion by the delay.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from afsmc.core.types import Vector
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.observer import DEFAULT_OBSERVER_FRACTION, OBSERVER_STATES, observer_gain
from afsmc.model.robot import RobotModel

#: Velocity filter time without a design [s].
DEFAULT_FILTER_TIME = 1e-3


class Sensor:
    """The stateful part of a :class:`DigitalLoop`: measurements and the delayed torque.

    Args:
        loop: The settings.
        robot: The controller's nominal model (the observer predicts with it).
        period: Control period [s] (the sample time of the velocity estimate).
    """

    def __init__(self, loop: DigitalLoop, robot: RobotModel, period: float) -> None:
        self.loop = loop
        self.robot = robot
        self.n = robot.nv
        self.period = period
        tau = np.broadcast_to(
            DEFAULT_FILTER_TIME if loop.velocity_filter_time is None else loop.velocity_filter_time, (self.n,)
        )
        #: Weight of a new difference in the velocity low-pass, per joint [-].
        self.alpha = period / (tau + period)
        bandwidth = loop.observer_bandwidth or DEFAULT_OBSERVER_FRACTION / period
        #: Observer gain on (q, q̇, d, ḋ) per unit of position innovation, one column per joint.
        self.gain = np.column_stack([observer_gain(period, w) for w in np.broadcast_to(bandwidth, (self.n,))])
        self._rng = np.random.default_rng(loop.seed)
        self._previous_q = np.zeros(self.n)
        self._velocity = np.zeros(self.n)
        self._estimate = np.zeros((OBSERVER_STATES, self.n))
        self._applied = np.zeros(self.n)
        self._started = False
        self._pending: deque[Vector] = deque()
        #: Time after the sample of the state the last :meth:`measure` returned [s].
        self.lead = 0.0

    def reset(self, q0: Vector, dq0: Vector) -> None:
        """Restart the noise and the estimators from the known initial state (as after homing)."""
        self._rng = np.random.default_rng(self.loop.seed)
        self._previous_q = self.encoder(np.asarray(q0, dtype=float))
        self._velocity = np.array(dq0, dtype=float)
        self._estimate = np.vstack([q0, dq0, np.zeros((OBSERVER_STATES - 2, self.n))]).astype(float)
        self._applied = np.zeros(self.n)
        self._started = False
        self._pending.clear()
        self.lead = 0.0

    def encoder(self, q: Vector) -> Vector:
        """Exact positions through the encoder: quantized, without noise."""
        step = self.loop.quantization
        return q if step == 0.0 else step * np.round(q / step)

    def measure(self, q: Vector, dq: Vector) -> tuple[Vector, Vector]:
        """The controller's positions [rad] and velocities [rad/s] at a control sample."""
        loop = self.loop
        q_m = q + self._rng.normal(0.0, loop.noise_q, self.n) if loop.noise_q > 0.0 else q
        q_m = self.encoder(q_m)
        if loop.velocity == "observer":
            return self._observe(q_m)
        if loop.velocity == "difference":
            raw = (q_m - self._previous_q) / self.period
            self._velocity = self._velocity + self.alpha * (raw - self._velocity)
            self._previous_q = q_m
            return q_m, self._velocity.copy()
        if loop.noise_dq > 0.0:
            return q_m, dq + self._rng.normal(0.0, loop.noise_dq, self.n)
        return q_m, dq

    def _step(
        self, q: Vector, v: Vector, d: Vector, rate: Vector, tau: Vector
    ) -> tuple[Vector, Vector, Vector]:
        """One period of the nominal model under τ plus the estimated unmodelled acceleration ramp."""
        a = self.robot.forward_dynamics(q, v, tau) + d
        h = self.period
        return (
            q + h * v + (0.5 * h * h) * a + (h * h * h / 6.0) * rate,
            v + h * a + (0.5 * h * h) * rate,
            d + h * rate,
        )

    def _observe(self, q_m: Vector) -> tuple[Vector, Vector]:
        """Predict over the last period, correct with q_m, then predict over the delay."""
        q, v, d, rate = self._estimate
        if self._started:
            q, v, d = self._step(q, v, d, rate, self._applied)
        self._started = True
        innovation = q_m - q
        self._estimate = np.vstack([q, v, d, rate]) + self.gain * innovation
        q, v, d, rate = self._estimate
        for tau in self._pending:
            q, v, d = self._step(q, v, d, rate, tau)
        self.lead = len(self._pending) * self.period
        return q, v

    def output(self, tau: Vector) -> Vector:
        """The torque applied now for the command τ just computed [N·m] (delayed if set).

        With a delay of d samples the command of sample k is applied at sample k + d;
        until d commands have been computed, the first one is applied.
        """
        delay = self.loop.delay
        if delay == 0:
            applied = tau
        else:
            self._pending.append(tau)
            applied = self._pending.popleft() if len(self._pending) > delay else self._pending[0]
        self._applied = applied
        return applied
