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
from afsmc.design.grid_filters import sliding_maxima


class OneShift:
    """The layer and gain terms at each late sample with the disturbance at one shift (module
    docstring), and where they are largest.

    Args:
        dyn: The set's dynamics.
        middle: The layer S/K the error is taken at [rad per N·m].
        spread: σ, half the range of S/K (0 for a fixed gain).
        swings: σΓ at each corner and late sample [corner, late sample, joint] [rad].

    Attributes:
        apart: The same terms with the disturbance at its worst shift and the gain's part of it
            at its largest, which bound them too [late sample, joint] [rad].
    """

    def __init__(self, dyn: SetDynamics, middle: Vector, spread: Vector, swings: np.ndarray) -> None:
        layer = self.layer = dyn.layer
        self.apart = (
            np.max(layer.motion_errors(middle) + swings, axis=0)
            + layer.disturbance_errors(middle)
            + spread * dyn.disturbance_swing
        )
        low, high = dyn.plan.uncertainty_set.disturbance_scale
        #: The disturbance's scales, on its largest (none without a disturbance).
        self.scales = (low / high, 1.0) if high > 0.0 else ()
        self.high = high
        motion = layer.signed_motion_errors(middle)
        #: e_m + σΓ and σΓ − e_m at each corner [corner, late sample, joint] [rad].
        self.corners = (motion + swings, swings - motion)
        self.upper, self.lower = np.max(self.corners[0], axis=0), np.max(self.corners[1], axis=0)
        if self.scales:
            self.steady, self.moving, self.owed = layer.disturbance_by_shape_time(middle)
            self.swing = spread * dyn.disturbance_swing_at(layer.shape_times)
            self.slack = 0.5 * layer.step * layer.worst_disturbance_error(middle, 1)

    def terms(self) -> np.ndarray:
        """The terms at each late sample, at most :attr:`apart` [late sample, joint] [rad]."""
        if not self.scales:  # no disturbance: nothing to take together
            return self.apart
        n = self.apart.shape[1]  # the largest over the shifts, rising and falling (c ≥ 0 scales them both)
        windows = sliding_maxima(
            np.hstack([self.moving + self.swing, self.swing - self.moving]), self.layer.shifts.size
        )
        rising, falling = windows[:, :n], windows[:, n:]
        largest = np.full(self.apart.shape, -np.inf)
        for scale in self.scales:
            at_scale = np.maximum(
                self.upper + scale * self.steady + scale * rising,
                self.lower - scale * self.steady + scale * falling,
            )
            largest = np.maximum(largest, at_scale + scale * self.owed)
        return np.asarray(np.minimum(largest + self.slack, self.apart), dtype=float)

    def worst_at(self, sample: int, joint: int) -> tuple[int, float, float]:
        """Where :meth:`terms` is largest at one late sample of one joint: the corner of
        :func:`~afsmc.design.layer_model.torque_corners` (its index), the disturbance's scale and its
        shift [-, -, s]."""
        shifts, j = self.layer.shifts, joint
        corners = [side[:, sample, j] for side in self.corners]
        if not self.scales:
            side = int(np.max(corners[1]) > np.max(corners[0]))
            return int(np.argmax(corners[side])), 0.0, float(shifts[0])
        entries = sample + shifts.size - 1 - np.arange(shifts.size)  # shift p reads entry i + W − p
        disturbance = self.steady[sample, j] + self.moving[entries, j]
        best = (-np.inf, 0, 0.0, 0)
        for scale in self.scales:
            for side, sign in enumerate((1.0, -1.0)):
                values = np.max(corners[side]) + sign * scale * disturbance + scale * self.swing[entries, j]
                p = int(np.argmax(values))
                if values[p] > best[0]:
                    best = (float(values[p]), int(np.argmax(corners[side])), scale * self.high, p)
        return best[1], best[2], float(shifts[best[3]])
