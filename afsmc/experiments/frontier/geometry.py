"""Where a point lies against the fixed-gain frontier: the lower-left edge of IAE against chattering.

Every function takes the fixed gains' indices as arrays [point, column] and one point's as
[column]; a column is a joint, or any other index (the sums over joints). Pure numpy.
"""

from __future__ import annotations

import numpy as np

from afsmc.core.types import Mask, Vector


def frontier_edge(chattering: Vector, iae: Vector) -> tuple[Vector, Vector]:
    """The non-dominated fixed points of one column, by growing chattering: (chattering, IAE).

    A point is kept when its IAE is below that of every point with no more chattering.
    """
    order = np.lexsort((iae, chattering))
    kept_c: list[float] = []
    kept_i: list[float] = []
    for k in order:
        if not kept_i or iae[k] < kept_i[-1]:
            kept_c.append(float(chattering[k]))
            kept_i.append(float(iae[k]))
    return np.array(kept_c), np.array(kept_i)


def frontier_iae(chattering: Vector, iae: Vector, at: float) -> float:
    """The frontier's IAE at chattering ``at``, interpolated in log-log between fixed points.

    A fixed gain's IAE falls and its chattering grows like powers of K, so that the frontier
    between two sweep points is close to a straight line in log-log. Beyond the ends the
    frontier is flat: a point must beat the least-chattering gain's IAE below the sweep, and
    the lowest IAE above it.
    """
    edge_c, edge_i = frontier_edge(chattering, iae)
    return float(np.exp(np.interp(np.log(at), np.log(edge_c), np.log(edge_i))))


def margins(fixed_iae: Vector, fixed_chattering: Vector, iae: Vector, chattering: Vector) -> Vector:
    """ln(frontier IAE at the point's chattering / the point's IAE) per column: > 0 is below the frontier."""
    return np.array(
        [
            np.log(frontier_iae(fixed_chattering[:, j], fixed_iae[:, j], float(chattering[j])) / iae[j])
            for j in range(iae.size)
        ]
    )


def dominated(fixed_iae: Vector, fixed_chattering: Vector, iae: Vector, chattering: Vector) -> Mask:
    """Per column, whether some fixed gain is at least as good in both IAE and chattering."""
    return np.asarray(np.any((fixed_iae <= iae) & (fixed_chattering <= chattering), axis=0))


def outside(fixed_iae: Vector, fixed_chattering: Vector, iae: Vector, chattering: Vector) -> Mask:
    """Per column, whether the point is strictly outside the frontier: below it, dominated by no gain."""
    below = margins(fixed_iae, fixed_chattering, iae, chattering) > 0.0
    return np.asarray(below & ~dominated(fixed_iae, fixed_chattering, iae, chattering))
