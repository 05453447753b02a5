"""The state observer of a controller board, per joint: (q, q̇, d) from measured positions.

d is the acceleration the nominal model does not explain (disturbance, friction, model
error), modelled as constant over a period. The gain places the three poles of the
estimation error at e^{−ωT} (bandwidth ω); :class:`afsmc.simulation.sensor.Sensor` runs it.
"""

from __future__ import annotations

import math

import numpy as np

from afsmc.core.types import Vector

#: Observer bandwidth without a design, as a fraction of 1/T.
DEFAULT_OBSERVER_FRACTION = 0.2


def observer_matrices(period: float) -> tuple[Vector, Vector]:
    """(F, H) of one joint's (q, q̇, d) with q measured, d a constant unmodelled acceleration."""
    t = period
    transition = np.array([[1.0, t, 0.5 * t * t], [0.0, 1.0, t], [0.0, 0.0, 1.0]])
    return transition, np.array([[1.0, 0.0, 0.0]])


def observer_gain(period: float, bandwidth: float) -> Vector:
    """Gain L of the current-estimate observer whose three error poles are at e^{−ω T}.

    The error evolves as e_k = (F − L H F) e_{k−1}; L follows from Ackermann's formula for
    the pair (F, H F) and the characteristic polynomial (z − p)³.
    """
    transition, measure = observer_matrices(period)
    p = math.exp(-bandwidth * period)
    output = measure @ transition
    observability = np.vstack([output, output @ transition, output @ transition @ transition])
    eye = np.eye(3)
    desired = (transition - p * eye) @ (transition - p * eye) @ (transition - p * eye)
    return np.asarray(desired @ np.linalg.solve(observability, np.array([0.0, 0.0, 1.0])), dtype=float)
