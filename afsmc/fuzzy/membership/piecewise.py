"""The piecewise-linear sets: trimf, trapmf, linzmf and linsmf, each a trapezoid ``(a, b, c, d)``.

Being trapezoids is what lets :mod:`afsmc.fuzzy.aggregate` and :mod:`afsmc.fuzzy.defuzzify`
compute Mamdani outputs made of them exactly, without sampling.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from afsmc.fuzzy.membership.base import (
    MembershipFunction,
    Vector,
    clamp,
    trapezoid_scalar,
    trapezoid_values,
)


class PiecewiseLinear(MembershipFunction):
    """A set given by its trapezoid: evaluated, centred and aggregated from ``(a, b, c, d)``.

    The vertices are kept as attributes ``_a`` ... ``_d`` too: :meth:`scalar` is the general
    engine's hot path, and passing four attributes is quicker than unpacking a tuple.
    """

    _trap: tuple[float, float, float, float]
    _a: float
    _b: float
    _c: float
    _d: float

    def _set_trapezoid(self, a: float, b: float, c: float, d: float) -> None:
        object.__setattr__(self, "_trap", (a, b, c, d))
        for name, value in zip(("_a", "_b", "_c", "_d"), self._trap, strict=True):
            object.__setattr__(self, name, value)

    def __call__(self, x: ArrayLike) -> Vector:
        return trapezoid_values(np.asarray(x, dtype=float), *self._trap)

    def scalar(self, x: float) -> float:
        return trapezoid_scalar(x, self._a, self._b, self._c, self._d)

    def trapezoid(self) -> tuple[float, float, float, float]:
        return self._trap

    def center(self, low: float, high: float) -> float:
        _, b, c, _ = self._trap
        return 0.5 * (clamp(b, low, high) + clamp(c, low, high))


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


@dataclass(frozen=True)
class Triangular(PiecewiseLinear):
    """``trimf [a b c]``: 0 at ``a``, 1 at ``b``, 0 at ``c`` (``a <= b <= c``, ``a < c``).

    ``a == b`` or ``b == c`` give a vertical edge, the usual way to draw a shoulder at the
    edge of a universe (e.g. ``[-1 -1 -2/3]``).
    """

    a: float
    b: float
    c: float
    matlab_name: ClassVar[str] = "trimf"

    def __post_init__(self) -> None:
        ok = _finite(self.a, self.b, self.c) and self.a <= self.b <= self.c and self.a < self.c
        self._check(ok, "finite, a <= b <= c, a < c")
        self._set_trapezoid(self.a, self.b, self.b, self.c)

    def center(self, low: float, high: float) -> float:
        return clamp(self.b, low, high)


@dataclass(frozen=True)
class Trapezoidal(PiecewiseLinear):
    """``trapmf [a b c d]``: rises on ``[a, b]``, 1 on ``[b, c]``, falls on ``[c, d]``.

    ``a = b = -inf`` makes a left shoulder and ``c = d = inf`` a right shoulder: the set
    stays at 1 beyond its core.
    """

    a: float
    b: float
    c: float
    d: float
    matlab_name: ClassVar[str] = "trapmf"

    def __post_init__(self) -> None:
        a, b, c, d = self.params
        ordered = a <= b <= c <= d and a < d and not any(math.isnan(p) for p in self.params)
        shoulders = (math.isfinite(a) or a == b == -math.inf) and (math.isfinite(d) or c == d == math.inf)
        inner = math.isfinite(b) or math.isfinite(c)
        self._check(
            ordered and shoulders and inner,
            "a <= b <= c <= d with a < d, infinite only as a = b = -inf or c = d = inf",
        )
        self._set_trapezoid(a, b, c, d)


@dataclass(frozen=True)
class LinearZ(PiecewiseLinear):
    """``linzmf [a b]``: 1 up to ``a``, falling in a straight line to 0 at ``b`` (``a <= b``)."""

    a: float
    b: float
    matlab_name: ClassVar[str] = "linzmf"

    def __post_init__(self) -> None:
        self._check(_finite(self.a, self.b) and self.a <= self.b, "finite with a <= b")
        self._set_trapezoid(-math.inf, -math.inf, self.a, self.b)


@dataclass(frozen=True)
class LinearS(PiecewiseLinear):
    """``linsmf [a b]``: 0 up to ``a``, rising in a straight line to 1 at ``b`` (``a <= b``)."""

    a: float
    b: float
    matlab_name: ClassVar[str] = "linsmf"

    def __post_init__(self) -> None:
        self._check(_finite(self.a, self.b) and self.a <= self.b, "finite with a <= b")
        self._set_trapezoid(self.a, self.b, math.inf, math.inf)
