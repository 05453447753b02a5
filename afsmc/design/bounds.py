"""Filters the design and its certificate rest on: how far a bounded sliding variable (or a
bounded acceleration) lets the tracking error go, and the torque variation a task needs.

The surface s = K_p e + K_i ∫e + K_d ė is a filter from e to s; inverted, e is s through

.. math:: G(p) = \\frac{p}{K_d p^2 + K_p p + K_i}

so |e(t)| ≤ ‖g‖₁ sup|s| exactly, with g the impulse response of G (its L1 norm is the
peak-to-peak gain).
"""

from __future__ import annotations

import functools

import numpy as np

from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, sample
from afsmc.model.uncertainty import Friction, PaperDisturbance


def task_variation(
    robot: RobotModel,
    trajectory: Trajectory,
    friction: Friction | None,
    disturbance: PaperDisturbance | None,
    duration: float,
) -> Vector:
    """Torque variation the task needs even with exact state, as a total variation per second
    [N·m/s] per joint: that of u_eq + u_r = ID(q_d, q̇_d, q̈_d) + τ_d + F(q̇_d) along the motion
    (the reaching torque cancels the friction and the disturbance)."""
    times = np.linspace(0.0, duration, 2001)
    q, dq, ddq = sample(trajectory, times)
    torque = robot.inverse_dynamics_along(q, dq, ddq)
    if disturbance is not None:
        torque += disturbance.sample(times, robot.nv)
    if friction is not None:
        torque += friction.torque(dq)
    return np.asarray(np.abs(np.diff(torque, axis=0)).sum(axis=0) / duration, dtype=float)


def impulse_response(numerator_order: int, kp: float, ki: float, kd: float, t: Vector) -> Vector:
    """K_d times the impulse response of p^k / (K_d p² + K_p p + K_i), k ∈ {0, 1}, at the times ``t``.

    In real arithmetic (a quarter of the complex exponentials' time): for poles r₁ ≠ r₂,
    (r₁^k e^{r₁t} − r₂^k e^{r₂t})/(r₁ − r₂); for a pair σ ± iω that is e^{σt} sin(ωt)/ω and
    e^{σt}(cos ωt + σ sin(ωt)/ω); for a double pole r, t e^{rt} and (1 + rt) e^{rt}.
    """
    r1, r2 = np.roots([kd, kp, ki]).astype(complex)
    t = np.asarray(t, dtype=float)
    if abs(r1 - r2) < 1e-9 * max(abs(r1), 1.0):
        r = float(0.5 * (r1 + r2).real)
        decay = np.exp(r * t)
        g = (1.0 + r * t) * decay if numerator_order else t * decay
    elif r1.imag == 0.0:
        a, b = float(r1.real), float(r2.real)
        if numerator_order:
            g = (a * np.exp(a * t) - b * np.exp(b * t)) / (a - b)
        else:
            g = (np.exp(a * t) - np.exp(b * t)) / (a - b)
    else:
        sigma, omega = float(r1.real), abs(float(r1.imag))
        decay, phase = np.exp(sigma * t), omega * t
        sine = np.sin(phase) / omega
        g = decay * (np.cos(phase) + sigma * sine) if numerator_order else decay * sine
    return np.asarray(g, dtype=float)


@functools.lru_cache(maxsize=256)  # a pure function of four numbers, asked again by every design
def _impulse_l1(numerator_order: int, kp: float, ki: float, kd: float) -> float:
    """L1 norm of the impulse response of p^k / (K_d p² + K_p p + K_i), k ∈ {0, 1}."""
    r1, r2 = np.roots([kd, kp, ki]).astype(complex)
    t = np.linspace(0.0, 40.0 / min(-r1.real, -r2.real), 40001)
    return float(np.trapezoid(np.abs(impulse_response(numerator_order, kp, ki, kd, t)), t) / kd)


def surface_to_error_gain(kp: Vector, ki: Vector, kd: Vector) -> Vector:
    """‖g‖₁ of G(p) = p/(K_d p² + K_p p + K_i) per joint: |e| ≤ this · sup|s| [rad per unit of s]."""
    return np.array([_impulse_l1(1, a, b, c) for a, b, c in zip(kp, ki, kd, strict=True)])


def inverse_inertia_bound(inverses: np.ndarray) -> np.ndarray:
    """max over the configurations of |(B⁻¹)_jk|, element by element [1/(kg·m²)].

    Row j times a vector of torque bounds bounds joint j's acceleration when every joint
    carries a torque of either sign up to its bound. ``inverses``: B⁻¹ at each
    configuration, indexed [configuration, j, k] (the design's, inverted once).
    """
    bound = np.zeros(inverses.shape[1:])
    for b in inverses:  # a running maximum: no copy of the stack
        np.maximum(bound, np.abs(b), out=bound)
    return bound


def sliding_error_bound(error_gain: Vector, layer: Vector, uncertainty: Vector, gain: Vector) -> Vector:
    """‖g‖₁ · S Δ̄/K [rad]: inside the layer |s| ≤ S (slope K/S), s settles within S Δ̄/K of zero.

    Infinite where Δ̄ ≥ K: the reaching gain cannot hold s inside the layer.
    """
    with np.errstate(divide="ignore", invalid="ignore"):  # a gain of 0 is the infinite case
        return np.where(uncertainty < gain, error_gain * layer * uncertainty / gain, np.inf)
