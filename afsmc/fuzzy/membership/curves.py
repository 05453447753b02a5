"""The smooth sets, with MATLAB's definitions: Gaussians, bells, sigmoids and the S, Z and Pi curves.

None of these is piecewise linear, so a Mamdani output made of them is sampled (see
:class:`~afsmc.fuzzy.mamdani.MamdaniSystem`'s ``resolution``). Each is evaluated on arrays
(numpy, without overflow warnings) and on one float in plain Python.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from afsmc.fuzzy.membership.base import MembershipFunction, Vector, clamp

#: Beyond this, exp(-z) is 0 in double precision and exp(z) overflows.
_EXP_LIMIT = 700.0


def _finite(mf: MembershipFunction) -> bool:
    return all(math.isfinite(p) for p in mf.params)


def _gauss(x: float, sigma: float, c: float) -> float:
    z = (x - c) / sigma
    return math.exp(-0.5 * z * z)


def _sigmoid(x: float, a: float, c: float) -> float:
    z = -a * (x - c)
    return 0.0 if z > _EXP_LIMIT else 1.0 / (1.0 + math.exp(z))


def _sigmoids(x: ArrayLike, a: float, c: float) -> Vector:
    with np.errstate(over="ignore", under="ignore"):
        return 1.0 / (1.0 + np.exp(-a * (np.asarray(x, dtype=float) - c)))


@dataclass(frozen=True)
class Gaussian(MembershipFunction):
    """``gaussmf [sigma c]``: ``exp(-(x - c)^2 / (2 sigma^2))``, ``sigma > 0``."""

    sigma: float
    c: float
    matlab_name: ClassVar[str] = "gaussmf"

    def __post_init__(self) -> None:
        self._check(_finite(self) and self.sigma > 0.0, "finite with sigma > 0")

    def __call__(self, x: ArrayLike) -> Vector:
        with np.errstate(over="ignore", under="ignore"):
            z = (np.asarray(x, dtype=float) - self.c) / self.sigma
            return np.exp(-0.5 * z * z)

    def scalar(self, x: float) -> float:
        return _gauss(x, self.sigma, self.c)

    def center(self, low: float, high: float) -> float:
        return clamp(self.c, low, high)


@dataclass(frozen=True)
class Gaussian2(MembershipFunction):
    """``gauss2mf [sigma1 c1 sigma2 c2]``: a Gaussian left of ``c1`` times one right of ``c2``.

    With ``c1 <= c2`` the set is 1 on ``[c1, c2]``; with ``c1 > c2`` it peaks below 1
    (MATLAB's definition: each factor is 1 on its inner side).
    """

    sigma1: float
    c1: float
    sigma2: float
    c2: float
    matlab_name: ClassVar[str] = "gauss2mf"

    def __post_init__(self) -> None:
        self._check(_finite(self) and self.sigma1 > 0.0 and self.sigma2 > 0.0, "finite with sigmas > 0")

    def __call__(self, x: ArrayLike) -> Vector:
        arr = np.asarray(x, dtype=float)
        with np.errstate(over="ignore", under="ignore"):
            left = np.where(arr < self.c1, np.exp(-0.5 * ((arr - self.c1) / self.sigma1) ** 2), 1.0)
            right = np.where(arr > self.c2, np.exp(-0.5 * ((arr - self.c2) / self.sigma2) ** 2), 1.0)
        return left * right

    def scalar(self, x: float) -> float:
        left = _gauss(x, self.sigma1, self.c1) if x < self.c1 else 1.0
        return left * (_gauss(x, self.sigma2, self.c2) if x > self.c2 else 1.0)

    def center(self, low: float, high: float) -> float:
        if self.c1 <= self.c2:
            return 0.5 * (clamp(self.c1, low, high) + clamp(self.c2, low, high))
        s1, s2 = self.sigma1**2, self.sigma2**2  # the product's peak, between c2 and c1
        return clamp((self.c1 * s2 + self.c2 * s1) / (s1 + s2), low, high)


@dataclass(frozen=True)
class GeneralizedBell(MembershipFunction):
    """``gbellmf [a b c]``: ``1 / (1 + |(x - c) / a|^(2 b))``, width ``a > 0``, slope ``b > 0``."""

    a: float
    b: float
    c: float
    matlab_name: ClassVar[str] = "gbellmf"

    def __post_init__(self) -> None:
        self._check(_finite(self) and self.a > 0.0 and self.b > 0.0, "finite with a > 0 and b > 0")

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
        return clamp(self.c, low, high)


@dataclass(frozen=True)
class Sigmoid(MembershipFunction):
    """``sigmf [a c]``: ``1 / (1 + exp(-a (x - c)))``; ``a > 0`` opens right, ``a < 0`` left."""

    a: float
    c: float
    matlab_name: ClassVar[str] = "sigmf"

    def __post_init__(self) -> None:
        self._check(_finite(self) and self.a != 0.0, "finite with a != 0")

    def __call__(self, x: ArrayLike) -> Vector:
        return _sigmoids(x, self.a, self.c)

    def scalar(self, x: float) -> float:
        return _sigmoid(x, self.a, self.c)

    def center(self, low: float, high: float) -> float:
        return high if self.a > 0.0 else low


@dataclass(frozen=True)
class DifferenceSigmoid(MembershipFunction):
    """``dsigmf [a1 c1 a2 c2]``: ``|sigmf(x; a1, c1) - sigmf(x; a2, c2)|`` (MATLAB's definition)."""

    a1: float
    c1: float
    a2: float
    c2: float
    matlab_name: ClassVar[str] = "dsigmf"

    def __post_init__(self) -> None:
        self._check(_finite(self), "finite")

    def __call__(self, x: ArrayLike) -> Vector:
        return np.abs(_sigmoids(x, self.a1, self.c1) - _sigmoids(x, self.a2, self.c2))

    def scalar(self, x: float) -> float:
        return abs(_sigmoid(x, self.a1, self.c1) - _sigmoid(x, self.a2, self.c2))


@dataclass(frozen=True)
class ProductSigmoid(MembershipFunction):
    """``psigmf [a1 c1 a2 c2]``: ``sigmf(x; a1, c1) * sigmf(x; a2, c2)``."""

    a1: float
    c1: float
    a2: float
    c2: float
    matlab_name: ClassVar[str] = "psigmf"

    def __post_init__(self) -> None:
        self._check(_finite(self), "finite")

    def __call__(self, x: ArrayLike) -> Vector:
        return _sigmoids(x, self.a1, self.c1) * _sigmoids(x, self.a2, self.c2)

    def scalar(self, x: float) -> float:
        return _sigmoid(x, self.a1, self.c1) * _sigmoid(x, self.a2, self.c2)


def _s_curve(x: Vector, a: float, b: float) -> Vector:
    """MATLAB's ``smf``: 0 up to ``a``, two parabolas meeting at 1/2 halfway, 1 from ``b``."""
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return np.where(t <= 0.5, 2.0 * t * t, 1.0 - 2.0 * (1.0 - t) ** 2)


def _s_scalar(x: float, a: float, b: float) -> float:
    if x <= a:
        return 0.0
    if x >= b:
        return 1.0
    t = (x - a) / (b - a)
    return 2.0 * t * t if t <= 0.5 else 1.0 - 2.0 * (1.0 - t) ** 2


@dataclass(frozen=True)
class SCurve(MembershipFunction):
    """``smf [a b]``: 0 up to ``a``, rising along two parabolas (1/2 halfway) to 1 at ``b`` (``a < b``)."""

    a: float
    b: float
    matlab_name: ClassVar[str] = "smf"

    def __post_init__(self) -> None:
        self._check(_finite(self) and self.a < self.b, "finite with a < b")

    def __call__(self, x: ArrayLike) -> Vector:
        return _s_curve(np.asarray(x, dtype=float), self.a, self.b)

    def scalar(self, x: float) -> float:
        return _s_scalar(x, self.a, self.b)

    def breakpoints(self) -> tuple[float, ...]:
        return (self.a, self.b)

    def center(self, low: float, high: float) -> float:
        return 0.5 * (clamp(self.b, low, high) + high)


@dataclass(frozen=True)
class ZCurve(MembershipFunction):
    """``zmf [a b]``: 1 up to ``a``, falling along two parabolas (1/2 halfway) to 0 at ``b`` (``a < b``)."""

    a: float
    b: float
    matlab_name: ClassVar[str] = "zmf"

    def __post_init__(self) -> None:
        self._check(_finite(self) and self.a < self.b, "finite with a < b")

    def __call__(self, x: ArrayLike) -> Vector:
        return 1.0 - _s_curve(np.asarray(x, dtype=float), self.a, self.b)

    def scalar(self, x: float) -> float:
        return 1.0 - _s_scalar(x, self.a, self.b)

    def breakpoints(self) -> tuple[float, ...]:
        return (self.a, self.b)

    def center(self, low: float, high: float) -> float:
        return 0.5 * (low + clamp(self.a, low, high))


@dataclass(frozen=True)
class PiCurve(MembershipFunction):
    """``pimf [a b c d]``: ``smf(x; a, b) * zmf(x; c, d)``, 1 on ``[b, c]`` (``a < b``, ``c < d``)."""

    a: float
    b: float
    c: float
    d: float
    matlab_name: ClassVar[str] = "pimf"

    def __post_init__(self) -> None:
        self._check(_finite(self) and self.a < self.b and self.c < self.d, "finite with a < b and c < d")

    def __call__(self, x: ArrayLike) -> Vector:
        arr = np.asarray(x, dtype=float)
        return _s_curve(arr, self.a, self.b) * (1.0 - _s_curve(arr, self.c, self.d))

    def scalar(self, x: float) -> float:
        return _s_scalar(x, self.a, self.b) * (1.0 - _s_scalar(x, self.c, self.d))

    def breakpoints(self) -> tuple[float, ...]:
        return (self.a, self.b, self.c, self.d)

    def center(self, low: float, high: float) -> float:
        if self.b <= self.c:
            return 0.5 * (clamp(self.b, low, high) + clamp(self.c, low, high))
        return super().center(low, high)
