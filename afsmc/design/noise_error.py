"""The tracking error the sensor's noise causes: a statistical term, apart from the bounds.

The controller sees ŝ = s + n_s, n_s = K_p ε_q + K_i ∫ε_q + K_d ε_v from the position and
velocity errors of its sensor (:mod:`afsmc.design.noise`: each a filter of white noise). The
layer drives ŝ, not s, to its equilibrium: within the loop's bandwidth ω_j the arm follows
the noise, s = −H n_s with H = ρ/(z − 1 + ρ), ρ = ω_j T, and e = G s. So e is filtered white
noise, σ_e = σ ‖g * h * h_s‖₂ summed in variance over the sources, and the largest |e| over a
run's N samples stays below k σ_e with k the two-sided Gaussian quantile of 0.3 %/N: a
statement at 99.7 % confidence about the whole run, not about one sample.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.bounds import impulse_response
from afsmc.design.noise import sensing_options
from afsmc.design.sizing import Design
from afsmc.model.digital_loop import DigitalLoop

#: Chance that the run's largest noise-driven error exceeds the noise term [-].
EXCEEDANCE = 0.003
#: Longest filter kept for the noise's error [samples].
NOISE_LENGTH = 40_000


def run_quantile(samples: int, chance: float = EXCEEDANCE) -> float:
    """k with P(max over ``samples`` of |x| > kσ) ≤ ``chance`` for Gaussian x (union bound) [-]."""
    target = chance / max(samples, 1)
    low, high = 0.0, 40.0
    for _ in range(100):  # erfc(k/√2) = target, by bisection
        middle = 0.5 * (low + high)
        low, high = (middle, high) if math.erfc(middle / math.sqrt(2.0)) > target else (low, middle)
    return high


def noise_sigma(plan: Design) -> Vector:
    """σ_e per joint [rad] for the uncertainty set's largest sensor noise."""
    stated, n, period = plan.uncertainty_set, plan.robot.nv, plan.control_dt
    loop = replace(plan.loop, noise_q=stated.noise_q, quantization=stated.quantization)
    if loop.velocity == "measured":
        loop = replace(loop, noise_dq=stated.noise_dq)
    gains = plan.gains
    if max(loop.noise_q, loop.noise_dq, loop.quantization) == 0.0:
        return np.zeros(n)
    slowest = float(np.min(gains.kp / (2.0 * gains.kd)))
    length = int(min(NOISE_LENGTH, 40.0 / (slowest * period) + 10))
    times: Vector = np.arange(length, dtype=float) * period
    variance = np.zeros(n)
    for j in range(n):
        option = sensing_options(_joint_loop(loop, j), period)[0]
        g = impulse_response(1, gains.kp[j], gains.ki[j], gains.kd[j], times) / gains.kd[j] * period
        rho = min(1.0, float(plan.loop_bandwidth[j]) * period)
        loop_response = rho * (1.0 - rho) ** np.arange(length - 1)
        follow = _convolve(g, np.concatenate([[0.0], loop_response]))[:length]
        for source in option.sources:
            h_q, h_v = source.position_response, source.velocity_response
            size = max(h_q.size, h_v.size)
            h_q, h_v = np.pad(h_q, (0, size - h_q.size)), np.pad(h_v, (0, size - h_v.size))
            surface = gains.kp[j] * h_q + gains.ki[j] * period * np.cumsum(h_q) + gains.kd[j] * h_v
            error = _convolve(follow, surface)
            variance[j] += (source.sigma * float(np.linalg.norm(error))) ** 2
    return np.sqrt(variance)


def _joint_loop(loop: DigitalLoop, j: int) -> DigitalLoop:
    """The loop with joint j's own estimator setting (a design picks one per joint)."""
    settings = {}
    for name in ("velocity_filter_time", "observer_bandwidth"):
        value = getattr(loop, name)
        if isinstance(value, tuple):
            settings[name] = value[j]
    return replace(loop, **settings)


def _convolve(a: Vector, b: Vector) -> Vector:
    """The full linear convolution of two sequences, by FFT."""
    size = a.size + b.size - 1
    padded = 1 << int(np.ceil(np.log2(size)))
    return np.asarray(
        np.fft.irfft(np.fft.rfft(a, padded) * np.fft.rfft(b, padded), padded)[:size], dtype=float
    )
