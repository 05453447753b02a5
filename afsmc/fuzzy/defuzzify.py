r"""Defuzzification: from fired rules, or from an aggregated output set, to one crisp value.

Mamdani methods on the aggregated set :math:`\mu(z)` over the output universe:

* ``"centroid"``: :math:`\int z\,\mu\,dz / \int \mu\,dz`, the center of gravity.
* ``"bisector"``: the :math:`z` that splits the area under :math:`\mu` in two halves.
* ``"mom"``, ``"som"``, ``"lom"``: mean, smallest and largest of the points where
  :math:`\mu` is largest (the mean is weighted by length when the maximum is a plateau).

and, without building :math:`\mu` at all,

* ``"center-average"``: :math:`\sum_l w_l \bar z_l / \sum_l w_l`, the rules' strengths
  :math:`w_l` weighting the centers :math:`\bar z_l` of their consequents (the paper's).

Sugeno systems use ``"wtaver"`` (the same weighted mean of the rules' outputs) or
``"wtsum"`` (their weighted sum). On piecewise-linear aggregates (see
:mod:`afsmc.fuzzy.aggregate`) every Mamdani method here is exact: integrals of straight
pieces in closed form, the bisector from the root of a quadratic. Each function returns
NaN where nothing fired (the systems substitute their default output).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from afsmc.fuzzy.aggregate import PiecewiseLinear

Array = NDArray[np.float64]

MamdaniDefuzzification = Literal["centroid", "bisector", "mom", "som", "lom", "center-average"]
SugenoDefuzzification = Literal["wtaver", "wtsum"]
#: Methods that need the aggregated output set (all Mamdani methods but center-average).
AREA_METHODS = ("centroid", "bisector", "mom", "som", "lom")
MAMDANI_METHODS = (*AREA_METHODS, "center-average")
SUGENO_METHODS = ("wtaver", "wtsum")
#: Points within this relative distance of the maximum count as at the maximum.
MAX_TOLERANCE = 1e-10


def center_average(strengths: Array, centers: Array) -> Array:
    """Weighted mean of ``centers`` (rules,) by ``strengths`` (points, rules); NaN if none fired."""
    total = strengths.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0.0, (strengths @ centers) / total, np.nan)


def defuzzify(curve: PiecewiseLinear, method: str) -> Array:
    """Defuzzify piecewise-linear aggregates row by row; the result is relative to the lower edge."""
    x, left, right = curve
    x0, x1 = x[:, :-1], x[:, 1:]
    y0, y1 = right[:, :-1], left[:, 1:]
    h = x1 - x0
    if method in ("centroid", "bisector"):
        areas = 0.5 * h * (y0 + y1)
        total = areas.sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            if method == "centroid":
                moment = (h * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1))).sum(axis=1) / 6.0
                return np.where(total > 0.0, moment / total, np.nan)
            return np.where(total > 0.0, _bisector(x0, y0, y1, h, areas, total), np.nan)
    peak = np.maximum(left.max(axis=1), right.max(axis=1))
    threshold = (peak * (1.0 - MAX_TOLERANCE))[:, None]
    at_max = (left >= threshold) | (right >= threshold)
    with np.errstate(invalid="ignore", divide="ignore"):
        if method == "som":
            out = np.where(at_max, x, np.inf).min(axis=1)
        elif method == "lom":
            out = np.where(at_max, x, -np.inf).max(axis=1)
        else:
            flat = (y0 >= threshold) & (y1 >= threshold) & (h > 0.0)
            length = np.where(flat, h, 0.0).sum(axis=1)
            plateau_mean = np.where(flat, h * (x0 + x1), 0.0).sum(axis=1) / (2.0 * length)
            distinct = at_max & np.concatenate([np.ones_like(x[:, :1], dtype=bool), x1 > x0], axis=1)
            point_mean = np.where(distinct, x, 0.0).sum(axis=1) / distinct.sum(axis=1)
            out = np.where(length > 0.0, plateau_mean, point_mean)
    return np.where(peak > 0.0, out, np.nan)


def _bisector(x0: Array, y0: Array, y1: Array, h: Array, areas: Array, total: Array) -> Array:
    """Where the cumulative area reaches half the total, solving the quadratic in each piece."""
    cumulative = np.cumsum(areas, axis=1)
    half = 0.5 * total
    k = np.argmax(cumulative >= half[:, None], axis=1)[:, None]

    def pick(a: Array) -> Array:
        return np.take_along_axis(a, k, axis=1)[:, 0]

    target = half - (pick(cumulative) - pick(areas))
    ya, hk = pick(y0), pick(h)
    slope = np.where(hk > 0.0, (pick(y1) - ya) / np.where(hk > 0.0, hk, 1.0), 0.0)
    root = np.sqrt(np.maximum(ya * ya + 2.0 * slope * target, 0.0))
    denominator = ya + root
    t = np.where(denominator > 0.0, 2.0 * target / np.where(denominator > 0.0, denominator, 1.0), 0.0)
    return pick(x0) + np.clip(t, 0.0, hk)


def defuzzify_scalar(xs: list[float], left: list[float], right: list[float], method: str) -> float:
    """Plain-Python :func:`defuzzify` of one aggregate (NaN if it is zero)."""
    n = len(xs)
    if method in ("centroid", "bisector"):
        areas = [0.5 * (xs[k + 1] - xs[k]) * (right[k] + left[k + 1]) for k in range(n - 1)]
        total = math.fsum(areas)
        if not total > 0.0:
            return math.nan
        if method == "centroid":
            moment = 0.0
            for k in range(n - 1):
                x0, x1, y0, y1 = xs[k], xs[k + 1], right[k], left[k + 1]
                moment += (x1 - x0) * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1))
            return moment / (6.0 * total)
        half, cumulative = 0.5 * total, 0.0
        for k, area in enumerate(areas):
            if cumulative + area >= half:
                h = xs[k + 1] - xs[k]
                target, y0 = half - cumulative, right[k]
                slope = (left[k + 1] - y0) / h if h > 0.0 else 0.0
                denominator = y0 + math.sqrt(max(y0 * y0 + 2.0 * slope * target, 0.0))
                t = 2.0 * target / denominator if denominator > 0.0 else 0.0
                return xs[k] + min(max(t, 0.0), h)
            cumulative += area
        return xs[-1]
    peak = max(max(left), max(right))
    if not peak > 0.0:
        return math.nan
    threshold = peak * (1.0 - MAX_TOLERANCE)
    points = [x for x, lo, hi in zip(xs, left, right, strict=True) if lo >= threshold or hi >= threshold]
    if method == "som":
        return points[0]
    if method == "lom":
        return points[-1]
    length = weighted = 0.0
    for k in range(n - 1):
        h = xs[k + 1] - xs[k]
        if h > 0.0 and right[k] >= threshold and left[k + 1] >= threshold:
            length += h
            weighted += h * (xs[k] + xs[k + 1])
    if length > 0.0:
        return weighted / (2.0 * length)
    distinct = sorted(set(points))
    return math.fsum(distinct) / len(distinct)
