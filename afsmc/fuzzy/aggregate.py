"""The aggregated output set of a Mamdani system, exactly, as a piecewise-linear function.

Each fired rule shapes its output set by its strength (clipped by ``min`` or scaled by
``prod``); the shaped sets are combined by ``max`` or ``sum``. For triangles and
trapezoids the result is piecewise linear, and its breakpoints are all among:

* the universe's edges and the sets' vertices ``a, b, c, d``;
* where a clipped set meets its level (``a + L (b - a)`` and ``d - L (d - c)``);
* with ``max``, where the line of one set's piece crosses the line of another's.

Taking every such candidate (a superset of the breakpoints does no harm), evaluating the
aggregate there and joining the values by straight lines is then exact. Vertical edges
inside the universe (``a == b``) make jumps, so each node keeps its left and right limits.
The arithmetic is done relative to the universe's lower edge, for precision.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from afsmc.fuzzy.membership.base import trapezoid_limit, trapezoid_values
from afsmc.fuzzy.operators import AggregationMethod, disjunction

Array = NDArray[np.float64]


class PiecewiseLinear(NamedTuple):
    """Piecewise-linear functions on ``[0, span]``, one per row.

    Between nodes ``x[:, k]`` and ``x[:, k + 1]`` the function runs straight from
    ``right[:, k]`` to ``left[:, k + 1]``.

    Attributes:
        x: Sorted nodes, measured from the universe's lower edge, shape (points, nodes).
        left: Left limit of the function at each node.
        right: Right limit at each node.
    """

    x: Array
    left: Array
    right: Array


def finite_traps(traps: Array, low: float, high: float) -> Array:
    """Trapezoids ``(T, 4)`` shifted by ``-low``, with no infinite or vertical edge outside.

    Infinite shoulders move to ``-span`` or ``2 span``; a vertical edge on or beyond an
    edge of the universe is tilted outwards, over a span outside the universe. Inside the
    universe (its edges included) the sets keep their values, and every slope is finite
    unless a vertical edge lies strictly inside (see :func:`has_inner_jump`).
    """
    span = high - low
    t = np.asarray(traps, dtype=float) - low
    t = np.where(np.isneginf(t), -span, np.where(np.isposinf(t), 2.0 * span, t))
    a, b, c, d = t.T.copy()
    rise, fall = a == b, c == d
    a = np.where(rise & (b <= 0.0), b - span, a)
    b = np.where(rise & (a >= span), a + span, b)
    d = np.where(fall & (c >= span), c + span, d)
    c = np.where(fall & (d <= 0.0), d - span, c)
    return np.stack([a, b, c, d], axis=1)


def has_inner_jump(traps: Array, low: float, high: float) -> bool:
    """True when a set has a vertical edge strictly inside the universe."""
    t = np.asarray(traps, dtype=float)
    left = (t[:, 0] == t[:, 1]) & (t[:, 0] > low) & (t[:, 0] < high)
    right = (t[:, 2] == t[:, 3]) & (t[:, 3] > low) & (t[:, 3] < high)
    return bool(np.any(left | right))


def _shaped_continuous(x: Array, traps: Array, levels: Array, clip: bool, use_max: bool) -> Array:
    """:func:`_shaped` for sets without vertical edges inside the universe (finite slopes)."""
    a, b, c, d = (traps[:, None, :, i] for i in range(4))
    lv = levels[:, None, :]
    xx = x[:, :, None]
    mu = (xx - a) / (b - a)
    np.minimum(mu, (d - xx) / (d - c), out=mu)
    np.minimum(mu, lv if clip else 1.0, out=mu)
    np.maximum(mu, 0.0, out=mu)
    if not clip:
        mu *= lv
    return mu.max(axis=2) if use_max else mu.sum(axis=2)


def _shaped(x: Array, traps: Array, levels: Array, clip: bool, use_max: bool, side: int) -> Array:
    """Aggregate of the shaped sets at ``x`` (points, C), sets ``traps`` (points, K, 4)."""
    mu = trapezoid_values(
        x[:, :, None],
        traps[:, None, :, 0],
        traps[:, None, :, 1],
        traps[:, None, :, 2],
        traps[:, None, :, 3],
        side,
    )
    lv = levels[:, None, :]
    shaped = np.minimum(mu, lv) if clip else mu * lv
    return shaped.max(axis=2) if use_max else shaped.sum(axis=2)


def _crossings(traps: Array, levels: Array, clip: bool) -> Array:
    """x of every crossing of a piece's line of one set with one of another, (points, 9 pairs)."""
    a, b, c, d = (traps[..., i] for i in range(4))
    scale = np.ones_like(levels) if clip else levels
    with np.errstate(divide="ignore", invalid="ignore"):
        rise = scale / (b - a)
        fall = scale / (d - c)
        slopes = np.stack([rise, np.zeros_like(levels), -fall], axis=-1)
        offsets = np.stack([-a * rise, levels, d * fall], axis=-1)
        p, q = np.triu_indices(levels.shape[1], 1)
        m1, q1 = slopes[:, p, :, None], offsets[:, p, :, None]
        m2, q2 = slopes[:, q, None, :], offsets[:, q, None, :]
        x = (q2 - q1) / (m1 - m2)
    return x.reshape(levels.shape[0], -1)


def piecewise_linear_aggregate(
    levels: Array,
    traps: Array,
    span: float,
    clip: bool,
    use_max: bool,
    jumps: bool,
) -> PiecewiseLinear:
    """The aggregated output set for many points at once.

    Args:
        levels: Strength of each shaped set, shape (points, K).
        traps: Its trapezoid, shifted by the universe's lower edge, (points, K, 4) or (K, 4).
        span: Width of the universe.
        clip: True for ``min`` implication, False for ``prod``.
        use_max: True for ``max`` aggregation, False for ``sum``.
        jumps: Whether some set has a vertical edge inside the universe.
    """
    n, k = levels.shape
    traps = np.broadcast_to(traps, (n, k, 4))
    parts = [np.zeros((n, 1)), np.full((n, 1), span), traps.reshape(n, 4 * k)]
    if clip:
        a, b, c, d = (traps[..., i] for i in range(4))
        with np.errstate(invalid="ignore"):
            parts += [a + levels * (b - a), d - levels * (d - c)]
    if use_max and k > 1:
        parts.append(_crossings(traps, levels, clip))
    x = np.concatenate(parts, axis=1)
    x = np.clip(np.where(np.isfinite(x), x, 0.0), 0.0, span)
    x.sort(axis=1)
    if not jumps:
        y = _shaped_continuous(x, traps, levels, clip, use_max)
        return PiecewiseLinear(x, y, y)
    left = _shaped(x, traps, levels, clip, use_max, -1)
    right = _shaped(x, traps, levels, clip, use_max, 1)
    return PiecewiseLinear(x, left, right)


def sampled_aggregate(
    levels: Array, sampled: Array, grid: Array, clip: bool, aggregation: AggregationMethod
) -> PiecewiseLinear:
    """The aggregated output set on a fixed grid, for sets that are not piecewise linear.

    Args:
        levels: Strength of each set, shape (points, K).
        sampled: Membership of each set on the grid, shape (K, nodes) or (points, K, nodes).
        grid: The grid, measured from the universe's lower edge, shape (nodes,).
        clip: True for ``min`` implication, False for ``prod``.
        aggregation: ``"max"``, ``"sum"`` or ``"probor"``.
    """
    lv = levels[:, :, None]
    shaped = np.minimum(sampled, lv) if clip else sampled * lv
    y = shaped.sum(axis=1) if aggregation == "sum" else disjunction(shaped, aggregation, axis=1)
    return PiecewiseLinear(np.broadcast_to(grid, y.shape), y, y)


def _pieces(
    level: float, a: float, b: float, c: float, d: float, clip: bool
) -> list[tuple[float, float, float, float]]:
    """``(slope, offset, x_from, x_to)`` of the rising edge, top and falling edge of a shaped set."""
    if clip:
        s, top_from, top_to = 1.0, a + level * (b - a), d - level * (d - c)
    else:
        s, top_from, top_to = level, b, c
    out = [(0.0, level, top_from, top_to)]
    if b > a:
        out.append((s / (b - a), -a * s / (b - a), a, top_from))
    if d > c:
        out.append((-s / (d - c), d * s / (d - c), top_to, d))
    return out


def piecewise_linear_aggregate_scalar(
    sets: list[tuple[float, float, float, float, float]],
    span: float,
    clip: bool,
    use_max: bool,
    jumps: bool,
) -> tuple[list[float], list[float], list[float]]:
    """Plain-Python :func:`piecewise_linear_aggregate` for one point.

    Only crossings that fall on both pieces are kept, and repeated nodes are merged.

    Args:
        sets: ``(level, a, b, c, d)`` of each fired set, trapezoid shifted and finite.

    Returns:
        Nodes, left limits and right limits, as lists.
    """
    nodes = {0.0, span}
    for level, a, b, c, d in sets:
        nodes.update((a, b, c, d))
        if clip:
            nodes.add(a + level * (b - a))
            nodes.add(d - level * (d - c))
    if use_max and len(sets) > 1:
        pieces = [_pieces(*s, clip) for s in sets]
        slack = 1e-12 * span
        for i in range(len(pieces)):
            for j in range(i + 1, len(pieces)):
                for m1, q1, lo1, hi1 in pieces[i]:
                    for m2, q2, lo2, hi2 in pieces[j]:
                        if m1 != m2:
                            x = (q2 - q1) / (m1 - m2)
                            if lo1 - slack <= x <= hi1 + slack and lo2 - slack <= x <= hi2 + slack:
                                nodes.add(x)
    xs = sorted(x for x in nodes if 0.0 <= x <= span)
    if not jumps:
        values = [_aggregate_at(x, sets, clip, use_max) for x in xs]
        return xs, values, values
    left = [_aggregate_side(x, sets, clip, use_max, -1) for x in xs]
    right = [_aggregate_side(x, sets, clip, use_max, 1) for x in xs]
    return xs, left, right


def _aggregate_at(
    x: float, sets: list[tuple[float, float, float, float, float]], clip: bool, use_max: bool
) -> float:
    """The aggregate at ``x`` for continuous sets (the common, fast case).

    The trapezoid is :func:`~afsmc.fuzzy.membership.base.trapezoid_scalar` written inline
    (for continuous sets, one of its two edges suffices): calling it instead makes an exact
    scalar centroid of the paper's systems about 5 % slower.
    """
    total = 0.0
    for level, a, b, c, d in sets:
        if x < b:
            if x <= a:
                continue
            mu = (x - a) / (b - a)
        elif x > c:
            if x >= d:
                continue
            mu = (d - x) / (d - c)
        else:
            mu = 1.0
        v = (mu if mu < level else level) if clip else mu * level
        if use_max:
            if v > total:
                total = v
        else:
            total += v
    return total


def _aggregate_side(
    x: float, sets: list[tuple[float, float, float, float, float]], clip: bool, use_max: bool, side: int
) -> float:
    """The aggregate's left (``side = -1``) or right (``+1``) limit at ``x``."""
    total = 0.0
    for level, a, b, c, d in sets:
        mu = trapezoid_limit(x, a, b, c, d, side)
        v = (mu if mu < level else level) if clip else mu * level
        if use_max:
            if v > total:
                total = v
        else:
            total += v
    return total
