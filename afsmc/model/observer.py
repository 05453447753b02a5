"""The state observer of a controller board, per joint: (q, q̇, d, ḋ) from measured positions.

d is the acceleration the nominal model does not explain (disturbance, friction, model
error), modelled as a ramp over a period (its rate ḋ constant): a friction or disturbance
torque that drifts along the motion is then followed without a lag, where a constant-d model
lags it by a period per pole. The gain places the four poles of the estimation error at
e^{−ωT} (bandwidth ω); :class:`afsmc.simulation.sensor.Sensor` runs it.
"""

from __future__ import annotations

import math

import numpy as np

from afsmc.core.types import Vector

#: Observer bandwidth without a design, as a fraction of 1/T.
DEFAULT_OBSERVER_FRACTION = 0.2
#: States of one joint's observer: q, q̇, d and ḋ.
OBSERVER_STATES = 4


def observer_matrices(period: float) -> tuple[Vector, Vector]:
    """(F, H) of one joint's (q, q̇, d, ḋ) with q measured and d a ramp over the period."""
    t = period
    transition = np.array(
        [
            [1.0, t, 0.5 * t * t, t * t * t / 6.0],
            [0.0, 1.0, t, 0.5 * t * t],
            [0.0, 0.0, 1.0, t],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )
    return transition, np.array([[1.0, 0.0, 0.0, 0.0]])


def observer_gain(period: float, bandwidth: float) -> Vector:
    """Gain L of the current-estimate observer whose four error poles are at e^{−ω T}.

    The error evolves as e_k = (F − L H F) e_{k−1}; L follows from Ackermann's formula for
    the pair (F, H F) and the characteristic polynomial (z − p)⁴.
    """
    transition, measure = observer_matrices(period)
    p = math.exp(-bandwidth * period)
    output = measure @ transition
    observability = np.vstack(
        [output @ np.linalg.matrix_power(transition, k) for k in range(OBSERVER_STATES)]
    )
    desired = np.linalg.matrix_power(transition - p * np.eye(OBSERVER_STATES), OBSERVER_STATES)
    last = np.eye(OBSERVER_STATES)[-1]
    return np.asarray(desired @ np.linalg.solve(observability, last), dtype=float)


def error_dynamics(period: float, bandwidth: float) -> Vector:
    """A = F − L H F: the estimation error's one-period map, e_k = A e_{k−1}."""
    transition, measure = observer_matrices(period)
    return transition - np.outer(observer_gain(period, bandwidth), measure @ transition)


def error_response(dynamics: Vector, start: Vector, steps: int) -> Vector:
    """A^k e_0 for k = 0 … steps − 1, indexed [k, state], by doubling (rows k … 2k−1 are A^k
    times rows 0 … k−1)."""
    response, power = np.atleast_2d(start), dynamics
    while response.shape[0] < steps:
        response = np.vstack([response, response @ power.T])
        power = power @ power
    return response[:steps]
