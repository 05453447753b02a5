"""The sums behind a run's cheap indices, in one compiled pass over its full-rate signals.

:func:`signal_sums` reads t, e, τ and u_r once, as they are logged ([step, joint], no copy), and
returns every sum of :func:`afsmc.analysis.metrics.compute_metrics` but the spectra's: the
trapezoidal integrals of |e|, t|e|, e² and τ², max|e|, Σ τ², the total variations of τ and
u_r and the paper's per-sample sums. The pass is
:func:`afsmc.simulation.signal_sums.array_sums`, the terms the fast loop adds as it runs
(its result arrives with them: :class:`~afsmc.simulation.result.RunSums`). The numpy
functions of :mod:`afsmc.analysis.metrics` are the reference: the same terms, summed in step
order here rather than pairwise, so the two agree to rounding (about N·1e-16 relative for N
steps; ``tests/test_sums.py``).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import Any

import numpy as np

from afsmc.core.types import Vector

#: Rows of :func:`signal_sums`' result, one value per joint each (those of
#: :mod:`afsmc.simulation.signal_sums`, which imports numba: written here again, and tested).
IAE, ITAE, ISE, ENERGY, MAX_ERROR, SQUARED_TORQUE, VARIATION, REACHING_VARIATION = range(8)
IAE_PAPER, ITAE_PAPER = 8, 9
ROWS = 10


@cache
def _compiled() -> Callable[..., Any]:
    """The compiled pass, numba imported on first use.

    Raises:
        ImportError: numba cannot be imported (a broken install: the caller falls back to numpy).
    """
    from afsmc.simulation.signal_sums import array_sums

    return array_sums  # type: ignore[no-any-return]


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
