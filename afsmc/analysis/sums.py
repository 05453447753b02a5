"""The sums behind a run's cheap indices, in one compiled pass over its full-rate signals.

:func:`signal_sums` reads t, e, τ and u_r once, as they are logged ([step, joint], no copy), and
returns every sum of :func:`afsmc.analysis.metrics.compute_metrics` but the spectra's: the
trapezoidal integrals of |e|, t|e|, e² and τ², max|e|, Σ τ², the total variations of τ and
u_r and the paper's per-sample sums. The numpy functions of :mod:`afsmc.analysis.metrics` are
the reference: the same terms, summed in step order here rather than pairwise, so the two
agree to rounding (about N·1e-16 relative for N steps; ``tests/test_sums.py``).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import Any

import numpy as np

from afsmc.core.types import Vector

#: Rows of :func:`signal_sums`' result, one value per joint each.
IAE, ITAE, ISE, ENERGY, MAX_ERROR, SQUARED_TORQUE, VARIATION, REACHING_VARIATION = range(8)
IAE_PAPER, ITAE_PAPER = 8, 9
ROWS = 10


def _sums(  # pragma: no cover (compiled)
    t: Vector, e: Vector, tau: Vector, u_r: Vector, stride: int, out: Vector
) -> None:
    """Fill ``out`` [row, joint] with the sums of the signals [step, joint] (see the module)."""
    steps, joints = e.shape
    for k in range(steps):
        # the trapezoid's weight of sample k: half of each time step beside it
        weight = 0.0
        if k + 1 < steps:
            weight += 0.5 * (t[k + 1] - t[k])
        if k > 0:
            weight += 0.5 * (t[k] - t[k - 1])
        sampled = k % stride == 0
        for j in range(joints):
            error, torque = e[k, j], tau[k, j]
            magnitude, squared = abs(error), torque * torque
            out[IAE, j] += magnitude * weight
            out[ITAE, j] += magnitude * t[k] * weight
            out[ISE, j] += error * error * weight
            out[ENERGY, j] += squared * weight
            largest = out[MAX_ERROR, j]
            if largest == largest and not largest >= magnitude:  # a NaN stays, as in numpy's max
                out[MAX_ERROR, j] = magnitude
            out[SQUARED_TORQUE, j] += squared
            if k > 0:
                out[VARIATION, j] += abs(torque - tau[k - 1, j])
                out[REACHING_VARIATION, j] += abs(u_r[k, j] - u_r[k - 1, j])
            if sampled:
                out[IAE_PAPER, j] += magnitude
                out[ITAE_PAPER, j] += t[k] * magnitude


@cache
def _compiled() -> Callable[..., Any]:
    """The loop compiled, numba imported on first use.

    Raises:
        ImportError: numba cannot be imported (a broken install: the caller falls back to numpy).
    """
    from numba import njit

    return njit(cache=True, error_model="numpy", nogil=True)(_sums)  # type: ignore[no-any-return]


def signal_sums(t: Vector, e: Vector, tau: Vector, u_r: Vector, stride: int) -> Vector:
    """The sums [row, joint] of the rows above (:data:`IAE` ...), the per-sample ones every ``stride`` steps.

    Args:
        t: Times [s], (steps,), at least one.
        e: Tracking error [rad], (steps, joints).
        tau: Applied torque [N·m], (steps, joints).
        u_r: Reaching torque [N·m], (steps, joints).
        stride: Steps between the samples of the paper's sums (>= 1).

    Raises:
        ImportError: numba cannot be imported.
    """
    out = np.zeros((ROWS, e.shape[1]))
    out[MAX_ERROR] = -np.inf
    t, e, tau, u_r = (np.ascontiguousarray(a, dtype=float) for a in (t, e, tau, u_r))
    _compiled()(t, e, tau, u_r, stride, out)
    return out
