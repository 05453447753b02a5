"""Linguistic variables: a universe of discourse and named fuzzy sets on it."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError, UnknownNameError
from afsmc.fuzzy.membership import MembershipFunction


def check_universe(name: str, low: float, high: float, point: bool = False) -> tuple[float, float]:
    """``(low, high)`` as floats, or InvalidParameterError naming ``name.universe``.

    Args:
        name: Variable name, for the message.
        low: Lower edge.
        high: Upper edge.
        point: Accept ``low == high`` (a Sugeno output's range, which only sets its default).
    """
    try:
        lo, hi = float(low), float(high)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name}.universe", (low, high), "two numbers low < high") from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi < lo or (hi == lo and not point):
        relation = "low <= high" if point else "low < high"
        raise InvalidParameterError(f"{name}.universe", (low, high), f"an interval with {relation}")
    return lo, hi


def index_of(field: str, names: tuple[str, ...], name: str) -> int:
    """Position of ``name`` in ``names``, or UnknownNameError for ``field`` listing the names.

    Args:
        field: What is looked up, for the message (``"term of e"``, ``"input variable"``).
        names: The known names (terms of a variable, names of variables).
        name: The name to find.
    """
    try:
        return names.index(name)
    except ValueError:
        raise UnknownNameError(field, name, names) from None


class Variable:
    """A variable of a fuzzy system: its universe ``[low, high]`` and its terms.

    Args:
        name: Variable name (e.g. ``"e"``).
        universe: ``(low, high)``, the range of the variable, in its own unit.
        terms: Term name to membership function, in display order (NB ... PB); may be empty
            (MATLAB's ``NumMFs = 0``: an input that no rule tests).

    Raises:
        InvalidParameterError: Empty or reversed universe, an empty term name.
    """

    __slots__ = ("_centers", "functions", "high", "low", "name", "terms")

    def __init__(
        self, name: str, universe: tuple[float, float], terms: Mapping[str, MembershipFunction]
    ) -> None:
        self.name = str(name)
        self.low, self.high = check_universe(self.name, *universe)
        if any(not str(t).strip() for t in terms):
            raise InvalidParameterError(f"{self.name}.terms", tuple(terms), "non-empty names")
        for term, mf in terms.items():
            if not isinstance(mf, MembershipFunction):
                raise InvalidParameterError(f"{self.name}.{term}", mf, "a MembershipFunction")
        self.terms: tuple[str, ...] = tuple(str(t) for t in terms)
        self.functions: tuple[MembershipFunction, ...] = tuple(terms.values())
        self._centers = tuple(mf.center(self.low, self.high) for mf in self.functions)

    def __repr__(self) -> str:
        sets = ", ".join(f"{t}={mf!r}" for t, mf in zip(self.terms, self.functions, strict=True))
        return f"Variable({self.name!r}, ({self.low!r}, {self.high!r}), {sets})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Variable):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def _key(self) -> tuple[object, ...]:
        return (self.name, self.low, self.high, self.terms, self.functions)

    def __len__(self) -> int:
        return len(self.terms)

    def __iter__(self) -> Iterator[tuple[str, MembershipFunction]]:
        return iter(zip(self.terms, self.functions, strict=True))

    def __getitem__(self, term: str) -> MembershipFunction:
        return self.functions[self.index(term)]

    @property
    def universe(self) -> tuple[float, float]:
        """``(low, high)``."""
        return self.low, self.high

    @property
    def centers(self) -> NDArray[np.float64]:
        """Center of each term within the universe (the peaks of triangles)."""
        return np.array(self._centers)

    def index(self, term: str) -> int:
        """Position of a term name.

        Raises:
            UnknownNameError: Not a term of this variable; the message lists the terms.
        """
        return index_of(f"term of {self.name}", self.terms, term)

    def clip(self, x: ArrayLike) -> NDArray[np.float64]:
        """``x`` clamped to the universe."""
        return np.clip(np.asarray(x, dtype=float), self.low, self.high)

    def membership(self, x: ArrayLike) -> NDArray[np.float64]:
        """Membership of every term at ``x`` (not clamped), shape ``x.shape + (terms,)``."""
        arr = np.asarray(x, dtype=float)
        if not self.functions:
            return np.zeros((*arr.shape, 0))
        return np.stack([mf(arr) for mf in self.functions], axis=-1)

    def membership_scalar(self, x: float) -> list[float]:
        """Membership of every term at one float, in plain Python."""
        return [mf.scalar(x) for mf in self.functions]

    def uncovered_point(self) -> float | None:
        """A point of the universe where every term is 0, or None if the terms cover it.

        Exact: between consecutive breakpoints (:meth:`MembershipFunction.breakpoints`) each
        set is 0 throughout or positive throughout, so it vanishes inside a piece only if it
        vanishes at its middle. Gaussian, bell and sigmoid sets are positive everywhere. A
        variable without terms covers nothing (its low edge is returned).
        """
        points = {self.low, self.high}
        for mf in self.functions:
            breaks = mf.breakpoints()
            if breaks is None:
                return None
            points.update(p for p in breaks if self.low < p < self.high)
        if not self.functions:
            return self.low
        nodes = np.array(sorted(points))
        probes = np.concatenate([nodes, 0.5 * (nodes[:-1] + nodes[1:])])
        covered = self.membership(probes).max(axis=-1) > 0.0
        return None if covered.all() else float(probes[np.argmin(covered)])
