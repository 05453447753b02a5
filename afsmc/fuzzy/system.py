"""Two-input Mamdani fuzzy systems with min inference and center-average defuzzification."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.fuzzy.partition import TriangularPartition
from afsmc.fuzzy.rule_table import RuleTable

Vector = NDArray[np.float64]


@dataclass(frozen=True)
class FuzzySystem:
    """A complete rule base over two uniformly partitioned inputs.

    Each rule fires with strength ``min(mu_x, mu_y)``; the crisp output is the mean of the
    consequents' centres weighted by those strengths (center-average defuzzification):

    .. math:: z = \\frac{\\sum_l w_l \\, \\bar z_l}{\\sum_l w_l}, \\qquad
              w_l = \\min(\\mu_{X_l}(x), \\mu_{Y_l}(y))

    Inputs outside their universe are clamped to its edge. With triangular sets of 50 %
    overlap at most two terms of each input are active, so at most 2 x 2 rules fire and the
    evaluation is exact without sampling any universe.

    Attributes:
        name: Name of the system.
        x: First input (columns of the rule table).
        y: Second input (rows of the rule table).
        output: Output variable; only the centres of its terms are used.
        rules: The rule table.
    """

    name: str
    x: TriangularPartition
    y: TriangularPartition
    output: TriangularPartition
    rules: RuleTable
    _cell_centers: Vector = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        centers = self.output.centers[self.rules.output_indices(self.x, self.y, self.output)]
        # Corners of each cell [row j, column i] of the input grid, flattened for np.take:
        # (z[j, i], z[j, i + 1], z[j + 1, i], z[j + 1, i + 1]).
        corners = np.stack([centers[:-1, :-1], centers[:-1, 1:], centers[1:, :-1], centers[1:, 1:]], axis=-1)
        object.__setattr__(self, "_cell_centers", corners.reshape(-1, 4))

    def rule_centers(self) -> Vector:
        """Centre of each rule's consequent, shape (y.size, x.size)."""
        return self.output.centers[self.rules.output_indices(self.x, self.y, self.output)]

    def __call__(self, x: ArrayLike, y: ArrayLike) -> Vector:
        """Crisp output for inputs of any matching shape (scalars or arrays)."""
        x_arr = np.asarray(x, dtype=float)
        y_arr = np.asarray(y, dtype=float)
        return self.evaluate(x_arr, y_arr)

    def evaluate(self, x: Vector, y: Vector) -> Vector:
        """Crisp output for float arrays of the same shape; the controllers' hot path."""
        nx = self.x.size - 1
        u = np.clip((x - self.x.low) * (1.0 / self.x.width), 0.0, nx)
        w = np.clip((y - self.y.low) * (1.0 / self.y.width), 0.0, self.y.size - 1)
        i = np.minimum(u.astype(np.intp), nx - 1)
        j = np.minimum(w.astype(np.intp), self.y.size - 2)
        f = u - i
        g = w - j
        f1 = 1.0 - f
        g1 = 1.0 - g
        z = np.take(self._cell_centers, j * nx + i, axis=0)
        w00 = np.minimum(f1, g1)
        w01 = np.minimum(f, g1)
        w10 = np.minimum(f1, g)
        w11 = np.minimum(f, g)
        num = w00 * z[..., 0] + w01 * z[..., 1] + w10 * z[..., 2] + w11 * z[..., 3]
        return num / (w00 + w01 + w10 + w11)
