"""The tracking error an observer setting lets through, predicted along the motion per joint.

A faster observer passes more of the encoder's noise into s, which the noise allowance answers
with a larger S, a softer loop whose sliding layer holds a larger error; a slower one lags
the unmodelled acceleration d = −B⁻¹ τ_u it estimates (τ_u the friction and disturbance the
design states). Both errors follow from the design's own τ_u along the motion, quasi-statically
(the s loop is much faster than either):

- the reaching torque cancels τ_u, so in the law's linear zone the controller's ŝ = S τ_u / K;
- the observer's error ε = x − x̂ obeys ε_k = A ε_{k−1} + b (Δd_k − Δd_{k−1}) with
  b = (0, 0, 1, 1/T), A = F − L H F and Δd_k the change of d over a period (d is a ramp to
  the observer), whatever the control, whose effect the model predicts; the state handed
  to the controller is predicted ``delay`` periods on, with error F^delay ε;
- the true surface is s = ŝ − s̃, s̃ = K_p ε_q + K_d ε_v, and the error e = G s with
  G(p) = p/(K_d p² + K_p p + K_i).

:class:`ErrorPrediction` returns T Σ |e_k|, the predicted IAE, which the design minimizes per
joint over the observer's settings. The noise's own share of the error is left out: it is
far below these on the realistic cases (their IAE is the same with and without the noise).
"""

from __future__ import annotations

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.bounds import impulse_response
from afsmc.design.conditions import Conditions
from afsmc.design.noise import Sensing
from afsmc.model.observer import error_dynamics, error_response, observer_matrices
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, sample
from afsmc.model.uncertainty import Friction, PaperDisturbance

#: Samples of the motion its velocity is interpolated from, and of the inertia (held) [-].
VELOCITY_KNOTS, HELD_INERTIAS = 2001, 101


def unmodelled_torque(
    robot: RobotModel,
    trajectory: Trajectory,
    friction: Friction | None,
    disturbance: PaperDisturbance | None,
    period: float,
    duration: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(τ_u, d) at each control sample of the motion [N·m], [rad/s²], indexed [sample, joint]."""
    n = robot.nv
    times = np.arange(round(duration / period) + 1) * period
    knots = np.linspace(0.0, duration, min(times.size, VELOCITY_KNOTS))
    q, dq, _ = sample(trajectory, knots)
    torque = np.zeros((times.size, n))
    if friction is not None:
        speed = np.column_stack([np.interp(times, knots, dq[:, j]) for j in range(n)])
        torque += friction.torque(speed)
    if disturbance is not None:
        torque += disturbance.sample(times, n)
    held = np.linspace(0, knots.size - 1, min(knots.size, HELD_INERTIAS)).round().astype(int)
    inverse = np.linalg.inv(robot.mass_matrices(q[held]))
    nearest = np.minimum(np.round(times / duration * (held.size - 1)).astype(int), held.size - 1)
    return torque, -np.einsum("kij,kj->ki", inverse[nearest], torque)


def estimation_response(period: float, bandwidth: float, delay: int, steps: int) -> np.ndarray:
    """(ε_q, ε_v) of the handed-over state per unit step of d at sample 0, indexed [sample, 2].

    A step Δd of d over period 0 is, for the ramp model, a change Δd/T of ḋ at sample 0 and
    its opposite at sample 1: the state error takes b = Δd (0, 0, 1, 1/T) at sample 0 and −b
    at sample 1 (H b = 0, so the correction leaves b as it is).
    """
    transition, _ = observer_matrices(period)
    kick = np.array([0.0, 0.0, 1.0, 1.0 / period])
    response = error_response(error_dynamics(period, bandwidth), kick, steps)
    step = response.copy()
    step[1:] -= response[:-1]
    handed = step @ np.linalg.matrix_power(transition, delay).T
    return handed[:, :2]


class ErrorPrediction:
    """Predicted IAE per joint of a design on an observer setting and its S (module docstring).

    Args:
        robot: The controller's nominal model.
        conditions: The design's motion, surface gains and the friction and disturbance it
            assumes (``nominal_friction``, ``nominal_disturbance``).
        gain: The reaching gain K the layer is predicted with [N·m] (FSMC's K_f).
        period: Control period T [s].
        duration: Length of the motion [s].
        delay: Samples the observer predicts its state over.
    """

    def __init__(
        self,
        robot: RobotModel,
        conditions: Conditions,
        gain: Vector,
        period: float,
        duration: float,
        delay: int,
    ) -> None:
        friction, disturbance = conditions.nominal_friction, conditions.nominal_disturbance
        torque, acceleration = unmodelled_torque(
            robot, conditions.trajectory, friction, disturbance, period, duration
        )
        gains = conditions.gains
        self.steps = torque.shape[0]
        self.size = 1 << int(np.ceil(np.log2(2 * self.steps)))
        self.period, self.delay, self.gains = period, delay, gains
        times: Vector = np.arange(self.steps, dtype=float) * period
        surfaces = zip(gains.kp, gains.ki, gains.kd, strict=True)
        kernel = np.array([impulse_response(1, a, b, c, times) / c for a, b, c in surfaces]).T
        g = np.fft.rfft(kernel * period, self.size, axis=0)
        change = np.diff(acceleration, axis=0, prepend=acceleration[:1])
        #: G τ_u / K and G Δd in the frequency domain, per joint.
        self._layer = g * np.fft.rfft(torque / np.asarray(gain), self.size, axis=0)
        self._lag = g * np.fft.rfft(change, self.size, axis=0)
        self._responses: dict[float, np.ndarray] = {}

    def __call__(self, option: Sensing, surface_scale: Vector) -> Vector:
        """T Σ |e_k| per joint [rad·s] with the observer of ``option`` and these S."""
        bandwidth = float(option.setting)
        if bandwidth not in self._responses:
            steps = int(min(self.steps, 40.0 / (bandwidth * self.period) + 10))
            response = estimation_response(self.period, bandwidth, self.delay, steps)
            self._responses[bandwidth] = np.fft.rfft(response, self.size, axis=0)
        h_q, h_v = self._responses[bandwidth].T
        estimation = self.gains.kp * h_q[:, None] + self.gains.kd * h_v[:, None]
        spectrum = np.asarray(surface_scale) * self._layer - estimation * self._lag
        error = np.fft.irfft(spectrum, self.size, axis=0)[: self.steps]
        return np.asarray(self.period * np.abs(error).sum(axis=0), dtype=float)
