"""Whether the sampled reaching loop of a gain is stable with the set's delay and actuator lag.

In its layer a smooth law acts like u = K s/S, and one control period moves s by −M s with
M = T K_d B⁻¹ diag(K/S) (:mod:`afsmc.design.normalization`). M's eigenvalues μ are real and
positive; on each mode the torque is computed from the sample d periods back and reaches the
arm through the actuator's first-order lag (a fraction α = 1 − e^{−T/τ} of the way per
period):

.. math:: s_{k+1} = s_k - \\mu\\,a_k, \\qquad a_k = a_{k-1} + \\alpha\\,(s_{k-d} - a_{k-1})

whose characteristic polynomial is z^d (z − 1)(z − 1 + α) + μ α z. Without a lag the
largest stable μ is 2 sin(π/(2(2d+1))) (:func:`stability_limit`). The certificate checks it at
the largest loop gain each controller reaches, on the lightest plant of the set.
"""

from __future__ import annotations

import math

import numpy as np

#: Largest number of further samples of delay the margin is counted to.
MARGIN_LIMIT = 1000


def lag_fraction(period: float, lag: float) -> float:
    """α = 1 − e^{−T/τ}: how far a first-order actuator of time constant τ [s] moves in a period."""
    return 1.0 if lag <= 0.0 else 1.0 - math.exp(-period / lag)


def mode_radius(loop_gain: float, delay: int, alpha: float = 1.0) -> float:
    """Spectral radius of the loop above for a mode of gain μ, d periods of delay and lag α."""
    polynomial = np.polymul(np.polymul([1.0] + [0.0] * delay, [1.0, -1.0]), [1.0, alpha - 1.0])
    polynomial = np.polyadd(polynomial, [loop_gain * alpha, 0.0])
    return float(np.max(np.abs(np.roots(polynomial))))


def is_stable(loop_gain: float, delay: int, alpha: float = 1.0) -> bool:
    """True when the loop of a mode of gain μ is stable (its roots inside the unit circle)."""
    if alpha >= 1.0:
        return loop_gain < stability_limit(delay)
    return mode_radius(loop_gain, delay, alpha) < 1.0 - 1e-12


def stability_limit(delay: int) -> float:
    """2 sin(π/(2(2d+1))): the largest μ for which s_{k+1} = s_k − μ s_{k−d} is stable."""
    return 2.0 * math.sin(math.pi / (2.0 * (2 * delay + 1)))


def delay_margin(loop_gain: float, delay: int, alpha: float = 1.0) -> int:
    """How many more samples of delay the loop stays stable with (-1 if it is not stable now;
    counted up to :data:`MARGIN_LIMIT`, or a tenth of it with a lag)."""
    if not is_stable(loop_gain, delay, alpha):
        return -1
    limit = MARGIN_LIMIT if alpha >= 1.0 else MARGIN_LIMIT // 10
    margin = 0
    while margin < limit and is_stable(loop_gain, delay + margin + 1, alpha):
        margin += 1
    return margin
