"""Mamdani fuzzy systems of any number of inputs and outputs, with exact defuzzification."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.aggregate import (
    finite_traps,
    has_inner_jump,
    piecewise_linear_aggregate,
    piecewise_linear_aggregate_scalar,
    sampled_aggregate,
)
from afsmc.fuzzy.defuzzify import MAMDANI_METHODS, MamdaniDefuzzification, defuzzify, defuzzify_scalar
from afsmc.fuzzy.fuzzification import Fuzzifier, OutOfRange
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.rule_system import RuleSystem, output_defaults
from afsmc.fuzzy.rules import Rule, RuleBase
from afsmc.fuzzy.variable import Variable

if TYPE_CHECKING:
    from afsmc.fuzzy.sugeno import SugenoSystem

Array = NDArray[np.float64]
#: Points evaluated together by the exact defuzzifiers (bounds their temporary arrays).
CHUNK = 2048


@dataclass(frozen=True)
class _Output:
    """What one output needs at evaluation time, compiled once (arrays, and lists for the scalar path)."""

    low: float
    span: float
    default: float
    rules: NDArray[np.intp]  # rules acting on this output
    terms: NDArray[np.intp]  # their consequent terms
    centers: Array  # center of each rule's consequent
    onehot: NDArray[np.bool_]  # (rules, terms)
    by_term: NDArray[np.intp]  # this output's rules (positions in ``rules``) sorted by term
    starts: NDArray[np.intp]  # where each used term's run starts in ``by_term``
    used_terms: NDArray[np.intp]  # the terms some rule names
    traps: Array | None  # shifted finite trapezoids (terms, 4), None if not piecewise linear
    jumps: bool
    grid: Array | None  # sampling grid for sets that are not piecewise linear
    sampled: Array | None  # (terms, grid)
    term_of_rule: tuple[int, ...]  # consequent term of every rule of the base, -1 if none
    center_of_rule: tuple[float, ...]  # its center (0 if none)
    trap_list: tuple[tuple[float, float, float, float], ...]


class MamdaniSystem(RuleSystem):
    """A Mamdani rule base: fuzzify, fire the rules, shape and aggregate the output sets, defuzzify.

    Args:
        name: Name of the system.
        inputs: Input variables, in the order values are given.
        outputs: Output variables.
        rules: The rules (see :class:`~afsmc.fuzzy.rules.Rule`).
        operators: AND, OR, implication and aggregation methods (default min, max, min, max).
        defuzzification: ``"centroid"`` (default), ``"bisector"``, ``"mom"``, ``"som"``,
            ``"lom"`` or ``"center-average"`` (see :mod:`afsmc.fuzzy.defuzzify`).
        out_of_range: Inputs beyond their universe: ``"clamp"`` (default) or ``"raise"``.
        default: Output where no rule fires, one per output; default: the universe's middle
            (as MATLAB).
        resolution: Samples of the output universe for sets that are not piecewise linear
            (Gaussian, bell, sigmoid); triangles and trapezoids are handled exactly.

    Raises:
        InvalidParameterError: A bad method, policy, resolution or default, no outputs,
            repeated variable names, an uncovered input universe, a duplicate rule.
        UnknownNameError: A rule names an unknown variable or term.
    """

    def __init__(
        self,
        name: str,
        inputs: Sequence[Variable],
        outputs: Sequence[Variable],
        rules: Sequence[Rule],
        operators: Operators | None = None,
        defuzzification: MamdaniDefuzzification = "centroid",
        out_of_range: OutOfRange = "clamp",
        default: Sequence[float] | None = None,
        resolution: int = 1001,
    ) -> None:
        self.name = str(name)
        self.fuzzifier = Fuzzifier(inputs, out_of_range)
        self.outputs = tuple(outputs)
        self.operators = operators if operators is not None else Operators()
        if not isinstance(self.operators, Operators):
            raise InvalidParameterError("operators", operators, "an Operators")
        if not self.outputs or not all(isinstance(v, Variable) for v in self.outputs):
            raise InvalidParameterError("outputs", outputs, "at least one output Variable")
        names = [*self.fuzzifier.names, *(v.name for v in self.outputs)]
        if len(set(names)) != len(names):
            raise InvalidParameterError("variables", names, "distinct names")
        if defuzzification not in MAMDANI_METHODS:
            raise InvalidParameterError(
                "defuzzification", defuzzification, f"one of {', '.join(MAMDANI_METHODS)}"
            )
        self.defuzzification: MamdaniDefuzzification = defuzzification
        if not isinstance(resolution, int) or resolution < 3:
            raise InvalidParameterError("resolution", resolution, "an integer >= 3")
        self.resolution = resolution
        self.default = output_defaults(self.outputs, default)
        self.rule_base = RuleBase(
            self.fuzzifier.inputs, [(v.name, v.terms) for v in self.outputs], rules, self.operators
        )
        self._compiled = tuple(self._compile(o) for o in range(len(self.outputs)))

    def _compile(self, o: int) -> _Output:
        var = self.outputs[o]
        column = self.rule_base.consequents[:, o]
        rules = np.flatnonzero(column >= 0)
        terms = column[rules]
        onehot = terms[:, None] == np.arange(len(var))[None, :]
        shapes = [mf.trapezoid() for mf in var.functions]
        span = var.high - var.low
        grid = sampled = traps = None
        jumps = False
        if all(t is not None for t in shapes):
            raw = np.array(shapes, dtype=float)
            traps, jumps = finite_traps(raw, var.low, var.high), has_inner_jump(raw, var.low, var.high)
        else:
            grid = np.linspace(0.0, span, self.resolution)
            sampled = var.membership(grid + var.low).T.copy()
        centers = var.centers[terms]
        by_term = np.argsort(terms, kind="stable")
        used_terms, starts = np.unique(terms[by_term], return_index=True)
        trap_list = () if traps is None else tuple((t[0], t[1], t[2], t[3]) for t in traps.tolist())
        return _Output(
            var.low,
            span,
            self.default[o],
            rules,
            terms,
            centers,
            onehot,
            by_term,
            starts,
            used_terms,
            traps,
            jumps,
            grid,
            sampled,
            tuple(column.tolist()),
            tuple(np.where(column >= 0, var.centers[column], 0.0).tolist()),
            trap_list,
        )

    def arguments(self) -> dict[str, Any]:
        """The constructor arguments that rebuild this system."""
        return {**super().arguments(), "resolution": self.resolution}

    def to_sugeno(self) -> SugenoSystem:
        """The zero-order Sugeno system with each output set replaced by its center.

        Its ``wtaver`` output equals this system's center-average output exactly.
        """
        from afsmc.fuzzy.sugeno import SugenoOutput, SugenoSystem

        outputs = [
            SugenoOutput(v.name, v.universe, dict(zip(v.terms, v.centers.tolist(), strict=True)))
            for v in self.outputs
        ]
        return SugenoSystem(
            self.name,
            self.inputs,
            outputs,
            self.rules,
            self.operators,
            "wtaver",
            self.out_of_range,
            self.default,
        )

    # ---------------------------------------------------------------- evaluation
    def evaluate(self, x: ArrayLike) -> Array:
        """Crisp outputs, vectorized: ``x`` has a last axis of inputs, the result one of outputs."""
        flat, shape = self.fuzzifier.points(x)
        strengths = self.rule_base.firing(self.fuzzifier.memberships(flat))
        result = np.empty((flat.shape[0], len(self.outputs)))
        for o, out in enumerate(self._compiled):
            w = strengths[:, out.rules]
            if self.defuzzification == "center-average":
                total = w.sum(axis=1)
                with np.errstate(invalid="ignore", divide="ignore"):
                    z = np.where(total > 0.0, (w @ out.centers) / total, np.nan)
            else:
                z = np.concatenate([self._area(out, w[k : k + CHUNK]) for k in range(0, len(w), CHUNK)])
            result[:, o] = np.where(np.isnan(z) & ~np.isnan(flat).any(axis=1), out.default, z)
        return result.reshape((*shape, len(self.outputs)))

    def _area(self, out: _Output, w: Array) -> Array:
        """An area-based defuzzifier for a block of points, in the output's unit."""
        ops = self.operators
        clip, use_max = ops.implication == "min", ops.aggregation == "max"
        if clip and not use_max:  # sum of clipped sets: each rule shapes its own copy
            levels, sets = w, out.terms
        else:  # one set per term, at the max (or sum) of its rules' strengths
            levels = np.zeros((w.shape[0], out.onehot.shape[1]))
            if out.rules.size:
                reduce = np.maximum.reduceat if use_max else np.add.reduceat
                levels[:, out.used_terms] = reduce(w[:, out.by_term], out.starts, axis=1)
            sets = np.arange(out.onehot.shape[1])
        if out.traps is None:
            assert out.sampled is not None and out.grid is not None
            curve = sampled_aggregate(levels, out.sampled[sets], out.grid, clip, use_max)
        else:
            traps = out.traps[sets]
            active = max(int((levels > 0.0).sum(axis=1).max(initial=0)), 1)
            order = np.argsort(-levels, axis=1, kind="stable")[:, :active]
            curve = piecewise_linear_aggregate(
                np.take_along_axis(levels, order, axis=1), traps[order], out.span, clip, use_max, out.jumps
            )
        return out.low + defuzzify(curve, self.defuzzification)

    def evaluate_point(self, values: Sequence[float]) -> list[float]:
        """Crisp outputs for one point, in plain Python (no numpy on the piecewise-linear path)."""
        x = self.fuzzifier.point(values)
        if any(v != v for v in x):  # NaN
            return [math.nan] * len(self.outputs)
        strengths = self.rule_base.firing_scalar(self.fuzzifier.memberships_scalar(x))
        return [self._output_scalar(out, strengths) for out in self._compiled]

    def evaluate_scalar(self, *values: float) -> float:
        """The first output for one point given as floats, in plain Python."""
        x = self.fuzzifier.point(values)
        if any(v != v for v in x):  # NaN
            return math.nan
        strengths = self.rule_base.firing_scalar(self.fuzzifier.memberships_scalar(x))
        return self._output_scalar(self._compiled[0], strengths)

    def evaluate_each(self, x: Array, y: Array) -> Array:
        """First output for pairs of two short vectors, element by element (the controllers' call)."""
        scalar = self.evaluate_scalar
        return np.array([scalar(a, b) for a, b in zip(x.tolist(), y.tolist(), strict=True)])

    def _output_scalar(self, out: _Output, fired: list[tuple[int, float]]) -> float:
        term_of = out.term_of_rule
        if self.defuzzification == "center-average":
            num = total = 0.0
            center_of = out.center_of_rule
            for r, w in fired:
                if term_of[r] >= 0:
                    num += w * center_of[r]
                    total += w
            return num / total if total > 0.0 else out.default
        if out.traps is None:
            dense = np.zeros((1, len(term_of)))
            for r, w in fired:
                dense[0, r] = w
            return float(self._area(out, dense[:, out.rules])[0])
        ops = self.operators
        clip, use_max = ops.implication == "min", ops.aggregation == "max"
        traps = out.trap_list
        if clip and not use_max:
            sets = [(w, *traps[term_of[r]]) for r, w in fired if term_of[r] >= 0]
        else:
            level = [0.0] * len(traps)
            for r, w in fired:
                t = term_of[r]
                if t < 0:
                    continue
                if not use_max:
                    level[t] += w
                elif w > level[t]:
                    level[t] = w
            sets = [(lv, *traps[t]) for t, lv in enumerate(level) if lv > 0.0]
        if not sets:
            return out.default
        xs, left, right = piecewise_linear_aggregate_scalar(sets, out.span, clip, use_max, out.jumps)
        z = defuzzify_scalar(xs, left, right, self.defuzzification)
        return out.default if math.isnan(z) else out.low + z
