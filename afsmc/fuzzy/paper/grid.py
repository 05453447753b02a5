"""The paper's kind of system, compiled: two uniform triangular inputs, a full rule table,
min inference and center-average defuzzification, evaluated on its grid of cells.

This is the controllers' hot path (under a microsecond per call in plain Python). The
general engine (:class:`~afsmc.fuzzy.mamdani.MamdaniSystem`) evaluates the same system,
and any other; :meth:`FuzzySystem.to_mamdani` gives the equivalent general system.
:class:`TwoInputSystem` is what the controllers need of either.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.fuzzy.paper.partition import TriangularPartition
from afsmc.fuzzy.paper.rule_table import RuleTable
from afsmc.fuzzy.rule_system import PairwiseEvaluation

if TYPE_CHECKING:
    from afsmc.fuzzy.defuzzify import MamdaniDefuzzification
    from afsmc.fuzzy.explain import Explanation
    from afsmc.fuzzy.mamdani import MamdaniSystem
    from afsmc.fuzzy.sugeno import SugenoSystem

Vector = NDArray[np.float64]


class TwoInputSystem(Protocol):
    """What the reaching law and the supervisor need from a fuzzy system.

    :class:`FuzzySystem`, and :class:`~afsmc.fuzzy.mamdani.MamdaniSystem` or
    :class:`~afsmc.fuzzy.sugeno.SugenoSystem` with two inputs, all qualify.
    """

    @property
    def output_range(self) -> tuple[float, float]:
        """Universe of the (first) output."""
        ...

    def evaluate_each(self, x: Vector, y: Vector) -> Vector:
        """Output for each pair ``(x[k], y[k])`` of two short vectors."""
        ...


@dataclass(frozen=True)
class FuzzySystem(PairwiseEvaluation):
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
    _cells: tuple[tuple[float, float, float, float], ...] = field(init=False, repr=False, compare=False)
    _grid: tuple[float, float, float, float, int, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        centers = self.output.centers[self.rules.output_indices(self.x, self.y, self.output)]
        # Corners of each cell [row j, column i] of the input grid, flattened for np.take:
        # (z[j, i], z[j, i + 1], z[j + 1, i], z[j + 1, i + 1]).
        corners = np.stack([centers[:-1, :-1], centers[:-1, 1:], centers[1:, :-1], centers[1:, 1:]], axis=-1)
        object.__setattr__(self, "_cell_centers", corners.reshape(-1, 4))
        # Plain-float copies for the scalar path: numpy calls cost more than the arithmetic.
        object.__setattr__(self, "_cells", tuple(tuple(row) for row in corners.reshape(-1, 4).tolist()))
        grid = (self.x.low, 1.0 / self.x.width, self.y.low, 1.0 / self.y.width, self.x.size, self.y.size)
        object.__setattr__(self, "_grid", grid)

    @property
    def output_range(self) -> tuple[float, float]:
        """Smallest and largest output: the centers of the outermost output terms."""
        return float(self.output.low), float(self.output.high)

    def to_mamdani(self, defuzzification: MamdaniDefuzzification = "center-average") -> MamdaniSystem:
        """The same system for the general engine; with center-average it gives the same outputs.

        The outer sets become half triangles (``[low, low, low + w]``), which inside the
        universe is what the clamped shoulders of :class:`TriangularPartition` are.
        """
        from afsmc.fuzzy.mamdani import MamdaniSystem

        rules = self.rules.to_rules(self.x.name, self.y.name, self.output.name, self.x.terms, self.y.terms)
        inputs = [self.x.to_variable(), self.y.to_variable()]
        return MamdaniSystem(
            self.name, inputs, [self.output.to_variable()], rules, defuzzification=defuzzification
        )

    def to_sugeno(self) -> SugenoSystem:
        """The equivalent zero-order Sugeno system (constant outputs at the centers, wtaver, min)."""
        return self.to_mamdani().to_sugeno()

    def explain(self, values: Sequence[float]) -> Explanation:
        """Why the system decides what it does at ``values = (x, y)``: the rules that fire, with
        what strength, the output sets' heights and the center-average value (of
        :meth:`to_mamdani`, equal to this grid's to rounding)."""
        return self.to_mamdani().explain(values)

    @property
    def compiled(self) -> tuple[tuple[float, float, float, float, int, int], Vector]:
        """What :meth:`evaluate_scalar` reads: (x low, 1/x width, y low, 1/y width, x terms, y terms)
        and the outputs at the four corners of each cell, shape (cells, 4) (for compiled kernels)."""
        return self._grid, self._cell_centers

    def rule_centers(self) -> Vector:
        """Centre of each rule's consequent, shape (y.size, x.size)."""
        return self.output.centers[self.rules.output_indices(self.x, self.y, self.output)]

    def __call__(self, x: ArrayLike, y: ArrayLike) -> Vector:
        """Crisp output for inputs of any matching shape (scalars or arrays)."""
        x_arr = np.asarray(x, dtype=float)
        y_arr = np.asarray(y, dtype=float)
        return self.evaluate(x_arr, y_arr)

    def evaluate_scalar(self, x: float, y: float) -> float:
        """Crisp output for one pair of floats: the controllers' hot path, in plain Python."""
        x_low, x_inv, y_low, y_inv, nx, ny = self._grid
        u = (x - x_low) * x_inv
        u = 0.0 if u < 0.0 else (nx - 1.0 if u > nx - 1.0 else u)
        w = (y - y_low) * y_inv
        w = 0.0 if w < 0.0 else (ny - 1.0 if w > ny - 1.0 else w)
        i = min(int(u), nx - 2)
        j = min(int(w), ny - 2)
        f = u - i
        g = w - j
        f1 = 1.0 - f
        g1 = 1.0 - g
        z00, z01, z10, z11 = self._cells[j * (nx - 1) + i]
        w00 = f1 if f1 < g1 else g1
        w01 = f if f < g1 else g1
        w10 = f1 if f1 < g else g
        w11 = f if f < g else g
        return (w00 * z00 + w01 * z01 + w10 * z10 + w11 * z11) / (w00 + w01 + w10 + w11)

    def evaluate(self, x: Vector, y: Vector) -> Vector:
        """Crisp output for float arrays of the same shape, vectorized (surfaces, batches)."""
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
