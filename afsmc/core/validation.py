"""Checks run once at construction, so that the per-step code needs none."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError


def per_joint(field: str, value: ArrayLike, n: int, *, positive: bool = True) -> NDArray[np.float64]:
    """Return ``value`` as a float vector of length ``n`` (a scalar is broadcast).

    Raises:
        InvalidParameterError: Wrong length, non-finite entries, or (when ``positive``)
            entries that are not strictly positive.
    """
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise InvalidParameterError(field, value, f"a scalar or {n} values (one per joint)")
    if not np.all(np.isfinite(arr)):
        raise InvalidParameterError(field, value, "finite")
    if positive and not np.all(arr > 0.0):
        raise InvalidParameterError(field, value, "strictly positive")
    return arr


def positive_float(field: str, value: float) -> float:
    """Return ``value`` as a float, raising unless it is finite and > 0."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(field, value, "a positive number") from None
    if not math.isfinite(x) or x <= 0.0:
        raise InvalidParameterError(field, value, "a positive number")
    return x


def steps_per_period(period: float, dt: float) -> int:
    """Number of physics steps in a control period, which must be a whole multiple of ``dt``."""
    ratio = period / dt
    k = round(ratio)
    if k < 1 or abs(ratio - k) > 1e-9 * max(1.0, ratio):
        raise InvalidParameterError("control_dt", period, f"a whole multiple of dt = {dt} s")
    return k
