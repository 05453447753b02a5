"""What every membership function is, and the trapezoid that the piecewise-linear ones share."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import astuple
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError

Vector = NDArray[np.float64]
#: Points of the universe sampled by :meth:`MembershipFunction.center` when no closed form is known.
CENTER_SAMPLES = 1001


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
    """Plain-Python :func:`trapezoid_values` for one float (``side = 0``: 1 on a vertical edge)."""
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


def trapezoid_limit(x: float, a: float, b: float, c: float, d: float, side: int) -> float:
    """The left (``side = -1``) or right (``+1``) limit of :func:`trapezoid_scalar` at ``x``.

    They differ from the value only at a vertical edge: 0 left of a rising one, 0 right of
    a falling one.
    """
    if (side < 0 and x == a == b) or (side > 0 and x == c == d):
        return 0.0
    return trapezoid_scalar(x, a, b, c, d)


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

    def breakpoints(self) -> tuple[float, ...] | None:
        """Points between which the function is either 0 throughout or positive throughout.

        None for functions that are positive on the whole real line (Gaussians, bells,
        sigmoids); the breakpoints of a trapezoid are its vertices.
        """
        return self.trapezoid()

    def center(self, low: float, high: float) -> float:
        """Middle of the set's highest part within ``[low, high]``: the center-average center.

        This default samples the universe (:data:`CENTER_SAMPLES` points) and averages the
        points at the maximum; the shapes with a closed form override it.
        """
        x = np.linspace(low, high, CENTER_SAMPLES)
        mu = self(x)
        return float(x[mu >= mu.max() * (1.0 - 1e-12)].mean())

    def _check(self, ok: bool, expected: str) -> None:
        if not ok:
            raise InvalidParameterError(self.matlab_name, self.params, expected)


def clamp(x: float, low: float, high: float) -> float:
    """``x`` within ``[low, high]``."""
    return min(max(x, low), high)
