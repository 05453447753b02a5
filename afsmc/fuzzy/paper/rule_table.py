"""Two-input rule bases held as data: a matrix of output labels, as printed in the paper."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.paper.partition import TriangularPartition
from afsmc.fuzzy.rules import Rule


@dataclass(frozen=True)
class RuleTable:
    """The rules ``IF x is X_j AND y is Y_i THEN z is labels[i][j]`` for every pair of terms.

    Rows follow the terms of the second input ``y`` and columns those of the first input
    ``x``, which is the layout of the paper's Tables 1 (rows ṡ, columns s) and 2 (rows ė,
    columns e).

    Attributes:
        labels: Output labels, one row per term of ``y``, one column per term of ``x``.
    """

    labels: tuple[tuple[str, ...], ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "labels", tuple(tuple(row) for row in self.labels))

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, columns) = (terms of y, terms of x)."""
        return len(self.labels), len(self.labels[0]) if self.labels else 0

    def label(self, x_term: int, y_term: int) -> str:
        """Output label of the rule for term indices (x, y)."""
        return self.labels[y_term][x_term]

    def output_indices(
        self, x: TriangularPartition, y: TriangularPartition, z: TriangularPartition
    ) -> NDArray[np.intp]:
        """Index into ``z``'s terms of each rule's consequent, shape (y.size, x.size).

        Raises:
            InvalidParameterError: The table's shape does not match the input partitions.
            UnknownNameError: A label is not a term of the output variable.
        """
        if any(len(row) != x.size for row in self.labels) or len(self.labels) != y.size:
            raise InvalidParameterError(
                "rule table", self.shape, f"{y.size} rows ({y.name}) x {x.size} columns ({x.name})"
            )
        return np.array([[z.index(label) for label in row] for row in self.labels], dtype=np.intp)

    def to_rules(
        self, x: str, y: str, output: str, x_terms: tuple[str, ...], y_terms: tuple[str, ...]
    ) -> list[Rule]:
        """The table as a list of rules, row by row: ``IF x is X_j AND y is Y_i THEN output is labels[i][j]``.

        Args:
            x: Name of the first input (columns).
            y: Name of the second input (rows).
            output: Name of the output.
            x_terms: Terms of ``x``, one per column.
            y_terms: Terms of ``y``, one per row.
        """
        if any(len(row) != len(x_terms) for row in self.labels) or len(self.labels) != len(y_terms):
            raise InvalidParameterError(
                "rule table", self.shape, f"{len(y_terms)} rows ({y}) x {len(x_terms)} columns ({x})"
            )
        return [
            Rule({x: x_terms[j], y: y_terms[i]}, {output: label})
            for i, row in enumerate(self.labels)
            for j, label in enumerate(row)
        ]
