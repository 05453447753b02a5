"""Membership functions with MATLAB's names and parameter order: trimf, trapmf, gaussmf, gbellmf, sigmf.

Every function is a frozen value, checked when it is built, evaluated either on arrays
(``mf(x)``) or on one float in plain Python (``mf.scalar(x)``, the hot path). The two
piecewise-linear shapes also report themselves as a trapezoid ``(a, b, c, d)``, which is
what lets :mod:`afsmc.fuzzy.defuzzify` compute Mamdani centroids exactly.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import astuple, dataclass, fields
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError, UnknownNameError

Vector = NDArray[np.float64]


def trapezoid_values(
    x: NDArray[np.float64],
    a: ArrayLike,
    b: ArrayLike,
    c: ArrayLike,
    d: ArrayLike,
    side: int = 0,
) -> NDArray[np.float64]:
    """Trapezoid membership ``(a, b, c, d)`` at ``x``, parameters broadcast against ``x``.

    A vertical edge (``a == b`` or ``c == d``) takes the value 1 at the edge, as in MATLAB.
    ``side = -1`` and ``side = +1`` give the left and right limits there instead, which the
    exact defuzzifiers need; elsewhere the three agree. Infinite ``a = b`` or ``c = d``
    make shoulders that stay at 1 beyond ``b`` or ``c``.
    """
    a_, b_, c_, d_ = (np.asarray(p, dtype=float) for p in (a, b, c, d))
    with np.errstate(invalid="ignore", divide="ignore"):
        up = (x >= b_) if side >= 0 else (x > b_)
        down = (x <= c_) if side <= 0 else (x < c_)
        rise = np.where(up, 1.0, np.where(x > a_, (x - a_) / (b_ - a_), 0.0))
        fall = np.where(down, 1.0, np.where(x < d_, (d_ - x) / (d_ - c_), 0.0))
    return np.minimum(rise, fall)


def trapezoid_scalar(x: float, a: float, b: float, c: float, d: float) -> float:
    """Plain-Python :func:`trapezoid_values` for one float (``side = 0``)."""
    if x < b:
        if x <= a:
            return 0.0
        rise = (x - a) / (b - a)
    else:
        rise = 1.0
    if x > c:
        if x >= d:
            return 0.0
        fall = (d - x) / (d - c)
        return fall if fall < rise else rise
    return rise


class MembershipFunction(ABC):
    """A fuzzy set's membership function ``mu: R -> [0, 1]``.

    Attributes:
        matlab_name: The MATLAB Fuzzy Logic Toolbox type (``"trimf"``...).
    """

    matlab_name: ClassVar[str]

    @property
    def params(self) -> tuple[float, ...]:
        """Parameters in MATLAB's order, as written in a .fis file."""
        return tuple(float(p) for p in astuple(self))  # type: ignore[call-overload]

    @abstractmethod
    def __call__(self, x: ArrayLike) -> Vector:
        """Membership of every element of ``x`` (any shape)."""

    @abstractmethod
    def scalar(self, x: float) -> float:
        """Membership of one float, in plain Python."""

    def trapezoid(self) -> tuple[float, float, float, float] | None:
        """``(a, b, c, d)`` when the function is piecewise linear, else None."""
        return None

    @abstractmethod
    def center(self, low: float, high: float) -> float:
        """Middle of the set's highest part within ``[low, high]``: the center-average center."""

    def _check(self, ok: bool, expected: str) -> None:
        if not ok:
            raise InvalidParameterError(self.matlab_name, self.params, expected)


@dataclass(frozen=True)
class Triangular(MembershipFunction):
    """``trimf [a b c]``: 0 at ``a``, 1 at ``b``, 0 at ``c`` (``a <= b <= c``, ``a < c``).

    ``a == b`` or ``b == c`` give a vertical edge, the usual way to draw a shoulder at the
    edge of a universe (e.g. ``[-1 -1 -2/3]``).
    """

    a: float
    b: float
    c: float
    matlab_name: ClassVar[str] = "trimf"

    def __post_init__(self) -> None:
        finite = all(math.isfinite(p) for p in self.params)
        self._check(finite and self.a <= self.b <= self.c and self.a < self.c, "finite, a <= b <= c, a < c")

    def __call__(self, x: ArrayLike) -> Vector:
        return trapezoid_values(np.asarray(x, dtype=float), self.a, self.b, self.b, self.c)

    def scalar(self, x: float) -> float:
        return trapezoid_scalar(x, self.a, self.b, self.b, self.c)

    def trapezoid(self) -> tuple[float, float, float, float]:
        return (self.a, self.b, self.b, self.c)

    def center(self, low: float, high: float) -> float:
        return min(max(self.b, low), high)


@dataclass(frozen=True)
class Trapezoidal(MembershipFunction):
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

    def __call__(self, x: ArrayLike) -> Vector:
        return trapezoid_values(np.asarray(x, dtype=float), self.a, self.b, self.c, self.d)

    def scalar(self, x: float) -> float:
        return trapezoid_scalar(x, self.a, self.b, self.c, self.d)

    def trapezoid(self) -> tuple[float, float, float, float]:
        return (self.a, self.b, self.c, self.d)

    def center(self, low: float, high: float) -> float:
        return 0.5 * (min(max(self.b, low), high) + min(max(self.c, low), high))


@dataclass(frozen=True)
class Gaussian(MembershipFunction):
    """``gaussmf [sigma c]``: ``exp(-(x - c)^2 / (2 sigma^2))``, ``sigma > 0``."""

    sigma: float
    c: float
    matlab_name: ClassVar[str] = "gaussmf"

    def __post_init__(self) -> None:
        finite = all(math.isfinite(p) for p in self.params)
        self._check(finite and self.sigma > 0.0, "finite with sigma > 0")

    def __call__(self, x: ArrayLike) -> Vector:
        with np.errstate(over="ignore", under="ignore"):
            z = (np.asarray(x, dtype=float) - self.c) / self.sigma
            return np.exp(-0.5 * z * z)

    def scalar(self, x: float) -> float:
        z = (x - self.c) / self.sigma
        return math.exp(-0.5 * z * z)

    def center(self, low: float, high: float) -> float:
        return min(max(self.c, low), high)


@dataclass(frozen=True)
class GeneralizedBell(MembershipFunction):
    """``gbellmf [a b c]``: ``1 / (1 + |(x - c) / a|^(2 b))``, width ``a > 0``, slope ``b > 0``."""

    a: float
    b: float
    c: float
    matlab_name: ClassVar[str] = "gbellmf"

    def __post_init__(self) -> None:
        finite = all(math.isfinite(p) for p in self.params)
        self._check(finite and self.a > 0.0 and self.b > 0.0, "finite with a > 0 and b > 0")

    def __call__(self, x: ArrayLike) -> Vector:
        with np.errstate(over="ignore", under="ignore"):
            z = np.abs((np.asarray(x, dtype=float) - self.c) / self.a)
            return 1.0 / (1.0 + z ** (2.0 * self.b))

    def scalar(self, x: float) -> float:
        z = abs((x - self.c) / self.a)
        try:
            return 1.0 / (1.0 + z ** (2.0 * self.b))
        except OverflowError:
            return 0.0

    def center(self, low: float, high: float) -> float:
        return min(max(self.c, low), high)


@dataclass(frozen=True)
class Sigmoid(MembershipFunction):
    """``sigmf [a c]``: ``1 / (1 + exp(-a (x - c)))``; ``a > 0`` opens right, ``a < 0`` left."""

    a: float
    c: float
    matlab_name: ClassVar[str] = "sigmf"

    def __post_init__(self) -> None:
        finite = all(math.isfinite(p) for p in self.params)
        self._check(finite and self.a != 0.0, "finite with a != 0")

    def __call__(self, x: ArrayLike) -> Vector:
        with np.errstate(over="ignore", under="ignore"):
            return 1.0 / (1.0 + np.exp(-self.a * (np.asarray(x, dtype=float) - self.c)))

    def scalar(self, x: float) -> float:
        z = -self.a * (x - self.c)
        return 0.0 if z > 700.0 else 1.0 / (1.0 + math.exp(z))

    def center(self, low: float, high: float) -> float:
        return high if self.a > 0.0 else low


#: Membership function classes by MATLAB type name.
MEMBERSHIP_TYPES: dict[str, type[MembershipFunction]] = {
    cls.matlab_name: cls for cls in (Triangular, Trapezoidal, Gaussian, GeneralizedBell, Sigmoid)
}


def membership_function(kind: str, params: ArrayLike) -> MembershipFunction:
    """Build a membership function from its MATLAB type name and parameter vector.

    Raises:
        UnknownNameError: ``kind`` is not one of :data:`MEMBERSHIP_TYPES`.
        InvalidParameterError: Wrong number of parameters, or parameters out of order.
    """
    try:
        cls = MEMBERSHIP_TYPES[kind]
    except KeyError:
        raise UnknownNameError("membership function type", kind, tuple(MEMBERSHIP_TYPES)) from None
    values = tuple(float(p) for p in np.atleast_1d(np.asarray(params, dtype=float)))
    count = len(fields(cls))  # type: ignore[arg-type]
    if len(values) != count:
        raise InvalidParameterError(kind, values, f"{count} parameters")
    return cls(*values)
