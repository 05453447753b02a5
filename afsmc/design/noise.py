"""What the sensor puts into the controller: noise on e, ė, s and ṡ for each way of getting q̇.

The encoder's error is modelled as white noise of standard deviation
σ_m = sqrt(σ_q² + Δ²/12) (Gaussian noise plus uniform quantization of step Δ). Each
velocity source is a linear filter of that noise, described by its impulse responses h_q
(controller's position) and h_v (controller's velocity) per unit of σ_m; any signal built
from them, x = Σ h ∗ n, then has σ_x = σ_m ‖h_x‖₂ and a sample-to-sample change of
σ_Δx = σ_m ‖Δh_x‖₂. The second is what the chattering index counts.

- ``measured``: q has the encoder's noise, q̇ the reading's own (white, σ_q̇); no lag.
- ``difference``: a first-order low-pass (time constant τ) of (y_k − y_{k−1})/T; its lag
  keeps the loop monotone only up to 1/(4τ) rad/s.
- ``observer``: an observer on the nominal model with states (q, q̇, d, ḋ), d the unmodelled
  acceleration, and its four error poles at e^{−ω_o T}; the torque's effect is predicted
  by the model, so it adds no lag to the loop, and the delay is predicted away.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import cache, cached_property
from typing import cast

import numpy as np

from afsmc.core.types import Vector
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.observer import error_dynamics, error_response, observer_gain

#: Filter times tried for ``difference``, in control periods.
FILTER_PERIODS = (0.0, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0)
#: Observer bandwidths tried for ``observer``, as fractions of 1/T.
OBSERVER_FRACTIONS = (0.5, 0.25, 0.125, 1 / 16, 1 / 32, 1 / 64, 1 / 128, 1 / 256)
#: Ratio of neighbouring observer bandwidths tried above a floor [-].
OBSERVER_STEP = 2.0**0.25
#: Longest impulse response kept [samples].
RESPONSE_LENGTH = 20_000


@dataclass(frozen=True)
class NoiseSource:
    """One independent white noise in the measurement and how it reaches the controller.

    Attributes:
        sigma: Its standard deviation (σ_m for the encoder [rad], σ_q̇ for a velocity reading
            [rad/s]).
        position_response: h_q, the controller's position per unit of it.
        velocity_response: h_v, the controller's velocity per unit of it.
    """

    sigma: float
    position_response: Vector
    velocity_response: Vector


@dataclass(frozen=True)
class Sensing:
    """One way of measuring the state, with the noise and the lag it brings.

    Attributes:
        loop: The loop with its estimator's setting filled in.
        period: Control period T [s].
        setting: That setting: the filter time [s], the observer bandwidth [rad/s], or 0.
        lag_limit: Largest loop bandwidth the estimator's lag allows [rad/s] (inf: none).
        compensated: True when the delay is predicted away (the observer).
        lag: The estimator's time scale: the filter's time constant for ``difference``,
            1/ω_o for the observer, 0 for ``measured`` [s].
    """

    loop: DigitalLoop
    period: float
    setting: float
    lag_limit: float
    compensated: bool
    lag: float

    @cached_property
    def sources(self) -> tuple[NoiseSource, ...]:
        """The independent noises and their impulse responses (built when first asked for)."""
        sigma, unit = encoder_noise(self.loop), np.array([1.0])
        if self.loop.velocity == "measured":
            return NoiseSource(sigma, unit, np.zeros(1)), NoiseSource(self.loop.noise_dq, np.zeros(1), unit)
        if self.loop.velocity == "difference":
            return (NoiseSource(sigma, unit, difference_response(self.period, self.setting)),)
        return (NoiseSource(sigma, *observer_responses(self.period, self.setting)),)


def encoder_noise(loop: DigitalLoop) -> float:
    """σ_m = sqrt(σ_q² + Δ²/12): the encoder's error as white noise [rad]."""
    return math.sqrt(loop.noise_q**2 + loop.quantization**2 / 12.0)


def low_pass(signal: Vector, period: float, filter_time: float) -> Vector:
    """A first-order low-pass (time constant ``filter_time``) applied to an impulse response."""
    a = period / (filter_time + period)
    if a == 1.0:
        return signal
    loop = _compiled_first_order() if "numba" in sys.modules else _first_order_loop
    return loop(np.ascontiguousarray(signal, dtype=float), a)


def _first_order_loop(signal: Vector, a: float) -> Vector:
    """y_k = y_{k−1} + a (x_k − y_{k−1}) from y = 0, in this order of operations."""
    out = np.empty_like(signal)
    y = 0.0
    for k in range(signal.size):
        y += a * (signal[k] - y)
        out[k] = y
    return out


@cache
def _compiled_first_order() -> Callable[[Vector, float], Vector]:
    """The loop compiled (no fast-math: the same bits). A design tries hundreds of filters; they are
    compiled once numba is loaded (by a run or a campaign), so a lone design does not import it."""
    from numba import njit

    return cast(
        Callable[[Vector, float], Vector],
        njit(cache=True, error_model="numpy", nogil=True)(_first_order_loop),
    )


def difference(signal: Vector, period: float) -> Vector:
    """(x_k − x_{k−1})/T of an impulse response (one sample longer)."""
    return np.diff(np.concatenate([[0.0], signal, [0.0]])) / period


def _length(period: float, filter_time: float) -> int:
    return int(min(RESPONSE_LENGTH, 12.0 * filter_time / period + 8))


def difference_response(period: float, filter_time: float) -> Vector:
    """h_v of a low-passed difference of the measured position [1/s]."""
    impulse = np.zeros(_length(period, filter_time))
    impulse[0] = 1.0
    return low_pass(difference(impulse, period)[: impulse.size], period, filter_time)


def observer_responses(period: float, bandwidth: float) -> tuple[Vector, Vector]:
    """(h_q, h_v) of the observer's estimates per unit of measurement noise.

    A noise sample n enters as e_0 = −L n and decays as e_k = A^k e_0 with the error
    dynamics A = F − L H F.
    """
    steps = int(min(RESPONSE_LENGTH, 40.0 / (bandwidth * period) + 10))
    response = error_response(error_dynamics(period, bandwidth), observer_gain(period, bandwidth), steps)
    return response[:, 0], response[:, 1]


def _tried(fixed: float | tuple[float, ...] | None, defaults: list[float]) -> list[float]:
    """The settings to try: the fixed one(s), or the defaults."""
    if fixed is None:
        return defaults
    return sorted(set(fixed)) if isinstance(fixed, tuple) else [fixed]


def observer_bandwidths(period: float, floor: float | None) -> list[float]:
    """The observer bandwidths tried: 1/(2T) down to ``floor`` in steps of 2^(1/4), and the floor
    itself; without a floor (or one above 1/(2T)), 1/(2T) … 1/(256T) in octaves [rad/s]."""
    fastest = 0.5 / period
    if floor is None or floor >= fastest:
        return [f / period for f in OBSERVER_FRACTIONS]
    count = int(np.floor(np.log(fastest / floor) / np.log(OBSERVER_STEP) + 1e-9))
    tried = [fastest / OBSERVER_STEP**k for k in range(count + 1)]
    return tried if tried[-1] <= floor * (1.0 + 1e-9) else [*tried, floor]


def lag_limit(filter_time: float) -> float:
    """1/(4τ): the fastest loop a filtered difference keeps monotone [rad/s] (none without a filter)."""
    return math.inf if filter_time == 0.0 else 0.25 / filter_time


def sensing_options(loop: DigitalLoop, period: float, observer_floor: float | None = None) -> list[Sensing]:
    """Every setting of the loop's velocity source the design may choose from (the fixed ones if set).

    ``observer_floor``: the slowest observer bandwidth worth trying [rad/s] (see
    :func:`observer_bandwidths`).
    """
    if loop.velocity == "measured":
        return [Sensing(loop, period, 0.0, math.inf, False, 0.0)]
    if loop.velocity == "difference":
        return [
            Sensing(replace(loop, velocity_filter_time=tau), period, tau, lag_limit(tau), False, tau)
            for tau in _tried(loop.velocity_filter_time, [k * period for k in FILTER_PERIODS])
        ]
    return [
        Sensing(replace(loop, observer_bandwidth=w), period, w, math.inf, True, 1.0 / w)
        for w in _tried(loop.observer_bandwidth, observer_bandwidths(period, observer_floor))
    ]


@dataclass(frozen=True)
class SurfaceNoise:
    """Noise on s and on its filtered rate ṡ for one joint: levels and sample-to-sample changes.

    Attributes:
        level: σ_s.
        change: σ of s_k − s_{k−1}.
        rate_level: σ_ṡ.
        rate_change: σ of ṡ_k − ṡ_{k−1}.
        velocity_level: σ_ė [rad/s].
    """

    level: float
    change: float
    rate_level: float
    rate_change: float
    velocity_level: float


def _norm(h: Vector) -> float:
    return float(np.sqrt(np.sum(h * h)))


def _change(h: Vector) -> float:
    """‖Δh‖₂: the σ of a filtered white noise's sample-to-sample change, per unit of the noise."""
    return _norm(np.diff(np.concatenate([[0.0], h, [0.0]])))


def surface_noise(
    option: Sensing, kp: float, kd: float, period: float, rate_filter_time: float
) -> SurfaceNoise:
    """The noise of s = K_p e + K_d ė (K_i ∫e is negligible) and of ṡ for one joint.

    ṡ is the low-passed difference of s (time constant ``rate_filter_time``); the sources
    are independent, so their variances add.
    """
    levels = np.zeros(5)
    for source in option.sources:
        size = max(source.position_response.size, source.velocity_response.size)
        h_q = np.pad(source.position_response, (0, size - source.position_response.size))
        h_v = np.pad(source.velocity_response, (0, size - source.velocity_response.size))
        h_s = kp * h_q + kd * h_v
        tail = np.zeros(_length(period, rate_filter_time))
        h_rate = low_pass(difference(np.concatenate([h_s, tail]), period), period, rate_filter_time)
        parts = (_norm(h_s), _change(h_s), _norm(h_rate), _change(h_rate), _norm(h_v))
        levels += (source.sigma * np.array(parts)) ** 2
    level, change, rate_level, rate_change, velocity = np.sqrt(levels)
    return SurfaceNoise(float(level), float(change), float(rate_level), float(rate_change), float(velocity))


def with_coupling(own: Vector, coupling: np.ndarray) -> Vector:
    """A joint's noise torque with what it spends rejecting the other joints' [N·m]:
    sqrt(σ_j² + Σ_i (c_ji σ_i)²), c from :func:`afsmc.design.normalization.cross_coupling`.

    Joint i's noise torque σ_i accelerates joint j like c_ji σ_i at joint j, which j's loop
    answers within its bandwidth; counting all of it (and c at its largest over the motion)
    makes this a bound. The joints' noises are independent, so they add in variance.
    """
    return np.asarray(np.sqrt(own**2 + np.square(coupling) @ own**2), dtype=float)


def noise_allowance(
    budget: Vector, variation: Vector, period: float, fraction: float, rate_fraction: float
) -> tuple[Vector, Vector]:
    """(σ_max, σ_Δ,max): the largest RMS noise-induced torque and sample-to-sample change [N·m].

    The amplitude stays within ``fraction`` of the torque budget b. The change adds to the
    chattering index about sqrt(2/π) σ_Δ/T per second; it stays within ``rate_fraction``
    of the variation ``variation`` [N·m/s] the task needs anyway (the motion's u_eq and
    the disturbance), so that the chattering index grows by at most that share:

    .. math:: \\sigma_{max} = \\nu\\, b, \\qquad \\sigma_{\\Delta,max} = \\nu_c\\,\\sqrt{\\pi/2}\\; T\\, V
    """
    by_rate = rate_fraction * math.sqrt(0.5 * math.pi) * period * variation
    amplitude = fraction * budget
    return amplitude, np.where(variation > 0.0, by_rate, np.inf)
