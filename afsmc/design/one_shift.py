"""The smooth laws' terms at each late sample with the disturbance at one shift.

A plant's disturbance comes at one shift φ and one scale c, and they set at once the
disturbance's error in the layer, d(t, φ) (its steps' ages and its sines' phases), and what a
gain moving in its range makes of it, σ F(t − φ) (F the shape's ∫|g||τ_d| at shape time
t − φ). At a corner x of the torque set the layer and gain terms at a late sample t are then
at most

.. math:: |e_{m,x}(t) + c\\,d(t,\\varphi)| + \\sigma\\,\\Gamma_x(t) + c\\,\\sigma F(t-\\varphi),

where the bounds with the disturbance apart take |e_m| + max_φ |d| + σΓ + σ max F. The largest
over the corners is max(U + c d, L − c d) + c σF with U = max_x(e_m + σΓ) and
L = max_x(−e_m + σΓ): |·| of a multilinear function is largest at a corner of the box, and c
at an end of its range. Once the start has died out, d is the constant's response plus a
function of t − φ alone (:meth:`~afsmc.design.layer_model.LayerModel.disturbance_by_shape_time`,
what the sines still owe to the start added), so the largest over the shifts is a sliding
maximum over shape times: linear in the run's length. The shifts are taken on the grid's
step, with half a step of |ḋ| for those between.
"""

from __future__ import annotations

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.error_bounds import SetDynamics
from afsmc.design.grid_filters import sliding_extremes


def at_each_sample(
    dyn: SetDynamics, middle: Vector, spread: Vector, swings: np.ndarray, apart: np.ndarray
) -> np.ndarray:
    """The layer and gain terms at each late sample with the disturbance at one shift (module
    docstring), at most ``apart`` (the same with the disturbance at its worst shift)
    [late sample, joint] [rad].

    Args:
        dyn: The set's dynamics.
        middle: The layer S/K the error is taken at [rad per N·m].
        spread: σ, half the range of S/K (0 for a fixed gain).
        swings: σΓ at each corner and late sample [corner, late sample, joint] [rad].
        apart: The layer and gain terms with the disturbance apart [late sample, joint] [rad].
    """
    layer = dyn.layer
    low, high = dyn.plan.uncertainty_set.disturbance_scale
    if high <= 0.0:  # no disturbance: nothing to take together
        return apart
    motion = layer.signed_motion_errors(middle)
    upper, lower = np.max(motion + swings, axis=0), np.max(swings - motion, axis=0)
    steady, moving, owed = layer.disturbance_by_shape_time(middle)
    swing = spread * dyn.disturbance_swing_at(layer.shape_times)
    n = apart.shape[1]  # the largest over the shifts, rising and falling (c ≥ 0 scales them both)
    windows = sliding_extremes(np.hstack([moving + swing, swing - moving]), layer.shifts.size)[1]
    rising, falling = windows[:, :n], windows[:, n:]
    largest = np.full(apart.shape, -np.inf)
    for scale in (low / high, 1.0):
        at_scale = np.maximum(
            upper + scale * steady + scale * rising, lower - scale * steady + scale * falling
        )
        largest = np.maximum(largest, at_scale + scale * owed)
    slack = 0.5 * layer.step * layer.worst_disturbance_error(middle, 1)
    return np.asarray(np.minimum(largest + slack, apart), dtype=float)


def worst_at(
    dyn: SetDynamics, middle: Vector, spread: Vector, swings: np.ndarray, sample: int, joint: int
) -> tuple[int, float, float]:
    """Where :func:`at_each_sample` is largest at one late sample of one joint: the corner of
    :func:`~afsmc.design.layer_model.torque_corners` (its index), the disturbance's scale and its
    shift [-, -, s]."""
    layer, j = dyn.layer, joint
    low, high = dyn.plan.uncertainty_set.disturbance_scale
    motion = layer.signed_motion_errors(middle)[:, sample, j]
    corners = swings[:, sample, j] + motion, swings[:, sample, j] - motion
    if high <= 0.0:
        side = int(np.max(corners[1]) > np.max(corners[0]))
        return int(np.argmax(corners[side])), 0.0, float(layer.shifts[0])
    steady, moving, _ = layer.disturbance_by_shape_time(middle)
    width = layer.shifts.size
    entries = sample + width - 1 - np.arange(width)  # shift p reads entry i + W − p
    swing = spread[j] * dyn.disturbance_swing_at(layer.shape_times[entries])[:, j]
    disturbance = steady[sample, j] + moving[entries, j]
    best = (-np.inf, 0, 0.0, 0)
    for scale in (low / high, 1.0):
        for side, sign in enumerate((1.0, -1.0)):
            values = np.max(corners[side]) + sign * scale * disturbance + scale * swing
            p = int(np.argmax(values))
            if values[p] > best[0]:
                best = (float(values[p]), int(np.argmax(corners[side])), scale * high, p)
    return best[1], best[2], float(layer.shifts[best[3]])
