"""The paper's partitions: triangles with uniformly spaced peaks, each overlapping its neighbours by half.

This compact form (a universe and the term labels) is what the compiled grid
(:class:`~afsmc.fuzzy.paper.grid.FuzzySystem`) needs; :meth:`TriangularPartition.to_variable`
gives the same sets as a general :class:`~afsmc.fuzzy.variable.Variable`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.partition import uniform_partition
from afsmc.fuzzy.variable import Variable, check_universe, index_of


@dataclass(frozen=True)
class TriangularPartition:
    """Triangular fuzzy sets with uniformly spaced peaks, each overlapping its neighbours by half.

    Term ``k`` peaks at ``centers[k]`` and falls to zero at the neighbouring peaks, so at any
    point of the universe the memberships of at most two adjacent terms are non-zero and sum
    to one. The outermost terms are shoulders: inputs beyond the universe are clamped to it.

    Attributes:
        name: Variable name (e.g. ``"s"``).
        low: Lower edge of the universe, centre of the first term.
        high: Upper edge of the universe, centre of the last term.
        terms: Term labels from ``low`` to ``high`` (e.g. NB ... PB).
    """

    name: str
    low: float
    high: float
    terms: tuple[str, ...]
    centers: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        low, high = check_universe(self.name, self.low, self.high)
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        if len(self.terms) < 2:
            raise InvalidParameterError(f"{self.name}.terms", self.terms, "at least two labels")
        if len(set(self.terms)) != len(self.terms):
            raise InvalidParameterError(f"{self.name}.terms", self.terms, "distinct labels")
        object.__setattr__(self, "terms", tuple(self.terms))
        centers = np.linspace(self.low, self.high, len(self.terms))
        centers.setflags(write=False)
        object.__setattr__(self, "centers", centers)

    @property
    def size(self) -> int:
        """Number of terms."""
        return len(self.terms)

    @property
    def width(self) -> float:
        """Distance between neighbouring peaks (half the support of an inner set)."""
        return (self.high - self.low) / (self.size - 1)

    def index(self, term: str) -> int:
        """Position of a term label.

        Raises:
            UnknownNameError: Not a term of this partition; the message lists the terms.
        """
        return index_of(f"term of {self.name}", self.terms, term)

    def membership(self, x: ArrayLike) -> NDArray[np.float64]:
        """Degrees of membership of each term, shape ``x.shape + (size,)``, inputs clamped."""
        u = (np.clip(np.asarray(x, dtype=float), self.low, self.high) - self.low) / self.width
        return np.maximum(0.0, 1.0 - np.abs(u[..., None] - np.arange(self.size)))

    def to_variable(self) -> Variable:
        """The same sets as a general :class:`Variable` (shoulders drawn as half triangles)."""
        return uniform_partition(self.name, self.low, self.high, self.terms)
