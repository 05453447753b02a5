"""Indices of the reaching phase: when s reaches a layer for good, and the error after a settling time."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.validation import number, per_joint
from afsmc.simulation.outcome import settle_window
from afsmc.simulation.result import SimulationResult


def reaching_time(result: SimulationResult, layer: ArrayLike) -> float:
    """The earliest time after which |s_j| ≤ layer_j on every joint until the end of the run [s].

    NaN when the last sample is outside the layer (the run did not reach it for good), and
    the start time when s is inside from the first sample on.

    Args:
        result: A simulation result.
        layer: The layer's half-width, one or one per joint (units of s).
    """
    width = per_joint("layer", layer, result.joint_count)
    outside = np.flatnonzero(np.any(~(np.abs(result.s) <= width), axis=1))  # NaN counts as outside
    if outside.size == 0:
        return float(result.t[0])
    last = int(outside[-1])
    return float(result.t[last + 1]) if last + 1 < result.t.size else float("nan")


def settled_error(result: SimulationResult, settle_fraction: float = 0.5) -> float:
    """max over joints of |e| from ``settle_fraction`` of the run on [rad] (NaN if not finite)."""
    fraction = number("settle_fraction", settle_fraction, minimum=0.0, maximum=0.99)
    worst = float(np.max(np.abs(result.e[settle_window(result.t, fraction)])))
    return worst if np.isfinite(worst) else float("nan")
